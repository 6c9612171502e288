#pragma once

#include <Eigen/Core>
#include <optional>

namespace omninav {

// Extension to the seeds, which turn to "the empty area closest to its heading": when exploring,
// straight on is the way on, not the heading the robot happens to have after a detour. The way
// on follows every heading the robot takes within 90 deg of it. A heading farther from it (the
// look before a leg finding only the way back free, a step aside round a table, a decision with
// no empty area ahead) leaves it where it was, so that the next stop turns back to it: something
// that stood in the way for a moment (a person crossing the far end, whose motion the leg's edges
// took for a point near the robot) is passed that way. Turned away from it again within
// `retry_m` of the place where it last turned away, the robot takes the new heading as the way
// on: a dead end is left after one more look.
struct WayOn {
  double heading_rad = 0.0;                       // map frame
  std::optional<Eigen::Vector2d> turned_away_at;  // map frame: where the robot last turned away

  // The robot took heading `heading_rad` (map frame) at `position_m`.
  void follow(double heading_rad, const Eigen::Vector2d& position_m, double retry_m);
  // The way on's bearing from a robot heading `heading_rad`, in (-pi, pi].
  double bearing_rad(double robot_heading_rad) const;
};

}  // namespace omninav
