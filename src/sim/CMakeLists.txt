# The simulator: worlds, the omnidirectional renderer and the simulated robot. It owns the ground
# truth. Only evaluation/reporting code and the app may link it; perception modules must not.
omninav_embed_text(${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cc kBuiltinWorlds
  ${PROJECT_SOURCE_DIR}/worlds/corridor_20m.yaml
  ${PROJECT_SOURCE_DIR}/worlds/corner.yaml
  ${PROJECT_SOURCE_DIR}/worlds/ring.yaml)
omninav_add_library(sim
  SOURCES world.cc world_io.cc world_generator.cc free_path.cc renderer.cc render_conditions.cc robot.cc ground_truth.cc sim_robot_driver.cc faults.cc ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cc
  DEPS omninav::robot omninav::camera omninav::geometry omninav::common opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs OpenMP::OpenMP_CXX)
