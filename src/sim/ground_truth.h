#pragma once

#include <Eigen/Core>
#include <optional>

#include "sim/world.h"

namespace omninav::sim {

// Ground-truth geometry queries, for evaluation and reports only (never for perception).

// Distance along the unit direction `dir` from `origin` (world frame) to the first surface
// (floor, ceiling, wall, box); nullopt when the ray escapes.
std::optional<double> ray_depth(const World& world, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& dir);

// Distance from a world point to the nearest surface (floor, ceiling, walls, box faces).
double distance_to_surfaces(const World& world, const Eigen::Vector3d& p);

}  // namespace omninav::sim
