omninav_add_library(common
  SOURCES error.cc yaml_util.cc atomic_write.cc options.cc text_parse.cc stats.cc
  DEPS yaml-cpp Eigen3::Eigen nlohmann_json::nlohmann_json)
