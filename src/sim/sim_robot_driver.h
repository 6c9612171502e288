#pragma once

#include "robot/robot.h"
#include "sim/renderer.h"
#include "sim/robot.h"

namespace omninav::sim {

// The simulated robot behind the navigator's Robot interface: images rendered from the true pose
// (a fresh noise seed per image) at the simulation time (SimRobot::time_s: the world's people
// where they are then), odometry from SimRobot, advance stopped by collisions.
class SimRobotDriver : public Robot {
 public:
  SimRobotDriver(const World& world, const Calibration& calib, const RenderOptions& render,
                 const MotionNoiseOptions& noise, uint64_t seed);

  cv::Mat capture() override;
  double odometry_distance_m() const override { return robot_.odometry().distance_m; }
  double odometry_rotation_rad() const override { return robot_.odometry().rotation_rad; }
  bool advance(double distance_m) override;
  // The navigator turns once per stop, after measuring there: the stop's time (the world's
  // stop_time_s) is counted here, then the turn's.
  void rotate(double angle_rad) override {
    robot_.wait(world_.stop_time_s);
    robot_.rotate(angle_rad);
  }

  // Ground truth, for the judge and the report only.
  const SimRobot& truth() const { return robot_; }
  double min_clearance_m() const { return min_clearance_m_; }            // at every image taken
  const Pose2& last_capture_pose() const { return last_capture_pose_; }  // where the last was
  // Whether the robot's true path has passed through a goal region (the start and every advance,
  // not only the stops: the robot reaches a goal it drives through).
  // With a route (follow_route): every goal of it reached, in order.
  bool goal_reached() const { return route_.empty() ? goal_reached_ : next_ == route_.size(); }
  // A patrol: the goal test is the route's goals in order (the world's goals are not looked at),
  // from the robot's true position now on. The goals of the route reached so far.
  void follow_route(std::vector<Goal> route);
  int route_reached() const { return static_cast<int>(next_); }

 private:
  Renderer renderer_;
  SimRobot robot_;
  uint64_t image_seed_;
  double min_clearance_m_;
  Pose2 last_capture_pose_;
  bool goal_reached_ = false;
  std::vector<Goal> route_;
  size_t next_ = 0;  // the route's next goal
  void pass_route(const Eigen::Vector2d& before, const Eigen::Vector2d& after);
  World world_;
};

}  // namespace omninav::sim
