#include "report/sim_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

#include "report/evaluation.h"
#include "report/run_outputs.h"
#include "sim/world_io.h"

namespace omninav::report {
namespace {

// The closed loop on the default corridor: images, calibration and odometry only on the
// navigator's side; the simulator judges.
RunResult run_seed_1(const sim::World& world, const std::string& calib = "default") {
  RunOptions options;
  options.seed = 1;
  const RunResult run = run_simulation(world, load_calibration(calib), options);
  std::cout << world.name << " with " << calib
            << ", seed 1: " << (run.success ? "success" : "failure") << ", " << run.stops.size()
            << " stops, min clearance " << run.min_clearance_m << " m, drift "
            << run.final_position_drift_m << " m, " << run.wall_time_s << " s\n";
  return run;
}

TEST(SimRun, Corridor20mReachesTheGoal) {
  const sim::World world = sim::load_world("corridor_20m");
  const RunResult run = run_seed_1(world);
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_LE(run.stops.size(), 20u);
  EXPECT_GT(run.min_clearance_m, world.robot_radius_m);
  EXPECT_LT(run.final_position_drift_m, 0.3);
  EXPECT_FALSE(run.map_world.edges.empty());
  // The map is fused into voxels: the walls, seen from every stop, are kept once.
  const auto fused = [](const FusedCloud& cloud) {
    size_t n = 0;
    for (int c : cloud.counts()) n += c;
    return n;
  };
  std::cout << "map: " << run.map_world.edges.size() << " edge voxels of "
            << fused(run.map_world.edges) << " points, " << run.map_world.planes.size()
            << " plane voxels of " << fused(run.map_world.planes) << "\n";
  EXPECT_GT(fused(run.map_world.planes), 3 * run.map_world.planes.size());
  EXPECT_GT(fused(run.map_world.edges), run.map_world.edges.size());
  // map.ply holds one vertex per voxel, each with its stop and count.
  const std::string ply = map_ply(run);
  const size_t vertices = run.map_world.edges.size() + run.map_world.planes.size();
  EXPECT_NE(ply.find("element vertex " + std::to_string(vertices) + "\n"), std::string::npos);
  const size_t body = ply.find("end_header\n") + std::string("end_header\n").size();
  EXPECT_EQ(static_cast<size_t>(std::count(ply.begin() + body, ply.end(), '\n')), vertices);
  // run.json keeps each stop's whole decision: the sectors' counts add up to the points in range
  // (so that a closed mouth can be told from the report).
  const RunOptions default_options;  // (a temporary here trips GCC 12's -Wmaybe-uninitialized)
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, default_options));
  int with_sectors = 0;
  for (const auto& stop : doc["per_stop"]) {
    const auto& d = stop["decision"];
    if (d["sectors"].empty()) continue;
    ++with_sectors;
    int sum = 0;
    for (const auto& sector : d["sectors"]) sum += sector["count"].get<int>();
    EXPECT_EQ(sum, d["points_in_range"].get<int>());
  }
  EXPECT_GT(with_sectors, 0);
}

// The L-shaped corner of [Textureless-Nav] Fig. 14: the robot must find the turn (the branch to the
// right) and pass the closed doors beside the way without turning into them.
TEST(SimRun, CornerTurnsIntoTheBranchAndReachesTheGoal) {
  const sim::World world = sim::load_world("corner");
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

// Goal-directed (--goal world): the corner's goal, given to the navigator in its map frame, is
// reached along a near-shortest path (measured: SPL 0.904 at seed 0, 0.890 at seed 1), the
// turns chosen by the goal rule; run.json names the goal.
TEST(SimRun, CornerGoalWorldReachedWithSplAbove0_9) {
  const sim::World world = sim::load_world("corner");
  RunOptions options;
  options.seed = 0;
  options.goal = nearest_goal(world);
  ASSERT_TRUE(options.goal);
  const RunResult run = run_simulation(world, load_calibration("default"), options);
  const EvalRecord r = judge_run(world, EvalConfig{}, run, 10.0);
  std::cout << "corner --goal world, seed 0: " << (run.success ? "success" : "failure") << ", "
            << run.stops.size() << " stops, path " << run.path_length_m << " m, SPL " << r.spl
            << ", " << run.wall_time_s << " s\n";
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_GE(r.spl, 0.9);
  // The turns follow the plan on the occupancy grid (the plan rule, or the goal rule along it).
  int by_goal = 0;
  for (const JudgedStop& s : run.stops)
    by_goal += s.stop.decided_by == "goal" || s.stop.decided_by == "plan";
  EXPECT_GE(by_goal, static_cast<int>(run.stops.size()) / 2);
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, options));
  EXPECT_NEAR(doc["goal"]["x"].get<double>(), options.goal->position.x(), 1e-12);
  EXPECT_FALSE(doc["per_stop"][0]["plan"].is_null());
  EXPECT_EQ(doc["goals_reached"], 1);
}

// A patrol: the goal 6 m up the corridor, then one 3 m up. The robot passes the second on its way
// to the first; that does not count (the judge takes them in order), so it must come back.
TEST(SimRun, APatrolReachesItsGoalsInOrder) {
  const sim::World world = sim::load_world("corridor_20m");
  RunOptions options;
  options.seed = 0;
  options.max_stops = 14;
  options.goal = sim::Goal{{0.0, 6.0}, 0.6};
  options.patrol = {sim::Goal{{0.0, 3.0}, 0.6}};
  const RunResult run = run_simulation(world, load_calibration("default"), options);
  std::cout << "corridor_20m patrol (0,6) then (0,3): " << run.goals_reached << " reached, "
            << run.stops.size() << " stops, path " << run.path_length_m << " m\n";
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_EQ(run.goals_reached, 2);
  // There and back: into the first goal's disk (y >= 5.4), then into the second's (y <= 3.6).
  EXPECT_GT(run.path_length_m, (6.0 - 0.6) + (6.0 - 0.6) - (3.0 + 0.6) - 0.05);
  EXPECT_EQ(run.stops.front().stop.goal_index, 0);  // the first leg does not get there
  EXPECT_EQ(run.stops.back().stop.goal_index, 1);
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, options));
  ASSERT_EQ(doc["patrol"].size(), 1u);
  EXPECT_EQ(doc["goals_reached"], 2);
  // The same patrol with too few stops to come back: the first goal only, not a success.
  options.max_stops = 5;
  const RunResult short_run = run_simulation(world, load_calibration("default"), options);
  EXPECT_FALSE(short_run.success);
  EXPECT_EQ(short_run.goals_reached, 1);
}

// Out and back up the ring's west corridor: back near the start the place is recognised and
// verified, the closure is right (judged), and the estimate it corrects ends nearer the truth than
// the chain alone.
TEST(SimRun, OutAndBackClosesTheLoop) {
  sim::World world = sim::load_world("ring");
  world.start.position_m = {-7.0, -3.5};
  world.start.heading_rad = M_PI / 2.0;
  RunOptions options;
  options.seed = 0;
  options.max_stops = 30;
  options.goal = sim::Goal{{-7.0, 2.0}, 0.75};
  options.patrol = {sim::Goal{{-7.0, -3.5}, 0.75}};
  const RunResult run = run_simulation(world, load_calibration("default"), options);
  std::cout << "ring out and back: " << run.stops.size() << " stops, " << run.loop_candidates
            << " candidates, " << run.loop_closures_accepted << " accepted, "
            << run.loop_corrections << " corrections; drift " << run.final_position_drift_m
            << " m against the chain's " << run.chained_position_drift_m << " m\n";
  EXPECT_TRUE(run.success);
  EXPECT_GE(run.loop_closures_accepted, 1);
  EXPECT_EQ(run.loop_closures_wrong, 0);
  EXPECT_GE(run.loop_corrections, 1);
  EXPECT_LT(run.final_position_drift_m, 0.5 * run.chained_position_drift_m);
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, options));
  EXPECT_EQ(doc["loop_closures"]["accepted"], run.loop_closures_accepted);
  options.navigator.pose_graph.enabled = false;  // the same run without closing: the chain's
  const RunResult open = run_simulation(world, load_calibration("default"), options);
  EXPECT_EQ(open.loop_corrections, 0);
  EXPECT_NEAR(open.final_position_drift_m, open.chained_position_drift_m, 1e-9);
}

// Exploring to completion: the corner's two legs explored, no frontier left, the judge finding
// 90 % of the reachable floor free; the world's goal is not what ends the run. With too few
// stops the same run is not explored and says so.
TEST(SimRun, ExploresTheCornerToCompletion) {
  const sim::World world = sim::load_world("corner");
  RunOptions options;
  options.seed = 1;
  options.max_stops = 30;
  options.explore = true;
  const RunResult run = run_simulation(world, load_calibration("default"), options);
  ASSERT_TRUE(run.exploration.has_value());
  std::cout << "corner explored: " << run.exploration->explored << " in " << run.stops.size()
            << " stops, path " << run.path_length_m << " m, "
            << 100 * run.exploration->judged.free_share << " % of "
            << run.exploration->judged.reachable_floor_m2 << " m^2 free, occupied near a wall "
            << 100 * run.exploration->judged.occupied_near_obstacle_share << " %\n";
  EXPECT_TRUE(run.exploration->explored);
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_EQ(run.wrong_trusted_legs, 0);
  EXPECT_GE(run.exploration->judged.free_share, kExploredFreeShare);
  EXPECT_EQ(run.exploration->frontiers_left, 0);
  // The second leg was driven into: the robot went round the corner (x > 3 m).
  double farthest_x = 0.0;
  for (const JudgedStop& s : run.stops)
    farthest_x = std::max(farthest_x, s.true_end.position_m.x());
  EXPECT_GT(farthest_x, 3.0);
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, options));
  EXPECT_TRUE(doc["exploration"]["explored"].get<bool>());
  options.max_stops = 3;
  const RunResult short_run = run_simulation(world, load_calibration("default"), options);
  ASSERT_TRUE(short_run.exploration.has_value());
  EXPECT_FALSE(short_run.exploration->explored);
  EXPECT_FALSE(short_run.success);
  EXPECT_GT(short_run.exploration->frontiers_left, 0);
  EXPECT_LT(short_run.exploration->judged.free_share, kExploredFreeShare);
}

// The papers' method alone (--method seeds) runs the closed loop with every extension off: no stop
// is decided by an extension's rule (floor boundary alone, path check, early stop), nothing looks
// before a leg or refutes a floor triangle, and run.json says so. (Its outcome is what eval
// measures; on this corridor it drifts toward a wall it does not see.)
TEST(SimRun, SeedsMethodRunsWithoutTheExtensions) {
  RunOptions options =
      run_options_for({DecisionStrategy::kSectors, 2.0, Method::kSeeds}, /*seed=*/0);
  options.max_stops = 3;
  const RunResult run =
      run_simulation(sim::load_world("corridor_20m"), load_calibration("default"), options);
  ASSERT_GE(run.stops.size(), 2u);
  for (const JudgedStop& s : run.stops) {
    EXPECT_TRUE(s.stop.decided_by == "planes" || s.stop.decided_by == "fixed_turn")
        << s.stop.decided_by;
    EXPECT_EQ(s.stop.path_checks, 0);
    EXPECT_FALSE(s.stop.early_stop);
    EXPECT_EQ(s.stop.floor_triangles_refuted, 0);
  }
  EXPECT_EQ(run.stops[0].stop.motion_status, MotionStatus::kOk);
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, options));
  EXPECT_EQ(doc["options"]["method"], "seeds");
  EXPECT_EQ(doc["options"]["pipeline"]["motion"]["solver"], "8point");
  EXPECT_EQ(doc["options"]["pipeline"]["floor_boundary_in_decision"], false);
  EXPECT_EQ(doc["options"]["heading_rules"].size(), 3u);
  // Fig. 16's chart draws run.json's per-stop counts; a trusted leg measures some.
  const BarChart chart = floor_boundary_edge_points_chart(run);
  ASSERT_EQ(chart.values.size(), run.stops.size());
  for (size_t i = 0; i < run.stops.size(); ++i) {
    EXPECT_EQ(doc["per_stop"][i]["floor_boundary_edge_points"].get<int>(), chart.values[i]);
  }
  EXPECT_GT(chart.values[0], 0.0);
}

RunResult run_with_faults(const std::string& spec, int stops) {
  RunOptions options;
  options.seed = 3;
  options.max_stops = stops;
  options.faults = sim::parse_fault_spec(spec, "faults");
  return run_simulation(sim::load_world("corridor_20m"), load_calibration("default"), options);
}

// Every leg slips (the robot drives half of what odometry says): the points sink below the floor
// and the navigator trusts none of those legs; never a wrong leg taken as good.
TEST(SimRunFaults, SlippingLegsAreNeverTrusted) {
  const RunResult run = run_with_faults("slip=1", 3);
  ASSERT_EQ(run.stops.size(), 3u);
  EXPECT_FALSE(run.collision);
  EXPECT_EQ(run.wrong_trusted_legs, 0);
  int slips = 0;
  for (const JudgedFault& f : run.faults) {
    if (f.fault.kind != sim::FaultKind::kSlip) continue;
    ++slips;
    EXPECT_FALSE(f.trusted) << f.response;
  }
  EXPECT_GE(slips, 1);
  for (const JudgedStop& s : run.stops) {
    if (s.stop.odometry_distance_m > 0.0) {
      EXPECT_EQ(s.stop.motion_status, MotionStatus::kPointsBelowFloor);
    }
  }
}

// Missing, black and frozen images are all noticed and retaken; the legs stay right; run.json
// lists every fault with the navigator's response.
TEST(SimRunFaults, BadImagesAreNoticedAndRetaken) {
  const RunResult run = run_with_faults("drop=0.15,black=0.1,freeze=0.15", 3);
  EXPECT_FALSE(run.collision);
  EXPECT_EQ(run.wrong_trusted_legs, 0);
  ASSERT_GE(run.faults.size(), 3u);
  for (const JudgedFault& f : run.faults) {
    EXPECT_TRUE(f.noticed) << to_string(f.fault.kind) << " at image " << f.fault.capture;
  }
  int trusted = 0;
  for (const JudgedStop& s : run.stops) trusted += s.trusted;
  EXPECT_GE(trusted, 2);
  const RunOptions default_options;  // (a temporary here trips GCC 12's -Wmaybe-uninitialized)
  const nlohmann::json doc = nlohmann::json::parse(run_json(run, default_options));
  EXPECT_EQ(doc["faults"]["injected"].size(), run.faults.size());
  EXPECT_NE(doc["faults"]["injected"][0]["response"].get<std::string>().find("retaken"),
            std::string::npos);
}

// Every camera drives: the renderer draws the user's own camera model and the
// navigator runs on it with the same defaults. A 1280x960 Mei camera with distortion and a
// 1024x768 OCamCalib camera with another field of view (calib/*.yaml), one world each (each
// camera also passes the leg-motion gate on both worlds: LegMotionGate.GoodLegsOfOtherCamerasPass).
class OtherCameras : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(OtherCameras, ReachTheGoal) {
  const auto [world_name, calib] = GetParam();
  const sim::World world = sim::load_world(world_name);
  const RunResult run = run_seed_1(world, calib);
  EXPECT_TRUE(run.success);
  EXPECT_FALSE(run.collision);
  EXPECT_GT(run.min_clearance_m, world.robot_radius_m);
  EXPECT_LT(run.final_position_drift_m, 0.3);
}

INSTANTIATE_TEST_SUITE_P(SimRun, OtherCameras,
                         ::testing::Values(std::make_tuple("corridor_20m", "ocam_1024x768"),
                                           std::make_tuple("corner", "mei_1280x960")),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param)) + "_" +
                                  std::get<1>(param_info.param);
                         });

}  // namespace
}  // namespace omninav::report
