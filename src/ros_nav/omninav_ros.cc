// omninav_ros: the navigator on a robot over ROS 1 (README "ROS"). Parameters in the node's
// private namespace; topics: camera image and odometry in, cmd_vel out, per-stop products out.
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>

#include "common/error.h"
#include "ros_nav/navigator_node.h"

namespace {
std::atomic<bool> g_interrupted{false};
void on_sigint(int) {
  g_interrupted = true;
}
}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT handler: the robot must be stopped (zero velocity) before the node goes.
  ros::init(argc, argv, "omninav_ros", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  try {
    ros::NodeHandle nh, private_nh("~");
    const omninav::ros_nav::NodeOptions options = omninav::ros_nav::read_node_options(private_nh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    const int status = omninav::ros_nav::run_navigator_node(nh, private_nh, options, g_interrupted);
    spinner.stop();
    ros::shutdown();
    return status;
  } catch (const omninav::InputError& e) {
    std::cerr << "omninav_ros: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omninav_ros: internal error: " << e.what() << "\n";
    return 3;
  }
}
