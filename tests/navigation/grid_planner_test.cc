#include "navigation/grid_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/grid_drawing.h"

namespace omninav {
namespace {

using grid_drawing::floor;
using grid_drawing::wall;
double clearance(const OccupancyGrid& grid, const Eigen::Vector2d& p) {
  double c = 1e9;
  for (const Eigen::Vector2i& o : grid.cells(CellState::kOccupied))
    c = std::min(c, (grid.centre(o) - p).norm());
  return c;
}

constexpr double kRadius = 0.25;

// A wall across the way with a gap at its top end: the plan goes through the gap, keeping the
// robot's radius from the wall, and is longer than the straight line.
TEST(GridPlanner, GoesRoundAWallThroughItsGap) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());  // the floor seen on either side of the wall
  floor(&e, {-1, -3}, {2.4, 3});
  floor(&e, {2.6, -3}, {6, 3});
  floor(&e, {2.3, 1.9}, {2.7, 3});
  wall(&e, {2.5, -3.0}, {2.5, 1.8});
  grid.add(e);
  const auto plan = plan_on_grid(grid, {0, 0}, {5, 0}, 0.3, kRadius, GridPlannerOptions{});
  ASSERT_TRUE(plan.has_value());
  EXPECT_LE((plan->points.back() - Eigen::Vector2d(5, 0)).norm(), 0.3 + grid.cell_m());
  bool through_gap = false;
  for (const Eigen::Vector2d& p : plan->points) {
    EXPECT_GE(clearance(grid, p), kRadius - 1e-9) << p.transpose();
    if (std::abs(p.x() - 2.5) < grid.cell_m()) through_gap = p.y() > 1.8;
  }
  EXPECT_TRUE(through_gap);
  // At least the two straight lines by the gap's end, the robot's radius past it.
  EXPECT_GT(plan->length_m, 2 * std::hypot(2.5, 1.8 + kRadius) - 0.3);
  EXPECT_EQ(plan->unknown_cells, 0);
  // Its first straight stretch heads up toward the gap, not straight at the wall.
  const Eigen::Vector2d end = first_stretch_end(*plan, Eigen::Vector2d::Zero(), 1.25);
  EXPECT_GT(end.y(), 0.3);
  EXPECT_LE((end - Eigen::Vector2d(0, 0)).norm(), 1.25 + grid.cell_m());
}

// Nothing seen: the plan is the straight line through the unknown.
TEST(GridPlanner, PlansOptimisticallyThroughTheUnknown) {
  OccupancyGrid grid;
  const auto plan = plan_on_grid(grid, {0, 0}, {8, 6}, 0.5, kRadius, GridPlannerOptions{});
  ASSERT_TRUE(plan.has_value());
  // The grid's 8 directions make it up to 8 % longer than the straight line ...
  EXPECT_GT(plan->length_m, 10.0 - 0.5 - 0.1);
  EXPECT_LT(plan->length_m, 1.09 * (10.0 - 0.5));
  EXPECT_GT(plan->unknown_cells, 100);
  // ... and its first stretch is smoothed to the straight line's bearing, leg_length long.
  const Eigen::Vector2d end = first_stretch_end(*plan, Eigen::Vector2d::Zero(), 1.25);
  EXPECT_NEAR(std::atan2(end.y(), end.x()), std::atan2(6.0, 8.0), 0.03);
  EXPECT_NEAR(end.norm(), 1.25, grid.cell_m());
}

// A closed room: no plan gets out of it, and that is said (nullopt), not a path through a wall.
TEST(GridPlanner, NoPathOutOfAClosedRoom) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  floor(&e, {-1.5, -1.5}, {1.5, 1.5});
  wall(&e, {-1.6, -1.6}, {1.6, -1.6});
  wall(&e, {1.6, -1.6}, {1.6, 1.6});
  wall(&e, {1.6, 1.6}, {-1.6, 1.6});
  wall(&e, {-1.6, 1.6}, {-1.6, -1.6});
  grid.add(e);
  EXPECT_FALSE(plan_on_grid(grid, {0, 0}, {6, 0}, 0.5, kRadius, GridPlannerOptions{}));
  // A door in the right wall, 0.8 m wide: the plan leaves by it.
  OccupancyGrid with_door;
  GridEvidence d(with_door.cell_m());
  floor(&d, {-1.5, -1.5}, {1.5, 1.5});
  wall(&d, {-1.6, -1.6}, {1.6, -1.6});
  wall(&d, {1.6, -1.6}, {1.6, -0.4});
  wall(&d, {1.6, 0.4}, {1.6, 1.6});
  wall(&d, {1.6, 1.6}, {-1.6, 1.6});
  wall(&d, {-1.6, 1.6}, {-1.6, -1.6});
  with_door.add(d);
  const auto plan = plan_on_grid(with_door, {-1, 1}, {6, 0}, 0.5, kRadius, GridPlannerOptions{});
  ASSERT_TRUE(plan.has_value());
  for (const Eigen::Vector2d& p : plan->points) {
    if (std::abs(p.x() - 1.6) < with_door.cell_m())
      EXPECT_LT(std::abs(p.y()), 0.4 - kRadius + 0.05);
  }
}

// Seen free floor is cheaper than the unknown: between a known way round and an unknown straight
// line of about the same length, the plan keeps to the known floor when unknown cells cost more.
TEST(GridPlanner, UnknownCellsCostMore) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  floor(&e, {-0.5, 0.5}, {6.5, 1.5});  // a known lane 1 m to the left
  grid.add(e);
  GridPlannerOptions dear;
  dear.unknown_cost = 3.0;
  dear.near_cost = 0.0;
  const auto known = plan_on_grid(grid, {0, 1}, {6, 1}, 0.3, kRadius, dear);
  ASSERT_TRUE(known.has_value());
  EXPECT_EQ(known->unknown_cells, 0);
  const auto from_below = plan_on_grid(grid, {0, -1}, {6, -1}, 0.3, kRadius, dear);
  ASSERT_TRUE(from_below.has_value());
  EXPECT_GT(from_below->unknown_cells, 0);  // the lane is 2 m off: the straight line wins
}

// The robot stands within its radius of a wall (its map placed the wall a little near): it
// still gets a plan away from it rather than none.
TEST(GridPlanner, AStartNextToAWallStillPlans) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  floor(&e, {-1, -1}, {5, 1});
  wall(&e, {-1, 0.15}, {5, 0.15});
  grid.add(e);
  const auto plan = plan_on_grid(grid, {0, 0}, {4, -0.5}, 0.3, kRadius, GridPlannerOptions{});
  ASSERT_TRUE(plan.has_value());
  EXPECT_LT(plan->points.back().y(), 0.0);
}

}  // namespace
}  // namespace omninav
