#pragma once

// Evidence drawn by hand for the grid tests (planner, frontiers): walls and floors as a look
// would report them.
#include <Eigen/Core>
#include <cmath>

#include "navigation/occupancy_grid.h"

namespace omninav::grid_drawing {

// Occupied cells along a straight wall from a to b.
inline void wall(GridEvidence* e, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * e->cell_m())));
  for (int k = 0; k <= n; ++k) e->occupied(a + (b - a) * (double(k) / n));
}
// Free floor over the rectangle [lo, hi].
inline void floor(GridEvidence* e, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  for (double y = lo.y(); y <= hi.y(); y += 0.5 * e->cell_m())
    e->free_ray({lo.x(), y}, {hi.x(), y});
}

}  // namespace omninav::grid_drawing
