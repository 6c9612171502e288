#include "pipeline/process_leg.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "common/stopwatch.h"

namespace omninav {

std::vector<Eigen::Vector3d> plane_input_points(const EdgeResult& edges, const Calibration& calib,
                                                const PipelineOptions& options,
                                                int* floor_edge_points, const cv::Mat& mirrored) {
  std::vector<Eigen::Vector3d> points;
  for (const EdgePoint& p : edges.points) {
    if (p.depth_sigma <= options.planes_max_depth_sigma_m) points.push_back(p.position);
  }
  int added = 0;
  if (options.unmeasured_floor_edges) {
    const double min_depression_rad = options.floor_edge_min_depression_deg * M_PI / 180.0;
    for (size_t i = 0; i < edges.unmeasured_rays.size(); ++i) {
      const Eigen::Vector3d& r = edges.unmeasured_rays[i];
      if (!mirrored.empty() && i < edges.unmeasured_pixels.size()) {
        const Eigen::Vector2d& px = edges.unmeasured_pixels[i];
        const cv::Point q(static_cast<int>(std::lround(px.x())),
                          static_cast<int>(std::lround(px.y())));
        if (q.inside(cv::Rect(0, 0, mirrored.cols, mirrored.rows)) && mirrored.at<unsigned char>(q))
          continue;  // a mirror image: nothing there
      }
      const auto on_floor = calib.mount.floor_point_in_cam(r, min_depression_rad);
      if (!on_floor) continue;
      points.push_back(*on_floor);
      ++added;
    }
  }
  if (floor_edge_points != nullptr) *floor_edge_points = added;
  return points;
}

void assume_leg_length(double assumed_leg_length_m, int num_images, LegMotion* motion) {
  if (motion->metric || motion->status != MotionStatus::kOk || num_images < 2) return;
  const double metres_per_unit = assumed_leg_length_m * motion->scale_frame / (num_images - 1);
  for (FrameMotion& f : motion->frames) {
    if (f.cam0_from_camk) f.cam0_from_camk->translation *= metres_per_unit;
  }
  for (MotionPoint& p : motion->points) p.position_cam0 *= metres_per_unit;
}

namespace {

// process_leg expects options PipelineOptions::check passed. Its stages check or guard their own
// (estimate_leg_motion, measure_edges, reconstruct_planes, detect_floor_boundary,
// decide_heading); of the rest, these would give a wrong decision as ok: a leg scaled by a
// length that is not positive, obstacles dropped (a depth sigma, obstacle height, unseen-floor
// distance or floor-boundary reach that is not positive, a floor-triangle height reaching the
// obstacle height), or a floor check that passes legs it
// should refuse (a tolerance or fraction of 1 or more, a depression outside [0, 90), a sigma that
// is not positive). A bad floor-edge depression only finds no floor edges.
void expect_checked_options(const PipelineOptions& o) {
  constexpr const char* kFunction = "process_leg";
  expect_checked(o.assumed_leg_length_m > 0.0, kFunction, "assumed_leg_length_m");
  expect_checked(o.planes_max_depth_sigma_m > 0.0, kFunction, "planes_max_depth_sigma_m");
  expect_checked(o.max_obstacle_height_m > 0.0, kFunction, "max_obstacle_height_m");
  expect_checked(o.floor_triangle_height_m < o.max_obstacle_height_m, kFunction,
                 "floor_triangle_height_m");
  expect_checked(o.unseen_floor_distance_m > 0.0, kFunction, "unseen_floor_distance_m");
  expect_checked(!o.floor_boundary_range_m || *o.floor_boundary_range_m > 0.0, kFunction,
                 "floor_boundary_range_m");
  const FloorCheckOptions& f = o.floor_check;
  expect_checked(f.tolerance < 1.0, kFunction, "floor_check.tolerance");
  expect_checked(f.max_below_fraction < 1.0, kFunction, "floor_check.max_below_fraction");
  expect_checked(f.min_depression_deg >= 0.0 && f.min_depression_deg < 90.0, kFunction,
                 "floor_check.min_depression_deg");
  expect_checked(f.max_relative_sigma > 0.0, kFunction, "floor_check.max_relative_sigma");
}

// Kept triangles lying on the floor (every corner within `floor_triangle_height_m` of it, robot
// frame) that a measured edge point refutes as an obstacle's foot: something standing on the
// triangle, as high as an obstacle counts (max_obstacle_height_m), would hide every point behind
// it, so an edge point seen from camera 0 (where every edge point was detected) across the
// triangle's footprint, the sight line there lower than that height and the point beyond it by
// more than the visibility margin plus twice its depth uncertainty, shows that the floor goes on:
// the triangle is a marking, a threshold or a step of the lighting on the floor. Unmeasured
// floor edges refute nothing: placed on the floor, they lie at or beyond their true position.
std::vector<char> refuted_floor_triangles(const std::vector<Triangle>& kept,
                                          const std::vector<Eigen::Vector3d>& corners_robot,
                                          const EdgeResult& edges, const Rigid3d& robot_from_cam0,
                                          const PipelineOptions& options) {
  std::vector<char> refuted(kept.size(), 0);
  const Eigen::Vector3d o = robot_from_cam0.translation;  // camera 0's centre
  constexpr int kBins = 360;
  const auto bin_of = [&](const Eigen::Vector3d& p) {
    const double az = std::atan2(p.y() - o.y(), p.x() - o.x());
    return std::clamp(static_cast<int>(std::floor((az + M_PI) / (2.0 * M_PI) * kBins)), 0,
                      kBins - 1);
  };
  struct Seen {
    Eigen::Vector3d position;  // robot frame
    double sigma;
  };
  std::vector<std::vector<Seen>> bins(kBins);
  for (const EdgePoint& e : edges.points) {
    const Eigen::Vector3d p = robot_from_cam0 * e.position;
    bins[bin_of(p)].push_back({p, e.depth_sigma});
  }
  const double cross_tolerance = 1e-12;
  // Where the floor-plan segment o -> p (parameter t in [0, 1]) first crosses side (u, v), or 2.
  const auto crossing = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                            const Eigen::Vector3d& v) {
    const Eigen::Vector2d d = (p - o).head<2>(), e = (v - u).head<2>(), w = (u - o).head<2>();
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < cross_tolerance) return 2.0;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double s = (w.x() * d.y() - w.y() * d.x()) / den;
    return t >= 0.0 && t <= 1.0 && s >= 0.0 && s <= 1.0 ? t : 2.0;
  };
  for (size_t ti = 0; ti < kept.size(); ++ti) {
    const Triangle& tri = kept[ti];
    bool on_floor = true;
    for (int v : tri.vertices)
      on_floor = on_floor && std::abs(corners_robot[v].z()) <= options.floor_triangle_height_m;
    if (!on_floor) continue;
    const Eigen::Vector3d& a = corners_robot[tri.vertices[0]];
    const Eigen::Vector3d& b = corners_robot[tri.vertices[1]];
    const Eigen::Vector3d& c = corners_robot[tri.vertices[2]];
    // The bins of the corners' azimuth span (a triangle never surrounds camera 0: it lies on the
    // floor, a camera height below it).
    int lo = std::min({bin_of(a), bin_of(b), bin_of(c)});
    int hi = std::max({bin_of(a), bin_of(b), bin_of(c)});
    if (hi - lo > kBins / 2) {  // across the seam at +-180 deg
      const auto unwrap = [&](int i) { return i < kBins / 2 ? i + kBins : i; };
      lo = std::min({unwrap(bin_of(a)), unwrap(bin_of(b)), unwrap(bin_of(c))});
      hi = std::max({unwrap(bin_of(a)), unwrap(bin_of(b)), unwrap(bin_of(c))});
    }
    for (int i = lo; i <= hi && !refuted[ti]; ++i) {
      for (const Seen& seen : bins[i % kBins]) {
        const Eigen::Vector3d& p = seen.position;
        const double t = std::min({crossing(p, a, b), crossing(p, b, c), crossing(p, c, a)});
        if (t > 1.0) continue;
        const double length = (p - o).norm();
        const double margin = options.planes.visibility_margin_m +
                              options.planes.visibility_margin_per_m * length + 2.0 * seen.sigma;
        const double height = o.z() + t * (p.z() - o.z());
        if (height < options.max_obstacle_height_m && (1.0 - t) * length > margin) {
          refuted[ti] = 1;
          break;
        }
      }
    }
  }
  return refuted;
}

// The measured edge points that stand in the robot's way (edge_points_in_decision), on the floor
// plan of the robot frame at the last image.
std::vector<Eigen::Vector2d> edge_obstacle_points(const EdgeResult& edges,
                                                  const Rigid3d& robot_from_cam0,
                                                  const PipelineOptions& options) {
  std::vector<Eigen::Vector2d> points;
  const Eigen::Vector3d o = robot_from_cam0.translation;  // camera 0's centre
  for (const EdgePoint& e : edges.points) {
    const Eigen::Vector3d p = robot_from_cam0 * e.position;
    const double distance = (p - o).norm();
    if (!(distance > 0.0) || e.depth_sigma > options.obstacle_edge_max_relative_sigma * distance)
      continue;
    const double height_sigma = e.depth_sigma * std::abs(p.z() - o.z()) / distance;
    if (p.z() < options.obstacle_edge_min_height_m + 2.0 * height_sigma) continue;
    if (const auto q = obstacle_point(p, options)) points.push_back(*q);
  }
  return points;
}

// swept_body: removes the edge points inside the body the robot swept over the leg.
int remove_swept_edge_points(const std::vector<std::optional<Rigid3d>>& poses,
                             const Calibration& calib, const RobotGeometry& robot,
                             const PipelineOptions& options, EdgeResult* edges) {
  std::vector<Rigid3d> cameras;
  for (const auto& pose : poses) {
    if (pose) cameras.push_back(*pose);
  }
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  const SweptBody body = swept_body(cameras, robot_from_cam, robot.radius_m, options.swept_body);
  return remove_swept_points(body, robot_from_cam, options.obstacle_edge_min_height_m,
                             options.max_obstacle_height_m, &edges->points);
}

}  // namespace

void declare_options(OptionTable& t, PipelineOptions& o) {
  t.nest("motion", &o.motion);
  t.nest("edges", &o.edges);
  t.add("assumed_leg_length_m", &o.assumed_leg_length_m,
        "a leg without odometry is taken to be this long", Bounds::above_to(0, kMaxOptionLegM));
  t.nest("planes", &o.planes);
  t.add("planes_max_depth_sigma_m", &o.planes_max_depth_sigma_m,
        "edge points less certain than this do not make planes", Bounds::above_to(0, 10));
  t.nest("decision", &o.decision);
  t.add("unmeasured_floor_edges", &o.unmeasured_floor_edges,
        "edge pixels with no 3-D point looking down at the floor are placed where their ray meets "
        "it");
  t.add("max_obstacle_height_m", &o.max_obstacle_height_m,
        "plane and edge points higher than this above the floor cannot block the robot",
        Bounds::above_to(0, 100));
  t.add("floor_edge_min_depression_deg", &o.floor_edge_min_depression_deg,
        "unmeasured floor edges: at least this far below the horizon", Bounds::from_below(0, 90));
  t.add("edge_points_in_decision", &o.edge_points_in_decision,
        "well-measured edge points above the floor join the decision's points");
  t.add("obstacle_edge_min_height_m", &o.obstacle_edge_min_height_m,
        "such edge points: higher than this above the floor, plus twice their height's sigma "
        "(< max_obstacle_height_m)",
        Bounds::in(0, 100));
  t.add("obstacle_edge_max_relative_sigma", &o.obstacle_edge_max_relative_sigma,
        "such edge points: depth sigma within this fraction of their distance",
        Bounds::above_to(0, 10));
  t.add("floor_triangle_height_m", &o.floor_triangle_height_m,
        "a kept triangle with its corners within this of the floor lies on it "
        "(< max_obstacle_height_m)",
        Bounds::in(0, 10));
  t.add("refute_floor_triangles", &o.refute_floor_triangles,
        "floor triangles with measured edge points seen past them stay out of the decision");
  t.add("floor_boundary_in_decision", &o.floor_boundary_in_decision,
        "the floor's boundary in the last image joins the decision's points");
  t.nest("floor_boundary", &o.floor_boundary);
  t.add("mirror_depth_m", &o.mirror_depth_m,
        "points deeper than this below the floor are mirror images, no obstacles (m)",
        Bounds::above_to(0, 100));
  t.add("floor_parallax", &o.floor_parallax,
        "a leg's floor boundary is told by the parallax against an earlier image of it");
  t.add("floor_parallax_baseline_m", &o.floor_parallax_baseline_m,
        "the earlier image is the latest this far back (m)", Bounds::above_to(0, 100));
  t.add("unseen_floor_distance_m", &o.unseen_floor_distance_m,
        "floor boundary: the distance taken where none was seen at all", Bounds::above_to(0, 1000));
  t.add("floor_boundary_range_m", &o.floor_boundary_range_m,
        "how far the floor must be seen; none: the decision's range_m", Bounds::above_to(0, 1000));
  t.nest("floor_check", &o.floor_check);
  t.nest("swept_body", &o.swept_body);
}

void PipelineOptions::check() const {
  // The nested options first, under their own names (motion options, ...).
  motion.check();
  edges.check();
  planes.check();
  decision.check();
  floor_boundary.check();
  floor_check.check();
  swept_body.check();
  check_declared(*this, "pipeline options");
  // Relations between fields:
  if (!(floor_triangle_height_m < max_obstacle_height_m)) {
    throw_input_error("pipeline options", 0, "floor_triangle_height_m",
                      "must be in [0, max_obstacle_height_m)");
  }
  if (!(obstacle_edge_min_height_m < max_obstacle_height_m)) {
    throw_input_error("pipeline options", 0, "obstacle_edge_min_height_m",
                      "must be in [0, max_obstacle_height_m)");
  }
}

std::optional<Eigen::Vector2d> obstacle_point(const Eigen::Vector3d& robot_point,
                                              const PipelineOptions& options) {
  if (robot_point.z() > options.max_obstacle_height_m) return std::nullopt;
  if (robot_point.z() < -options.mirror_depth_m) return std::nullopt;  // a reflection
  return robot_point.head<2>();
}

std::vector<Eigen::Vector2d> floor_boundary_points(const FloorBoundary& fb,
                                                   const PipelineOptions& options) {
  std::vector<Eigen::Vector2d> points;
  if (fb.distance_m.empty()) return points;
  const double reach = options.floor_boundary_range_m.value_or(options.decision.range_m);
  const std::vector<double> filled = fb.filled_distance_m(options.unseen_floor_distance_m);
  for (size_t i = 0; i < filled.size(); ++i) {
    if (filled[i] > reach) continue;
    const double az = fb.bin_centre_rad(static_cast<int>(i));
    points.push_back(filled[i] * Eigen::Vector2d(std::cos(az), std::sin(az)));
  }
  return points;
}

namespace {

// The motion's options for this mount: the direction of travel and the vertical in the camera
// frame.
MotionOptions mounted_motion_options(const Calibration& calib, const PipelineOptions& options) {
  expect_checked_options(options);
  MotionOptions motion_options = options.motion;
  if (!motion_options.forward_direction) {
    // The robot drives along its x axis; in the camera frame that is the mount's inverse.
    motion_options.forward_direction = calib.mount.forward_in_cam();
  }
  // The planar solver's axis: the robot's vertical in the camera frame.
  motion_options.up_direction = calib.mount.up_in_cam();
  return motion_options;
}

}  // namespace

LegStream::LegStream(const Calibration& calib, const RobotGeometry& robot,
                     const PipelineOptions& options)
    : calib_(calib),
      robot_(robot),
      options_(options),
      motion_options_(mounted_motion_options(calib, options)),
      motion_(calib.camera, motion_options_),
      edges_(calib.camera, options.edges) {}

void LegStream::add(const cv::Mat& image, std::optional<double> odometry_m) {
  motion_.add(image, odometry_m);
  edges_.add(image, motion_.running_pose());
}

FloorBoundary look_at_floor(const cv::Mat& image, const Calibration& calib,
                            const PipelineOptions& options, const FloorLook& look) {
  if (image.empty()) return {};
  return detect_floor_boundary(image, calib, options.floor_boundary, look);
}

std::vector<EarlierView> earlier_in_leg(const std::vector<cv::Mat>& images,
                                        const std::vector<double>& odometry_m, size_t index,
                                        const PipelineOptions& options) {
  std::vector<EarlierView> views;
  if (!options.floor_parallax || index >= images.size() || odometry_m.size() != images.size())
    return views;
  // The latest image at least the baseline back, and the latest at least half of it back (the
  // first image when none is that far).
  std::vector<size_t> chosen;
  for (const double target :
       {options.floor_parallax_baseline_m, 0.5 * options.floor_parallax_baseline_m}) {
    size_t earlier = 0;
    for (size_t j = index; j-- > 0;) {
      if (odometry_m[index] - odometry_m[j] >= target) {
        earlier = j;
        break;
      }
    }
    if (std::find(chosen.begin(), chosen.end(), earlier) == chosen.end()) chosen.push_back(earlier);
  }
  for (size_t j : chosen) {
    const double baseline = odometry_m[index] - odometry_m[j];
    if (j >= index || !(baseline > 0.0) || images[j].empty()) continue;
    // The robot then was `baseline` behind: a point now is that much farther ahead of it.
    views.push_back({images[j], {Eigen::Matrix3d::Identity(), {baseline, 0.0, 0.0}}});
  }
  return views;
}

FloorBoundary look_at_floor_in_leg(const Leg& leg, size_t index, const Calibration& calib,
                                   const PipelineOptions& options, bool motion_measured) {
  const std::vector<EarlierView> earlier =
      earlier_in_leg(leg.images, leg.odometry_m, index, options);
  return look_at_floor(leg.images[index], calib, options,
                       FloorLook{&earlier, nullptr, motion_measured});
}

LegResult process_leg(const Leg& leg, const Calibration& calib, const RobotGeometry& robot,
                      const PipelineOptions& options) {
  LegStream stream(calib, robot, options);
  for (size_t k = 0; k < leg.images.size(); ++k) {
    stream.add(leg.images[k],
               k < leg.odometry_m.size() ? std::optional<double>(leg.odometry_m[k]) : std::nullopt);
  }
  return stream.finish(leg);
}

namespace {

using LegPoses = std::vector<std::optional<Rigid3d>>;

// A metric leg's edges checked against the floor (a leg whose points lie below it is rejected:
// kPointsBelowFloor) and cleared of what lies inside the body the robot swept.
void check_metric_leg(const LegPoses& poses, const Calibration& calib, const RobotGeometry& robot,
                      const PipelineOptions& options, bool floor_mirrors, LegResult* result) {
  if (!result->motion.metric) return;
  result->floor_check =
      check_floor(result->edges.points, calib.mount.height_m, floor_mirrors, options.floor_check);
  if (!result->floor_check.passed) {
    reject_leg_motion(&result->motion, MotionStatus::kPointsBelowFloor);
    result->edges = {};
  } else if (options.swept_body.enabled) {
    result->swept_points = remove_swept_edge_points(poses, calib, robot, options, &result->edges);
  }
}

// The cameras of the frames with a pose, and the leg's last such frame.
struct LegCameras {
  std::vector<Rigid3d> cameras;  // cam0_from_camk
  int last = -1;                 // the last frame with a pose
};

// The leg's first image seen alone: the mirror test's reflections (an empty look when the test is
// off).
FloorBoundary first_look(const Leg& leg, const Calibration& calib, const PipelineOptions& options) {
  if (!options.floor_boundary.reflections.enabled || leg.images.empty()) return {};
  return look_at_floor(leg.images.front(), calib, options);
}

// The planes of a leg with a motion ([Textureless-Nav] §IV) from its edge points (and the
// unmeasured floor edges, but for the first image's mirror images, `mirrored`: a polished floor's
// reflections of the ceiling's edges along the way give no parallax and no 3-D point).
LegCameras reconstruct_leg_planes(const LegPoses& poses, const Calibration& calib,
                                  const PipelineOptions& options, const cv::Mat& mirrored,
                                  LegResult* result) {
  const auto t_planes = std::chrono::steady_clock::now();
  result->plane_points =
      plane_input_points(result->edges, calib, options, &result->floor_edge_points, mirrored);
  LegCameras legs;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (poses[k]) {
      legs.cameras.push_back(*poses[k]);
      legs.last = static_cast<int>(k);
    }
  }
  result->planes = reconstruct_planes(result->plane_points, legs.cameras, options.planes);
  result->planes_ms = ms_since(t_planes);
  return legs;
}

// The kept triangles the decision sees: those on the floor that the view past them refutes are
// no obstacle's foot (refuted_floor_triangles), counted in floor_triangles.
std::vector<Triangle> upright_triangles(const Rigid3d& robot_from_cam0,
                                        const PipelineOptions& options, LegResult* result) {
  std::vector<Eigen::Vector3d> corners_robot;
  corners_robot.reserve(result->plane_points.size());
  for (const Eigen::Vector3d& p : result->plane_points)
    corners_robot.push_back(robot_from_cam0 * p);
  const std::vector<char> refuted =
      options.refute_floor_triangles
          ? refuted_floor_triangles(result->planes.kept, corners_robot, result->edges,
                                    robot_from_cam0, options)
          : std::vector<char>(result->planes.kept.size(), 0);
  std::vector<Triangle> upright;
  for (size_t ti = 0; ti < refuted.size(); ++ti) {
    if (refuted[ti]) {
      ++result->floor_triangles;
    } else {
      upright.push_back(result->planes.kept[ti]);
    }
  }
  return upright;
}

// The decision's points on the floor around the robot at the last image, heights dropped
// ([Textureless-Nav] §V): the plane points (the edge points on kept triangles' sides and the
// points sampled on them), the edges standing in the way, the floor boundary; and the decision.
void decide_leg(const Leg& leg, const LegCameras& legs, const Calibration& calib,
                const RobotGeometry& robot, const PipelineOptions& options, LegResult* result) {
  const auto t_decision = std::chrono::steady_clock::now();
  const Rigid3d robot_from_cam0 = calib.mount.robot_from_cam() * legs.cameras.back().inverse();
  for (const EdgePoint& e : result->edges.points) {
    result->floor_boundary_edge_points +=
        std::abs((robot_from_cam0 * e.position).z()) <= options.floor_triangle_height_m;
  }
  const auto add = [&](const Eigen::Vector3d& p_cam0) {
    if (const auto q = obstacle_point(robot_from_cam0 * p_cam0, options))
      result->floor_points.push_back(*q);
  };
  const std::vector<Triangle> upright = upright_triangles(robot_from_cam0, options, result);
  if (result->floor_triangles == 0) {
    for (int i : result->planes.support) add(result->plane_points[i]);
    for (const Eigen::Vector3d& p : result->planes.samples) add(p);
  } else {
    const PlaneMapPoints obstacles = plane_map_points(
        result->plane_points, upright, legs.cameras.front().translation, options.planes);
    for (int i : obstacles.support) add(result->plane_points[i]);
    for (const Eigen::Vector3d& p : obstacles.samples) add(p);
  }
  if (options.edge_points_in_decision) {
    result->obstacle_edges = edge_obstacle_points(result->edges, robot_from_cam0, options);
    result->obstacle_edge_points = static_cast<int>(result->obstacle_edges.size());
    result->floor_points.insert(result->floor_points.end(), result->obstacle_edges.begin(),
                                result->obstacle_edges.end());
  }
  result->floor_boundary = look_at_floor_in_leg(leg, legs.last, calib, options, true);
  if (options.floor_boundary_in_decision) {
    for (const Eigen::Vector2d& p : floor_boundary_points(result->floor_boundary, options))
      result->floor_points.push_back(p);
  }
  result->decision = decide_heading(result->floor_points, robot, options.decision);
  result->decision_ms = ms_since(t_decision);
}

}  // namespace

LegResult LegStream::finish(const Leg& leg) {
  if (static_cast<int>(leg.images.size()) != motion_.frames()) {  // the caller's bug
    throw std::invalid_argument("LegStream::finish: " + std::to_string(leg.images.size()) +
                                " images, " + std::to_string(motion_.frames()) + " added");
  }
  const auto start = std::chrono::steady_clock::now();
  LegResult result;
  result.motion = motion_.finish(leg.odometry_m);
  // From here on every stage measures in metres, assumed ones without odometry.
  assume_leg_length(options_.assumed_leg_length_m, static_cast<int>(leg.images.size()),
                    &result.motion);
  LegPoses poses;
  FloorBoundary first;
  if (result.motion.status == MotionStatus::kOk) {
    for (const FrameMotion& f : result.motion.frames) poses.push_back(f.cam0_from_camk);
    result.edges = edges_.finish(poses);
    first = first_look(leg, calib_, options_);
    check_metric_leg(poses, calib_, robot_, options_, !first.reflection_heights_m.empty(), &result);
  }
  if (result.motion.status == MotionStatus::kOk) {  // still, after the floor check
    const LegCameras legs =
        reconstruct_leg_planes(poses, calib_, options_, first.reflection_mask, &result);
    decide_leg(leg, legs, calib_, robot_, options_, &result);
  } else {
    result.decision.status = DecisionStatus::kInsufficientData;
    result.decision.strategy = options_.decision.strategy;
    result.decision.range_m = options_.decision.range_m;
  }
  result.edges.during_leg_ms = edges_.during_leg_ms();  // also when the edges were not finished
  // The leg's whole processing: the tracking and the edges during the leg, the rest after it.
  result.total_ms = result.motion.tracking_ms + result.edges.during_leg_ms + ms_since(start);
  return result;
}

}  // namespace omninav
