# Modules link strictly downward:
#   common -> geometry -> camera -> tracking -> motion -> edges, planes, navigation -> pipeline
#   (places: camera -> place recognition, beside them)
#   -> navigator (the Navigator: the closed loop on any robot/Robot, its heading rules and map)
#   -> report (runs judged on truth)
#   sim (simulator: world, renderer, robot, ground truth) depends on camera/geometry; nothing on the
#   perception side may depend on sim. bag (recorded ROS 1 bags, only with ROS) depends on
#   pipeline. app (the omninav CLI) sits on top.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(camera)
add_subdirectory(calibrate)
add_subdirectory(tracking)
add_subdirectory(motion)
add_subdirectory(edges)
add_subdirectory(planes)
add_subdirectory(places)
add_subdirectory(robot)
add_subdirectory(navigation)
add_subdirectory(pipeline)
add_subdirectory(navigator)
add_subdirectory(sim)
add_subdirectory(report)
if(OMNINAV_HAVE_ROS)
  add_subdirectory(bag)
endif()
add_subdirectory(app)
# ROS 1 (cmake/OmninavRos.cmake): ros_bridge (messages) -> ros_nav (the navigator node, above
# navigator) and sim_ros (the simulator node and its judge, beside ros_nav above sim and report:
# the evaluation side of the ground-truth line). Nothing below links them.
if(OMNINAV_HAVE_ROS)
  omninav_ros_package()
  add_subdirectory(ros_bridge)
  add_subdirectory(ros_nav)
  add_subdirectory(sim_ros)
endif()
