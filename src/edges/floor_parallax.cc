#include "edges/floor_parallax.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, ParallaxOptions& o) {
  t.add("match_px", &o.match_px,
        "an earlier edge this near a hypothesis's pixel matches it (px, reference scale)",
        Bounds::above_to(0, 100));
  t.add("floor_px", &o.floor_px,
        "hypotheses this near the floor's pixel count as the floor (px, reference scale)",
        Bounds::in(0, 100));
  t.add("min_span_px", &o.min_span_px,
        "a pixel is told only when its below-floor curve is this long (px, reference scale)",
        Bounds::above_to(0, 10000));
  t.add("min_depth_heights", &o.min_depth_heights,
        "below means at least this many camera heights below the floor", Bounds::above_to(0, 1000));
  t.add("max_hit_fraction", &o.max_hit_fraction,
        "an edge whose hypotheses hold at this fraction of all lies along its epipolar curve",
        Bounds::above_to(0, 1));
  t.add(
      "min_floor_bins", &o.min_floor_bins,
      "the floor boundary trusts the parallax when this many bins' nearest edges are on the floor",
      Bounds::in(0, 100000));
  t.add("tip_max_azimuth_deg", &o.tip_max_azimuth_deg,
        "an edge along the way this near its line is told by where it ends (deg)",
        Bounds::between(0, 90));
  t.add("tip_min_misses", &o.tip_min_misses,
        "... when this many hypotheses beyond its end find no edge", Bounds::in(1, 1000));
  t.add("min_distance_m", &o.min_distance_m,
        "hypotheses nearer than this to the camera's axis are inside the robot (m)",
        Bounds::in(0, 100));
  t.add("line_run", &o.line_run,
        "hypotheses holding off the floor on both sides of its own: a line along the way",
        Bounds::in(1, 1000));
  t.add("samples", &o.samples, "hypotheses on each side of the floor", Bounds::in(4, 1000));
}

void ParallaxOptions::check() const {
  check_declared(*this, "floor parallax options");
}

ParallaxTest::ParallaxTest(const std::vector<EarlierView>& earlier,
                           const std::vector<cv::Mat>& earlier_edges, const Calibration& calib,
                           const ParallaxOptions& options)
    : calib_(calib), options_(options) {
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  camera_now_ = robot_from_cam.translation;
  for (size_t k = 0; k < earlier.size() && k < earlier_edges.size(); ++k) {
    View v;
    v.cam_then_from_robot_now = robot_from_cam.inverse() * earlier[k].earlier_from_now;
    v.baseline = v.cam_then_from_robot_now.inverse().translation - camera_now_;
    cv::Mat not_edge;
    cv::compare(earlier_edges[k], 0, not_edge, cv::CMP_EQ);
    cv::distanceTransform(not_edge, v.distance, cv::DIST_L2, 3, CV_32F);
    views_.push_back(std::move(v));
  }
}

bool ParallaxTest::near_travel_line(const Eigen::Vector3d& ray_robot) const {
  const double max_rad = options_.tip_max_azimuth_deg * M_PI / 180.0;
  for (const View& v : views_) {
    const Eigen::Vector3d& then = v.baseline;  // seen from the camera now
    const double angle = std::abs(std::remainder(
        std::atan2(ray_robot.y(), ray_robot.x()) - std::atan2(then.y(), then.x()), M_PI));
    if (!(then.head<2>().norm() > 0.0) || angle > max_rad) return false;
  }
  return true;
}

Standing ParallaxTest::standing_of_tip(const std::vector<std::pair<double, Hit>>& hyp,
                                       double min_below_s) const {
  const auto holds = [](Hit h) { return h == Hit::kFloor || h == Hit::kOff; };
  size_t first = 0;
  while (first < hyp.size() && !holds(hyp[first].second)) ++first;
  size_t last = first;
  while (last + 1 < hyp.size() && holds(hyp[last + 1].second)) ++last;
  if (first == hyp.size()) return Standing::kUntold;
  int misses = 0;
  for (size_t i = last + 1; i < hyp.size() && hyp[i].second == Hit::kNone; ++i) ++misses;
  if (misses < options_.tip_min_misses) return Standing::kUntold;
  const auto [s, h] = hyp[last];
  if (h == Hit::kFloor) return Standing::kOnFloor;
  if (s >= min_below_s) return Standing::kBelow;
  return s < 1.0 ? Standing::kAbove : Standing::kUntold;
}

bool ParallaxTest::floor_run_is_a_line(const std::vector<std::pair<double, Hit>>& hyp) const {
  size_t floor = 0;
  while (floor < hyp.size() && hyp[floor].second != Hit::kFloor) ++floor;
  if (floor == hyp.size()) return false;
  const auto off = [&](size_t i) { return hyp[i].second == Hit::kOff; };
  // Past the floor's hits, on each side: the run goes on off the floor.
  size_t lo = floor, hi = floor;
  while (lo > 0 && hyp[lo - 1].second == Hit::kFloor) --lo;
  while (hi + 1 < hyp.size() && hyp[hi + 1].second == Hit::kFloor) ++hi;
  int before = 0, after = 0;
  for (size_t i = lo; i-- > 0 && off(i);) ++before;
  for (size_t i = hi + 1; i < hyp.size() && off(i); ++i) ++after;
  return before >= options_.line_run && after >= options_.line_run;
}

std::optional<ParallaxTest::Match> ParallaxTest::match(const View& v, const Eigen::Vector3d& p_now,
                                                       const Eigen::Vector2d& floor_px,
                                                       const Eigen::Vector2d& far_px) const {
  const auto px = calib_.camera.project(v.cam_then_from_robot_now * p_now);
  if (!px) return std::nullopt;
  const int col = static_cast<int>(std::lround(px->x()));
  const int row = static_cast<int>(std::lround(px->y()));
  if (col < 0 || row < 0 || col >= v.distance.cols || row >= v.distance.rows) return std::nullopt;
  return Match{v.distance.at<float>(row, col) <= options_.match_px, (*px - floor_px).norm(),
               (*px - far_px).norm()};
}

Standing ParallaxTest::classify(const Eigen::Vector3d& ray_robot, bool* unmoved) const {
  if (unmoved) *unmoved = false;
  const double h = camera_now_.z();
  if (views_.empty() || !(ray_robot.z() < 0.0) || !(h > 0.0)) return Standing::kUntold;
  const Eigen::Vector3d d = ray_robot.normalized();
  const double t_floor = -h / d.z();  // along the ray to the floor
  const auto at = [&](double s) { return Eigen::Vector3d(camera_now_ + s * t_floor * d); };
  const Eigen::Vector3d floor_now = at(1.0);
  // Every view must tell: the floor's point and the ray's far end far enough apart in it (along
  // the direction of travel far ahead, and for a line parallel to it, the images do not differ).
  std::vector<Eigen::Vector2d> floor_px, far_px;  // per view
  for (const View& v : views_) {
    const auto floor = calib_.camera.project(v.cam_then_from_robot_now * floor_now);
    const auto far = calib_.camera.project(v.cam_then_from_robot_now.rotation * d);
    if (!floor || !far || (*floor - *far).norm() < options_.min_span_px) return Standing::kUntold;
    floor_px.push_back(*floor);
    far_px.push_back(*far);
  }
  // A hypothesis (a point along the ray, `s` times the floor's distance) holds when every view
  // shows an edge where it would be seen; it is the floor when it is seen near the floor's point
  // in every view.
  const auto hit = [&](double s) {
    bool near_floor = true, near_far = true;
    for (size_t k = 0; k < views_.size(); ++k) {
      const auto m = match(views_[k], at(s), floor_px[k], far_px[k]);
      if (!m || !m->edge) return Hit::kNone;
      near_floor = near_floor && m->to_floor <= options_.floor_px;
      near_far = near_far && m->to_far <= options_.floor_px;
    }
    // Seen where the ray's own direction is: no parallax, as when the robot did not move.
    if (near_far) return Hit::kUnmoved;
    return near_floor ? Hit::kFloor : Hit::kOff;
  };
  int on_floor = 0, above = 0, below = 0;
  const int n = options_.samples;
  const double min_below_s = 1.0 + options_.min_depth_heights;
  // The hypotheses from the nearest to the camera to the deepest: above the floor, s from near
  // the camera up to 1 (height (1 - s) h); below it, s = 1 / u for u from 1 down to near 0 (depth
  // (s - 1) h below the floor).
  std::vector<std::pair<double, Hit>> hyp;
  hyp.reserve(2 * (n + 1));
  for (int k = n; k >= 1; --k) hyp.emplace_back(1.0 - 0.9 * k / n, Hit::kNone);
  for (int k = 0; k <= n; ++k) hyp.emplace_back(1.0 / (1.0 - k / (n + 1.0)), Hit::kNone);
  const double floor_distance_m = t_floor * d.head<2>().norm();
  for (auto& [s, h] : hyp) {
    // Nearer to the camera's axis than min_distance_m is inside the robot: not a hypothesis.
    h = s * floor_distance_m >= options_.min_distance_m ? hit(s) : Hit::kNone;
    on_floor += h == Hit::kFloor;
    below += h == Hit::kOff && s >= min_below_s;
    above += h == Hit::kOff && s < 1.0;
  }
  // An edge along its own epipolar curve (a line parallel to the way) matches everywhere.
  if (on_floor + above + below >= options_.max_hit_fraction * 2 * (n + 1))
    return near_travel_line(d) ? standing_of_tip(hyp, min_below_s) : Standing::kUntold;
  if (unmoved) {  // every view shows an edge on the ray's own direction: as if nothing moved
    *unmoved = true;
    for (size_t k = 0; k < views_.size() && *unmoved; ++k) {
      const Eigen::Vector2d& q = far_px[k];
      const int col = static_cast<int>(std::lround(q.x())),
                row = static_cast<int>(std::lround(q.y()));
      *unmoved = col >= 0 && row >= 0 && col < views_[k].distance.cols &&
                 row < views_[k].distance.rows &&
                 views_[k].distance.at<float>(row, col) <= options_.match_px;
    }
  }
  if (on_floor > 0) return floor_run_is_a_line(hyp) ? Standing::kUntold : Standing::kOnFloor;
  // The side with more hypotheses holding: a repeated structure matches the other by chance.
  if (below > above && below >= 2) return Standing::kBelow;
  if (above > 0) return Standing::kAbove;
  return Standing::kUntold;
}

}  // namespace omninav
