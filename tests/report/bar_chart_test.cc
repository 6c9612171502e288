#include "report/bar_chart.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/atomic_write.h"
#include "report/run_outputs.h"

namespace omninav::report {
namespace {

namespace fs = std::filesystem;

bool is_colour(const cv::Mat& img, int x, int y, const Rgb& c) {
  return img.at<cv::Vec3b>(y, x) == cv::Vec3b(c.b, c.g, c.r);
}

// Runs of `c` along row y: one per bar standing there.
int runs_on_row(const cv::Mat& img, int y, const Rgb& c) {
  int runs = 0;
  for (int x = 0; x < img.cols; ++x)
    runs += is_colour(img, x, y, c) && !is_colour(img, x - 1, y, c);
  return runs;
}

// A run's Fig. 16 chart as `omninav run` writes it: the PNG has the layout's size, one bar per
// stop standing on the x axis, each as high as run.json's count for its stop.
TEST(FloorBoundaryEdgePointsPng, OneBarPerStopAsHighAsRunJsonSays) {
  RunResult run;
  run.world = "corridor_20m";
  const std::vector<int> counts = {120, 45, 212, 7, 88, 150};
  for (size_t i = 0; i < counts.size(); ++i) {
    JudgedStop s;
    s.stop.index = static_cast<int>(i);
    s.stop.floor_boundary_edge_points = counts[i];
    run.stops.push_back(s);
  }
  const fs::path dir =
      fs::temp_directory_path() / ("omninav_bar_chart_" + std::to_string(getpid()));
  fs::create_directories(dir);
  OutputBatch batch;
  add_floor_boundary_edge_points_png(batch, dir / "chart.png", run);
  batch.commit();
  const cv::Mat png = cv::imread((dir / "chart.png").string(), cv::IMREAD_COLOR);
  fs::remove_all(dir);

  const BarChart chart = floor_boundary_edge_points_chart(run);
  const BarChartLayout l = bar_chart_layout(chart);
  ASSERT_EQ(png.cols, l.width_px);
  ASSERT_EQ(png.rows, l.height_px);
  EXPECT_EQ(l.width_px, 800);
  EXPECT_EQ(l.height_px, 480);
  EXPECT_EQ(l.y_max, 250.0);  // 212 rounded up to the tick spacing of 50
  const int above_axis = l.plot.br().y - 1;
  EXPECT_EQ(runs_on_row(png, above_axis, chart.colour), static_cast<int>(counts.size()));
  const RunOptions default_options;  // (a temporary here trips GCC 12's -Wmaybe-uninitialized)
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, default_options));
  for (size_t i = 0; i < counts.size(); ++i) {
    const int drawn = doc["per_stop"][i]["floor_boundary_edge_points"].get<int>();
    EXPECT_EQ(drawn, counts[i]);
    EXPECT_EQ(chart.values[i], drawn);
    // The bar's top is where its value lies on the y axis (a pixel either way: rounding).
    const int x = l.bar_centre_x(static_cast<int>(i)), top = l.y_px(drawn);
    EXPECT_TRUE(is_colour(png, x, top + 1, chart.colour)) << "stop " << i + 1;
    EXPECT_FALSE(is_colour(png, x, top - 2, chart.colour)) << "stop " << i + 1;
  }
  // Stops with nothing measured draw no bar, and the axis starts at zero all the same.
  run.stops[1].stop.floor_boundary_edge_points = 0;
  const cv::Mat with_zero = draw_bar_chart_png(floor_boundary_edge_points_chart(run));
  EXPECT_EQ(runs_on_row(with_zero, above_axis, chart.colour), static_cast<int>(counts.size()) - 1);
}

// Many stops widen the chart rather than squeeze the bars below a readable width.
TEST(BarChart, ManyBarsWidenTheImage) {
  BarChart chart;
  chart.values.assign(200, 3.0);
  chart.categories.assign(200, "9");
  const BarChartLayout l = bar_chart_layout(chart);
  EXPECT_GT(l.width_px, 800);
  EXPECT_GE(l.slot_px, 12.0);
  const cv::Mat png = draw_bar_chart_png(chart);
  EXPECT_EQ(runs_on_row(png, l.plot.br().y - 1, chart.colour), 200);
}

}  // namespace
}  // namespace omninav::report
