# The navigator (the closed loop over process_leg) and the environment map it builds.
omninav_add_library(navigator
  SOURCES fused_cloud.cc goal_heading.cc heading_rule.cc method.cc moving_obstacles.cc
          early_stop_watch.cc moving_memory.cc navigator.cc place_memory.cc stop_snapshot.cc path_check.cc raised_edges.cc stop_record_json.cc
          rules/early_stop_rule.cc rules/fixed_turn_rule.cc rules/floor_boundary_rule.cc
          rules/free_path_rule.cc rules/goal_rule.cc rules/local_path_rule.cc rules/plan_rule.cc rules/planes_rule.cc
          rules/rules.cc rules/unvisited_rule.cc
  DEPS omninav::pipeline omninav::places nlohmann_json::nlohmann_json omninav::robot omninav::geometry omninav::common)
