#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <vector>

#include "edges/floor_boundary.h"
#include "geometry/rigid3.h"
#include "navigation/heading_decision.h"
#include "navigation/local_path.h"
#include "navigation/occupancy_grid.h"

namespace omninav {

// The path checks of the navigator and its heading rules (the look before the leg, the early
// stop, the free path, the early stop's free heading): whether the rectangle a robot sweeps
// along a heading, robot frame where it stands, is free of what the last image and the seen
// points show.

// Unseen bins far away: the floor boundary's seen bins only, evidence of something in the way,
// not lack of evidence of floor. The early stop uses it, so an image that shows nothing does not
// stop a leg the look before it found free.
inline constexpr double kNoEvidence = std::numeric_limits<double>::infinity();

// What a path check looks at, robot frame where the robot stands: the floor's boundary (per bin
// of `fb`: unseen bins filled as in FloorBoundary::filled_distance_m, or far) and the points seen
// standing in the way, of which a path tolerates `max_points`.
struct PathView {
  const FloorBoundary& fb;
  std::vector<double> floor_m;
  std::vector<Eigen::Vector2d> points;
  int max_points = 0;
};

// Whether `p_robot` lies in the swept rectangle ahead of a heading.
bool in_swept_path(const Eigen::Vector2d& p_robot, double heading_rad, double length_m,
                   double half_width_m);

// The floor boundary's points at `floor_m` (per bin, robot frame) in the swept rectangle ahead
// of a heading.
std::vector<Eigen::Vector2d> floor_in_path(const FloorBoundary& fb,
                                           const std::vector<double>& floor_m, double heading_rad,
                                           double length_m, double half_width_m);

// Whether the swept rectangle ahead of a heading is free in `view` (stops at the first floor
// point in it: the path checks scan many headings).
bool path_free(const PathView& view, double heading_rad, double length_m, double half_width_m);

// The nearest heading, in steps of `step_rad` either way (the positive first), whose path is free;
// nullopt when none is.
std::optional<double> nearest_free_heading(const PathView& view, double step_rad, double length_m,
                                           double half_width_m);

// A local path (plan_local_path) to `wanted_rad` over the floor `fb` shows (unseen bins filled,
// or at `unseen_floor_m` when none was seen) among the points standing in the way (`points`).
std::optional<LocalPath> local_path_over(const FloorBoundary& fb, double unseen_floor_m,
                                         std::vector<Eigen::Vector2d> points, double wanted_rad,
                                         double half_width_m, double max_leg_m,
                                         const LocalPathOptions& options);

// The centres of `grid`'s cells of log-odds at least `min_log_odds` within `range_m` of the robot
// at `pose` (map frame), robot frame: the path checks' obstacle layer.
std::vector<Eigen::Vector2d> grid_obstacles(const OccupancyGrid& grid, const Pose2& pose,
                                            double range_m, double min_log_odds);

// Whether one of `areas` holds `heading_rad` (robot frame).
bool in_empty_area(const std::vector<EmptyArea>& areas, double heading_rad);

}  // namespace omninav
