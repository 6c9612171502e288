# The omninav CLI: thin subcommands over the libraries. The logic lives in omninav_app (a
# library, so tests drive the exact code the binary runs); main.cc only forwards argv.
omninav_add_library(app
  SOURCES cli.cc render_command.cc camera_command.cc worlds_command.cc process_command.cc run_command.cc eval_command.cc inspect_command.cc
          calibrate_command.cc options_command.cc
  DEPS omninav::report omninav::pipeline omninav::sim omninav::calibrate omninav::camera omninav::common CLI11::CLI11
  PRIVATE_DEPS opencv_imgcodecs)
target_compile_definitions(omninav_app PRIVATE OMNINAV_VERSION="${PROJECT_VERSION}")
# `omninav process --bag` reads ROS 1 bags through omninav_bag; without ROS it says so.
if(OMNINAV_HAVE_ROS)
  target_link_libraries(omninav_app PUBLIC omninav::bag)
  target_compile_definitions(omninav_app PRIVATE OMNINAV_HAVE_ROS=1)
endif()

add_executable(omninav main.cc)
target_link_libraries(omninav PRIVATE omninav_app omninav_warnings)
