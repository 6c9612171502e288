#include "navigation/frontiers.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/grid_drawing.h"

namespace omninav {
namespace {

using grid_drawing::floor;
using grid_drawing::wall;

constexpr double kRadius = 0.25;

FrontierSearch search(const OccupancyGrid& grid, const Eigen::Vector2d& at,
                      const FrontierOptions& options = {},
                      const std::vector<Eigen::Vector2d>& given_up = {}) {
  return find_frontiers(grid, at, kRadius, GridPlannerOptions{}, options, std::nullopt, given_up);
}

// A stretch of a 2 m corridor from x = -1 to 3 seen whole, its two ends open into the unseen.
OccupancyGrid corridor_stretch() {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  floor(&e, {-1, -0.95}, {3, 0.95});
  wall(&e, {-1, -0.97}, {3, -0.97});
  wall(&e, {-1, 0.97}, {3, 0.97});
  grid.add(e);
  return grid;
}

// A stretch of a 2 m corridor seen from x = 0, its two ends open into the unseen: two frontiers
// across it, the nearer end's first; each as wide as the robot's centre can reach.
TEST(Frontiers, ACorridorsTwoOpenEndsNearerFirst) {
  const OccupancyGrid grid = corridor_stretch();
  const FrontierSearch s = search(grid, {0, 0});
  ASSERT_EQ(s.frontiers.size(), 2u);
  EXPECT_NEAR(s.frontiers[0].target.x(), -1.0, 0.1);
  EXPECT_NEAR(s.frontiers[1].target.x(), 3.0, 0.1);
  EXPECT_LT(s.frontiers[0].score, s.frontiers[1].score);
  for (const Frontier& f : s.frontiers) {
    // 2 m less the blocked strips along the walls (the radius and a cell each side).
    EXPECT_GT(f.length_m, 1.2);
    EXPECT_LT(f.length_m, 1.6);
    EXPECT_NEAR(f.path_cost_m, std::abs(f.target.x()), 0.3);
  }
  EXPECT_GT(s.reachable_free_m2, 4.0 * 1.2);
  EXPECT_LT(s.reachable_free_m2, 4.0 * 1.6);
}

// A closed room: nothing left to explore, and none is made up when its walls fade to unknown
// (they were observed).
TEST(Frontiers, AClosedRoomHasNoneEvenWhenItsWallsFade) {
  OccupancyGridOptions o;
  o.occupied_half_life_stops = 2;
  OccupancyGrid grid(o);
  GridEvidence e(grid.cell_m());
  floor(&e, {-1.5, -1.5}, {1.5, 1.5});
  wall(&e, {-1.52, -1.52}, {1.52, -1.52});
  wall(&e, {1.52, -1.52}, {1.52, 1.52});
  wall(&e, {1.52, 1.52}, {-1.52, 1.52});
  wall(&e, {-1.52, 1.52}, {-1.52, -1.52});
  grid.add(e);
  EXPECT_TRUE(search(grid, {0, 0}).frontiers.empty());
  EXPECT_GT(search(grid, {0, 0}).reachable_free_m2, 2.0 * 2.0);
  for (int i = 0; i < 20; ++i) grid.fade();
  ASSERT_TRUE(grid.cells(CellState::kOccupied).empty());  // the walls are unknown now ...
  EXPECT_TRUE(search(grid, {0, 0}).frontiers.empty());    // ... but were seen
}

// The room's other half seen through a gap narrower than the robot: its floor borders the
// unseen, but the robot cannot get there, so it is no frontier.
TEST(Frontiers, AFrontierBeyondAGapTooNarrowIsNotReachable) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  floor(&e, {-1.5, -1.5}, {4.0, 1.5});
  wall(&e, {-1.52, -1.52}, {1.52, -1.52});
  wall(&e, {-1.52, 1.52}, {1.52, 1.52});
  wall(&e, {-1.52, 1.52}, {-1.52, -1.52});
  wall(&e, {1.6, -1.52}, {1.6, -0.2});  // a gap of 0.4 m: the robot is 0.5 m wide
  wall(&e, {1.6, 0.2}, {1.6, 1.52});
  grid.add(e);
  EXPECT_TRUE(search(grid, {0, 0}).frontiers.empty());
  // The same floor with the gap 1.2 m wide: the far side's frontiers are reachable.
  OccupancyGrid open;
  GridEvidence o(open.cell_m());
  floor(&o, {-1.5, -1.5}, {4.0, 1.5});
  wall(&o, {-1.52, -1.52}, {1.52, -1.52});
  wall(&o, {-1.52, 1.52}, {1.52, 1.52});
  wall(&o, {-1.52, 1.52}, {-1.52, -1.52});
  wall(&o, {1.6, -1.52}, {1.6, -0.6});
  wall(&o, {1.6, 0.6}, {1.6, 1.52});
  open.add(o);
  const FrontierSearch s = search(open, {0, 0});
  ASSERT_FALSE(s.frontiers.empty());
  EXPECT_GT(s.frontiers[0].target.x(), 1.6);
}

// The gain: a short frontier near, a long one farther. Without gain the near one wins; with
// gain weighed high the long one does.
TEST(Frontiers, TheGainWeighsALongFrontierAgainstANearOne) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  // A 4 m wide hall from x = 0 to 3 (its far side open, 4 m of frontier at x = 3), and a 1 m
  // wide passage opening off its left side near the start (its end open 0.5 m of frontier away).
  floor(&e, {-0.5, -2.0}, {3.0, 2.0});
  wall(&e, {-0.52, -2.02}, {3.0, -2.02});
  wall(&e, {-0.52, 2.02}, {-0.52, -2.02});
  wall(&e, {-0.52, 2.02}, {-0.1, 2.02});
  wall(&e, {1.1, 2.02}, {3.0, 2.02});
  floor(&e, {-0.05, 2.0}, {1.1, 3.0});
  wall(&e, {-0.1, 2.02}, {-0.1, 3.0});
  wall(&e, {1.1, 2.02}, {1.1, 3.0});
  grid.add(e);
  FrontierOptions nearest;
  nearest.gain_weight = 0.0;
  const FrontierSearch near = search(grid, {0.5, 1.5}, nearest);
  ASSERT_EQ(near.frontiers.size(), 2u);
  EXPECT_GT(near.frontiers[0].target.y(), 2.5);  // the passage's end
  FrontierOptions gain;
  gain.gain_weight = 2.0;
  const FrontierSearch far = search(grid, {0.5, 1.5}, gain);
  ASSERT_EQ(far.frontiers.size(), 2u);
  EXPECT_NEAR(far.frontiers[0].target.x(), 3.0, 0.1);  // the hall's far side
  EXPECT_GT(far.frontiers[0].length_m, 3.0);
}

// A frontier near one given up is not headed for, and is counted.
TEST(Frontiers, AGivenUpFrontierIsSkipped) {
  const OccupancyGrid grid = corridor_stretch();
  const FrontierSearch s = search(grid, {0, 0}, {}, {Eigen::Vector2d(-1.0, 0.1)});
  ASSERT_EQ(s.frontiers.size(), 1u);
  EXPECT_NEAR(s.frontiers[0].target.x(), 3.0, 0.1);
  EXPECT_EQ(s.given_up_skipped, 1);
}

Frontier at(double x, double cost) {
  Frontier f;
  f.target = {x, 0.0};
  f.path_cost_m = cost;
  return f;
}

// Progress: a frontier that recedes as the robot comes nearer (a corridor's end seen farther at
// each stop, its path no shorter) is not given up; one that stays where it is with its path no
// shorter (a closed door seen as floor) is, after patience_stops.
TEST(Frontiers, AFrontierWithoutProgressIsGivenUpARecedingOneIsNot) {
  FrontierOptions o;
  FrontierProgress receding(o);
  for (int stop = 0; stop < 20; ++stop) EXPECT_FALSE(receding.head_for(at(3.0 + 1.25 * stop, 3.0)));
  EXPECT_TRUE(receding.given_up().empty());
  FrontierProgress stuck(o);
  int given_up_at = -1;
  for (int stop = 0; stop < 20 && given_up_at < 0; ++stop)
    if (stuck.head_for(at(5.0, 2.0 - 0.05 * stop))) given_up_at = stop;
  EXPECT_EQ(given_up_at, o.patience_stops);
  ASSERT_EQ(stuck.given_up().size(), 1u);
  EXPECT_FALSE(stuck.target().has_value());
  // Swinging between a frontier it cannot reach and another does not reset the first's count.
  FrontierProgress swinging(o);
  int swings = 0;
  while (swings < 20 && swinging.given_up().empty()) {
    swinging.head_for(at(swings % 2 ? 5.0 : -3.0, 2.0));
    ++swings;
  }
  ASSERT_EQ(swinging.given_up().size(), 1u);
  EXPECT_LE(swings, 2 * o.patience_stops + 2);
  // Coming nearer counts as progress.
  FrontierProgress nearing(o);
  for (int stop = 0; stop < 6; ++stop) EXPECT_FALSE(nearing.head_for(at(5.0, 5.0 - 0.5 * stop)));
}

}  // namespace
}  // namespace omninav
