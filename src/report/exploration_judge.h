#pragma once

#include "geometry/rigid3.h"
#include "navigation/occupancy_grid.h"
#include "sim/world.h"

namespace omninav::report {

// How much of a world an occupancy grid covers and how well (truth: evaluation only).
struct GridJudgement {
  // The floor the robot can reach: every point within its radius of a centre it can get to from
  // the start keeping its radius from every static obstacle (sim::clearance_m), less the strip
  // within kNearObstacleM of an obstacle (where the obstacle's own cells lie, judged below), m^2;
  // and the share of it the grid marks free (cells of kJudgeCellM, each judged at its centre
  // placed in the map frame).
  double reachable_floor_m2 = 0.0;
  double free_share = 0.0;
  // The share of the grid's occupied cells whose centre lies within kNearObstacleM of a static
  // obstacle's edge (sim::clearance_m); 0 with none.
  double occupied_near_obstacle_share = 0.0;
  int occupied_cells = 0;
};

inline constexpr double kJudgeCellM = 0.05;
inline constexpr double kNearObstacleM = 0.1;

// `grid` (map frame) placed in `world` by `world_from_map` (the true start pose), against the
// world's floor reachable from its start by a robot of `robot_radius_m`.
GridJudgement judge_grid(const OccupancyGrid& grid, const Pose2& world_from_map,
                         const sim::World& world, double robot_radius_m);

}  // namespace omninav::report
