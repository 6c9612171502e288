#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/rigid3.h"
#include "motion/leg_motion.h"
#include "navigation/heading_decision.h"
#include "navigator/place_memory.h"
#include "navigator/stop_snapshot.h"

namespace omninav {

// An image the navigator found unusable (image_problem) and what it did: retook it (the robot
// stands where the image was taken) or, after kMaxRetakes, went on without a good one.
struct ImageEvent {
  int capture = 0;  // the navigator's image count, 1-based
  ImageProblem problem = ImageProblem::kMissing;
  bool retaken = false;
  const char* action() const { return retaken ? "retaken" : "went on without a good image"; }
};

// An odometry reading the navigator did not believe: a step longer than the wheels can drive
// (kMaxOdometryStepRatio of the step commanded) or backwards on a forward leg. It reads again;
// `reread_ok` says whether a believable reading came.
struct OdometryEvent {
  int capture = 0;      // the image the reading belongs to
  double step_m = 0.0;  // the disbelieved step
  double commanded_m = 0.0;
  bool reread_ok = false;
  const char* action() const { return reread_ok ? "read again" : "no believable reading"; }
};

// The fixed turn's rule name (navigator/rules/fixed_turn_rule.cc): a turn by
// NavigatorOptions::turn_step_deg to look again, when no rule chose another.
inline constexpr std::string_view kFixedTurnRule = "fixed_turn";

// One stop of the loop: the leg just driven and what was decided at its end. Poses are the
// navigator's estimates in its map frame (the start pose is the origin, x forward), never truth.
struct StopRecord {
  int index = 0;
  Pose2 start_estimate;  // where the leg began
  Pose2 end_estimate;    // where it ended (before the turn)
  double odometry_distance_m = 0.0;
  bool bumped = false;
  MotionStatus motion_status = MotionStatus::kTooFewTracks;
  DecisionStatus decision_status = DecisionStatus::kInsufficientData;
  double executed_turn_rad = 0.0;   // the turn executed after the leg (decision: the chosen one)
  double pre_turn_rad = 0.0;        // turns before the leg because its path was not seen free
  int path_checks = 0;              // images checked before the leg
  bool path_clear = true;           // the leg's path was seen free before it was driven
  bool look_stepped_aside = false;  // ... after a local path's step aside (local_path)
  bool look_cautious = false;       // ... or not seen free: a cautious leg (cautious_leg)
  int path_grid_points = 0;  // the grid's occupied cells the last look saw (path_check_sees_grid)
  HeadingDecision decision;
  // The decision came from the last image's floor boundary alone (the leg's motion was not
  // estimated: NavigatorOptions::decide_without_motion), not from the leg's planes.
  bool decision_on_floor_boundary = false;
  // The heading rule whose turn the stop left with (HeadingRule::name(), navigator/rules/), or
  // kDecidedByPathCheck: the look before the leg never saw its path free.
  std::string decided_by{kFixedTurnRule};
  // The leg stopped early (NavigatorOptions::early_stop) at this image (navigator's count; 0: no).
  bool early_stop = false;
  int early_stop_capture = 0;
  bool early_stop_raised = false;  // ... stopped by an edge above the floor (raised_edges)
  int early_stop_points = 0;       // the floor boundary's points that stopped it, remembered
  int leg_images = 0;              // the images the leg was processed with
  double leg_length_m = 0.0;       // the leg commanded (leg_length_m, or a local path's stretch)
  // With a goal: its bearing (robot frame at the leg's end, before the turn) and distance from
  // the estimated end pose.
  std::optional<double> goal_bearing_rad;
  double goal_distance_m = 0.0;
  bool arrived =
      false;  // the leg ended where the estimate entered the goal (goal_arrival_margin_m)
  // With a goal and the grid planner (NavigatorOptions::planner): the plan on the occupancy grid
  // from the leg's estimated end, its first straight stretch's bearing (robot frame, before the
  // turn) and length, the whole path's length, its cells through unknown and the time it took.
  // plan_bearing_rad unset: the planner is off, or found no path (the goal's bearing rules then).
  std::optional<double> plan_bearing_rad;
  // A patrol's goal the goal fields above and the turn after the leg are for
  // (Navigator::goal_index: the next one once the leg arrived).
  int goal_index = 0;
  double plan_stretch_m = 0.0, plan_length_m = 0.0, plan_ms = 0.0;
  int plan_unknown_cells = 0;
  // Exploring to completion (NavigationTask::explore): the frontiers the robot could head for
  // from the leg's end (navigation/frontiers.h), the one it heads for (map frame; the plan
  // fields above are the plan to it), those given up so far, and whether none was left: the
  // floor is explored and the run ends.
  struct Exploration {
    int frontiers = 0;
    int given_up = 0;
    std::optional<Eigen::Vector2d> target;
    double reachable_free_m2 = 0.0;
    bool explored = false;
  };
  std::optional<Exploration> exploration;
  // The earlier stop whose place the leg's last image matched (NavigatorOptions::loop_candidates),
  // with its verification; an accepted one is a loop closure.
  std::optional<LoopCandidate> loop_candidate;
  // When the closure moved the estimate (the pose graph optimised): the corrected pose at the
  // last image in the chain's (end_estimate is the corrected one).
  std::optional<Pose2> loop_correction;
  // Exploring with keep_way_on: the way on's bearing (robot frame at the leg's end, before the
  // turn), the direction the free_path and local_path rules turn toward; unset with a goal, without
  // keep_way_on, and on a stop that drove no leg (its looks found no path free).
  std::optional<double> way_on_bearing_rad;
  int first_capture = 0, last_capture = 0;  // the images this stop took (navigator's count)
  std::vector<ImageEvent> image_events;
  std::vector<OdometryEvent> odometry_events;
  int edge_points = 0, kept_triangles = 0;
  int swept_edge_points = 0;  // removed inside the robot's swept body (LegResult::swept_points)
  // Frame 0's edge pixels, and those followed after the leg (EdgeResult::refollowed: the
  // running motion did not serve them).
  int edge_pixels = 0, edges_refollowed = 0;
  int floor_triangles_refuted = 0;     // LegResult::floor_triangles
  int floor_boundary_edge_points = 0;  // [Textureless-Nav] Fig. 16 (LegResult)
  // Moving obstacles (NavigatorOptions::remember_moving_images) found at this stop, and the
  // points remembered of them.
  int moving_movers = 0, moving_points = 0;
  double motion_ms = 0, edges_ms = 0, planes_ms = 0, decision_ms = 0, total_ms = 0;
  // From the leg's last image to the turn commanded: what the robot waits at the stop (the
  // leg's processing, the decision and the navigator's rules after it).
  double latency_ms = 0;
  // With NavigatorOptions::keep_stop_snapshots: the stop's last image and what it measured there.
  std::optional<StopSnapshot> snapshot;
};

// StopRecord::decided_by of a stop that drove no leg: the look before it never saw the path free
// (NavigatorOptions::check_path_before_leg), and the robot turned the fixed step to look again.
inline constexpr const char* kDecidedByPathCheck = "path_check";

}  // namespace omninav
