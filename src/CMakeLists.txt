# Modules link strictly downward:
#   common -> camera -> geometry -> (tracking, edges, planes, navigation, mapping: later issues)
#   sim (simulator: world, renderer, robot, ground truth) depends on camera/geometry; nothing on the
#   perception side may depend on sim. app (the omninav CLI) sits on top.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(camera)
add_subdirectory(sim)
add_subdirectory(app)
