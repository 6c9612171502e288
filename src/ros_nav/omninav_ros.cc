// omninav_ros: the navigator on a robot over ROS 1 (docs/reference/ros.md). Parameters in the
// node's private namespace; topics: camera image and odometry in, cmd_vel out, per-stop products
// out.
#include "ros_bridge/node_main.h"
#include "ros_nav/navigator_node.h"

int main(int argc, char** argv) {
  using namespace omninav;
  return ros_bridge::run_node(
      argc, argv, "omninav_ros", 2,
      [](ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::atomic<bool>& interrupted) {
        const ros_nav::NodeOptions options = ros_nav::read_node_options(private_nh);
        return ros_nav::run_navigator_node(nh, private_nh, options, interrupted);
      });
}
