#include "sim/sim_robot_driver.h"

#include <algorithm>

namespace omninav::sim {

SimRobotDriver::SimRobotDriver(const World& world, const Calibration& calib,
                               const RenderOptions& render, const MotionNoiseOptions& noise,
                               uint64_t seed)
    : renderer_(world, calib, render),
      robot_(world, noise, seed),
      image_seed_(seed * 100003),
      min_clearance_m_(clearance_m(world, world.start.position_m)),
      world_(world) {
  for (const Goal& g : world_.goals) {
    goal_reached_ = goal_reached_ || (world_.start.position_m - g.position).norm() <= g.radius_m;
  }
}

cv::Mat SimRobotDriver::capture() {
  const double t = robot_.time_s();
  min_clearance_m_ =
      std::min(min_clearance_m_, clearance_m(world_, robot_.true_pose().position_m, t));
  last_capture_pose_ = robot_.true_pose();
  return renderer_.render(robot_.true_pose(), image_seed_++, t);
}

bool SimRobotDriver::advance(double distance_m) {
  const Eigen::Vector2d before = robot_.true_pose().position_m;
  const bool ok = !robot_.advance(distance_m).collided;
  const Eigen::Vector2d after = robot_.true_pose().position_m;
  for (const Goal& g : world_.goals) {
    goal_reached_ = goal_reached_ || distance_to_segment(g.position, before, after) <= g.radius_m;
  }
  pass_route(before, after);
  return ok;
}

void SimRobotDriver::follow_route(std::vector<Goal> route) {
  route_ = std::move(route);
  next_ = 0;
  const Eigen::Vector2d at = robot_.true_pose().position_m;
  pass_route(at, at);
}

void SimRobotDriver::pass_route(const Eigen::Vector2d& before, const Eigen::Vector2d& after) {
  while (next_ < route_.size() &&
         distance_to_segment(route_[next_].position, before, after) <= route_[next_].radius_m)
    ++next_;
}

}  // namespace omninav::sim
