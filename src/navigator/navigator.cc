#include "navigator/navigator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "navigator/early_stop_watch.h"
#include "navigator/path_check.h"

namespace omninav {

void declare_options(OptionTable& t, NavigatorOptions& o) {
  // not options: keep_stop_snapshots (what a run keeps for its report, set by the command)
  t.add("leg_length_m", &o.leg_length_m, "advance per stop, metres",
        Bounds::above_to(0.0, kMaxOptionLegM));
  t.add("images_per_leg", &o.images_per_leg,
        "images per leg, equally spaced, the first at the stop", Bounds::in(3, 200));
  t.add("turn_step_deg", &o.turn_step_deg, "the fixed turn when there is no empty area",
        Bounds::from_below(0.1, 360.0));
  t.add("decide_with_map", &o.decide_with_map,
        "the decision also sees the earlier stops' plane points nearby");
  t.add("check_path_before_leg", &o.check_path_before_leg,
        "look before each leg: its swept path must be seen free");
  t.add("path_margin_m", &o.path_margin_m, "the swept path's margin beside the robot, a side",
        Bounds::in(0.0, 10.0));
  t.add("path_scan_step_deg", &o.path_scan_step_deg,
        "the look's and the early stop's scan step for a free heading", Bounds::in(0.1, 180.0));
  t.add("max_path_checks", &o.max_path_checks, "turns before a leg at most", Bounds::in(1, 100));
  t.add("path_check_sees_grid", &o.path_check_sees_grid,
        "the look before the leg also sees the grid's cells earlier looks held occupied");
  t.add("path_check_grid_log_odds", &o.path_check_grid_log_odds,
        "... those of at least this log-odds", Bounds::in(0.0, 20.0));
  t.add("path_check_sees_points", &o.path_check_sees_points,
        "the path checks also see the last trusted leg's points");
  t.add("heading_rules", &o.heading_rules,
        "the rules for the turn after a leg, in order (docs/design/navigation-rules.md)");
  t.add("free_path_step_deg", &o.free_path_step_deg, "free_path rule: its scan step",
        Bounds::in(0.1, 90.0));
  t.add("free_path_blind_deg", &o.free_path_blind_deg,
        "free_path rule: the cone round the direction of travel taken only inside an empty area",
        Bounds::from_below(0.0, 90.0));
  t.nest("local_path_options", &o.local_path_options);
  t.add("look_steps_aside", &o.look_steps_aside,
        "the look before a blocked leg steps aside by a local path first");
  t.add("cautious_leg", &o.cautious_leg,
        "a blocked look on a mirroring floor drives a cautious leg up to what blocks it");
  t.add("cautious_leg_min_m", &o.cautious_leg_min_m, "the shortest cautious leg (m)",
        Bounds::above_to(0.0, kMaxOptionLegM));
  t.add("keep_way_on", &o.keep_way_on, "exploring, the rules turn toward the way on");
  t.add("way_on_retry_m", &o.way_on_retry_m,
        "a second turn away from the way on within this of the first takes it",
        Bounds::in(0.0, 1000.0));
  t.nest("unvisited", &o.unvisited);
  t.add("early_stop", &o.early_stop, "a leg ends early when something enters its path ahead");
  t.nest("raised_edges", &o.raised_edges);
  t.add("decide_without_motion", &o.decide_without_motion,
        "a leg without a motion decides on its last image's floor boundary");
  t.add("remember_moving_images", &o.remember_moving_images,
        "moving obstacles are remembered for this many images (0: off)", Bounds::in(0, 100000));
  t.nest("moving", &o.moving);
  t.nest("goal_heading", &o.goal_heading);
  t.add("goal_arrival_margin_m", &o.goal_arrival_margin_m,
        "with a goal, a leg ends this far inside the goal's radius", Bounds::in(0.0, 100.0));
  t.add("map_edge_voxel_m", &o.map_edge_voxel_m, "the map's voxel for edge points",
        Bounds::in(0.001, 10.0));
  t.add("map_plane_voxel_m", &o.map_plane_voxel_m, "the map's voxel for plane points",
        Bounds::in(0.001, 10.0));
  t.nest("occupancy", &o.occupancy);
  t.nest("planner", &o.planner);
  t.nest("frontiers", &o.frontiers);
  t.nest("loop_candidates", &o.loop_candidates);
  t.nest("pose_graph", &o.pose_graph);
  t.nest("pipeline", &o.pipeline);
}

void NavigatorOptions::check() const {
  check_declared(*this, "navigator options");
  pipeline.check();
  moving.check();
  raised_edges.check();
  goal_heading.check();
  local_path_options.check();
  unvisited.check();
  occupancy.check();
  planner.check();
  frontiers.check();
  loop_candidates.check();
  pose_graph.check();
}

void NavigationTask::check() const {
  const auto check_goal = [](const Goal& g, const std::string& name) {
    if (!g.position_m.allFinite())
      throw_input_error("navigation task", 0, name, "position must be finite");
    if (!(g.radius_m >= kMinGoalRadiusM && std::isfinite(g.radius_m)))
      throw_input_error("navigation task", 0, name + ".radius_m",
                        "must be at least " + quantity(kMinGoalRadiusM, "m") + " and finite");
  };
  if (goal) check_goal(*goal, "goal");
  if (!goal && !waypoints.empty())
    throw_input_error("navigation task", 0, "waypoints", "a patrol needs a goal first");
  for (size_t i = 0; i < waypoints.size(); ++i)
    check_goal(waypoints[i], "waypoints[" + std::to_string(i) + "]");
  if (explore && goal)
    throw_input_error("navigation task", 0, "explore", "explores, or heads for a goal: not both");
}

void Navigator::next_waypoint(StopRecord* rec) {
  if (!task_.goal || goal_index_ >= static_cast<int>(task_.waypoints.size())) return;
  const double inside = task_.goal->radius_m - options_.goal_arrival_margin_m;
  if ((task_.goal->position_m - pose_.position_m).norm() >= std::max(inside, 0.0) && !rec->arrived)
    return;
  task_.goal = task_.waypoints[goal_index_];
  ++goal_index_;
}

Navigator::Navigator(Calibration calib, RobotGeometry robot, NavigatorOptions options,
                     NavigationTask task, const HeadingRuleRegistry& rules)
    : calib_(std::move(calib)),
      robot_(robot),
      options_(std::move(options)),
      task_(std::move(task)),
      frontier_progress_(options_.frontiers),
      places_(calib_, options_.loop_candidates) {
  robot_.check();
  options_.check();
  task_.check();
  if (task_.explore && !options_.planner.enabled)
    throw_input_error("navigation task", 0, "explore", "needs the grid planner (planner.enabled)");
  rules_ = rules.make(options_.heading_rules, options_, robot_);
  moving_ = MovingMemory(options_.remember_moving_images, options_.moving);
  map_.edges = FusedCloud(options_.map_edge_voxel_m);
  map_.planes = FusedCloud(options_.map_plane_voxel_m);
  map_.occupancy = OccupancyGrid(options_.occupancy);
}

const StopRecord& Navigator::step(Robot& robot) {
  StopRecord rec;
  rec.index = static_cast<int>(stops_.size());
  rec.goal_index = goal_index_;
  rec.first_capture = captures_ + 1;
  cv::Mat first = capture(robot, &rec);
  // A local path's stretch is looked at as it was planned: the plane samples' false planes are
  // not in its way.
  const bool local = next_leg_m_.has_value();
  rec.leg_length_m = next_leg_m_.value_or(options_.leg_length_m);
  next_leg_m_.reset();
  if (options_.check_path_before_leg) look_before_leg(robot, local, &first, &rec);
  rec.start_estimate = pose_;
  if (!rec.path_clear) return stay_and_turn(robot, std::move(rec));
  follow_way_on();

  // The leg is processed as its images arrive (LegStream): what is left after the last image
  // is the stop's latency.
  LegStream stream(calib_, robot_, options_.pipeline);
  const Leg leg = drive_leg(robot, rec.leg_length_m, std::move(first), &rec, &stream);
  const auto last_image_time = std::chrono::steady_clock::now();
  rec.leg_images = static_cast<int>(leg.images.size());
  const LegResult result = stream.finish(leg);
  record_result(result, &rec);
  const FloorBoundary last_floor = last_floor_boundary(leg, result);
  if (options_.keep_stop_snapshots && !leg.images.empty()) {
    rec.snapshot = stop_snapshot(leg.images.back(), last_floor, calib_);
    add_leg_to_snapshot(result, calib_, &*rec.snapshot);
  }
  // A leg's points and poses are metric and trusted only with a good motion and odometry.
  const bool trusted = result.motion.status == MotionStatus::kOk && result.motion.metric;
  rec.end_estimate = pose_ * Pose2::planar_part(leg_motion(result, rec, trusted));
  pose_ = rec.end_estimate;
  driven_m_ += rec.odometry_distance_m;
  if (!leg.images.empty())
    rec.loop_candidate = places_.observe(rec.index, pose_, driven_m_, leg.images.back(),
                                         places_.landmarks(result.motion, result.edges));
  if (!leg.images.empty()) add_to_pose_graph(trusted, &rec);
  remember_stopped_by(&rec);
  observe_floor_boundary(last_floor, captures_, &rec);
  add_leg_to_grid(rec);
  add_look_to_grid(last_floor,
                   trusted ? standing_edges(result, rec) : std::vector<Eigen::Vector2d>{});
  fade_grid();
  reflections_ = last_floor.reflection_points;
  reflections_heading_rad_ = rec.end_estimate.heading_rad;
  if (!leg.images.empty())
    behind_ = earlier_in_leg(leg.images, leg.odometry_m, leg.images.size() - 1, options_.pipeline);
  behind_heading_rad_ = rec.end_estimate.heading_rad;
  behind_measured_ = trusted;
  seen_points_.clear();
  seen_edges_.clear();
  if (trusted) {
    if (options_.path_check_sees_points) {
      seen_points_ = result.floor_points;
      seen_edges_ = result.obstacle_edges;
    }
    seen_points_heading_rad_ = rec.end_estimate.heading_rad;
    add_to_map(result, rec);
    if (options_.decide_with_map) decide_with_map(result, &rec);
  } else if (options_.decide_without_motion && result.motion.status != MotionStatus::kOk) {
    decide_from_floor_boundary(last_floor, &rec);
  }
  next_waypoint(&rec);  // arrived: the turn after the leg heads for the next waypoint
  rec.goal_index = goal_index_;
  const double turn = choose_turn(last_floor, &rec);
  rec.latency_ms = ms_since(last_image_time);
  rec.executed_turn_rad = turn_in_place(robot, turn);
  follow_way_on();
  rec.last_capture = captures_;
  stops_.push_back(std::move(rec));
  return stops_.back();
}

void Navigator::follow_way_on() {
  if (options_.keep_way_on && !task_.goal)
    way_on_.follow(pose_.heading_rad, pose_.position_m, options_.way_on_retry_m);
}

FloorBoundary Navigator::last_floor_boundary(const Leg& leg, const LegResult& result) const {
  if (!result.floor_boundary.distance_m.empty() || leg.images.back().empty())
    return result.floor_boundary;
  return look_at_floor_in_leg(leg, leg.images.size() - 1, calib_, options_.pipeline);
}

double Navigator::choose_turn(const FloorBoundary& last_floor, StopRecord* rec) {
  if (task_.goal) {
    const Eigen::Vector2d to_goal = task_.goal->position_m - rec->end_estimate.position_m;
    rec->goal_distance_m = to_goal.norm();
    rec->goal_bearing_rad =
        wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - rec->end_estimate.heading_rad);
  }
  if (options_.keep_way_on && !task_.goal)
    rec->way_on_bearing_rad = way_on_.bearing_rad(rec->end_estimate.heading_rad);
  plan_to_goal(rec);
  plan_to_frontier(rec);
  const std::vector<Eigen::Vector2d> points = seen_points_now(seen_points_);
  const std::vector<Eigen::Vector2d> edges = seen_points_now(seen_edges_);
  const StopView view{*rec, stops_, last_floor, points, edges, !seen_points_.empty()};
  TurnChoice chosen = run_heading_rules(rules_, view, options_.turn_step_deg * kRadPerDeg);
  rec->decided_by = std::move(chosen.rule);
  if (chosen.next_leg_m) next_leg_m_ = chosen.next_leg_m;
  return chosen.turn_rad;
}

std::optional<LocalPath> Navigator::local_path_near(const FloorBoundary& fb,
                                                    double wanted_rad) const {
  return local_path_over(
      fb, options_.pipeline.unseen_floor_distance_m, seen_points_now(seen_edges_), wanted_rad,
      robot_.radius_m + options_.path_margin_m, options_.leg_length_m, options_.local_path_options);
}

void Navigator::decide_from_floor_boundary(const FloorBoundary& fb, StopRecord* rec) const {
  if (fb.distance_m.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  rec->decision = decide_heading(floor_boundary_points(fb, options_.pipeline), robot_,
                                 options_.pipeline.decision);
  rec->decision_status = rec->decision.status;
  rec->decision_on_floor_boundary = true;
  rec->decision_ms =  // the boundary's detection included
      fb.ms + ms_since(start);
}

const StopRecord& Navigator::stay_and_turn(Robot& robot, StopRecord rec) {
  // A full turn's looks found no free path with the seen points: the next looks trust the images
  // alone (as without path_check_sees_points), or the robot would stay there for good.
  seen_points_.clear();
  seen_edges_.clear();
  moving_.forget();
  rec.end_estimate = pose_;
  rec.motion_status = MotionStatus::kInsufficientTranslation;
  rec.decision_status = DecisionStatus::kNoEmptyArea;
  rec.decided_by = kDecidedByPathCheck;
  rec.executed_turn_rad = turn_in_place(robot, options_.turn_step_deg * kRadPerDeg);
  rec.last_capture = captures_;
  stops_.push_back(std::move(rec));
  return stops_.back();
}

cv::Mat Navigator::capture(Robot& robot, StopRecord* rec) {
  const double min_stddev = options_.pipeline.motion.unusable_stddev;
  cv::Mat image;
  for (int attempt = 0; attempt <= kMaxRetakes; ++attempt) {
    image = robot.capture();
    ++captures_;
    const auto problem = image_problem(image, last_image_, calib_.camera, min_stddev);
    if (!problem) break;
    rec->image_events.push_back({captures_, *problem, attempt < kMaxRetakes});
  }
  if (!image.empty()) last_image_ = image;
  return image;
}

double Navigator::read_odometry(Robot& robot, double previous_m, double commanded_m,
                                StopRecord* rec) const {
  // Odometry's own jitter is far below a centimetre per step.
  constexpr double kToleranceM = 0.02;
  const auto believable = [&](double reading) {
    const double step = reading - previous_m;
    return step >= -kToleranceM && step <= kMaxOdometryStepRatio * commanded_m + kToleranceM;
  };
  double reading = robot.odometry_distance_m();
  if (!believable(reading)) {
    OdometryEvent event{captures_ + 1, reading - previous_m, commanded_m, false};
    for (int attempt = 0; attempt < kMaxRetakes && !event.reread_ok; ++attempt) {
      reading = robot.odometry_distance_m();
      event.reread_ok = believable(reading);
    }
    rec->odometry_events.push_back(event);
  }
  return std::max(previous_m, reading);
}

double Navigator::to_arrival(double driven_m) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (!task_.goal) return inf;
  // The goal in the frame of the leg's start; the leg runs along its x axis.
  const Eigen::Vector2d goal = pose_.inverse() * task_.goal->position_m;
  const double r = task_.goal->radius_m - options_.goal_arrival_margin_m;
  if (!(r > 0.0) || goal.y() * goal.y() >= r * r) return inf;
  const double entry = goal.x() - std::sqrt(r * r - goal.y() * goal.y());
  // A millimetre past the entry, so that the estimate is inside when the step ends.
  return entry > driven_m ? entry - driven_m + 1e-3 : inf;
}

Leg Navigator::drive_leg(Robot& robot, double leg_m, cv::Mat first, StopRecord* rec,
                         LegStream* stream) {
  Leg leg;
  stopped_by_.clear();
  const double start_odometry = robot.odometry_distance_m();
  std::vector<double> odometry_m = {0.0};  // per image, since the first
  leg.images.push_back(std::move(first));
  stream->add(leg.images.back(), odometry_m.back());
  const double spacing = leg_m / (options_.images_per_leg - 1);
  EarlyStopWatch watch(calib_, options_.pipeline, options_.raised_edges,
                       robot_.radius_m + options_.path_margin_m, robot_.radius_m);
  if (options_.early_stop) watch.start(leg.images.back());
  for (int k = 1; k < options_.images_per_leg && !rec->bumped; ++k) {
    // With a goal the step may end short, where the estimate arrives.
    const double step = std::min(spacing, to_arrival(odometry_m.back()));
    rec->bumped = !robot.advance(step);
    // Where this image was taken (a bump cuts the last step short).
    const double reading = read_odometry(robot, start_odometry + odometry_m.back(), step, rec);
    leg.images.push_back(capture(robot, rec));
    odometry_m.push_back(reading - start_odometry);
    stream->add(leg.images.back(), odometry_m.back());
    const int left = options_.images_per_leg - 1 - k;  // advances still ahead
    if (task_.goal && left > 0) {
      const Eigen::Vector2d at = pose_ * Eigen::Vector2d(odometry_m.back(), 0.0);
      if ((task_.goal->position_m - at).norm() <
          task_.goal->radius_m - options_.goal_arrival_margin_m) {
        rec->arrived = true;
        break;
      }
    }
    if (options_.early_stop && left > 0 && !rec->bumped && !leg.images.back().empty()) {
      const double step_m = odometry_m.back() - odometry_m[odometry_m.size() - 2];
      const bool entered = watch.entered(leg.images.back(), left * spacing, step_m);
      rec->early_stop_raised = watch.by_raised_edge();
      if (entered) {
        stopped_by_ = watch.stopped_by();
        rec->early_stop = true;
        rec->early_stop_capture = captures_;
        break;
      }
    }
  }
  rec->odometry_distance_m = odometry_m.back();
  if (rec->odometry_distance_m > kMinOdometryDistanceM) leg.odometry_m = std::move(odometry_m);
  return leg;
}

void Navigator::record_result(const LegResult& result, StopRecord* rec) {
  rec->motion_status = result.motion.status;
  rec->decision = result.decision;
  rec->decision_status = result.decision.status;
  rec->edge_points = static_cast<int>(result.edges.points.size());
  rec->swept_edge_points = result.swept_points;
  rec->edge_pixels = result.edges.detected;
  rec->edges_refollowed = result.edges.refollowed;
  rec->kept_triangles = static_cast<int>(result.planes.kept.size());
  rec->floor_triangles_refuted = result.floor_triangles;
  rec->floor_boundary_edge_points = result.floor_boundary_edge_points;
  rec->motion_ms =
      result.motion.tracking_ms + result.motion.ransac_ms + result.motion.bundle_adjustment_ms;
  rec->edges_ms = result.edges.ms + result.edges.during_leg_ms;
  rec->planes_ms = result.planes_ms;
  rec->decision_ms = result.decision_ms;
  rec->total_ms = result.total_ms;
}

Rigid3d Navigator::leg_motion(const LegResult& result, const StopRecord& rec, bool trusted) const {
  const auto& last = result.motion.frames.back();
  if (trusted && last.cam0_from_camk) {
    const Rigid3d robot_from_cam = calib_.mount.robot_from_cam();
    return robot_from_cam * *last.cam0_from_camk * robot_from_cam.inverse();
  }
  return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(rec.odometry_distance_m, 0.0, 0.0)};
}

void Navigator::add_to_map(const LegResult& result, const StopRecord& rec) {
  const Rigid3d map_from_cam0 =
      rec.start_estimate.world_from_robot() * calib_.mount.robot_from_cam();
  for (const EdgePoint& p : result.edges.points)
    map_.edges.add(map_from_cam0 * p.position, rec.index);
  const auto add_plane_point = [&](const Eigen::Vector3d& p_cam0) {
    map_.planes.add(map_from_cam0 * p_cam0, rec.index);
  };
  for (int i : result.planes.support) add_plane_point(result.plane_points[i]);
  map_.triangles.clear();
  map_.triangle_stop.clear();
  for (const Triangle& t : result.planes.kept) {
    std::array<Eigen::Vector3d, 3> corners;
    for (int k = 0; k < 3; ++k) corners[k] = map_from_cam0 * result.plane_points[t.vertices[k]];
    map_.triangles.push_back(corners);
    map_.triangle_stop.push_back(rec.index);
  }
  for (const Eigen::Vector3d& p : result.planes.samples) add_plane_point(p);
  // The floor boundary of the leg's last image, placed by the estimated end pose.
  for (const Eigen::Vector2d& p : result.floor_boundary.points) {
    map_.floor_boundary.push_back(rec.end_estimate * p);
    map_.floor_boundary_stop.push_back(rec.index);
  }
}

void Navigator::decide_with_map(const LegResult& result, StopRecord* rec) const {
  std::vector<Eigen::Vector2d> floor = result.floor_points;
  const Rigid3d robot_from_map = rec->end_estimate.world_from_robot().inverse();
  const double range2 = std::pow(options_.pipeline.decision.range_m + options_.leg_length_m, 2);
  for (size_t i = 0; i < map_.planes.size(); ++i) {
    if (map_.planes.stops()[i] == rec->index) continue;  // in this leg's points already
    const auto p = obstacle_point(robot_from_map * map_.planes.points()[i], options_.pipeline);
    if (p && p->squaredNorm() <= range2) floor.push_back(*p);
  }
  rec->decision = decide_heading(floor, robot_, options_.pipeline.decision);
  rec->decision_status = rec->decision.status;
}

double Navigator::turn_in_place(Robot& robot, double angle_rad) {
  const double before = robot.odometry_rotation_rad();
  robot.rotate(angle_rad);
  const double turned = robot.odometry_rotation_rad() - before;
  pose_.heading_rad = wrap_angle(pose_.heading_rad + turned);
  return turned;
}

std::vector<Eigen::Vector2d> Navigator::seen_points_now(
    const std::vector<Eigen::Vector2d>& seen) const {
  const Eigen::Rotation2Dd now_from_seen(seen_points_heading_rad_ - pose_.heading_rad);
  const Pose2 robot_from_map = pose_.inverse();
  std::vector<Eigen::Vector2d> points;
  points.reserve(seen.size() + moving_.points_m().size());
  for (const Eigen::Vector2d& p : seen) points.push_back(now_from_seen * p);
  for (const Eigen::Vector2d& p : moving_.points_m()) points.push_back(robot_from_map * p);
  return points;
}

void Navigator::remember_stopped_by(StopRecord* rec) {
  if (moving_.enabled()) {
    moving_.remember(stopped_by_, pose_, captures_);
    rec->early_stop_points = static_cast<int>(stopped_by_.size());
  }
  stopped_by_.clear();
}

void Navigator::observe_floor_boundary(const FloorBoundary& fb, int capture, StopRecord* rec) {
  const MovingObstacles moved = moving_.observe(fb, capture, pose_);
  rec->moving_movers += moved.movers;
  rec->moving_points += static_cast<int>(moved.points.size());
}

std::vector<Eigen::Vector2d> Navigator::reflections_now() const {
  const Eigen::Rotation2Dd now_from_then(reflections_heading_rad_ - pose_.heading_rad);
  std::vector<Eigen::Vector2d> points;
  points.reserve(reflections_.size());
  for (const Eigen::Vector2d& p : reflections_) points.push_back(now_from_then * p);
  return points;
}

std::vector<EarlierView> Navigator::behind_now() const {
  // Turned in place by `turned` since: the robot then is the leg's end turned back.
  const double turned = pose_.heading_rad - behind_heading_rad_;
  const Rigid3d end_from_now{Eigen::AngleAxisd(turned, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                             Eigen::Vector3d::Zero()};
  std::vector<EarlierView> views;
  views.reserve(behind_.size());
  for (const EarlierView& v : behind_)
    views.push_back({v.image, v.earlier_from_now * end_from_now});
  return views;
}

std::optional<double> Navigator::cautious_leg_m(const PathView& view, double half_width) const {
  if (!options_.cautious_leg || view.fb.reflection_heights_m.empty()) return std::nullopt;
  // The nearest thing in the strip ahead: the floor boundary's points and the seen points.
  double nearest = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Eigen::Vector2d& p) {
    if (p.x() > 0.0 && std::abs(p.y()) < half_width) nearest = std::min(nearest, p.x());
  };
  for (const Eigen::Vector2d& p : floor_in_path(view.fb, view.floor_m, 0.0, 1e9, half_width))
    consider(p);
  for (const Eigen::Vector2d& p : view.points) consider(p);
  const double leg = nearest - robot_.radius_m - options_.path_margin_m;
  if (!(leg >= options_.cautious_leg_min_m)) return std::nullopt;
  return std::min(leg, options_.leg_length_m);
}

void Navigator::look_before_leg(Robot& robot, bool local, cv::Mat* image, StopRecord* rec) {
  const double half_width = robot_.radius_m + options_.path_margin_m;
  const double step = options_.path_scan_step_deg * kRadPerDeg;
  // After max_path_checks turns the last image decides: drive if it shows the path free.
  for (int check = 0;; ++check) {
    ++rec->path_checks;
    if (image->empty()) {  // no image after the retakes: nothing is seen free
      rec->path_clear = false;
      return;
    }
    const double length = rec->leg_length_m + robot_.radius_m;
    const std::vector<Eigen::Vector2d> remembered = reflections_now();
    const std::vector<EarlierView> behind = behind_now();
    const FloorBoundary fb = look_at_floor(*image, calib_, options_.pipeline,
                                           FloorLook{&behind, &remembered, behind_measured_});
    observe_floor_boundary(fb, captures_, rec);
    // The earlier looks' obstacles, before this look's evidence frees what it does not show.
    std::vector<Eigen::Vector2d> points;
    if (options_.path_check_sees_grid) {
      points = grid_obstacles(map_.occupancy, pose_, length + half_width,
                              options_.path_check_grid_log_odds);
    }
    add_look_to_grid(fb, {});
    if (options_.keep_stop_snapshots) rec->snapshot = stop_snapshot(*image, fb, calib_);
    rec->path_grid_points = static_cast<int>(points.size());
    const std::vector<Eigen::Vector2d> seen = seen_points_now(local ? seen_edges_ : seen_points_);
    points.insert(points.end(), seen.begin(), seen.end());
    const PathView view{fb, fb.filled_distance_m(options_.pipeline.unseen_floor_distance_m),
                        std::move(points), options_.pipeline.decision.empty_sector_max_points};
    rec->path_clear = path_free(view, 0.0, length, half_width);
    if (rec->path_clear) return;
    // A mirroring floor: one image cannot tell; a cautious leg lets the parallax decide.
    if (const auto cautious = cautious_leg_m(view, half_width)) {
      rec->leg_length_m = std::min(rec->leg_length_m, *cautious);
      rec->look_cautious = rec->path_clear = true;
      return;
    }
    if (check == options_.max_path_checks) return;
    // A step aside round what blocks the heading chosen (a local path's first stretch, once);
    // else the nearest heading whose path is free, either way; the fixed step when there is none.
    const auto path = options_.look_steps_aside && !local ? local_path_near(fb, 0.0) : std::nullopt;
    double turn = options_.turn_step_deg * kRadPerDeg;
    if (path) {
      local = true;
      rec->leg_length_m = path->leg_m;
      rec->look_stepped_aside = true;
      turn = path->heading_rad;
    } else if (const auto free = nearest_free_heading(view, step, length, half_width)) {
      turn = *free;
    }
    rec->pre_turn_rad += turn_in_place(robot, turn);
    *image = capture(robot, rec);
  }
}

std::vector<Eigen::Vector2d> Navigator::standing_edges(const LegResult& result,
                                                       const StopRecord& rec) const {
  const OccupancyGridOptions& o = options_.occupancy;
  const Rigid3d map_from_cam0 =
      rec.start_estimate.world_from_robot() * calib_.mount.robot_from_cam();
  std::vector<Eigen::Vector2d> standing;
  for (const EdgePoint& e : result.edges.points) {
    const Eigen::Vector3d p = map_from_cam0 * e.position;
    if (e.depth_sigma <= o.max_edge_sigma_m && p.z() >= o.min_edge_height_m &&
        p.z() <= o.max_edge_height_m && (p.head<2>() - pose_.position_m).norm() <= o.max_range_m)
      standing.push_back(p.head<2>());
  }
  // The decision's points: the planes' samples on the floor plan (a closed door between its
  // jambs, which the floor boundary sees as floor), the edges standing in the way.
  for (const Eigen::Vector2d& p : result.floor_points)
    if (p.norm() <= o.max_range_m) standing.push_back(pose_ * p);
  return standing;
}

Navigator::GridRecord Navigator::grid_record(GridRecord::Kind kind) const {
  GridRecord r;
  r.kind = kind;
  r.node = static_cast<int>(graph_nodes_.size()) - 1;
  r.node_from_robot = r.node >= 0 ? graph_nodes_.back().inverse() * pose_ : pose_;
  return r;
}

void Navigator::fuse(const GridRecord& r, const Pose2& robot) {
  if (r.kind == GridRecord::Kind::kFade) {
    map_.occupancy.fade();
    return;
  }
  GridEvidence evidence(map_.occupancy.cell_m());
  if (r.kind == GridRecord::Kind::kLeg) {
    evidence.free_swept(robot * r.leg_start, robot.position_m, robot_.radius_m);
    map_.occupancy.add(evidence);
    return;
  }
  const double reach = map_.occupancy.options().max_range_m;
  const double unseen = std::min(reach, options_.pipeline.unseen_floor_distance_m);
  const Eigen::Vector2d at = robot.position_m;
  const FloorBoundary& fb = r.floor;
  for (size_t i = 0; i < fb.distance_m.size(); ++i) {
    const double azimuth = robot.heading_rad + fb.bin_centre_rad(static_cast<int>(i));
    const Eigen::Vector2d direction(std::cos(azimuth), std::sin(azimuth));
    const double d = fb.distance_m[i];
    // An unseen bin is floor only as far as unseen_floor_distance_m (free means seen as floor).
    evidence.free_ray(at, at + std::min(d < 0.0 ? unseen : d, reach) * direction);
    if (d >= 0.0 && d <= reach) evidence.occupied(at + d * direction);
  }
  for (const Eigen::Vector2d& p : r.standing) evidence.occupied(robot * p);
  map_.occupancy.add(evidence);
}

void Navigator::rebuild_grid() {
  map_.occupancy = OccupancyGrid(options_.occupancy);
  for (const GridRecord& r : grid_log_) {
    const Pose2 node = r.node >= 0 ? graph_nodes_[r.node] : Pose2{};
    fuse(r, node * r.node_from_robot);
  }
}

void Navigator::add_look_to_grid(const FloorBoundary& fb,
                                 const std::vector<Eigen::Vector2d>& standing) {
  if (fb.distance_m.empty()) return;
  GridRecord r = grid_record(GridRecord::Kind::kLook);
  r.floor.bin_rad = fb.bin_rad;
  r.floor.distance_m = fb.distance_m;
  const Pose2 robot_from_map = pose_.inverse();
  for (const Eigen::Vector2d& p : standing) r.standing.push_back(robot_from_map * p);
  fuse(r, pose_);
  grid_log_.push_back(std::move(r));
}

void Navigator::add_leg_to_grid(const StopRecord& rec) {
  // A loop closure moved the leg's end (loop_correction): its start moves with it.
  const Pose2 chained_end =
      rec.loop_correction ? rec.end_estimate * rec.loop_correction->inverse() : rec.end_estimate;
  GridRecord r = grid_record(GridRecord::Kind::kLeg);
  r.leg_start = (chained_end.inverse() * rec.start_estimate).position_m;
  fuse(r, pose_);
  grid_log_.push_back(std::move(r));
}

void Navigator::fade_grid() {
  const GridRecord r = grid_record(GridRecord::Kind::kFade);
  fuse(r, pose_);
  grid_log_.push_back(r);
}

void Navigator::add_to_pose_graph(bool trusted, StopRecord* rec) {
  const PoseGraphOptions& o = options_.pose_graph;
  const int node = static_cast<int>(graph_nodes_.size());
  if (node > 0) {
    PoseGraphEdge e{node - 1, node, last_node_pose_.inverse() * pose_};
    const double length = e.from_to.position_m.norm();
    e.sigma_m =
        o.chain_sigma_m + (trusted ? o.chain_sigma_per_m : o.untrusted_sigma_per_m) * length;
    e.sigma_rad =
        o.chain_sigma_deg * kRadPerDeg + o.chain_sigma_per_turn * std::abs(e.from_to.heading_rad);
    graph_edges_.push_back(e);
  }
  graph_nodes_.push_back(pose_);
  graph_node_of_stop_.resize(rec->index + 1, -1);
  graph_node_of_stop_[rec->index] = node;
  last_node_pose_ = pose_;
  const auto& c = rec->loop_candidate;
  if (!o.enabled || !c || !c->accepted() ||
      c->stop >= static_cast<int>(graph_node_of_stop_.size()) || graph_node_of_stop_[c->stop] < 0)
    return;
  const int earlier = graph_node_of_stop_[c->stop];
  const PlaceVerification& v = *c->verification;
  PoseGraphEdge closure{earlier, node, v.earlier_from_current};
  closure.sigma_m = std::max(o.closure_min_sigma_m, o.closure_sigma_factor * v.position_sigma_m);
  closure.sigma_rad =
      std::max(o.closure_min_sigma_deg, o.closure_sigma_factor * v.heading_sigma_deg) * kRadPerDeg;
  closure.closure = true;
  graph_edges_.push_back(closure);
  const Pose2 off = (graph_nodes_[earlier].inverse() * pose_).inverse() * v.earlier_from_current;
  if (off.position_m.norm() < o.min_correction_m &&
      std::abs(off.heading_rad) < o.min_correction_deg * kRadPerDeg)
    return;
  const std::vector<Pose2> optimised = optimize_pose_graph(graph_nodes_, graph_edges_, o);
  rec->loop_correction = pose_.inverse() * optimised[node];
  chain_correction_ = optimised[node] * (chain_correction_.inverse() * pose_).inverse();
  const bool regrid =
      largest_look_shift(graph_nodes_, optimised, o.regrid_reach_m) > o.regrid_min_m;
  graph_nodes_ = optimised;
  for (size_t stop = 0; stop < graph_node_of_stop_.size(); ++stop)
    if (graph_node_of_stop_[stop] >= 0)
      places_.set_estimate(static_cast<int>(stop), graph_nodes_[graph_node_of_stop_[stop]]);
  pose_ = optimised[node];
  last_node_pose_ = pose_;
  rec->end_estimate = pose_;  // what the stop goes on from: its goal, its points, its grid
  if (regrid) rebuild_grid();
}

void Navigator::plan_to_goal(StopRecord* rec) const {
  if (!task_.goal || !options_.planner.enabled) return;
  const auto start = std::chrono::steady_clock::now();
  const double radius =
      std::max(task_.goal->radius_m - options_.goal_arrival_margin_m, map_.occupancy.cell_m());
  plan_to(task_.goal->position_m, radius, robot_.radius_m, start, rec);
}

bool Navigator::plan_to(const Eigen::Vector2d& goal, double radius_m, double inflation_m,
                        std::chrono::steady_clock::time_point start, StopRecord* rec) const {
  const Eigen::Vector2d from = rec->end_estimate.position_m;
  const auto plan = plan_on_grid(map_.occupancy, from, goal, radius_m, inflation_m,
                                 options_.planner, &planner_workspace_);
  rec->plan_ms = ms_since(start);
  if (!plan) return false;
  if (plan->points.size() < 2) return true;
  const Eigen::Vector2d end = first_stretch_end(*plan, from, options_.leg_length_m);
  const Eigen::Vector2d to_end = end - from;
  rec->plan_bearing_rad =
      wrap_angle(std::atan2(to_end.y(), to_end.x()) - rec->end_estimate.heading_rad);
  rec->plan_stretch_m = to_end.norm();
  rec->plan_length_m = plan->length_m;
  rec->plan_unknown_cells = plan->unknown_cells;
  rec->plan_ms = ms_since(start);
  return true;
}

void Navigator::plan_to_frontier(StopRecord* rec) {
  if (!task_.explore || !options_.planner.enabled) return;
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector2d from = rec->end_estimate.position_m;
  StopRecord::Exploration& e = rec->exploration.emplace();
  const double inflation = options_.frontiers.radius_share * robot_.radius_m;
  for (;;) {  // the best frontier that is not given up now, and a plan to it
    const FrontierSearch found = find_frontiers(map_.occupancy, from, inflation, options_.planner,
                                                options_.frontiers, frontier_progress_.target(),
                                                frontier_progress_.given_up(), &planner_workspace_);
    e.frontiers = static_cast<int>(found.frontiers.size());
    e.reachable_free_m2 = found.reachable_free_m2;
    if (found.frontiers.empty()) break;
    const Frontier& best = found.frontiers.front();
    if (frontier_progress_.head_for(best)) continue;  // given up: the next best
    // Arrived when the robot's centre is within a cell of the frontier's target: the look there
    // saw beyond it, or it will be given up.
    if (plan_to(best.target, map_.occupancy.cell_m(), inflation, start, rec)) {
      e.target = best.target;
      break;
    }
    frontier_progress_.give_up(best.target);
  }
  e.given_up = static_cast<int>(frontier_progress_.given_up().size());
  e.explored = !e.target;
  rec->plan_ms = ms_since(start);
}

}  // namespace omninav
