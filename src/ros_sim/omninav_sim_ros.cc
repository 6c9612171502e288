// omninav_sim_ros: the built-in simulator as a ROS 1 robot (README "ROS"): cmd_vel in; camera
// images, odometry, tf and /clock out; the true pose on ~true_pose for evaluation; run.json at
// the end of the run.
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>

#include "common/error.h"
#include "ros_sim/sim_node.h"

namespace {
std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
}
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "omninav_sim", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    ros::NodeHandle nh, private_nh("~");
    omninav::ros_sim::SimNode node(nh, private_nh,
                                   omninav::ros_sim::read_sim_node_options(private_nh));
    ros::AsyncSpinner spinner(1);
    spinner.start();
    const int status = node.run(g_interrupted);
    spinner.stop();
    ros::shutdown();
    return status;
  } catch (const omninav::InputError& e) {
    std::cerr << "omninav_sim_ros: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omninav_sim_ros: internal error: " << e.what() << "\n";
    return 3;
  }
}
