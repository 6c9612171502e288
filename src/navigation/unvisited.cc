#include "navigation/unvisited.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, UnvisitedOptions& o) {
  t.add("look_m", &o.look_m,
        "a heading leads somewhere new when the point this far along it (finite) is far from the "
        "track",
        Bounds::above_to(0.0, 100.0));
  t.add("seen_radius_m", &o.seen_radius_m,
        "... farther than this from it: what the robot saw round its stops (< look_m)",
        Bounds::above_to(0.0, 100.0));
  t.add("turned_back_radius_m", &o.turned_back_radius_m,
        "nor a heading whose way passes within this of a place ahead where the robot turned back",
        Bounds::in(0.0, 100.0));
  t.add("turned_back_deg", &o.turned_back_deg,
        "a turn at least this large, at a stop or a look, turns back", Bounds::above_to(0, 180));
}

void UnvisitedOptions::check() const {
  check_declared(*this, "unvisited options");
  // What Bounds cannot say, and a relation between fields:
  if (!std::isfinite(look_m)) {
    throw_input_error("unvisited options", 0, "look_m", "must be finite and > 0");
  }
  if (!(seen_radius_m < look_m)) {
    throw_input_error("unvisited options", 0, "seen_radius_m",
                      "must be in (0, look_m): nothing would lead anywhere new");
  }
}

bool leads_somewhere_new(const Visited& visited, const Eigen::Vector2d& from_m, double heading_rad,
                         double reach_m, const UnvisitedOptions& options) {
  const double look_m = std::min(options.look_m, reach_m);
  const Eigen::Vector2d look =
      from_m + look_m * Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
  const double r = options.turned_back_radius_m;
  for (const Eigen::Vector2d& p : visited.turned_back_m) {
    if ((p - from_m).norm() > r && distance_to_segment(p, from_m, look) < r) return false;
  }
  return distance_to_polyline(look, visited.track_m) > options.seen_radius_m;
}

std::optional<int> closest_new_area(const std::vector<EmptyArea>& areas, const Visited& visited,
                                    const Pose2& pose, const FloorReach& reach,
                                    const UnvisitedOptions& options) {
  return closest_area(areas, [&](const EmptyArea& a) {
    return leads_somewhere_new(visited, pose.position_m, pose.heading_rad + a.centre_rad,
                               reach(a.centre_rad), options);
  });
}

}  // namespace omninav
