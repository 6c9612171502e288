#include "mapping/method.h"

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

void apply_method(Method method, NavigatorOptions* options) {
  if (method == Method::kFull) return;
  options->check_path_before_leg = false;
  options->early_stop = false;
  options->path_check_sees_points = false;
  options->heading_rules = {"goal", "planes", std::string(kFixedTurnRule)};
  options->look_steps_aside = false;
  options->keep_way_on = false;
  options->decide_without_motion = false;
  options->remember_moving_images = 0;
  options->decide_with_map = false;
  PipelineOptions& p = options->pipeline;
  p.unmeasured_floor_edges = false;
  p.floor_boundary_in_decision = false;
  p.edge_points_in_decision = false;
  p.refute_floor_triangles = false;
  p.floor_check.enabled = false;
  p.swept_body.enabled = false;
  set_motion_solver(RelativePoseSolver::kEightPoint, &p.motion);
}

}  // namespace omninav
