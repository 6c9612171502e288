#include "navigator/rules/rules.h"

namespace omninav {

HeadingRuleRegistry builtin_heading_rules() {
  HeadingRuleRegistry r;
  r.add("goal", make_goal_rule);
  r.add("planes", make_planes_rule);
  r.add("floor_boundary", make_floor_boundary_rule);
  r.add("early_stop", make_early_stop_rule);
  r.add(std::string(kFixedTurnRule), make_fixed_turn_rule);
  r.add("unvisited", make_unvisited_rule);
  r.add("free_path", make_free_path_rule);
  r.add("local_path", make_local_path_rule);
  r.add("plan", make_plan_rule);
  return r;
}

}  // namespace omninav
