#pragma once

#include <optional>
#include <vector>

#include "common/options.h"
#include "navigation/heading_decision.h"

namespace omninav {

// How the navigator heads for a goal (extension to the papers, which only explore).
struct GoalHeadingOptions {
  // An empty area faces the goal when the goal's bearing lies within this of it; with none, the
  // navigator explores (the decision's own rule: the area closest to the current heading).
  double max_offset_deg = 90.0;
  // Hysteresis: the area the robot already drives in (the one holding its forward direction)
  // keeps winning unless another lies this much closer to the goal's bearing, so that two areas
  // at nearly the same offset do not take turns from stop to stop.
  double hysteresis_deg = 20.0;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, GoalHeadingOptions& o);

struct GoalHeading {
  double heading_change_rad = 0.0;  // counter-clockwise, robot frame
  int area = -1;                    // the empty area chosen (index into the areas given)
  bool straight_at_goal = false;    // the bearing lay inside the area: the heading is the bearing
};

// The heading toward a goal at `goal_bearing_rad` (robot frame, counter-clockwise from forward)
// among the decision's empty areas: the centre of the area closest to the bearing, or, when the
// bearing lies inside an area, the bearing itself clamped to the part of the area that keeps the
// robot's width inside it (`min_width_rad` / 2 from either end; the area's centre when it is no
// wider than that). The area holding the forward direction (0) is preferred by the hysteresis.
// nullopt when no area faces the goal (GoalHeadingOptions::max_offset_deg): explore then.
std::optional<GoalHeading> choose_goal_heading(const std::vector<EmptyArea>& areas,
                                               double goal_bearing_rad, double min_width_rad,
                                               const GoalHeadingOptions& options);

// The angle from the bearing to the nearest point of the area (0 inside it), radians, >= 0.
double angular_offset_to_area(const EmptyArea& area, double bearing_rad);

}  // namespace omninav
