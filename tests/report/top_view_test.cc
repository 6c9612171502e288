#include "report/top_view.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/world_io.h"
#include "support/test_util.h"

namespace omninav::report {
namespace {

using omninav::testing::occurrences;

cv::Vec3b png_colour(const cv::Mat& img, const TopViewFrame& f, const Eigen::Vector2d& p) {
  return img.at<cv::Vec3b>(f.pixel(p));
}

cv::Vec3b bgr_pixel(const Rgb& c) {
  return cv::Vec3b(c.b, c.g, c.r);
}

// The two renderers draw whatever layers a scene holds: one layer of each shape, apart from each
// other, shows in the PNG (its colour where it lies) and in the SVG (its group and elements).
TEST(TopView, BothRenderersDrawEveryLayerOfTheScene) {
  TopViewScene scene(sim::load_world("corner"));
  const TopViewFrame& f = scene.frame;
  const auto at = [&](double fx, double fy) -> Eigen::Vector2d {
    return f.lo + (f.hi - f.lo).cwiseProduct(Eigen::Vector2d(fx, fy));
  };
  using Shape = TopViewLayer::Shape;
  TopViewLayer segments;
  segments.name = "a segment";
  segments.shape = Shape::kSegments;
  segments.colour = {10, 20, 30};
  segments.size_px = 3.0;
  segments.points = {at(0.1, 0.1), at(0.3, 0.1)};
  TopViewLayer dots;
  dots.name = "two dots";
  dots.shape = Shape::kDots;
  dots.colour = {40, 50, 60};
  dots.size_px = 3.0;
  dots.points = {at(0.5, 0.5), at(0.6, 0.5)};
  TopViewLayer rings;
  rings.name = "a ring";
  rings.shape = Shape::kRings;
  rings.colour = {70, 80, 90};
  rings.size_px = 3.0;
  rings.points = {at(0.3, 0.8)};
  rings.radii_m = {1.0};
  TopViewLayer markers;
  markers.name = "a square";
  markers.shape = Shape::kMarkers;
  markers.colour = {100, 110, 120};
  markers.marker_px = {{-7, -7}, {7, -7}, {7, 7}, {-7, 7}};
  markers.points = {at(0.8, 0.2)};
  TopViewLayer empty;
  empty.name = "nothing";
  scene.layers = {segments, dots, rings, markers, empty};
  scene.title = "a <test>";

  const cv::Mat png = draw_topview_png(scene);
  ASSERT_EQ(png.cols, f.width_px);
  ASSERT_EQ(png.rows, f.height_px);
  EXPECT_EQ(png_colour(png, f, at(0.2, 0.1)), bgr_pixel(segments.colour));
  EXPECT_EQ(png_colour(png, f, at(0.5, 0.5)), bgr_pixel(dots.colour));
  EXPECT_EQ(png_colour(png, f, at(0.6, 0.5)), bgr_pixel(dots.colour));
  const cv::Point ring_east =
      f.pixel(rings.points[0]) + cv::Point(static_cast<int>(rings.radii_m[0] * f.px_per_m), 0);
  EXPECT_EQ(png.at<cv::Vec3b>(ring_east), bgr_pixel(rings.colour));
  EXPECT_EQ(png_colour(png, f, rings.points[0]), cv::Vec3b(255, 255, 255));  // a ring, not a disk
  EXPECT_EQ(png_colour(png, f, at(0.8, 0.2)), bgr_pixel(markers.colour));
  EXPECT_EQ(png_colour(png, f, at(0.9, 0.9)), cv::Vec3b(255, 255, 255));  // nothing drawn there

  const std::string svg = draw_topview_svg(scene);
  EXPECT_NE(svg.find("<title>a &lt;test&gt;</title>"), std::string::npos);
  EXPECT_EQ(occurrences(svg, "<line "), 1u);
  EXPECT_EQ(occurrences(svg, "<circle "), 3u);  // two dots and the ring
  EXPECT_EQ(occurrences(svg, "<polygon "), 1u);
  EXPECT_EQ(occurrences(svg, "<g "), 4u);  // the empty layer has no group
  EXPECT_EQ(svg.find("nothing"), std::string::npos);
  size_t last = 0;  // the groups in the scene's order, each in its layer's colour
  for (const auto& [title, colour] : {std::pair{"a segment", "stroke=\"#0a141e\""},
                                      {"two dots", "fill=\"#28323c\""},
                                      {"a ring", "stroke=\"#46505a\""},
                                      {"a square", "fill=\"#646e78\""}}) {
    const size_t group = svg.find(colour), named = svg.find(title);
    EXPECT_GT(group, last) << title;
    EXPECT_NE(named, std::string::npos) << title;
    EXPECT_GT(named, group) << title;
    last = named;
  }
}

// A run's scene holds what both files show: the walls, each map point, a leg and two headings per
// stop, the start and end markers, and the goals.
TEST(TopView, RunSceneHoldsTheRunsLayers) {
  const sim::World world = sim::load_world("corner");
  RunResult run;
  for (double x : {1.0, 1.1, 1.2}) run.map_world.edges.add({x, 1.0, 0.5}, 0);
  run.map_world.planes.add({0.5, 2.0, 1.0}, 0);
  JudgedStop stop;
  stop.estimated_start = world.start;
  stop.estimated_end = world.start;
  stop.estimated_end.position_m += Eigen::Vector2d(0.0, 1.0);
  run.stops = {stop, stop};
  const TopViewScene scene = topview_scene(run, world);
  const auto layer = [&](const std::string& name) -> const TopViewLayer& {
    for (const TopViewLayer& l : scene.layers) {
      if (l.name == name) return l;
    }
    ADD_FAILURE() << "no layer " << name;
    return scene.layers.front();
  };
  EXPECT_EQ(layer("true walls").points.size(), 2 * sim::obstacle_segments(world).size());
  EXPECT_EQ(layer("3-D edge points").points.size(), 3u);
  EXPECT_EQ(layer("plane points").points.size(), 1u);
  EXPECT_EQ(layer("legs (estimated)").points.size(), 4u);
  EXPECT_EQ(layer("current headings").points.size(), 4u);
  EXPECT_EQ(layer("chosen headings").points.size(), 4u);
  ASSERT_EQ(layer("start").points.size(), 1u);
  EXPECT_EQ(layer("start").points[0], world.start.position_m);
  ASSERT_EQ(layer("end").points.size(), 1u);
  EXPECT_EQ(layer("end").points[0], stop.estimated_end.position_m);
  EXPECT_EQ(layer("goals").points.size(), world.goals.size());
  EXPECT_EQ(layer("goals").radii_m.size(), world.goals.size());
  // A run with no stops has no start or end marker.
  const TopViewScene bare = topview_scene(RunResult{}, world);
  for (const TopViewLayer& l : bare.layers) {
    if (l.name == "start" || l.name == "end") {
      EXPECT_TRUE(l.points.empty()) << l.name;
    }
  }
}

// floor_boundary.png draws a scene too: the walls, and per stop its boundary points and its
// estimated end in the stop's colour.
TEST(TopView, FloorBoundarySceneColoursEachStop) {
  const sim::World world = sim::load_world("corner");
  RunResult run;
  JudgedStop stop;
  stop.estimated_end = world.start;
  run.stops = {stop, stop};
  run.stops[1].stop.index = 1;
  run.map_world.floor_boundary = {{0.0, 1.0}, {0.1, 1.0}, {0.2, 1.0}};
  run.map_world.floor_boundary_stop = {0, 1, 1};
  const TopViewScene scene = floor_boundary_scene(run, world);
  ASSERT_EQ(scene.layers.size(), 5u);  // walls, two boundaries, two ends
  EXPECT_EQ(scene.layers[0].points.size(), 2 * sim::obstacle_segments(world).size());
  EXPECT_EQ(scene.layers[1].points.size(), 1u);
  EXPECT_EQ(scene.layers[2].points.size(), 2u);
  EXPECT_EQ(scene.layers[2].colour.r, stop_colour(1).r);
  EXPECT_EQ(scene.layers[4].shape, TopViewLayer::Shape::kRings);
  EXPECT_NE(stop_colour(0).b, stop_colour(1).b);
  const cv::Mat png = draw_topview_png(scene);
  EXPECT_EQ(png.cols, scene.frame.width_px);
}

}  // namespace
}  // namespace omninav::report
