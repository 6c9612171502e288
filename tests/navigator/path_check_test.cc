#include "navigator/path_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.h"

namespace omninav {
namespace {

// A wall across the way (map frame: x = 2.0, y from -1 to 1) marked occupied by `looks` looks.
OccupancyGrid grid_with_wall(int looks) {
  OccupancyGrid grid;
  for (int k = 0; k < looks; ++k) {
    GridEvidence evidence(grid.cell_m());
    for (double y = -1.0; y <= 1.0; y += 0.025) evidence.occupied(Eigen::Vector2d(2.0, y));
    grid.add(evidence);
  }
  return grid;
}

// The obstacle layer of the look before the leg: the cells earlier looks held occupied come back
// in the robot frame, and a path the image shows free is blocked by them.
TEST(GridObstacles, EarlierLooksWallBlocksAPathTheImageShowsFree) {
  const OccupancyGrid grid = grid_with_wall(2);
  // The robot 1 m before the wall, turned to face it from the side it came: map heading 0.
  const Pose2 pose{Eigen::Vector2d(1.0, 0.0), 0.0};
  const std::vector<Eigen::Vector2d> points = grid_obstacles(grid, pose, 1.8, 2.5);
  ASSERT_FALSE(points.empty());
  for (const Eigen::Vector2d& p : points) {
    EXPECT_NEAR(p.x(), 1.0, grid.cell_m());  // 1 m ahead, in the robot frame
    EXPECT_LE(p.norm(), 1.8);
  }
  FloorBoundary open;  // the image shows nothing: unseen everywhere
  open.bin_rad = kRadPerDeg;
  open.distance_m.assign(360, -1.0);
  const std::vector<double> far(360, 4.0);
  const PathView with_grid{open, far, points, 3};
  EXPECT_FALSE(path_free(with_grid, 0.0, 1.5, 0.3));
  EXPECT_TRUE(path_free(PathView{open, far, {}, 3}, 0.0, 1.5, 0.3));
  // Turned away from it (map heading 90 deg): the wall is to the robot's right, the path free.
  const Pose2 turned{Eigen::Vector2d(1.0, 0.0), M_PI_2};
  const PathView beside{open, far, grid_obstacles(grid, turned, 1.8, 2.5), 3};
  EXPECT_FALSE(beside.points.empty());
  EXPECT_TRUE(path_free(beside, 0.0, 1.5, 0.3));
}

// One look's hit is not enough (log-odds 1.4): a spurious foot does not block; out of reach
// neither.
TEST(GridObstacles, OneHitOrFarCellsAreNotObstacles) {
  EXPECT_TRUE(grid_obstacles(grid_with_wall(1), Pose2{}, 3.0, 2.5).empty());
  EXPECT_TRUE(grid_obstacles(grid_with_wall(2), Pose2{}, 1.8, 2.5).empty());  // 2 m off
  EXPECT_FALSE(grid_obstacles(grid_with_wall(2), Pose2{}, 2.1, 2.5).empty());
  EXPECT_TRUE(grid_obstacles(OccupancyGrid{}, Pose2{}, 3.0, 2.5).empty());
}

}  // namespace
}  // namespace omninav
