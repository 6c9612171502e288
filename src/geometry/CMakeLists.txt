omninav_add_library(geometry
  SOURCES rigid3.cc
  DEPS omninav::common Eigen3::Eigen)
