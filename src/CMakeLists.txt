# Modules link strictly downward:
#   common -> geometry -> camera -> tracking -> motion -> edges, planes, navigation -> pipeline
#   -> mapping (the Navigator: the closed loop on any robot/Robot) -> report (runs judged on truth)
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
add_subdirectory(navigation)
add_subdirectory(pipeline)
add_subdirectory(robot)
add_subdirectory(mapping)
add_subdirectory(sim)
add_subdirectory(report)
if(OMNINAV_HAVE_ROS)
  add_subdirectory(bag)
endif()
add_subdirectory(app)
# ROS 1 (cmake/OmninavRos.cmake): ros_bridge (messages) -> ros_nav (the navigator node, above
# mapping) and sim_ros (the simulator node, above sim and report: it lives in src/sim/ros, the
# simulator's side, and builds into sim_ros). Nothing below links them.
if(OMNINAV_HAVE_ROS)
  omninav_ros_package()
  add_subdirectory(ros_bridge)
  add_subdirectory(ros_nav)
  add_subdirectory(sim/ros sim_ros)
endif()
