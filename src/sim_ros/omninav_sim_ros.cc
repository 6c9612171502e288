// omninav_sim_ros: the built-in simulator as a ROS 1 robot (docs/reference/ros.md): cmd_vel in;
// camera images, odometry, tf and /clock out; the true pose on ~true_pose for evaluation; run.json
// at the end of the run.
#include "ros_bridge/node_main.h"
#include "sim_ros/sim_node.h"

int main(int argc, char** argv) {
  using namespace omninav;
  return ros_bridge::run_node(
      argc, argv, "omninav_sim", 1,
      [](ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::atomic<bool>& interrupted) {
        sim_ros::SimNode node(nh, private_nh, sim_ros::read_sim_node_options(private_nh));
        return node.run(interrupted);
      });
}
