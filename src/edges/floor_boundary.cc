#include "edges/floor_boundary.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <unordered_map>

#include "camera/image.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "edges/canny.h"

namespace omninav {

void declare_options(OptionTable& t, FloorBoundaryOptions& o) {
  t.add("bin_deg", &o.bin_deg, "azimuth resolution (divides 360)", Bounds::in(0.05, 45));
  t.add("canny_low", &o.canny_low, "Canny hysteresis low threshold, as the edge stage",
        Bounds::in(0, 1000));
  t.add("canny_high", &o.canny_high, "Canny hysteresis high threshold (>= canny_low)",
        Bounds::in(0, 1000));
  t.add("mask_margin_px", &o.mask_margin_px,
        "edge pixels this close to the annulus edges are ignored (px, reference scale)",
        Bounds::in(0, 1000));
  t.add("min_depression_deg", &o.min_depression_deg,
        "edges closer to the horizon than this are not floor evidence", Bounds::from_below(0, 90));
  t.add("min_edge_pixels", &o.min_edge_pixels,
        "edge chains (8-connected) of fewer pixels are not floor evidence (reference scale)",
        Bounds::in(1, 1000000));
  t.nest("reflections", &o.reflections);
  t.nest("parallax", &o.parallax);
  t.add("max_left_out_per_bin", &o.max_left_out_per_bin,
        "edges left out per bin at most; the next is the boundary", Bounds::in(0, 1000000));
  t.add("remembered_tolerance_m", &o.remembered_tolerance_m,
        "a remembered reflection matches an edge whose floor point is this near (m)",
        Bounds::in(0, 10));
  t.add("remembered_fraction", &o.remembered_fraction, "... plus this fraction of its distance",
        Bounds::in(0, 1));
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
  parallax.check();
}

FloorBoundaryOptions FloorBoundaryOptions::at_scale(double s) const {
  FloorBoundaryOptions o = *this;
  o.mask_margin_px = scale_px(mask_margin_px, s);
  o.min_edge_pixels = static_cast<int>(std::lround(scale_px(min_edge_pixels, s)));
  o.reflections.min_votes = static_cast<int>(std::lround(scale_px(reflections.min_votes, s)));
  o.parallax.match_px = scale_px(parallax.match_px, s);
  o.parallax.floor_px = scale_px(parallax.floor_px, s);
  o.parallax.min_span_px = scale_px(parallax.min_span_px, s);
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

cv::Mat floor_edge_map(const cv::Mat& image, const Calibration& calib,
                       const FloorBoundaryOptions& options) {
  return without_short_chains(
      canny_edge_map(image, options.canny_low, options.canny_high, calib.camera.valid_mask()),
      options.min_edge_pixels);
}

namespace {

// An edge pixel below the horizon, where its ray meets the floor.
struct FloorEdge {
  double distance_m;
  Eigen::Vector2d floor_robot;  // robot frame
  Eigen::Vector3d ray_robot;
  cv::Point px;
};

// Every edge pixel's floor point, per bin (unsorted).
std::vector<std::vector<FloorEdge>> floor_edges(const cv::Mat& edges, const cv::Mat& valid,
                                                const Calibration& calib, double min_depression_rad,
                                                const FloorBoundary& out) {
  std::vector<std::vector<FloorEdge>> per_bin(out.distance_m.size());
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  for (int row = 0; row < edges.rows; ++row) {
    const unsigned char* e = edges.ptr<unsigned char>(row);
    const unsigned char* ok = valid.ptr<unsigned char>(row);
    for (int col = 0; col < edges.cols; ++col) {
      if (!e[col] || !ok[col]) continue;
      const auto ray = calib.camera.unproject(Eigen::Vector2d(col, row));
      if (!ray) continue;
      const auto on_floor = calib.mount.floor_point_in_cam(*ray, min_depression_rad);
      if (!on_floor) continue;  // at or above the horizon: not on the floor
      const Eigen::Vector2d p = (robot_from_cam * *on_floor).head<2>();
      per_bin[out.bin_of(std::atan2(p.y(), p.x()))].push_back(
          {p.norm(), p, robot_from_cam.rotation * *ray, cv::Point(col, row)});
    }
  }
  return per_bin;
}

// Remembered reflections' floor points, looked up by cell (the tolerance grows with distance,
// so a point is checked against the cells within its own tolerance).
class RememberedReflections {
 public:
  RememberedReflections(const std::vector<Eigen::Vector2d>* points, double tolerance_m,
                        double fraction)
      : tolerance_m_(tolerance_m), fraction_(fraction) {
    if (!points) return;
    for (const Eigen::Vector2d& p : *points) cells_[key(cell(p.x()), cell(p.y()))].push_back(p);
  }
  bool near(const Eigen::Vector2d& p) const {
    if (cells_.empty()) return false;
    const double tol = tolerance_m_ + fraction_ * p.norm();
    const int reach = static_cast<int>(std::ceil(tol / kCellM));
    const int cx = cell(p.x()), cy = cell(p.y());
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        const auto it = cells_.find(key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const Eigen::Vector2d& q : it->second) {
          if ((q - p).norm() <= tol) return true;
        }
      }
    }
    return false;
  }

 private:
  static constexpr double kCellM = 0.05;
  static int cell(double v) { return static_cast<int>(std::floor(v / kCellM)); }
  static long long key(int x, int y) {
    return (static_cast<long long>(x) << 32) ^ (y & 0xffffffffLL);
  }
  double tolerance_m_, fraction_;
  std::unordered_map<long long, std::vector<Eigen::Vector2d>> cells_;
};

}  // namespace

FloorBoundary detect_floor_boundary(const cv::Mat& image, const Calibration& calib,
                                    const FloorBoundaryOptions& reference_options,
                                    const FloorLook& look) {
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
  const cv::Mat edges = floor_edge_map(image, calib, options);
  const cv::Mat valid = calib.camera.valid_mask(options.mask_margin_px);
  const double min_depression_rad = options.min_depression_deg * M_PI / 180.0;
  FloorReflections reflections =
      find_floor_reflections(image, edges, valid, calib, min_depression_rad, options.reflections);
  out.reflection_heights_m = std::move(reflections.heights_m);
  const cv::Mat& mirrored = reflections.mask;
  std::optional<ParallaxTest> parallax;
  if (look.earlier && !look.earlier->empty()) {
    std::vector<cv::Mat> earlier_edges;
    for (const EarlierView& v : *look.earlier) {
      if (v.image.size() != image.size()) {
        throw_input_error(calib.source, 0, "image", "an earlier image differs in size");
      }
      earlier_edges.push_back(floor_edge_map(v.image, calib, options));
    }
    parallax.emplace(*look.earlier, earlier_edges, calib, options.parallax);
  }
  const RememberedReflections remembered(look.reflections, options.remembered_tolerance_m,
                                         options.remembered_fraction);
  // An edge is left out when the earlier image puts it below the floor, or when the mirror test
  // or a remembered reflection explains it and the earlier image does not put it on the floor or
  // above.
  const auto left_out = [&](const FloorEdge& e) {
    const bool explained = (parallax && !mirrored.empty() && mirrored.at<unsigned char>(e.px)) ||
                           remembered.near(e.floor_robot);
    if (!explained && !parallax) return false;
    const Standing standing = parallax ? parallax->classify(e.ray_robot) : Standing::kUntold;
    if (standing == Standing::kBelow) ++out.parallax_below;
    return standing == Standing::kBelow ||
           (explained && standing != Standing::kOnFloor && standing != Standing::kAbove);
  };
  std::vector<std::vector<FloorEdge>> per_bin =
      floor_edges(edges, valid, calib, min_depression_rad, out);
  for (auto& candidates : per_bin) {
    std::stable_sort(
        candidates.begin(), candidates.end(),  // ties: the first in raster order
        [](const FloorEdge& a, const FloorEdge& b) { return a.distance_m < b.distance_m; });
  }
  // Unless the motion was measured, the parallax is trusted only when the floor itself confirms
  // it: enough bins whose nearest edge the earlier images see on the floor, and twice as many of
  // them as of bins whose nearest edge they see unmoved (a robot held back, its odometry counting
  // distance not driven, would put the floor's own edges below it).
  if (parallax) {
    int confirmed = 0, unmoved = 0;
    for (const auto& candidates : per_bin) {
      if (candidates.empty()) continue;
      bool still = false;
      confirmed += parallax->classify(candidates.front().ray_robot, &still) == Standing::kOnFloor;
      unmoved += still;
    }
    out.parallax_floor_bins = confirmed;
    if (!look.motion_measured &&
        (confirmed < options.parallax.min_floor_bins || confirmed < 2 * unmoved))
      parallax.reset();
  }
  out.mirror_pixels = reflections.pixels;
  out.reflection_mask = mirrored.empty() ? cv::Mat::zeros(edges.size(), CV_8UC1) : mirrored.clone();
  for (int i = 0; i < bins; ++i) {
    const auto& candidates = per_bin[i];
    int walked = 0;
    for (const FloorEdge& e : candidates) {
      // A bin's walk is bounded: past `max_left_out_per_bin` the next edge is the boundary
      // (nearer than the truth, never farther).
      if (walked++ >= options.max_left_out_per_bin || !left_out(e)) {
        out.distance_m[i] = e.distance_m;
        out.points.push_back(e.floor_robot);
        break;
      }
      out.reflection_mask.at<unsigned char>(e.px) = 255;
      out.reflection_points.push_back(e.floor_robot);
      ++out.reflection_pixels;
    }
  }
  if (out.reflection_pixels == 0 && out.mirror_pixels == 0) out.reflection_mask.release();
  out.ms = ms_since(start);
  return out;
}

}  // namespace omninav
