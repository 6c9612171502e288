#pragma once

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "report/sim_run.h"
#include "sim/renderer.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace omninav::sim_ros {

// The simulator node's parameters (private namespace; docs/reference/ros.md).
struct SimNodeOptions {
  std::string world = "corridor_20m";
  std::string calib = "default";
  uint64_t seed = 0;
  double physics_hz = 50.0;  // motion integration and odometry rate (simulation time)
  double image_hz = 10.0;    // camera rate
  // Simulation time per wall-clock second. The node publishes /clock: every node must run with
  // /use_sim_time true (scripts/ros-sim.sh sets it).
  double speedup = 1.0;
  double cmd_timeout_s = 0.5;  // a base stops when cmd_vel goes quiet for this long
  // The run's end, for the judge: the navigator's stops (0: the world's max_stops) and a limit of
  // simulation time.
  int max_stops = 0;
  double time_limit_s = 900.0;
  std::string out;                            // run.json goes here at the end (empty: none)
  std::string navigator_ns = "/omninav_ros";  // where the navigator's stop and status topics are
  std::string image_topic = "camera/image", odom_topic = "odom", cmd_vel_topic = "cmd_vel";
  // Tests: the camera stops publishing at the first moment after this (simulation seconds from
  // the start) when the robot is moving; 0: never.
  double camera_off_after_s = 0.0;

  void check() const;  // throws InputError naming the parameter
};

SimNodeOptions read_sim_node_options(const ros::NodeHandle& private_nh);

// The built-in simulator as a ROS robot: integrates cmd_vel (the simulator's motion noise and
// collisions), publishes rendered images, odometry, tf odom -> base_link, and the true pose on
// ~true_pose (for evaluation only). It also judges the run (report::judge_stop on the navigator's
// stop topic against the true trajectory) and writes run.json like `omninav run` when the run
// ends: goal reached, collision, stops used up, the navigator done or stopped, or the time limit.
class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, SimNodeOptions options);
  // Runs until the run ends or `interrupted`; returns `omninav run`'s exit status (0 success).
  int run(const std::atomic<bool>& interrupted);

 private:
  struct TruthSample {
    double t = 0.0;
    Pose2 pose;
    double rotation_rad = 0.0;
  };
  void tick(double dt);
  void publish(const ros::Time& stamp, bool image);
  void on_stop(const std::string& json);
  TruthSample truth_at(double t) const;
  cv::Mat frame(const Pose2& truth, double time_s);  // the camera's image at the true pose
  void finish(const std::string& why);

  SimNodeOptions options_;
  sim::World world_;
  Calibration calib_;
  sim::Renderer renderer_;
  sim::SimRobot robot_;
  ros::Publisher clock_, image_, odom_, true_pose_;
  tf2_ros::TransformBroadcaster tf_;
  ros::Subscriber cmd_sub_, stop_sub_, status_sub_;
  std::mutex mutex_;
  double cmd_v_ = 0.0, cmd_w_ = 0.0, cmd_at_ = -1e9;
  double t_ = 0.0;  // simulation time, seconds (ros::Time)
  bool moving_ = false;
  sim::MotionErrors errors_;
  sim::Odometry last_odometry_;
  Pose2 odom_pose_;
  uint64_t image_seed_;
  Pose2 still_pose_;  // the pose of still_radiance_
  cv::Mat still_radiance_;
  std::vector<TruthSample> history_;
  bool goal_reached_ = false;
  std::optional<std::string> end_;  // why the run ended
  std::optional<double> camera_off_at_;
  double last_motion_command_s_ = 0.0;  // the last cmd_vel that was not zero
  std::string navigator_status_;
  report::RunResult result_;
  report::RunOptions run_options_;
};

}  // namespace omninav::sim_ros
