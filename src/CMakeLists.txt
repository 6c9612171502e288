# Modules link strictly downward:
#   common -> geometry -> camera -> tracking -> motion -> (edges, planes, navigation, mapping)
#   sim (simulator: world, renderer, robot, ground truth) depends on camera/geometry; nothing on the
#   perception side may depend on sim. app (the omninav CLI) sits on top.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(camera)
add_subdirectory(tracking)
add_subdirectory(motion)
add_subdirectory(sim)
add_subdirectory(app)
