#include "report/image_overlay.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "camera/image.h"
#include "common/error.h"
#include "common/stats.h"
#include "edges/canny.h"
#include "report/drawing.h"

namespace omninav::report {

ImageStage run_image_stage(const cv::Mat& image, const Calibration& calib,
                           const PipelineOptions& options, const FloorLook& look) {
  options.edges.check();
  options.floor_boundary.check();
  const Camera& camera = calib.camera;
  if (image.empty() || image.cols != camera.width_px() || image.rows != camera.height_px()) {
    throw_input_error(calib.source, 0, "image",
                      "the image is " + std::to_string(image.cols) + "x" +
                          std::to_string(image.rows) + ", the camera " +
                          std::to_string(camera.width_px()) + "x" +
                          std::to_string(camera.height_px()));
  }
  ImageStage stage;
  stage.valid = camera.valid_mask();
  stage.valid_pixels = cv::countNonZero(stage.valid);
  // The edge stage's edge map and region (the options at the camera's pixel scale); the floor
  // boundary uses the same map with its options, whose defaults are the same.
  // tests/app/inspect_test.cc checks that they agree.
  const EdgeOptions edge_options = options.edges.at_scale(camera.pixel_scale());
  stage.edges = canny_edge_map(image, edge_options.canny_low, edge_options.canny_high, stage.valid,
                               camera.valid_mask(edge_options.mask_margin_px));
  stage.edge_pixels = cv::countNonZero(stage.edges);

  stage.floor_boundary = look_at_floor(image, calib, options, look);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& p : stage.floor_boundary.points) {
    const auto pixel = floor_point_pixel(calib, p);
    stage.boundary_pixels.push_back(pixel ? *pixel : Eigen::Vector2d(nan, nan));
  }
  std::vector<double> seen;
  for (double d : stage.floor_boundary.distance_m) {
    if (d >= 0.0) seen.push_back(d);
  }
  if (!seen.empty()) stage.median_boundary_m = median(std::move(seen));
  return stage;
}

void OverlayOptions::check() const {
  if (max_width_px < 0) throw_input_error("overlay options", 0, "max_width_px", "must be >= 0");
  if (max_width_px > 0 && max_width_px < 64) {
    throw_input_error("overlay options", 0, "max_width_px", "must be 0 (full size) or >= 64");
  }
  if (!(inset_range_m >= 0.0 && inset_range_m <= 1000.0)) {
    throw_input_error("overlay options", 0, "inset_range_m", "must be in [0, 1000] metres");
  }
}

namespace {

const cv::Scalar kEdgeBgr(255, 255, 0);        // cyan
const cv::Scalar kBoundaryBgr(0, 0, 255);      // red
const cv::Scalar kRobotBgr(0, 160, 0);         // green
const cv::Scalar kReflectionBgr(255, 0, 255);  // magenta
constexpr double kInvalidShade = 0.3;          // the invalid region's brightness, relative
constexpr double kEdgeAlpha = 0.6;             // the edges' opacity

double auto_range_m(const FloorBoundary& boundary) {
  std::vector<double> seen;
  for (double d : boundary.distance_m) {
    if (d >= 0.0) seen.push_back(d);
  }
  if (seen.empty()) return 2.0;
  const size_t k = std::min(seen.size() - 1, static_cast<size_t>(0.9 * seen.size()));
  std::nth_element(seen.begin(), seen.begin() + k, seen.end());
  return std::clamp(std::ceil(seen[k]), 2.0, 10.0);
}

// The top view: robot frame, forward (x) up, left (y) to the left, the robot at the centre.
void draw_top_view(cv::Mat panel, const FloorBoundary& boundary, double range_m) {
  panel.setTo(cv::Scalar(255, 255, 255));
  const double side = panel.cols;
  const double px_per_m = 0.5 * (side - 8.0) / range_m;
  const cv::Point2d centre(0.5 * side, 0.5 * side);
  const auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point2d(centre.x - p.y() * px_per_m, centre.y - p.x() * px_per_m);
  };
  const int n = static_cast<int>(std::floor(range_m));
  for (int i = -n; i <= n; ++i) {
    const cv::Scalar grid = i == 0 ? cv::Scalar(150, 150, 150) : cv::Scalar(215, 215, 215);
    cv::line(panel, to_px({i, -range_m}), to_px({i, range_m}), grid, 1, cv::LINE_AA);
    cv::line(panel, to_px({-range_m, i}), to_px({range_m, i}), grid, 1, cv::LINE_AA);
  }
  const int dot = std::max(1, static_cast<int>(std::lround(side / 160.0)));
  for (const Eigen::Vector2d& p : boundary.points) {
    if (std::abs(p.x()) > range_m || std::abs(p.y()) > range_m) continue;
    cv::circle(panel, to_px(p), dot, kBoundaryBgr, cv::FILLED, cv::LINE_AA);
  }
  const double r = std::max(4.0, side / 40.0);
  const std::vector<cv::Point> robot = {centre + cv::Point2d(0, -r),
                                        centre + cv::Point2d(-0.7 * r, 0.7 * r),
                                        centre + cv::Point2d(0.7 * r, 0.7 * r)};
  cv::fillConvexPoly(panel, robot, kRobotBgr, cv::LINE_AA);
  cv::rectangle(panel, cv::Point(0, 0), cv::Point(panel.cols - 1, panel.rows - 1),
                cv::Scalar(120, 120, 120), 1);
}

}  // namespace

cv::Mat draw_image_overlay(const cv::Mat& image, const ImageStage& stage,
                           const OverlayOptions& options) {
  options.check();
  const cv::Mat gray = to_gray8(image);
  if (gray.size() != stage.valid.size() || gray.size() != stage.edges.size()) {
    throw std::invalid_argument("draw_image_overlay: the image and the stage differ in size");
  }
  // Canvas: the image, and beside it a column half the image's height wide (top view above the
  // legend), scaled down as a whole to the maximum width.
  const double full_width = gray.cols + 0.5 * gray.rows;
  const double scale =
      options.max_width_px > 0 ? std::min(1.0, options.max_width_px / full_width) : 1.0;
  const cv::Size image_size(std::max(1, static_cast<int>(std::lround(gray.cols * scale))),
                            std::max(1, static_cast<int>(std::lround(gray.rows * scale))));
  const int column = std::max(32, image_size.height / 2);

  cv::Mat small_gray, small_valid, small_edges;
  const int interpolation = scale < 1.0 ? cv::INTER_AREA : cv::INTER_NEAREST;
  cv::resize(gray, small_gray, image_size, 0, 0, interpolation);
  cv::resize(stage.valid, small_valid, image_size, 0, 0, interpolation);
  // An output pixel shows an edge when any input pixel under it is one (area averaging > 0).
  cv::resize(stage.edges, small_edges, image_size, 0, 0, interpolation);
  cv::Mat small_reflections;  // the edges taken for the floor's reflections
  const cv::Mat& reflections = stage.floor_boundary.reflection_mask;
  if (!reflections.empty() && reflections.size() == gray.size())
    cv::resize(reflections, small_reflections, image_size, 0, 0, interpolation);

  // At least the top view's height: an image under 64 px has a taller top view than itself.
  cv::Mat canvas(std::max(image_size.height, column), image_size.width + column, CV_8UC3,
                 cv::Scalar(255, 255, 255));
  cv::Mat left = canvas(cv::Rect(0, 0, image_size.width, image_size.height));
  for (int row = 0; row < image_size.height; ++row) {
    const unsigned char* g = small_gray.ptr<unsigned char>(row);
    const unsigned char* ok = small_valid.ptr<unsigned char>(row);
    const unsigned char* e = small_edges.ptr<unsigned char>(row);
    const unsigned char* m =
        small_reflections.empty() ? nullptr : small_reflections.ptr<unsigned char>(row);
    cv::Vec3b* out = left.ptr<cv::Vec3b>(row);
    for (int col = 0; col < image_size.width; ++col) {
      const unsigned char v =
          ok[col] >= 128 ? g[col] : static_cast<unsigned char>(kInvalidShade * g[col]);
      out[col] = cv::Vec3b(v, v, v);
      // Half cyan (magenta: a reflection), half the image: the edges stay readable where dense.
      const bool reflection = m && m[col] > 0;
      if (e[col] > 0 || reflection) {
        const cv::Scalar& colour = reflection ? kReflectionBgr : kEdgeBgr;
        for (int c = 0; c < 3; ++c) {
          out[col][c] = static_cast<unsigned char>(kEdgeAlpha * colour[c] + (1.0 - kEdgeAlpha) * v);
        }
      }
    }
  }
  // Pixel centres are at integers in both images: x_small = (x + 0.5) * scale - 0.5.
  const int dot = std::max(1, static_cast<int>(std::lround(image_size.height / 300.0)));
  for (const Eigen::Vector2d& p : stage.boundary_pixels) {
    if (!p.allFinite()) continue;
    const cv::Point2d q((p.x() + 0.5) * scale - 0.5, (p.y() + 0.5) * scale - 0.5);
    cv::circle(left, q, dot, kBoundaryBgr, cv::FILLED, cv::LINE_AA);
  }

  const double range_m =
      options.inset_range_m > 0.0 ? options.inset_range_m : auto_range_m(stage.floor_boundary);
  draw_top_view(canvas(cv::Rect(image_size.width, 0, column, column)), stage.floor_boundary,
                range_m);

  // Legend under the top view.
  const FloorBoundary& fb = stage.floor_boundary;
  const int bins = static_cast<int>(fb.distance_m.size());
  std::ostringstream range, seen, median, edges;
  range << "top view: +-" << std::setprecision(3) << range_m << " m, 1 m grid, forward up";
  seen << "floor boundary: " << bins - fb.unseen_bins() << "/" << bins << " bins";
  median << "median distance: ";
  if (stage.median_boundary_m >= 0.0) {
    median << std::fixed << std::setprecision(2) << stage.median_boundary_m << " m";
  } else {
    median << "none";
  }
  edges << "Canny edges: " << stage.edge_pixels << " px";
  const double text_scale = std::max(0.3, column / 700.0);
  const int line = std::max(10, static_cast<int>(std::lround(column / 11.0)));
  int y = column + line;
  const int x = std::max(4, column / 40) + image_size.width;
  put_text(canvas, range.str(), {x, y}, text_scale, cv::Scalar(60, 60, 60));
  put_text(canvas, edges.str() + " (cyan)", {x, y += line}, text_scale, cv::Scalar(160, 120, 0));
  put_text(canvas, seen.str() + " (red)", {x, y += line}, text_scale, cv::Scalar(0, 0, 200));
  put_text(canvas, median.str(), {x, y += line}, text_scale, cv::Scalar(0, 0, 200));
  std::ostringstream mirrored;
  mirrored << "mirror images: " << fb.mirror_pixels << " px (magenta)";
  put_text(canvas, mirrored.str(), {x, y += line}, text_scale, cv::Scalar(160, 0, 160));
  put_text(canvas, "dark: outside the valid region", {x, y += line}, text_scale,
           cv::Scalar(60, 60, 60));
  return canvas;
}

}  // namespace omninav::report
