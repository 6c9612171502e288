#include "navigator/goal_heading.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav {

void declare_options(OptionTable& t, GoalHeadingOptions& o) {
  t.add("max_offset_deg", &o.max_offset_deg,
        "an empty area faces the goal when its bearing lies within this of it",
        Bounds::above_to(0.0, 180.0));
  t.add("hysteresis_deg", &o.hysteresis_deg,
        "the area driven in keeps winning unless another is this much closer to the goal",
        Bounds::from_below(0.0, 180.0));
}

void GoalHeadingOptions::check() const {
  check_declared(*this, "goal heading options");
}

namespace {

// The area's extent counter-clockwise from its start, in [0, 2 pi] (a full circle when the start
// and end meet: everything is empty).
double area_width_rad(const EmptyArea& a) {
  const double w = std::fmod(a.end_rad - a.start_rad + 4.0 * M_PI, 2.0 * M_PI);
  return w < 1e-9 ? 2.0 * M_PI : w;
}

// Counter-clockwise angle from the area's start to `bearing`, in [0, 2 pi).
double from_start_rad(const EmptyArea& a, double bearing_rad) {
  return std::fmod(bearing_rad - a.start_rad + 4.0 * M_PI, 2.0 * M_PI);
}

}  // namespace

double angular_offset_to_area(const EmptyArea& area, double bearing_rad) {
  const double width = area_width_rad(area);
  const double along = from_start_rad(area, bearing_rad);
  if (along <= width) return 0.0;
  return std::min(along - width, 2.0 * M_PI - along);  // past the end, or before the start
}

std::optional<GoalHeading> choose_goal_heading(const std::vector<EmptyArea>& areas,
                                               double goal_bearing_rad, double min_width_rad,
                                               const GoalHeadingOptions& options) {
  const double max_offset = options.max_offset_deg * kRadPerDeg;
  const double hysteresis = options.hysteresis_deg * kRadPerDeg;
  int best = -1;
  double best_cost = 0.0;
  for (size_t i = 0; i < areas.size(); ++i) {
    const double offset = angular_offset_to_area(areas[i], goal_bearing_rad);
    if (offset > max_offset) continue;
    const bool ahead = angular_offset_to_area(areas[i], 0.0) == 0.0;
    const double cost = offset - (ahead ? hysteresis : 0.0);
    if (best < 0 || cost < best_cost) {
      best = static_cast<int>(i);
      best_cost = cost;
    }
  }
  if (best < 0) return std::nullopt;
  const EmptyArea& a = areas[best];
  GoalHeading h;
  h.area = best;
  if (angular_offset_to_area(a, goal_bearing_rad) > 0.0) {
    h.heading_change_rad = a.centre_rad;
    return h;
  }
  // Inside: straight at the goal, but no nearer an end than half the robot's angular width.
  const double width = area_width_rad(a);
  const double margin = 0.5 * min_width_rad;
  if (width >= 2.0 * M_PI - 1e-9) {
    h.heading_change_rad = wrap_angle(goal_bearing_rad);
    h.straight_at_goal = true;
  } else if (width <= 2.0 * margin) {
    h.heading_change_rad = a.centre_rad;
  } else {
    const double along = std::clamp(from_start_rad(a, goal_bearing_rad), margin, width - margin);
    h.heading_change_rad = wrap_angle(a.start_rad + along);
    h.straight_at_goal = true;
  }
  return h;
}

}  // namespace omninav
