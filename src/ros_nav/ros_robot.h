#pragma once

#include <ros/ros.h>

#include <atomic>
#include <mutex>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "geometry/rigid3.h"
#include "robot/robot.h"

namespace omninav::ros_nav {

struct RosRobotOptions {
  std::string image_topic = "camera/image";  // sensor_msgs/Image, or CompressedImage when
  bool compressed = false;                   // `compressed` (grey or colour either way)
  std::string odom_topic = "odom";           // nav_msgs/Odometry
  std::string cmd_vel_topic = "cmd_vel";     // geometry_msgs/Twist
  double linear_speed_mps = 0.4;             // cruise speed of an advance
  double angular_speed_dps = 60.0;           // cruise rate of a turn
  // Braking towards the end of a motion (the speed is sqrt(2 a d) at d from the end, at least a
  // tenth of the cruise speed), so that it ends where the odometry says, without overshoot.
  double linear_decel_mps2 = 1.0;
  double angular_decel_dps2 = 180.0;
  double control_hz = 50.0;  // velocity commands while moving
  // Safety: with no new image for `image_timeout_s` or no odometry for `odometry_timeout_s` the
  // robot stops (zero velocity) and the motion or capture throws SafetyStop saying why. Silence
  // counts on both the ROS clock and the wall clock (the same on a real robot; in a simulation
  // faster than real time, the stop comes after the timeout of wall time).
  double image_timeout_s = 0.5;
  double odometry_timeout_s = 0.5;
  // Bump rule: a motion that makes less than `no_progress_m` (or its angle) in `no_progress_s`
  // stopped against something; an advance then returns false, as a bumper would say.
  double no_progress_s = 1.0;
  double no_progress_m = 0.005;
  // A motion longer than this times its nominal duration (plus a second) gives up as a bump.
  double motion_timeout_factor = 3.0;

  void check() const;  // throws InputError naming the parameter
};

// The robot stopped for safety (no image, no odometry, interrupted): the reason in what().
class SafetyStop : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The navigator's Robot over ROS 1: images and odometry from topics, motions as velocity
// commands closed on odometry. Callbacks run on a spinner thread (the caller starts one); the
// navigator's thread blocks in these methods. Never returns an image taken before the robot
// stopped: capture() waits for one stamped after the last motion ended.
class RosRobot : public Robot {
 public:
  // `interrupted` (a signal handler's flag) makes every waiting or moving call stop the robot
  // and throw SafetyStop("interrupted"). Waits last at most a control period of the wall clock,
  // so that an interrupt is seen even when simulation time stands still.
  RosRobot(ros::NodeHandle& nh, RosRobotOptions options, const std::atomic<bool>& interrupted);

  cv::Mat capture() override;
  double odometry_distance_m() const override;
  double odometry_rotation_rad() const override;
  bool advance(double distance_m) override;
  void rotate(double angle_rad) override;

  // The stamp of the image capture() last returned, and when the last motion ended (capture()
  // returns only images stamped at or after it).
  ros::Time capture_stamp() const { return capture_stamp_; }
  ros::Time stopped_at() const { return stopped_at_; }

  // Publishes zero velocity.
  void stop();
  // The odometry pose of the latest message (odom frame), for tf.
  Pose2 odometry_pose() const;

 private:
  void on_image(const cv::Mat& grey, const ros::Time& stamp);
  void on_odometry(const Pose2& pose, const ros::Time& stamp);
  // Throws SafetyStop (after stopping the robot) when a topic has gone quiet or on interrupt.
  void check_health(const ros::Time& now);
  // Drives `target` of odometry (distance or rotation, by `measure`) at up to `cruise`.
  bool move(double target, double cruise, double decel, double no_progress, bool linear);
  // Waits for the first odometry and the first image (SafetyStop after the timeouts).
  void wait_for_topics();
  // One control period of the ROS clock, at most one of the wall clock.
  void pause() const;

  RosRobotOptions options_;
  ros::Publisher cmd_vel_;
  ros::Subscriber image_sub_, odom_sub_;
  mutable std::mutex mutex_;
  cv::Mat image_;
  ros::Time image_stamp_, image_received_;
  ros::WallTime image_received_wall_;
  bool have_odometry_ = false;
  Pose2 odom_pose_;
  ros::Time odom_received_;
  ros::WallTime odom_received_wall_;
  double distance_m_ = 0.0, rotation_rad_ = 0.0;  // cumulative from odometry
  ros::Time stopped_at_;                          // when the last motion ended
  ros::Time capture_stamp_;
  const std::atomic<bool>& interrupted_;
  bool started_ = false;
};

}  // namespace omninav::ros_nav
