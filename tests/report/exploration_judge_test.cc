#include "report/exploration_judge.h"

#include <gtest/gtest.h>

#include "sim/world_io.h"

namespace omninav::report {
namespace {

// corridor_20m: 1.8 m wide from y = -1 to 21, the start at the origin heading +y, so that the map
// frame's x is the world's y and its y the world's -x.
TEST(ExplorationJudge, TheFreeShareIsTheReachableFloorTheGridMarksFree) {
  const sim::World world = sim::load_world("corridor_20m");
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  for (double y = -0.9; y <= 0.9; y += 0.02) e.free_ray({-1.0, y}, {10.0, y});  // half its length
  grid.add(e);
  const GridJudgement j = judge_grid(grid, world.start, world, world.robot_radius_m);
  EXPECT_NEAR(j.reachable_floor_m2, (1.8 - 2 * kNearObstacleM) * (22.0 - 2 * kNearObstacleM), 0.4);
  EXPECT_NEAR(j.free_share, 11.0 / 22.0, 0.02);
  EXPECT_EQ(j.occupied_cells, 0);
  // The same grid laid across the corridor (a map placed by the wrong heading) covers little.
  const Pose2 turned{world.start.position_m, 0.0};
  EXPECT_LT(judge_grid(grid, turned, world, world.robot_radius_m).free_share, 0.1);
}

TEST(ExplorationJudge, OccupiedCellsAreJudgedByTheirDistanceToAWall) {
  const sim::World world = sim::load_world("corridor_20m");
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  for (int k = 0; k < 100; ++k) {
    e.occupied({0.05 + 0.1 * k, 0.9});  // on the wall at world x = -0.9
    e.occupied({0.05 + 0.1 * k, 0.0});  // in the corridor's middle
  }
  grid.add(e);
  const GridJudgement j = judge_grid(grid, world.start, world, world.robot_radius_m);
  EXPECT_EQ(j.occupied_cells, 200);
  EXPECT_NEAR(j.occupied_near_obstacle_share, 0.5, 0.01);
  EXPECT_DOUBLE_EQ(j.free_share, 0.0);
}

}  // namespace
}  // namespace omninav::report
