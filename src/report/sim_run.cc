#include "report/sim_run.h"

#include <chrono>
#include <cmath>

#include "sim/sim_robot_driver.h"

namespace omninav::report {
RunResult run_simulation(const sim::World& world, const Calibration& calib,
                         const RunOptions& options,
                         const std::function<void(const JudgedStop&, int)>& progress) {
  const auto start_time = std::chrono::steady_clock::now();
  RunResult result;
  result.world = world.name;
  result.seed = options.seed;
  NavigatorOptions nav_options = options.navigator;
  nav_options.pipeline.decision.robot_radius_m = world.robot_radius_m;  // the robot's own size
  Navigator navigator(calib, nav_options);
  sim::SimRobotDriver robot(world, calib, options.render, sim::MotionNoiseOptions{}, options.seed);
  const int max_stops = options.max_stops > 0 ? options.max_stops : world.max_stops;
  result.min_clearance_m = sim::clearance_m(world, world.start.position_m);
  // The map frame is the robot at its start; the judge knows where that is in the world.
  const Pose2 world_from_map = world.start;

  for (int i = 0; i < max_stops; ++i) {
    JudgedStop judged;
    judged.true_start = robot.truth().true_pose();
    const Eigen::Vector2d before = robot.truth().true_pose().position_m;
    judged.stop = navigator.step(robot);
    judged.true_end = robot.truth().true_pose();
    judged.estimated_start = world_from_map * judged.stop.start_estimate;
    judged.estimated_end = world_from_map * judged.stop.end_estimate;
    judged.clearance_m = sim::clearance_m(world, judged.true_end.position_m);
    result.path_length_m += (judged.true_end.position_m - before).norm();
    result.min_clearance_m =
        std::min({result.min_clearance_m, judged.clearance_m, robot.min_clearance_m()});
    result.stops.push_back(judged);
    if (progress) progress(result.stops.back(), max_stops);
    if (robot.truth().collided()) {
      result.collision = true;
      break;
    }
    if (robot.goal_reached()) {  // judged along every advance, the leg's end included
      result.success = true;
      break;
    }
  }
  const Pose2 estimate = world_from_map * navigator.pose_estimate();
  const Pose2 truth = robot.truth().true_pose();
  result.final_position_drift_m = (estimate.position_m - truth.position_m).norm();
  result.final_heading_drift_deg =
      std::abs(wrap_angle(estimate.heading_rad - truth.heading_rad)) * 180.0 / M_PI;
  const Rigid3d world_from_map3 = world_from_map.world_from_robot();
  const EnvironmentMap& map = navigator.map();
  result.map_world = map;
  for (auto& p : result.map_world.edge_points) p = world_from_map3 * p;
  for (auto& p : result.map_world.plane_points) p = world_from_map3 * p;
  for (auto& p : result.map_world.floor_boundary) {
    p = world_from_map * p;
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace omninav::report
