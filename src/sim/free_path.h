#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sim/world.h"

namespace omninav::sim {

// Length (m) of the shortest path for the robot's centre from `start` to the nearest point of any
// goal region of `world` (a point within a goal's radius of its centre) that keeps a clearance of
// at least `robot_radius_m` from every wall and box side (sim::obstacle_segments). nullopt when
// the start disk collides, the world has no goals, or no goal is reachable. 0 when the start is
// inside a goal. This is the shortest-path length l_i of SPL (Anderson et al. 2018, "On
// Evaluation of Embodied Navigation Agents", Eq. 1).
//
// Method: A* on a `cell_m` grid over the floor plan's bounds (padded by the robot radius) with
// 16-connectivity, then greedy string pulling with exact segment-clearance tests, then the last
// leg is cut where it enters the goal disk. A grid cell is free when its centre has clearance
// >= sqrt(r^2 + (l/2)^2), l = sqrt(5) * cell_m the longest grid step; this margin makes every
// grid step, hence the whole returned path, keep clearance >= r exactly (a step between two such
// centres cannot come closer than r to any obstacle point), at the price of narrowing passages
// by 2 * 0.006 m at 5 cm cells and r = 0.25 m.
//
// Accuracy: the result is the length of a valid path, so it is never below the true shortest
// length. It exceeds it by the 16-connected grid's bias (at most 2.75 %, before string pulling)
// only where pulling cannot straighten the grid path; measured on open straight lines and around
// an L corner (tests/sim/world_generator_test.cc) it is within 0.5 % of the analytic value.
// Passages narrower than about 2 * r + 2 * cell_m may be reported closed.
//
// Cost: clearance is evaluated lazily, only for cells A* touches, against all obstacle segments;
// a 30 m x 3 m corridor at 5 cm takes about 1 ms (Release). Throws InputError when cell_m or
// robot_radius_m is not positive or the grid would exceed 8 million cells.
std::optional<double> shortest_free_path_m(const World& world, const Eigen::Vector2d& start,
                                           double robot_radius_m, double cell_m = 0.05);

// Whether the straight segment a-b keeps clearance >= radius_m from every segment in `obstacles`
// (exact: segment-to-segment distances).
bool segment_is_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const std::vector<Segment2>& obstacles, double radius_m);

}  // namespace omninav::sim
