#include "report/sim_run.h"

#include <gtest/gtest.h>

#include <iostream>

#include "sim/world_io.h"

namespace omninav::sim {
namespace {

// The closed loop on the default corridor: images, calibration and odometry only on the
// navigator's side; the simulator judges.
RunResult run_seed_1(const World& world) {
  RunOptions options;
  options.seed = 1;
  const RunResult run = run_simulation(world, load_calibration("default"), options);
  std::cout << world.name << " seed 1: " << (run.success ? "success" : "failure") << ", "
            << run.stops.size() << " stops, min clearance " << run.min_clearance_m
            << " m, drift " << run.final_position_drift_m << " m, " << run.wall_time_s << " s\n";
  return run;
}

TEST(SimRun, Corridor20mReachesTheGoal) {
  const World world = load_world("corridor_20m");
  const RunResult run = run_seed_1(world);
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_LE(run.stops.size(), 20u);
  EXPECT_GT(run.min_clearance_m, world.robot_radius_m);
  EXPECT_LT(run.final_position_drift_m, 0.3);
  EXPECT_FALSE(run.map_world.edge_points.empty());
}

// The L-shaped corner of seed 000 Fig. 14: the robot must find the turn (the branch to the right)
// and pass the closed doors beside the way without turning into them.
TEST(SimRun, CornerTurnsIntoTheBranchAndReachesTheGoal) {
  const World world = load_world("corner");
  const RunResult run = run_seed_1(world);
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_LE(run.stops.size(), 12u);
  EXPECT_GT(run.min_clearance_m, world.robot_radius_m);
  EXPECT_LT(run.final_position_drift_m, 0.3);
  // The map holds the floor boundary of every stop where the motion was estimated.
  EXPECT_FALSE(run.map_world.floor_boundary.empty());
  EXPECT_EQ(run.map_world.floor_boundary.size(), run.map_world.floor_boundary_stop.size());
}

}  // namespace
}  // namespace omninav::sim
