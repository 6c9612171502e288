# The simulator as a ROS 1 robot (omninav_sim_ros) and the judge of a run over ROS. Evaluation
# side: it links the simulator and the report (ground truth), which ros_nav never does.
omninav_add_library(ros_sim
  SOURCES sim_node.cc
  DEPS omninav::report omninav::sim omninav::mapping omninav::ros_bridge omninav::common
       omninav_ros_deps nlohmann_json::nlohmann_json)
add_executable(omninav_sim_ros omninav_sim_ros.cc)
target_link_libraries(omninav_sim_ros PRIVATE omninav_ros_sim omninav_warnings)
omninav_ros_target(omninav_ros_sim)
omninav_ros_node(omninav_sim_ros)

