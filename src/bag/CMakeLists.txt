# Recorded ROS 1 bags: a drive's images and odometry read without a master (drive_bag.h) and run
# through the pipeline leg by leg (process_bag.h). Built only with ROS (cmake/OmninavRos.cmake);
# ROS stays private to this target: its headers include none.
omninav_add_library(bag
  SOURCES drive_bag.cc process_bag.cc
  DEPS omninav::pipeline omninav::camera omninav::common opencv_core
  PRIVATE_DEPS omninav::ros_bridge omninav_rosbag_deps)
# ROS 1's generated message headers use std::allocator<void>::rebind, which C++20 removed: this
# target is compiled as C++17 (the omninav headers it includes are C++17-clean).
omninav_ros_target(omninav_bag)
