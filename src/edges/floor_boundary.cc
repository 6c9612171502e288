#include "edges/floor_boundary.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "edges/canny.h"

namespace omninav {

void declare_options(OptionTable& t, FloorBoundaryOptions& o) {
  t.add("bin_deg", &o.bin_deg, "azimuth resolution (divides 360)", Bounds::above_to(0, 45));
  t.add("canny_low", &o.canny_low, "Canny hysteresis low threshold, as the edge stage",
        Bounds::at_least(0));
  t.add("canny_high", &o.canny_high, "Canny hysteresis high threshold (>= canny_low)");
  t.add("mask_margin_px", &o.mask_margin_px,
        "edge pixels this close to the annulus edges are ignored (px, reference scale)",
        Bounds::at_least(0));
  t.add("min_depression_deg", &o.min_depression_deg,
        "edges closer to the horizon than this are not floor evidence", Bounds::from_below(0, 90));
  t.add("min_edge_pixels", &o.min_edge_pixels,
        "edge chains (8-connected) of fewer pixels are not floor evidence (reference scale)",
        Bounds::at_least(1));
  t.nest("reflections", &o.reflections);
}

void FloorBoundaryOptions::check() const {
  check_declared(*this, "floor boundary options");
  // What Bounds cannot say, and relations between fields:
  if (std::abs(std::remainder(360.0, bin_deg)) > 1e-9) {
    throw_input_error("floor boundary options", 0, "bin_deg", "must divide 360");
  }
  if (!(canny_high >= canny_low)) {
    throw_input_error("floor boundary options", 0, "canny_high", "must be >= canny_low >= 0");
  }
  reflections.check();
}

FloorBoundaryOptions FloorBoundaryOptions::at_scale(double s) const {
  FloorBoundaryOptions o = *this;
  o.mask_margin_px = scale_px(mask_margin_px, s);
  o.min_edge_pixels = static_cast<int>(std::lround(scale_px(min_edge_pixels, s)));
  o.reflections.min_votes = static_cast<int>(std::lround(scale_px(reflections.min_votes, s)));
  o.reflections.min_chain_pixels =
      static_cast<int>(std::lround(scale_px(reflections.min_chain_pixels, s)));
  return o;
}

int FloorBoundary::unseen_bins() const {
  int n = 0;
  for (double d : distance_m) n += d < 0.0;
  return n;
}

std::vector<double> FloorBoundary::seen_distance_m(double unseen_m) const {
  std::vector<double> out = distance_m;
  for (double& d : out) {
    if (d < 0.0) d = unseen_m;
  }
  return out;
}

std::vector<double> FloorBoundary::filled_distance_m(double fallback_m) const {
  const int n = static_cast<int>(distance_m.size());
  std::vector<double> out = distance_m;
  int first_seen = -1;
  for (int i = 0; i < n && first_seen < 0; ++i) {
    if (distance_m[i] >= 0.0) first_seen = i;
  }
  if (first_seen < 0) {
    std::fill(out.begin(), out.end(), fallback_m);
    return out;
  }
  // Walk once around the circle from a seen bin; each unseen run is bounded by seen bins.
  int prev = first_seen;
  for (int k = 1; k <= n; ++k) {
    const int i = (first_seen + k) % n;
    if (distance_m[i] < 0.0) continue;
    const double fill = std::min(distance_m[prev], distance_m[i]);
    for (int j = (prev + 1) % n; j != i; j = (j + 1) % n) out[j] = fill;
    prev = i;
  }
  return out;
}

int FloorBoundary::bin_of(double azimuth_rad) const {
  const int bins = static_cast<int>(distance_m.size());
  return std::clamp(static_cast<int>(std::floor((azimuth_rad + M_PI) / bin_rad)), 0, bins - 1);
}

FloorBoundary detect_floor_boundary(const cv::Mat& image, const Calibration& calib,
                                    const FloorBoundaryOptions& reference_options) {
  reference_options.check();
  const FloorBoundaryOptions options = reference_options.at_scale(calib.camera.pixel_scale());
  const auto start = std::chrono::steady_clock::now();
  FloorBoundary out;
  const int bins = static_cast<int>(std::lround(360.0 / options.bin_deg));
  out.bin_rad = 2.0 * M_PI / bins;
  out.distance_m.assign(bins, -1.0);
  if (image.empty()) return out;
  if (image.cols != calib.camera.width_px() || image.rows != calib.camera.height_px()) {
    throw_input_error(calib.source, 0, "image",
                      "the image is " + std::to_string(image.cols) + "x" +
                          std::to_string(image.rows) + ", the camera " +
                          std::to_string(calib.camera.width_px()) + "x" +
                          std::to_string(calib.camera.height_px()));
  }
  const cv::Mat edges = without_short_chains(
      canny_edge_map(image, options.canny_low, options.canny_high, calib.camera.valid_mask()),
      options.min_edge_pixels);

  const Camera& camera = calib.camera;
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  const cv::Mat valid = camera.valid_mask(options.mask_margin_px);
  const double min_depression_rad = options.min_depression_deg * M_PI / 180.0;
  FloorReflections reflections =
      find_floor_reflections(image, edges, valid, calib, min_depression_rad, options.reflections);
  out.reflection_pixels = reflections.pixels;
  out.reflection_heights_m = std::move(reflections.heights_m);
  out.reflection_mask = reflections.mask;
  const cv::Mat& reflected = reflections.mask;
  std::vector<Eigen::Vector2d> nearest(bins);
  for (int row = 0; row < edges.rows; ++row) {
    const unsigned char* e = edges.ptr<unsigned char>(row);
    const unsigned char* ok = valid.ptr<unsigned char>(row);
    for (int col = 0; col < edges.cols; ++col) {
      if (!e[col] || !ok[col]) continue;
      if (!reflected.empty() && reflected.at<unsigned char>(row, col)) continue;
      const Eigen::Vector2d px(col, row);
      const auto ray = camera.unproject(px);
      if (!ray) continue;
      const auto on_floor = calib.mount.floor_point_in_cam(*ray, min_depression_rad);
      if (!on_floor) continue;  // at or above the horizon: not on the floor
      const Eigen::Vector2d p = (robot_from_cam * *on_floor).head<2>();
      const double az = std::atan2(p.y(), p.x());
      const int i = out.bin_of(az);
      const double dist = p.norm();
      if (out.distance_m[i] < 0.0 || dist < out.distance_m[i]) {
        out.distance_m[i] = dist;
        nearest[i] = p;
      }
    }
  }
  for (int i = 0; i < bins; ++i) {
    if (out.distance_m[i] >= 0.0) out.points.push_back(nearest[i]);
  }
  out.ms = ms_since(start);
  return out;
}

}  // namespace omninav
