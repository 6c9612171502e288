#include "report/sim_run.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/units.h"
#include "sim/sim_robot_driver.h"

namespace omninav::report {

bool JudgedStop::wrong() const {
  const double leg_m = (true_end.position_m - true_start.position_m).norm();
  return leg_position_error_m > kWrongLegPositionM + kWrongLegFraction * leg_m ||
         leg_heading_error_deg > kWrongLegHeadingDeg;
}

namespace {

std::string leg_outcome(const JudgedStop& s) {
  std::ostringstream out;
  out << "leg motion " << to_string(s.stop.motion_status);
  if (s.trusted) {
    out << (s.wrong() ? ", trusted but WRONG by " : ", trusted, right to ") << std::fixed
        << std::setprecision(3) << s.leg_position_error_m << " m";
  } else {
    out << " (not trusted: pose from odometry)";
  }
  return out.str();
}

// What the navigator recorded about the fault, in words: its own event at the fault's image (an
// image event for an image fault, an odometry event for a spike), or the bump; nullopt when it
// recorded nothing.
std::optional<std::string> navigator_record(const sim::InjectedFault& f, const StopRecord& r) {
  switch (f.kind) {
    case sim::FaultKind::kDrop:
    case sim::FaultKind::kBlack:
    case sim::FaultKind::kFreeze:
      for (const ImageEvent& e : r.image_events) {
        if (e.capture == f.capture)
          return "image found " + to_string(e.problem) + ", " + e.action();
      }
      return std::nullopt;
    case sim::FaultKind::kOdomSpike:
      for (const OdometryEvent& e : r.odometry_events) {
        if (e.capture == f.capture)
          return std::string("odometry reading disbelieved, ") + e.action();
      }
      return std::nullopt;
    case sim::FaultKind::kBump:
      if (r.bumped) return std::string("bump: leg ended early");
      return std::nullopt;
    case sim::FaultKind::kBlur:
    case sim::FaultKind::kExposure:
    case sim::FaultKind::kSlip:
      return std::nullopt;  // nothing to notice but the leg's outcome
  }
  return std::nullopt;
}

std::string fault_response(const sim::InjectedFault& f, const JudgedStop& s,
                           const std::optional<std::string>& record) {
  if (record) return *record + "; " + leg_outcome(s);
  const bool silent = f.kind == sim::FaultKind::kBlur || f.kind == sim::FaultKind::kExposure ||
                      f.kind == sim::FaultKind::kSlip;
  return silent ? leg_outcome(s) : "not noticed; " + leg_outcome(s);
}

}  // namespace

std::vector<JudgedFault> judge_faults(const std::vector<sim::InjectedFault>& log,
                                      const std::vector<JudgedStop>& stops) {
  std::vector<JudgedFault> judged;
  for (const sim::InjectedFault& f : log) {
    JudgedFault j;
    j.fault = f;
    j.response = "after the last stop";
    for (const JudgedStop& s : stops) {
      if (f.capture < s.stop.first_capture || f.capture > s.stop.last_capture) continue;
      j.stop = s.stop.index;
      const std::optional<std::string> record = navigator_record(f, s.stop);
      j.noticed = record.has_value();
      j.trusted = s.trusted;
      j.wrong = s.trusted && s.wrong();
      j.response = fault_response(f, s, record);
    }
    judged.push_back(std::move(j));
  }
  return judged;
}

JudgedStop judge_stop(const StepObservation& step, const sim::World& world,
                      const Pose2& world_from_map) {
  JudgedStop s;
  s.stop = step.stop;
  s.true_start = step.true_before;
  s.true_end = step.true_after;
  s.true_last_image = step.true_last_image;
  s.estimated_start = world_from_map * step.stop.start_estimate;
  s.estimated_end = world_from_map * step.stop.end_estimate;
  s.clearance_m = sim::clearance_m(world, s.true_end.position_m);
  // The position error includes the turns before the leg (they set its direction); the heading
  // error leaves the in-place turns out, whose only measure is the odometry's, so it is the leg's.
  const Pose2 truth = step.true_before.inverse() * step.true_after;
  const Pose2 estimate = step.estimate_before.inverse() * step.estimate_after;
  s.leg_position_error_m = (estimate.position_m - truth.position_m).norm();
  const double true_leg_rad = truth.heading_rad - step.true_turned_rad;
  const double estimated_leg_rad = estimate.heading_rad - step.odometry_turned_rad;
  s.leg_heading_error_deg = std::abs(wrap_angle(estimated_leg_rad - true_leg_rad)) * kDegPerRad;
  s.trusted = step.stop.motion_status == MotionStatus::kOk;
  return s;
}

void add_judged_stop(JudgedStop stop, RunResult* run) {
  if (stop.trusted && stop.wrong()) ++run->wrong_trusted_legs;
  run->path_length_m += (stop.true_end.position_m - stop.true_start.position_m).norm();
  run->min_clearance_m = std::min(run->min_clearance_m, stop.clearance_m);
  run->stops.push_back(std::move(stop));
}

void judge_final_pose(const Pose2& estimate, const Pose2& truth, RunResult* run) {
  run->final_position_drift_m = (estimate.position_m - truth.position_m).norm();
  run->final_heading_drift_deg =
      std::abs(wrap_angle(estimate.heading_rad - truth.heading_rad)) * kDegPerRad;
}

std::optional<sim::Goal> nearest_goal(const sim::World& world) {
  std::optional<sim::Goal> best;
  for (const sim::Goal& g : world.goals) {
    if (!best || (g.position - world.start.position_m).norm() <
                     (best->position - world.start.position_m).norm()) {
      best = g;
    }
  }
  return best;
}

sim::World world_for_goal(const sim::World& world, const std::optional<sim::Goal>& goal) {
  sim::World out = world;
  if (goal) out.goals = {*goal};
  return out;
}

namespace {

// Exploring to completion: the navigator's last word on it and the judge's look at its grid.
void judge_exploration(const Navigator& navigator, const sim::World& world,
                       const Pose2& world_from_map, RunResult* run) {
  RunResult::Exploration& e = run->exploration.emplace();
  const std::vector<StopRecord>& stops = navigator.stops();
  e.explored = navigator.explored();
  if (!stops.empty() && stops.back().exploration) {
    e.frontiers_left = stops.back().exploration->frontiers;
    e.given_up = stops.back().exploration->given_up;
  }
  e.free_m2 = navigator.map().occupancy.area_m2(CellState::kFree);
  e.judged = judge_grid(navigator.map().occupancy, world_from_map, world, world.robot_radius_m);
  run->success = !run->collision && e.explored && e.judged.free_share >= kExploredFreeShare;
}

// Each candidate against the truth: the two stops' true end positions.
void judge_loop_candidates(RunResult* run) {
  for (const JudgedStop& s : run->stops) {
    if (!s.stop.loop_candidate) continue;
    ++run->loop_candidates;
    run->loop_corrections += s.stop.loop_correction.has_value();
    const int k = s.stop.loop_candidate->stop;
    if (k >= 0 && k < static_cast<int>(run->stops.size()) &&
        (run->stops[k].true_end.position_m - s.true_end.position_m).norm() <= kSamePlaceM)
      ++run->loop_candidates_true;
    if (!s.stop.loop_candidate->accepted() || k < 0 || k >= static_cast<int>(run->stops.size()))
      continue;
    ++run->loop_closures_accepted;
    // The places are the stops' last images: their true poses, before the turns after the legs.
    const Pose2 truth = run->stops[k].true_last_image.inverse() * s.true_last_image;
    const Pose2& found = s.stop.loop_candidate->verification->earlier_from_current;
    const double error_m = (found.position_m - truth.position_m).norm();
    const double error_deg =
        std::abs(wrap_angle(found.heading_rad - truth.heading_rad)) * kDegPerRad;
    run->loop_closure_max_error_m = std::max(run->loop_closure_max_error_m, error_m);
    run->loop_closure_max_error_deg = std::max(run->loop_closure_max_error_deg, error_deg);
    if (error_m > kClosureRightM || error_deg > kClosureRightDeg) ++run->loop_closures_wrong;
  }
}

}  // namespace

RunResult run_simulation(const sim::World& world_in, const Calibration& calib,
                         const RunOptions& options,
                         const std::function<void(const JudgedStop&, int)>& progress) {
  const auto start_time = std::chrono::steady_clock::now();
  RunResult result;
  result.world = world_in.name;
  result.seed = options.seed;
  result.goal = options.goal;
  result.patrol = options.patrol;
  // With a goal, the robot's goal test sees that goal only; exploring, none.
  sim::World world = world_for_goal(world_in, options.goal);
  if (!options.patrol.empty() && !options.goal)
    throw InputError("a patrol's waypoints need a goal first");
  if (options.explore && options.goal) throw InputError("explore, or head for a goal: not both");
  if (options.explore) world.goals.clear();
  NavigationTask task;
  task.explore = options.explore;
  if (options.goal) {
    // The navigator never sees the world frame: its map frame is the robot at its start.
    task.goal = NavigationTask::Goal{world.start.inverse() * options.goal->position,
                                     options.goal->radius_m};
    for (const sim::Goal& g : options.patrol)
      task.waypoints.push_back({world.start.inverse() * g.position, g.radius_m});
  }
  Navigator navigator(calib, RobotGeometry{world.robot_radius_m}, options.navigator, task);
  sim::SimRobotDriver robot(world, calib, options.render, sim::MotionNoiseOptions{}, options.seed);
  if (!options.patrol.empty()) {  // the goal and the waypoints, in order
    std::vector<sim::Goal> route = {*options.goal};
    route.insert(route.end(), options.patrol.begin(), options.patrol.end());
    robot.follow_route(std::move(route));
  }
  // Faults have a stream of their own: the same seed with and without them renders alike.
  sim::FaultyRobot faulty(robot, options.faults, options.seed * 7919 + 17);
  Robot& navigated = options.faults.any() ? static_cast<Robot&>(faulty) : robot;
  const int max_stops = options.max_stops.value_or(world.max_stops);
  result.min_clearance_m = sim::clearance_m(world, world.start.position_m);
  // The map frame is the robot at its start; the judge knows where that is in the world.
  const Pose2 world_from_map = world.start;

  for (int i = 0; i < max_stops; ++i) {
    StepObservation step;
    step.true_before = robot.truth().true_pose();
    // The legs are judged on the chain: a loop closure's correction is not the leg's.
    step.estimate_before = navigator.chained_pose_estimate();
    step.true_turned_rad = -robot.truth().true_rotation_rad();
    step.odometry_turned_rad = -navigated.odometry_rotation_rad();
    step.stop = navigator.step(navigated);
    step.true_after = robot.truth().true_pose();
    step.true_last_image = robot.last_capture_pose();
    step.estimate_after = navigator.chained_pose_estimate();
    step.true_turned_rad += robot.truth().true_rotation_rad();
    step.odometry_turned_rad += navigated.odometry_rotation_rad();
    add_judged_stop(judge_stop(step, world, world_from_map), &result);
    result.min_clearance_m = std::min(result.min_clearance_m, robot.min_clearance_m());
    if (progress) progress(result.stops.back(), max_stops);
    if (robot.truth().collided()) {
      result.collision = true;
      result.collision_with_person = robot.truth().collided_with_person();
      break;
    }
    if (robot.goal_reached()) {  // judged along every advance, the leg's end included
      result.success = true;
      break;
    }
    if (navigator.explored()) break;
  }
  if (options.explore) judge_exploration(navigator, world, world_from_map, &result);
  judge_loop_candidates(&result);
  result.goals_reached =
      !options.patrol.empty() ? robot.route_reached() : static_cast<int>(result.success);
  result.faults = judge_faults(faulty.log(), result.stops);
  judge_final_pose(world_from_map * navigator.pose_estimate(), robot.truth().true_pose(), &result);
  const Pose2 chained = world_from_map * navigator.chained_pose_estimate();
  result.chained_position_drift_m =
      (chained.position_m - robot.truth().true_pose().position_m).norm();
  result.chained_heading_drift_deg =
      std::abs(wrap_angle(chained.heading_rad - robot.truth().true_pose().heading_rad)) *
      kDegPerRad;
  const Rigid3d world_from_map3 = world_from_map.world_from_robot();
  const EnvironmentMap& map = navigator.map();
  result.map_world = map;
  result.map_world.edges = map.edges.transformed(world_from_map3);
  result.map_world.planes = map.planes.transformed(world_from_map3);
  for (auto& t : result.map_world.triangles) {
    for (auto& p : t) p = world_from_map3 * p;
  }
  for (auto& p : result.map_world.floor_boundary) {
    p = world_from_map * p;
  }
  result.world_from_map = world_from_map;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace omninav::report
