#pragma once

#include <memory>
#include <string>
#include <vector>

#include "navigator/heading_rule.h"

namespace omninav {

// The heading rules omninav has, one file each in this folder. Each factory makes its rule from
// the navigator's (checked) options and the robot's geometry.
std::unique_ptr<HeadingRule> make_goal_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_planes_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_floor_boundary_rule(const NavigatorOptions&,
                                                      const RobotGeometry&);
std::unique_ptr<HeadingRule> make_early_stop_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_fixed_turn_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_unvisited_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_free_path_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_local_path_rule(const NavigatorOptions&, const RobotGeometry&);
std::unique_ptr<HeadingRule> make_plan_rule(const NavigatorOptions&, const RobotGeometry&);

// All of them, registered under their names.
HeadingRuleRegistry builtin_heading_rules();

}  // namespace omninav
