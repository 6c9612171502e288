# The navigator on a robot over ROS 1: RosRobot (the Robot interface over topics), the per-stop
# publisher, and the omninav_ros node. Perception side: it never links the simulator.
omninav_add_library(ros_nav
  SOURCES ros_robot.cc stop_publisher.cc navigator_node.cc
  DEPS omninav::navigator omninav::ros_bridge omninav::camera omninav::common omninav_ros_deps)
add_executable(omninav_ros omninav_ros.cc)
target_link_libraries(omninav_ros PRIVATE omninav_ros_nav omninav_warnings)
omninav_ros_target(omninav_ros_nav)
omninav_ros_node(omninav_ros)
