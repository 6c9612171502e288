# The navigator (the closed loop over process_leg) and the environment map it builds.
omninav_add_library(mapping
  SOURCES fused_cloud.cc goal_heading.cc method.cc moving_obstacles.cc navigator.cc
          raised_edges.cc stop_record_json.cc
  DEPS omninav::pipeline nlohmann_json::nlohmann_json omninav::robot omninav::geometry omninav::common)
