# The navigator (the closed loop over process_leg) and the environment map it builds.
omninav_add_library(mapping
  SOURCES navigator.cc
  DEPS omninav::pipeline omninav::robot omninav::geometry omninav::common)
