#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "navigator/method.h"
#include "navigator/navigator.h"
#include "report/exploration_judge.h"
#include "sim/faults.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace omninav::report {

struct RunOptions {
  // The method the navigator's options were set for (apply_method); run.json records it.
  Method method = Method::kFull;
  NavigatorOptions navigator;
  std::optional<int> max_stops;  // unset: the world's max_stops
  uint64_t seed = 0;
  sim::RenderOptions render;  // the robot's camera images (sim/render_conditions.h: named presets)
  sim::FaultSpec faults;      // injected between the robot and the navigator (sim/faults.h)
  // Goal-directed (world frame, metres): success is reaching this goal, not any of the world's.
  // The navigator gets it in its map frame (anchored at the start pose). Unset: explore, and any
  // of the world's goals counts.
  std::optional<sim::Goal> goal;
  // A patrol: after `goal`, these in order (world frame); success is every one reached in order.
  std::vector<sim::Goal> patrol;
  // Explore to completion (NavigationTask::explore; not with a goal): the world's goals are not
  // looked at; the run ends when the navigator finds no frontier left, and succeeds when it did
  // with kExploredFreeShare of the reachable floor marked free (judged, RunResult::exploration).
  bool explore = false;
};

inline constexpr double kExploredFreeShare = 0.9;
inline constexpr double kSamePlaceM = 1.0;
// An accepted loop closure is right when its pose of the current stop in the earlier one is
// within these of the truth.
inline constexpr double kClosureRightM = 0.1;
inline constexpr double kClosureRightDeg = 1.0;

// The world's goal nearest to its start (straight-line distance); nullopt when it has none.
std::optional<sim::Goal> nearest_goal(const sim::World& world);

// The world as the judge sees a run toward `goal`: the same world with that goal only (success,
// SPL and the top view then mean that goal). Unset: the world as it is.
sim::World world_for_goal(const sim::World& world, const std::optional<sim::Goal>& goal);

// What the judge saw at one stop (truth), beside what the navigator estimated.
struct JudgedStop {
  StopRecord stop;
  Pose2 true_start, true_end;            // world frame
  Pose2 true_last_image;                 // where the stop's last image was taken (world frame)
  Pose2 estimated_start, estimated_end;  // the navigator's map frame placed at the true start
  double clearance_m = 0.0;              // at the end of the leg
  // The navigator's estimate of the stop's motion against the truth: position error in metres
  // (the turns before the leg included), heading error of the leg alone in degrees. `trusted` when
  // the navigator took the estimate as good (motion ok): such a leg is wrong when the error exceeds
  // kWrongLegPositionM + kWrongLegFraction of the leg, or kWrongLegHeadingDeg.
  double leg_position_error_m = 0.0, leg_heading_error_deg = 0.0;
  bool trusted = false;
  bool wrong() const;
};

constexpr double kWrongLegPositionM = 0.05;
constexpr double kWrongLegFraction = 0.05;
constexpr double kWrongLegHeadingDeg = 3.0;

// A fault the simulation injected (sim::FaultyRobot's log), the stop it struck and what the
// navigator did about it, in words for the report.
struct JudgedFault {
  sim::InjectedFault fault;
  int stop = -1;         // -1: after the last stop
  bool noticed = false;  // the navigator saw it (an image or odometry event, a bump)
  bool trusted = false;  // the stop's leg was trusted nonetheless
  bool wrong = false;    // ... and its estimate was wrong
  std::string response;
};

struct RunResult {
  std::string world;
  std::optional<sim::Goal> goal;  // the run's goal (RunOptions::goal), world frame
  std::vector<sim::Goal> patrol;  // ... and the patrol's waypoints after it (RunOptions::patrol)
  int goals_reached = 0;          // of the goal and the patrol, in order (truth)
  uint64_t seed = 0;
  bool success = false;
  bool collision = false;
  bool collision_with_person = false;  // the collision was with a person walking
  std::vector<JudgedStop> stops;
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;
  double final_position_drift_m = 0.0;
  double final_heading_drift_deg = 0.0;
  // The same for the chain alone, without the loop closures' corrections.
  double chained_position_drift_m = 0.0, chained_heading_drift_deg = 0.0;
  int loop_corrections = 0;  // closures that moved the estimate (the graph optimised)
  std::vector<JudgedFault> faults;
  int wrong_trusted_legs = 0;  // legs the navigator trusted whose estimate was wrong (JudgedStop)
  // Exploring to completion: what the navigator said at its last stop (no frontier left, the
  // frontiers left and given up, the free area of its grid) and the judge's look at its grid.
  struct Exploration {
    bool explored = false;
    int frontiers_left = 0, given_up = 0;
    double free_m2 = 0.0;
    GridJudgement judged;
  };
  std::optional<Exploration> exploration;
  // The loop-closure candidates the navigator found (StopRecord::loop_candidate) and, judged,
  // those whose two stops truly ended within kSamePlaceM of each other; the verified ones
  // accepted, and of those the ones whose pose is wrong (off the truth by more than
  // kClosureRightM or kClosureRightDeg), with the largest error of the accepted ones.
  int loop_candidates = 0, loop_candidates_true = 0;
  int loop_closures_accepted = 0, loop_closures_wrong = 0;
  double loop_closure_max_error_m = 0.0, loop_closure_max_error_deg = 0.0;
  // The navigator's map, placed in the world by the true start pose; its occupancy grid stays
  // in the map frame (a grid does not turn): `occupancy`, placed by `world_from_map`.
  EnvironmentMap map_world;
  Pose2 world_from_map;  // the true start pose, which anchors the navigator's map frame
  double wall_time_s = 0.0;
};

// The truth and the navigator's estimates around one Navigator::step, for the judge: poses before
// and after the step (truth in the world frame, estimates in the navigator's map frame) and the
// in-place rotation the step made, truly and by odometry.
struct StepObservation {
  StopRecord stop;
  Pose2 true_before, true_after;
  Pose2 true_last_image;  // where the stop's last image was taken (its leg's last)
  Pose2 estimate_before, estimate_after;
  double true_turned_rad = 0.0, odometry_turned_rad = 0.0;
};

// One stop judged: its leg's estimate against the truth (JudgedStop), the estimates placed in the
// world by `world_from_map` (the true start pose).
JudgedStop judge_stop(const StepObservation& step, const sim::World& world,
                      const Pose2& world_from_map);
// Appends a judged stop to the run: path length, clearance, wrong trusted legs.
void add_judged_stop(JudgedStop stop, RunResult* run);
// The map drift at the end: the navigator's final pose (world frame) against the true one.
void judge_final_pose(const Pose2& estimate, const Pose2& truth, RunResult* run);
// The faults of `log` matched to the stops that took their images, and what the navigator did.
std::vector<JudgedFault> judge_faults(const std::vector<sim::InjectedFault>& log,
                                      const std::vector<JudgedStop>& stops);

// Drives the simulated robot with the navigator until a goal (RunOptions::goal when set) is
// reached, a collision happens or the stops run out. `progress` (optional) is called after every
// stop. The navigator's options and the world's robot are checked once, before the first stop, by
// the Navigator (InputError).
RunResult run_simulation(
    const sim::World& world, const Calibration& calib, const RunOptions& options,
    const std::function<void(const JudgedStop&, int max_stops)>& progress = {});

}  // namespace omninav::report
