# The simulator as a ROS 1 robot (omninav_sim_ros) and the judge of a run over ROS. Evaluation
# side: it links the simulator and the report (ground truth), which ros_nav never does.
omninav_add_library(sim_ros
  SOURCES sim_node.cc
  DEPS omninav::report omninav::sim omninav::navigator omninav::ros_bridge omninav::common
       omninav_ros_deps nlohmann_json::nlohmann_json
)
# The node's executable keeps the name omninav_sim_ros (the library target owns that name).
add_executable(omninav_sim_ros_node omninav_sim_ros.cc)
set_target_properties(omninav_sim_ros_node PROPERTIES OUTPUT_NAME omninav_sim_ros)
target_link_libraries(omninav_sim_ros_node PRIVATE omninav_sim_ros omninav_warnings)
omninav_ros_target(omninav_sim_ros)
omninav_ros_node(omninav_sim_ros_node)
