#include "places/place_verification.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "camera/image.h"
#include "camera/pixel_scale.h"
#include "common/error.h"
#include "edges/canny.h"

namespace omninav {

void declare_options(OptionTable& t, PlaceVerifyOptions& o) {
  t.add("enabled", &o.enabled, "verify loop-closure candidates geometrically");
  t.add("edge_max_range_m", &o.edge_max_range_m,
        "a place keeps its edge points within this, horizontally", Bounds::above_to(0.0, 100.0));
  t.add("edge_max_relative_depth_sigma", &o.edge_max_relative_depth_sigma,
        "... whose depth is known to this share of it", Bounds::above_to(0.0, 10.0));
  t.add("max_edge_points", &o.max_edge_points, "... at most this many", Bounds::in(1, 100000));
  t.add("min_edge_points", &o.min_edge_points, "an earlier place needs this many edge points ...",
        Bounds::in(1, 100000));
  t.add("min_landmarks", &o.min_landmarks, "... or this many corners", Bounds::in(2, 100000));
  t.add("min_tracked", &o.min_tracked, "corners count when this many are found again",
        Bounds::in(2, 100000));
  t.add("search_m", &o.search_m, "the pose is searched this far round the chain's guess",
        Bounds::in(0.0, 3.0));
  t.add("search_step_m", &o.search_step_m, "... in steps of this", Bounds::in(0.05, 1.0));
  t.add("yaw_search_deg", &o.yaw_search_deg, "... the yaw this far round the match's",
        Bounds::in(0.0, 10.0));
  t.add("yaw_step_deg", &o.yaw_step_deg, "... in steps of this", Bounds::in(0.25, 10.0));
  t.add("canny_low", &o.canny_low, "current image's edges: low hysteresis threshold",
        Bounds::in(0.0, 2000.0));
  t.add("canny_high", &o.canny_high, "... high threshold", Bounds::in(0.0, 2000.0));
  t.add("edge_inlier_px", &o.edge_inlier_px, "an edge point agrees within this of an edge",
        Bounds::above_to(0.0, 100.0));
  t.add("edge_truncation_px", &o.edge_truncation_px, "... and weighs nothing beyond this",
        Bounds::above_to(0.0, 200.0));
  t.add("window_px", &o.window_px, "Lucas-Kanade window, px at the reference scale",
        Bounds::in(5, 101));
  t.add("pyramid_levels", &o.pyramid_levels, "Lucas-Kanade pyramid levels", Bounds::in(0, 8));
  t.add("max_forward_backward_px", &o.max_forward_backward_px,
        "largest forward-backward disagreement, px", Bounds::above_to(0.0, 100.0));
  t.add("inlier_angle_rad", &o.inlier_angle_rad, "a landmark's ray explained to within this",
        Bounds::above_to(0.0, 0.5));
  t.add("min_edge_inliers", &o.min_edge_inliers, "accepted with this many edge points agreeing",
        Bounds::in(1, 100000));
  t.add("min_edge_inlier_share", &o.min_edge_inlier_share, "... and this share of those in view",
        Bounds::in(0.0, 1.0));
  t.add("min_inliers", &o.min_inliers, "... or this many corners agreeing", Bounds::in(2, 100000));
  t.add("min_inlier_share", &o.min_inlier_share, "... and this share of those found",
        Bounds::in(0.0, 1.0));
  t.add("min_octants", &o.min_octants, "... in this many of the eight octants round the robot",
        Bounds::in(1, 8));
  t.add("max_rms_rad", &o.max_rms_rad, "... the corners' RMS angular residual at most this",
        Bounds::above_to(0.0, 1.0));
  t.add("min_second_distance_m", &o.min_second_distance_m,
        "another pose this far from the best ...", Bounds::above_to(0.0, 100.0));
  t.add("min_second_yaw_deg", &o.min_second_yaw_deg, "... or turned this far from it ...",
        Bounds::above_to(0.0, 180.0));
  t.add("max_second_share", &o.max_second_share,
        "... agreeing with this share of the best's points: ambiguous", Bounds::in(0.0, 1.0));
  t.add("max_position_sigma_m", &o.max_position_sigma_m,
        "... the pose's position known to this (1 sigma)", Bounds::above_to(0.0, 100.0));
  t.add("max_heading_sigma_deg", &o.max_heading_sigma_deg, "... its heading to this (1 sigma)",
        Bounds::above_to(0.0, 180.0));
  t.add("max_yaw_disagreement_deg", &o.max_yaw_disagreement_deg,
        "... and its turn within this of the place match's", Bounds::in(0.0, 180.0));
}

void PlaceVerifyOptions::check() const {
  check_declared(*this, "place verification options");
  if (canny_high < canny_low)
    throw_input_error("place verification options", 0, "canny_high", "must be >= canny_low");
  if (edge_truncation_px <= edge_inlier_px)
    throw_input_error("place verification options", 0, "edge_truncation_px",
                      "must be > edge_inlier_px");
}

std::string to_string(PlaceVerifyStatus status) {
  switch (status) {
    case PlaceVerifyStatus::kAccepted:
      return "accepted";
    case PlaceVerifyStatus::kNoLandmarks:
      return "no_landmarks";
    case PlaceVerifyStatus::kTooFewInliers:
      return "too_few_inliers";
    case PlaceVerifyStatus::kPoorSpread:
      return "poor_spread";
    case PlaceVerifyStatus::kResidualTooLarge:
      return "residual_too_large";
    case PlaceVerifyStatus::kUncertain:
      return "uncertain";
    case PlaceVerifyStatus::kAmbiguous:
      return "ambiguous";
    case PlaceVerifyStatus::kYawDisagrees:
      return "yaw_disagrees";
  }
  return "?";
}

PlaceLandmarks place_landmarks(const LegMotion& motion, const EdgeResult& edges,
                               const CameraMount& mount, double max_range_m,
                               double max_relative_depth_sigma, int max_edge_points) {
  PlaceLandmarks out;
  if (motion.status != MotionStatus::kOk || !motion.metric || motion.frames.empty() ||
      !motion.frames.back().cam0_from_camk)
    return out;
  const int last = static_cast<int>(motion.frames.size()) - 1;
  const Rigid3d robot_from_cam0 =
      mount.robot_from_cam() * motion.frames.back().cam0_from_camk->inverse();
  for (const MotionPoint& p : motion.points) {
    const Track& track = motion.tracking.tracks[p.track];
    const int i = track.index_of(last);
    if (i < 0) continue;
    out.robot_xyz.push_back(robot_from_cam0 * p.position_cam0);
    out.pixels.push_back(track.pixels[i].cast<float>());
  }
  std::vector<Eigen::Vector3d> edge;
  for (const EdgePoint& p : edges.points) {
    if (!(p.depth > 0.0) || p.depth_sigma > max_relative_depth_sigma * p.depth) continue;
    const Eigen::Vector3d x = robot_from_cam0 * p.position;
    if (x.head<2>().norm() <= max_range_m) edge.push_back(x);
  }
  const size_t step = (edge.size() + max_edge_points - 1) / std::max(1, max_edge_points);
  for (size_t i = 0; i < edge.size(); i += std::max<size_t>(1, step))
    out.edge_xyz.push_back(edge[i]);
  return out;
}

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// A corner found again in the current image: its point in the earlier robot frame and the
// current robot frame's ray to it.
struct Sighting {
  Eigen::Vector3d earlier_xyz;
  Eigen::Vector3d ray;
};

// Every cell of this many pixels gets its exact source pixel; between them the map is
// interpolated (the turn's map is smooth over the mirror's image).
constexpr int kMapStepPx = 4;

// The current image as it would look turned back by `yaw_rad` about the robot's vertical axis:
// the pixel of each ray r (earlier orientation) samples the current image along Rz(-yaw) r.
cv::Mat turned_back(const cv::Mat& current, double yaw_rad, const Calibration& calib) {
  const Camera& cam = calib.camera;
  const Eigen::Matrix3d robot_from_cam = calib.mount.robot_from_cam().rotation;
  const Eigen::Matrix3d cam_turn =
      robot_from_cam.transpose() * rotation_z(-yaw_rad) * robot_from_cam;
  const int cols = cam.width_px() / kMapStepPx + 2, rows = cam.height_px() / kMapStepPx + 2;
  cv::Mat map_x(rows, cols, CV_32F, cv::Scalar(-1.0f));
  cv::Mat map_y(rows, cols, CV_32F, cv::Scalar(-1.0f));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const auto ray = cam.unproject({c * kMapStepPx, r * kMapStepPx});
      if (!ray) continue;
      const auto px = cam.project(cam_turn * *ray);
      if (!px) continue;
      map_x.at<float>(r, c) = static_cast<float>(px->x());
      map_y.at<float>(r, c) = static_cast<float>(px->y());
    }
  }
  // cv::resize places sample c at (c + 0.5) * step - 0.5; it was taken at c * step.
  const cv::Size big(cols * kMapStepPx, rows * kMapStepPx);
  const double half = 0.5 * (kMapStepPx - 1);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, half, 0, 1, half);
  cv::Mat maps[2];
  for (int k = 0; k < 2; ++k) {
    cv::Mat full;
    cv::resize(k == 0 ? map_x : map_y, full, big, 0, 0, cv::INTER_LINEAR);
    cv::warpAffine(full, maps[k], shift, big, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REPLICATE);
  }
  const cv::Rect image_rect(0, 0, cam.width_px(), cam.height_px());
  cv::Mat out;
  cv::remap(to_gray8(current), out, maps[0](image_rect), maps[1](image_rect), cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

// The corners found again in the turned-back image, forward and backward agreeing; each with its
// current robot-frame ray.
std::vector<Sighting> find_corners_again(const cv::Mat& earlier, const PlaceLandmarks& landmarks,
                                         const cv::Mat& current, double yaw_rad,
                                         const Calibration& calib, const PlaceVerifyOptions& o) {
  if (static_cast<int>(landmarks.robot_xyz.size()) < o.min_landmarks || earlier.empty()) return {};
  const cv::Mat turned = turned_back(current, yaw_rad, calib);
  const int window = scale_odd_px(o.window_px, calib.camera.pixel_scale(), 5);
  std::vector<cv::Point2f> from, to, back;
  for (const Eigen::Vector2f& p : landmarks.pixels) from.emplace_back(p.x(), p.y());
  std::vector<unsigned char> ok, ok_back;
  std::vector<float> err;
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  const cv::Mat earlier_grey = to_gray8(earlier);
  cv::calcOpticalFlowPyrLK(earlier_grey, turned, from, to, ok, err, {window, window},
                           o.pyramid_levels, stop);
  cv::calcOpticalFlowPyrLK(turned, earlier_grey, to, back, ok_back, err, {window, window},
                           o.pyramid_levels, stop);
  const Eigen::Matrix3d robot_from_cam = calib.mount.robot_from_cam().rotation;
  const Eigen::Matrix3d turn = rotation_z(-yaw_rad);
  std::vector<Sighting> out;
  for (size_t i = 0; i < from.size(); ++i) {
    if (!ok[i] || !ok_back[i] || cv::norm(back[i] - from[i]) > o.max_forward_backward_px) continue;
    const auto ray = calib.camera.unproject({to[i].x, to[i].y});
    if (!ray) continue;
    out.push_back({landmarks.robot_xyz[i], turn * (robot_from_cam * *ray)});
  }
  return out;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Pose2 moved(const Pose2& p, const Eigen::Vector3d& d) {
  Pose2 q = p;
  q.position_m += d.head<2>();
  q.heading_rad = wrap_angle(p.heading_rad + d.z());
  return q;
}

// How well a pose (the current robot in the earlier one's frame) explains the landmarks: each
// edge point's distance in the current image to the nearest edge (the distance transform,
// truncated), each corner's angle off its ray.
class PoseFit {
 public:
  PoseFit(const cv::Mat& current, const PlaceLandmarks& landmarks, std::vector<Sighting> corners,
          const Calibration& calib, const PlaceVerifyOptions& o)
      : landmarks_(landmarks), corners_(std::move(corners)), calib_(calib), o_(o) {
    const cv::Mat valid = calib.camera.valid_mask();
    const cv::Mat edges = canny_edge_map(current, o.canny_low, o.canny_high, valid, valid);
    cv::Mat not_edge = 255 - edges;
    cv::distanceTransform(not_edge, dt_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::min(dt_, o.edge_truncation_px, dt_);
    cam_from_robot_ = calib.mount.robot_from_cam().inverse();
    origin_ = calib.mount.robot_from_cam().translation;
    px_per_rad_ = calib.camera.median_pixels_per_radian();
  }

  const std::vector<Sighting>& corners() const { return corners_; }
  bool corners_count() const { return static_cast<int>(corners_.size()) >= o_.min_tracked; }

  // Edge point i's truncated distance to an edge at `pose`, or nullopt out of view.
  std::optional<double> edge_distance(int i, const Rigid3d& current_from_earlier) const {
    const Eigen::Vector3d p = cam_from_robot_ * (current_from_earlier * landmarks_.edge_xyz[i]);
    const auto px = calib_.camera.project(p);
    if (!px || !calib_.camera.in_valid_region(*px)) return std::nullopt;
    return bilinear(*px);
  }
  // Corner i's angle off its ray at `pose`.
  double corner_angle(int i, const Rigid3d& current_from_earlier) const {
    const Eigen::Vector3d ray =
        (current_from_earlier * corners_[i].earlier_xyz - origin_).normalized();
    return angle_between(ray, corners_[i].ray);
  }

  // The search's score: every edge point and corner counts up to 1, falling to 0 at the
  // truncation. `edge_stride` thins the edge points.
  double score(const Pose2& pose, int edge_stride) const {
    const Rigid3d cur = pose.world_from_robot().inverse();
    double s = 0.0;
    for (size_t i = 0; i < landmarks_.edge_xyz.size(); i += edge_stride)
      if (const auto d = edge_distance(static_cast<int>(i), cur))
        s += 1.0 - *d / o_.edge_truncation_px;
    if (corners_count()) {
      const double tau = o_.edge_truncation_px / px_per_rad_;
      for (size_t i = 0; i < corners_.size(); ++i)
        s += edge_stride * std::max(0.0, 1.0 - corner_angle(static_cast<int>(i), cur) / tau);
    }
    return s;
  }

  // One residual in pixels, its robust weight (a Tukey biweight on the truncation) and its
  // derivative by the pose's (x, y, heading) as moved() moves them.
  struct Row {
    double r = 0.0, w = 0.0;
    Eigen::RowVector3d j = Eigen::RowVector3d::Zero();
  };
  // Every edge point's distance to an edge (the derivative through the camera's projection and
  // the distance transform's slope) and every corner's angle times the camera's pixels per radian
  // (its derivative by differences), at `pose`.
  void linearise(const Pose2& pose, std::vector<Row>* rows) const {
    rows->clear();
    const Rigid3d cur = pose.world_from_robot().inverse();
    const Eigen::Matrix3d cam_rot = cam_from_robot_.rotation;
    const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
    for (const Eigen::Vector3d& x : landmarks_.edge_xyz) {
      const Eigen::Vector3d p = cur * x;  // the current robot frame
      Eigen::Matrix<double, 2, 3> d_px;
      const auto px = calib_.camera.project(cam_from_robot_ * p, &d_px);
      if (!px || !calib_.camera.in_valid_region(*px)) continue;
      Row row;
      row.r = bilinear(*px);
      row.w = tukey(row.r);
      if (row.w <= 0.0) continue;
      constexpr double kHalf = 0.5;
      const Eigen::RowVector2d slope(
          bilinear(*px + Eigen::Vector2d(kHalf, 0)) - bilinear(*px - Eigen::Vector2d(kHalf, 0)),
          bilinear(*px + Eigen::Vector2d(0, kHalf)) - bilinear(*px - Eigen::Vector2d(0, kHalf)));
      Eigen::Matrix3d d_p;  // the robot-frame point by (x, y, heading)
      d_p.col(0) = Eigen::Vector3d(-c, s, 0.0);
      d_p.col(1) = Eigen::Vector3d(-s, -c, 0.0);
      d_p.col(2) = Eigen::Vector3d(p.y(), -p.x(), 0.0);
      row.j = slope * d_px * cam_rot * d_p;
      rows->push_back(row);
    }
    if (!corners_count()) return;
    const Eigen::Vector3d steps(2e-3, 2e-3, 1e-3);  // m, m, rad: a few tenths of a pixel
    for (size_t i = 0; i < corners_.size(); ++i) {
      const int k = static_cast<int>(i);
      Row row;
      row.r = corner_angle(k, cur) * px_per_rad_;
      row.w = tukey(row.r);
      if (row.w <= 0.0) continue;
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d h = steps[a] * Eigen::Vector3d::Unit(a);
        const double plus = corner_angle(k, moved(pose, h).world_from_robot().inverse());
        const double minus = corner_angle(k, moved(pose, -h).world_from_robot().inverse());
        row.j[a] = (plus - minus) * px_per_rad_ / (2.0 * steps[a]);
      }
      rows->push_back(row);
    }
  }

  int edge_points() const { return static_cast<int>(landmarks_.edge_xyz.size()); }
  double px_per_rad() const { return px_per_rad_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  const PlaceVerifyOptions& options() const { return o_; }

 private:
  double tukey(double d) const {
    if (d >= o_.edge_truncation_px) return 0.0;
    const double u = d / o_.edge_truncation_px;
    return (1.0 - u * u) * (1.0 - u * u);
  }
  double bilinear(const Eigen::Vector2d& px) const {
    const int x0 = std::clamp(static_cast<int>(std::floor(px.x())), 0, dt_.cols - 2);
    const int y0 = std::clamp(static_cast<int>(std::floor(px.y())), 0, dt_.rows - 2);
    const double fx = std::clamp(px.x() - x0, 0.0, 1.0), fy = std::clamp(px.y() - y0, 0.0, 1.0);
    const float* a = dt_.ptr<float>(y0);
    const float* b = dt_.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * a[x0] + fx * a[x0 + 1]) +
           fy * ((1 - fx) * b[x0] + fx * b[x0 + 1]);
  }

  const PlaceLandmarks& landmarks_;
  std::vector<Sighting> corners_;
  const Calibration& calib_;
  PlaceVerifyOptions o_;
  cv::Mat dt_;
  Rigid3d cam_from_robot_;
  Eigen::Vector3d origin_;
  double px_per_rad_ = 1.0;
};

// Iteratively reweighted Gauss-Newton from `pose` (numeric derivatives: the distance transform is
// piecewise bilinear); the weighted normal matrix at the end, for the uncertainty.
struct Refined {
  Pose2 pose;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  double sigma_px = 0.0;  // the weighted residuals' RMS
};

Refined refine(const PoseFit& fit, Pose2 pose) {
  constexpr int kIterations = 10;
  Refined out;
  std::vector<PoseFit::Row> rows;
  for (int it = 0; it <= kIterations; ++it) {
    fit.linearise(pose, &rows);
    Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double wr2 = 0.0, wsum = 0.0;
    for (const PoseFit::Row& row : rows) {
      n += row.w * row.j.transpose() * row.j;
      g += row.w * row.j.transpose() * row.r;
      wr2 += row.w * row.r * row.r;
      wsum += row.w;
    }
    out.normal = n;
    out.sigma_px = wsum > 0.0 ? std::sqrt(wr2 / wsum) : 0.0;
    if (it == kIterations || !(n.determinant() > 0.0)) break;
    const Eigen::Vector3d step = n.ldlt().solve(-g);
    if (!step.allFinite()) break;
    pose = moved(pose, step);
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6) {
      it = kIterations - 1;  // converged: one more pass for the normal matrix at the pose
    }
  }
  out.pose = pose;
  return out;
}

// The chain's guess turned to the match's yaw, searched over a grid of positions and yaws; the
// best-scoring starts, farther apart than the ambiguity distances.
std::vector<Pose2> search_starts(const PoseFit& fit, const Pose2& guess, double yaw_rad,
                                 const PlaceVerifyOptions& o) {
  constexpr int kStarts = 4;
  constexpr int kSearchPoints = 150;  // edge points scored per start
  const int stride = std::max(1, fit.edge_points() / kSearchPoints);
  const int n_xy = static_cast<int>(std::floor(o.search_m / o.search_step_m));
  const int n_yaw = static_cast<int>(std::floor(o.yaw_search_deg / o.yaw_step_deg));
  std::vector<std::pair<double, Pose2>> scored;
  for (int iy = -n_yaw; iy <= n_yaw; ++iy) {
    for (int ix = -n_xy; ix <= n_xy; ++ix) {
      for (int jx = -n_xy; jx <= n_xy; ++jx) {
        Pose2 p;
        p.position_m = guess.position_m + o.search_step_m * Eigen::Vector2d(ix, jx);
        p.heading_rad = wrap_angle(yaw_rad + iy * o.yaw_step_deg * kRadPerDeg);
        scored.emplace_back(fit.score(p, stride), p);
      }
    }
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Pose2> starts;
  for (const auto& [score, p] : scored) {
    const bool distinct = std::none_of(starts.begin(), starts.end(), [&](const Pose2& q) {
      return (q.position_m - p.position_m).norm() < o.min_second_distance_m &&
             std::abs(wrap_angle(q.heading_rad - p.heading_rad)) <
                 o.min_second_yaw_deg * kRadPerDeg;
    });
    if (distinct) starts.push_back(p);
    if (static_cast<int>(starts.size()) == kStarts) break;
  }
  return starts;
}

// What a refined pose explains: edge points in view and agreeing, corners agreeing (and their
// RMS), the octants round the robot of everything agreeing.
struct Agreement {
  int edge_visible = 0, edge_inliers = 0, inliers = 0, octants = 0;
  double rms_rad = 0.0;
  int total() const { return edge_inliers + inliers; }
};

Agreement agreement(const PoseFit& fit, const PlaceLandmarks& landmarks, const Pose2& pose) {
  const PlaceVerifyOptions& o = fit.options();
  const Rigid3d cur = pose.world_from_robot().inverse();
  Agreement a;
  std::array<bool, 8> seen{};
  const auto mark = [&](const Eigen::Vector3d& p) {
    const double az = std::atan2(p.y(), p.x()) + M_PI;
    seen[std::min(7, static_cast<int>(az / (M_PI / 4.0)))] = true;
  };
  for (int i = 0; i < fit.edge_points(); ++i) {
    const auto d = fit.edge_distance(i, cur);
    if (!d) continue;
    ++a.edge_visible;
    if (*d > o.edge_inlier_px) continue;
    ++a.edge_inliers;
    mark(cur * landmarks.edge_xyz[i]);
  }
  double sum2 = 0.0;
  for (size_t i = 0; i < fit.corners().size(); ++i) {
    const double angle = fit.corner_angle(static_cast<int>(i), cur);
    if (angle > o.inlier_angle_rad) continue;
    ++a.inliers;
    sum2 += angle * angle;
    mark(cur * fit.corners()[i].earlier_xyz);
  }
  a.rms_rad = a.inliers > 0 ? std::sqrt(sum2 / a.inliers) : 0.0;
  a.octants = static_cast<int>(std::count(seen.begin(), seen.end(), true));
  return a;
}

// The verdict, in the order of the options.
PlaceVerifyStatus judge(const PlaceVerification& v, double yaw_rad, const PlaceVerifyOptions& o) {
  const bool edges_agree = v.edge_inliers >= o.min_edge_inliers &&
                           v.edge_inliers >= o.min_edge_inlier_share * v.edge_visible;
  const bool corners_found = v.tracked >= o.min_tracked;
  const bool corners_agree = corners_found && v.inliers >= o.min_inlier_share * v.tracked;
  if (corners_found && !corners_agree) return PlaceVerifyStatus::kTooFewInliers;
  // Edge points enough in view to tell must agree too: corners alone decide only without them
  // (on a fresh building floor, 54 of 70 corners agreed with a pose 0.27 m off that 30 % of the
  // edge points did).
  if (v.edge_visible >= o.min_edge_points && !edges_agree) return PlaceVerifyStatus::kTooFewInliers;
  if (!edges_agree && !(corners_agree && v.inliers >= o.min_inliers))
    return PlaceVerifyStatus::kTooFewInliers;
  if (v.octants < o.min_octants) return PlaceVerifyStatus::kPoorSpread;
  if (v.inliers >= 3 && v.rms_rad > o.max_rms_rad) return PlaceVerifyStatus::kResidualTooLarge;
  if (v.position_sigma_m > o.max_position_sigma_m || v.heading_sigma_deg > o.max_heading_sigma_deg)
    return PlaceVerifyStatus::kUncertain;
  if (v.second_share > o.max_second_share) return PlaceVerifyStatus::kAmbiguous;
  if (std::abs(wrap_angle(v.earlier_from_current.heading_rad - yaw_rad)) / kRadPerDeg >
      o.max_yaw_disagreement_deg)
    return PlaceVerifyStatus::kYawDisagrees;
  return PlaceVerifyStatus::kAccepted;
}

bool distinct_poses(const Pose2& a, const Pose2& b, const PlaceVerifyOptions& o) {
  return (a.position_m - b.position_m).norm() >= o.min_second_distance_m ||
         std::abs(wrap_angle(a.heading_rad - b.heading_rad)) >= o.min_second_yaw_deg * kRadPerDeg;
}

// verify_place's steps, untimed.
PlaceVerification verify_place_steps(const cv::Mat& earlier_image, const PlaceLandmarks& landmarks,
                                     const cv::Mat& current, const Pose2& guess, double yaw_rad,
                                     const Calibration& calib, const PlaceVerifyOptions& o);

}  // namespace

PlaceVerification verify_place(const cv::Mat& earlier_image, const PlaceLandmarks& landmarks,
                               const cv::Mat& current, const Pose2& guess, double yaw_rad,
                               const Calibration& calib, const PlaceVerifyOptions& o) {
  constexpr const char* kFunction = "verify_place";
  expect_checked(o.window_px >= 5, kFunction, "window_px");
  expect_checked(o.pyramid_levels >= 0, kFunction, "pyramid_levels");
  // The search's grid at the bounds: at most 121^2 positions by 81 yaws.
  expect_checked(o.search_step_m >= 0.05 && o.search_m <= 3.0, kFunction, "search_step_m");
  expect_checked(o.yaw_step_deg >= 0.25 && o.yaw_search_deg <= 10.0, kFunction, "yaw_step_deg");
  expect_checked(o.edge_truncation_px > 0.0, kFunction, "edge_truncation_px");
  const auto started = std::chrono::steady_clock::now();
  PlaceVerification v =
      verify_place_steps(earlier_image, landmarks, current, guess, yaw_rad, calib, o);
  v.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return v;
}

namespace {

PlaceVerification verify_place_steps(const cv::Mat& earlier_image, const PlaceLandmarks& landmarks,
                                     const cv::Mat& current, const Pose2& guess, double yaw_rad,
                                     const Calibration& calib, const PlaceVerifyOptions& o) {
  PlaceVerification v;
  v.landmarks = static_cast<int>(landmarks.robot_xyz.size());
  v.edge_points = static_cast<int>(landmarks.edge_xyz.size());
  if ((v.edge_points < o.min_edge_points && v.landmarks < o.min_landmarks) || current.empty())
    return v;
  PoseFit fit(current, landmarks,
              find_corners_again(earlier_image, landmarks, current, yaw_rad, calib, o), calib, o);
  v.tracked = static_cast<int>(fit.corners().size());
  // Each start refined; the best by what it explains, and the best other pose distinct from it.
  std::vector<std::pair<Refined, Agreement>> found;
  for (const Pose2& start : search_starts(fit, guess, yaw_rad, o)) {
    const Refined r = refine(fit, start);
    found.emplace_back(r, agreement(fit, landmarks, r.pose));
  }
  v.status = PlaceVerifyStatus::kTooFewInliers;
  if (found.empty()) return v;
  const auto best = std::max_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.second.total() < b.second.total();
  });
  const Refined& r = best->first;
  const Agreement& a = best->second;
  int second = 0;
  for (const auto& [other, agree] : found)
    if (distinct_poses(other.pose, r.pose, o)) second = std::max(second, agree.total());
  v.earlier_from_current = r.pose;
  v.edge_visible = a.edge_visible;
  v.edge_inliers = a.edge_inliers;
  v.inliers = a.inliers;
  v.octants = a.octants;
  v.rms_rad = a.rms_rad;
  v.second_share = a.total() > 0 ? static_cast<double>(second) / a.total() : 0.0;
  // The pose's uncertainty: the weighted residuals' spread (at least the edges' localisation,
  // a third of a pixel) through the normal matrix.
  constexpr double kMinSigmaPx = 0.3;
  const double sigma = std::max(r.sigma_px, kMinSigmaPx);
  if (!(r.normal.determinant() > 0.0)) {
    v.status = PlaceVerifyStatus::kUncertain;
    return v;
  }
  const Eigen::Matrix3d cov = sigma * sigma * r.normal.inverse();
  const Eigen::Matrix2d cov_xy = cov.topLeftCorner<2, 2>();
  v.position_sigma_m = std::sqrt(std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov_xy).eigenvalues().maxCoeff()));
  v.heading_sigma_deg = std::sqrt(cov(2, 2)) / kRadPerDeg;
  v.status = judge(v, yaw_rad, o);
  return v;
}

}  // namespace

}  // namespace omninav
