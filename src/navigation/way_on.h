#pragma once

#include <Eigen/Core>
#include <optional>

namespace omninav {

// Extension to the papers, which turn to "the empty area closest to its heading": when exploring,
// straight on is the way on, not the heading the robot happens to have after a detour. The
// navigator hands it each heading it takes twice a stop: when the leg starts (after the look
// before it) and after the turn at the leg's end. The way on follows every heading within 90 deg
// of it. A heading farther from it is a turn away: the first leaves the way on where it was and
// notes the place; a second within `retry_m` of that place takes the new heading as the way on.
// So the look before a leg turning the robot away (only the way back seen free: a person in the
// way, or the false points a person crossing the far end leaves; a step aside round a table) is
// turned back from at the leg's end (the navigator's free-path and local-path rules aim at the
// way on), and taken only when the robot turns away again near that place. The turn after a stop
// (the decision, which saw 2 m round) is taken when the next leg starts that way from the same
// place: that is the second turn away there.
struct WayOn {
  double heading_rad = 0.0;                       // map frame
  std::optional<Eigen::Vector2d> turned_away_at;  // map frame: where the robot last turned away

  // The robot took heading `taken_rad` (map frame) at `position_m`.
  void follow(double taken_rad, const Eigen::Vector2d& position_m, double retry_m);
  // The way on's bearing from a robot heading `robot_heading_rad`, in (-pi, pi].
  double bearing_rad(double robot_heading_rad) const;
};

}  // namespace omninav
