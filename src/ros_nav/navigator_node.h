#pragma once

#include <ros/ros.h>

#include <string>

#include "navigator/navigator.h"
#include "ros_nav/ros_robot.h"
#include "ros_nav/stop_publisher.h"

namespace omninav::ros_nav {

// The navigator node's parameters (private namespace, ROS params; docs/reference/ros.md): the
// camera, the loop, the robot over ROS, the frames.
struct NodeOptions {
  std::string calib = "default";
  NavigatorOptions navigator;
  RobotGeometry robot;
  RosRobotOptions ros_robot;
  FrameNames frames;
  int max_stops = 0;  // 0: until stopped
  // Explore to completion (NavigationTask::explore): the node ends when no frontier is left.
  bool explore = false;
};

// Reads NodeOptions from `private_nh` (defaults for the parameters not set); throws InputError
// naming the parameter for a bad value.
NodeOptions read_node_options(const ros::NodeHandle& private_nh);

// Runs the closed loop (the same Navigator as `omninav run`) on the robot behind the topics until
// max_stops, an interrupt or a safety stop; publishes every stop (StopPublisher). Returns the
// process exit status: 0 when the stops ran out or it was interrupted, 1 after a safety stop.
int run_navigator_node(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const NodeOptions& options,
                       const std::atomic<bool>& interrupted);

}  // namespace omninav::ros_nav
