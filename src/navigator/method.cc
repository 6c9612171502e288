#include "navigator/method.h"

namespace omninav {

std::string to_string(Method method) {
  switch (method) {
    case Method::kFull:
      return "full";
    case Method::kSeeds:
      return "seeds";
  }
  return "unknown";
}

std::optional<Method> parse_method(const std::string& name) {
  for (Method m : {Method::kFull, Method::kSeeds}) {
    if (to_string(m) == name) return m;
  }
  return std::nullopt;
}

std::vector<Setting> method_settings(Method method) {
  if (method == Method::kFull) return {};
  const std::string source = "--method seeds";
  std::vector<Setting> settings;
  const auto set = [&](const char* name, const std::string& value) {
    settings.push_back({name, value, source});
  };
  set("heading_rules", "goal,planes," + std::string(kFixedTurnRule));
  for (const char* off :
       {"check_path_before_leg", "early_stop", "path_check_sees_points", "path_check_sees_grid",
        "look_steps_aside", "raised_edges.enabled", "keep_way_on", "decide_without_motion",
        "decide_with_map", "pipeline.unmeasured_floor_edges", "pipeline.floor_boundary_in_decision",
        "pipeline.edge_points_in_decision", "pipeline.refute_floor_triangles",
        "pipeline.floor_check.enabled", "pipeline.swept_body.enabled",
        // The papers' motion: the 8-point and bundle adjustment on the rays alone
        // (set_motion_solver's pairing).
        "pipeline.motion.floor_prior", "planner.enabled", "loop_candidates.enabled"})
    set(off, "false");
  set("remember_moving_images", "0");
  set("pipeline.motion.solver", to_string(RelativePoseSolver::kEightPoint));
  return settings;
}

void apply_method(Method method, NavigatorOptions* options) {
  apply_settings(option_table(options), method_settings(method));
}

}  // namespace omninav
