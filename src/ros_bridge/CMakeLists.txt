# ROS 1 message conversions shared by the navigator node (ros_nav) and the simulator node
# (sim_ros). Built only with ROS (cmake/OmninavRos.cmake); the core libraries never link it.
omninav_add_library(ros_bridge
  SOURCES messages.cc node_main.cc
  DEPS omninav::geometry omninav::navigation omninav::common omninav_ros_deps
  PRIVATE_DEPS opencv_imgcodecs opencv_imgproc)
omninav_ros_target(omninav_ros_bridge)
