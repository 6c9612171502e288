#pragma once

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "geometry/rigid3.h"
#include "navigation/frontiers.h"
#include "navigation/grid_planner.h"
#include "navigation/local_path.h"
#include "navigation/occupancy_grid.h"
#include "navigation/pose_graph.h"
#include "navigation/unvisited.h"
#include "navigation/way_on.h"
#include "navigator/fused_cloud.h"
#include "navigator/goal_heading.h"
#include "navigator/heading_rule.h"
#include "navigator/moving_memory.h"
#include "navigator/moving_obstacles.h"
#include "navigator/path_check.h"
#include "navigator/place_memory.h"
#include "navigator/raised_edges.h"
#include "navigator/rules/rules.h"
#include "navigator/stop_record.h"
#include "pipeline/process_leg.h"
#include "robot/robot.h"

namespace omninav {

struct NavigatorOptions {
  PipelineOptions pipeline;
  double leg_length_m = 1.25;   // advance per stop ([Textureless-Nav] §VI: 16 stops over 20 m)
  int images_per_leg = 10;      // captured at equal spacing, the first at the stop
  double turn_step_deg = 45.0;  // in-place turn when there is no empty area (then measure again)
  // The decision also sees the map of earlier stops nearby. Off by default: far observations
  // from earlier stops are the least accurate points, and once they come within range they block
  // open ways (the floor boundary now covers walls the current leg drives parallel to).
  bool decide_with_map = false;
  // Extension to the papers: before each leg, the floor boundary of the image at the stop must show
  // free floor over the leg's swept path (the robot's width plus `path_margin_m` a side, the leg's
  // length plus the radius). When it does not, the robot turns to the nearest heading, in steps
  // of `path_scan_step_deg` either way, whose path is free, and looks again; with none it turns by
  // `turn_step_deg`. A heading the decision chose is never driven into a wall the image shows.
  bool check_path_before_leg = true;
  double path_margin_m = 0.05;
  double path_scan_step_deg = 15.0;
  int max_path_checks = 4;  // turns before a leg at most (the image after the last decides)
  // Extension to the papers: the path checks (before the leg, and the heading after an early stop)
  // also need the swept path free of the points the last trusted leg's decision saw (its
  // floor_points: plane points, edge points standing in the way, the floor boundary; turned with
  // the robot since), beyond the decision's empty-sector tolerance; after a stop whose looks found
  // no path free, the images alone. The floor boundary places what
  // stands above the floor (a table top) too far, so alone it would turn the robot under a table
  // the decision saw.
  bool path_check_sees_points = true;
  // Extension to the papers: the look before the leg also sees the occupancy grid's cells that
  // earlier looks held occupied (log-odds at least `path_check_grid_log_odds`: two hits, a fade
  // less) within the leg's reach, as a local costmap sees its obstacle layer: a wall's foot that
  // this image does not show (a lamp's glare on a pale wall) was seen from the stops before.
  bool path_check_sees_grid = true;
  double path_check_grid_log_odds = 2.5;
  // The rules for the turn after a leg, in order (navigator/heading_rule.h; each rule's file in
  // navigator/rules/ says what it does): a rule sees the choice of the rules before it and may
  // leave, replace or settle it; the fixed turn when none chose. A method is a list of rules
  // (navigator/method.cc); the names are builtin_heading_rules()'s, or a registry's the navigator
  // is given.
  std::vector<std::string> heading_rules = {"plan",           "goal",       "planes",
                                            "floor_boundary", "early_stop", "fixed_turn",
                                            "unvisited",      "free_path",  "local_path"};
  // The free_path rule: its scan step and its blind cone round the direction of travel.
  double free_path_step_deg = 5.0;
  double free_path_blind_deg = 15.0;
  // The local_path rule's planner, and the look before the leg's step aside.
  LocalPathOptions local_path_options;
  // Extension to the papers: when the heading the look before the leg checks is blocked, it
  // steps aside by a local path (local_path.h; the leg becomes its first stretch) before turning
  // to the nearest heading whose whole leg is free.
  bool look_steps_aside = true;
  // Extension to the papers: where the look before the leg finds its path blocked and the image
  // shows a mirroring floor (the floor boundary's mirror test found heights), one image cannot
  // tell a reflection from an obstacle: the robot drives a cautious leg up to the nearest thing
  // in its path (stopping `path_margin_m` short of it), at least `cautious_leg_min_m` long, and
  // the leg's parallax decides (PipelineOptions::floor_parallax). The reflections a leg left out
  // are remembered for the looks after it (the same rays after a turn in place). Off by default:
  // under `gloss` on 30 fresh worlds one cautious leg touched a wall (the experiment log).
  bool cautious_leg = false;
  double cautious_leg_min_m = 0.1;
  // Extension to the papers: when exploring, the free_path and local_path rules turn toward the
  // way on (navigation/way_on.h), not straight on: a look before the leg that turned the robot
  // away from it is turned back from at the leg's end. `way_on_retry_m`: WayOn's retry_m.
  bool keep_way_on = true;
  double way_on_retry_m = 2.0;
  // The unvisited rule's options.
  UnvisitedOptions unvisited;
  // Extension to the papers: every image captured during a leg is checked too, and the leg ends
  // early when the floor boundary seen in it (seen bins only: an obstacle's foot, not unseen
  // floor) enters the swept path still ahead (the rest of the leg plus the radius). The images so
  // far are processed as a shorter leg.
  bool early_stop = true;
  // ... and an edge above the floor (a table top's front edge) straight ahead, which the floor
  // boundary places too far and the leg's motion measures not at all (no parallax along the
  // direction of travel), stops it too when it comes nearer, between two images, faster than
  // the floor does (raised_edges.h).
  RaisedEdgeOptions raised_edges;
  // Extension to the papers: a leg whose motion could not be estimated still decides, from the
  // floor boundary of its last image alone (it needs no motion), with the pose from odometry,
  // instead of turning the fixed step blind.
  bool decide_without_motion = true;
  // Extension to the papers, whose world stands still: the floor boundary of the leg's last image
  // and of each look before the next leg (the same place, the robot turned in between, a stop's
  // time later) are compared (moving_obstacles.h); what moved, and the way between where it was
  // and where it is, is remembered for `remember_moving_images` images (placed in the map frame
  // by the estimated pose) and the path checks (before the leg and the free path after it) see
  // it, beyond the decision's empty-sector tolerance. A person pacing across the corridor is at
  // one place in each image: its whole way is what the robot must not drive into, not the place
  // it happens to stand in when the robot looks. The floor boundary that stopped a leg early is
  // remembered with them (remember_stopped_by). 0: off.
  int remember_moving_images = 40;
  MovingObstacleOptions moving;
  GoalHeadingOptions goal_heading;
  // With a goal, a leg ends at the first image whose estimated position (the leg's start and the
  // odometry) lies this far inside the goal's radius: the robot stops where it believes it has
  // arrived rather than driving the rest of the leg past it (StopRecord::arrived).
  double goal_arrival_margin_m = 0.1;
  // The map's voxels (EnvironmentMap): edge points are measured to a few centimetres, plane
  // points are sampled every PlaneOptions::interpolation_spacing_m.
  double map_edge_voxel_m = 0.02;
  double map_plane_voxel_m = 0.05;
  // Extension to the papers: every look at the floor (the leg's last image, each look before a
  // leg) is fused into an occupancy grid (EnvironmentMap::occupancy), and with a goal the planner
  // plans on it at every stop (StopRecord::plan_bearing_rad): the rules head along the plan
  // (StopView::wanted_rad), the plan rule drives its first straight stretch.
  OccupancyGridOptions occupancy;
  GridPlannerOptions planner;
  // Exploring to completion (NavigationTask::explore): the frontier headed for at every stop,
  // and the plan on the grid to it as with a goal (the plan rule, StopView::wanted_rad).
  FrontierOptions frontiers;
  // Every stop's last image described as a place, and loop-closure candidates among the earlier
  // stops nearby, verified (navigator/place_memory.h; StopRecord::loop_candidate).
  LoopCandidateOptions loop_candidates;
  // The stops' pose graph (navigation/pose_graph.h): an accepted closure that disagrees with the
  // chain optimises it and moves the current estimate (StopRecord::loop_correction).
  PoseGraphOptions pose_graph;
  // Each stop keeps its last image and what was measured in it (StopRecord::snapshot) for the run's
  // report (report.html): one image per stop in memory. An output choice, not a tuning.
  bool keep_stop_snapshots = false;

  void check() const;  // throws InputError naming the option
};
// Every option above under its field's name (common/options.h).
void declare_options(OptionTable& t, NavigatorOptions& o);

// What the navigator is asked to do: explore, or reach a goal. The task, not a tuning: no option.
struct NavigationTask {
  // Goal-directed navigation (extension to the papers, which explore): the goal in the
  // navigator's own map frame (the start pose is the origin, x forward) and its radius.
  struct Goal {
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
    double radius_m = 0.75;
  };
  std::optional<Goal> goal;  // unset: explore
  // A patrol (Nav2's waypoint follower): after `goal`, these in order. When the estimate arrives
  // at the goal (goal_arrival_margin_m inside its radius), the next waypoint becomes the goal.
  std::vector<Goal> waypoints;
  // Explore to completion (with the planner on; not with a goal): head for a frontier of the
  // occupancy grid at every stop, until none is left (StopRecord::exploration's explored).
  // Unset, and without a goal: the heading rules wander, as the papers' robot does.
  bool explore = false;

  void check() const;  // throws InputError naming the field
};

// The map: edge points and plane points of every stop in the map frame, fused into voxels
// (NavigatorOptions::map_edge_voxel_m, map_plane_voxel_m) so that it grows with the space seen,
// not with the stops.
struct EnvironmentMap {
  FusedCloud edges;
  FusedCloud planes;  // the kept triangles' samples and the edge points on their sides
  // The kept triangles ([Textureless-Nav] §IV) of the last trusted stop, corners in the map frame:
  // the map keeps their samples (`planes`); every stop's triangles would grow it by some 5 000 a
  // stop (1.1 million over a 300 m corridor).
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  std::vector<int> triangle_stop;
  // The floor's boundary seen in the last image of each stop ([Textureless-Nav] Fig. 16), on the
  // floor.
  std::vector<Eigen::Vector2d> floor_boundary;
  std::vector<int> floor_boundary_stop;
  // Every look at the floor fused (NavigatorOptions::occupancy), map frame.
  OccupancyGrid occupancy;
};

// The closed loop of [Textureless-Nav] §II on any Robot: advance capturing images, process the leg,
// turn to the chosen heading (or by a fixed step when there is no empty area), and keep the map.
class Navigator {
 public:
  // Checks the robot, the options and the task once (InputError naming the field): every
  // stop's process_leg and decide_heading take them as checked. The heading rules are made from
  // `rules` by the names NavigatorOptions::heading_rules lists.
  Navigator(Calibration calib, RobotGeometry robot, NavigatorOptions options,
            NavigationTask task = {}, const HeadingRuleRegistry& rules = builtin_heading_rules());

  // Retakes of an unusable image before going on with it.
  static constexpr int kMaxRetakes = 2;
  // A wheel odometry step longer than this times the step commanded is not believed.
  static constexpr double kMaxOdometryStepRatio = 1.5;

  // Drives one stop: a leg and the turn after it.
  const StopRecord& step(Robot& robot);

  const std::vector<StopRecord>& stops() const { return stops_; }
  const EnvironmentMap& map() const { return map_; }
  const Pose2& pose_estimate() const { return pose_; }
  // The estimate as the chain alone gives it, without the loop closures' corrections: the legs'
  // and turns' increments composed from the start.
  Pose2 chained_pose_estimate() const { return chain_correction_.inverse() * pose_; }
  // Exploring to completion: the last stop found no frontier left.
  bool explored() const {
    return !stops_.empty() && stops_.back().exploration && stops_.back().exploration->explored;
  }
  // With a patrol: the goal being headed for (0: NavigationTask::goal, k: waypoints[k - 1]).
  int goal_index() const { return goal_index_; }

 private:
  // Captures an image; an unusable one (missing, flat, a repeat of the last) is retaken up to
  // kMaxRetakes times. Records what it found in `rec`.
  cv::Mat capture(Robot& robot, StopRecord* rec);
  // The odometry distance after a step of `commanded_m` from `previous_m`, read again when not
  // believable (OdometryEvent); never behind `previous_m`.
  double read_odometry(Robot& robot, double previous_m, double commanded_m, StopRecord* rec) const;
  // Rotates in place and keeps the estimate's heading by the odometry's rotation; returns it.
  double turn_in_place(Robot& robot, double angle_rad);
  // Look before driving (check_path_before_leg): until the path of the record's leg is seen
  // free in `*image` and among the seen points (seen_edges_ for a `local` path's stretch, else
  // seen_points_), steps aside by a local path (look_steps_aside, once: the leg becomes its
  // stretch)
  // or turns to the nearest free heading, and captures again. Fills the record's path fields.
  void look_before_leg(Robot& robot, bool local, cv::Mat* image, StopRecord* rec);
  // The remembered reflections (reflections_) in the robot frame now.
  std::vector<Eigen::Vector2d> reflections_now() const;
  // The last leg's images behind its end (behind_), as seen from the robot now (turned in place
  // since).
  std::vector<EarlierView> behind_now() const;
  // The cautious leg's length (cautious_leg) where `view`, blocked, shows a mirroring floor:
  // up to path_margin_m short of the nearest thing in the strip ahead; nullopt when it is off,
  // the floor does not mirror or the leg would be shorter than cautious_leg_min_m.
  std::optional<double> cautious_leg_m(const PathView& view, double half_width) const;
  // The path was not seen free: no leg; turn by turn_step_deg to look again.
  const StopRecord& stay_and_turn(Robot& robot, StopRecord rec);
  // The floor boundary's points that stopped the leg (stopped_by_: the leg's last image, the
  // current estimate) are remembered with the moving obstacles (remember_moving_images): a
  // person who stepped into the path and back out of it before the next look is still in the
  // way. Counted in the record's early_stop_points.
  void remember_stopped_by(StopRecord* rec);
  // Advances the leg capturing images at equal spacing (the first, `first`, at the stop), each
  // added to `stream` as it is taken; stops at a bump. Fills the record's odometry and bump
  // fields.
  Leg drive_leg(Robot& robot, double leg_m, cv::Mat first, StopRecord* rec, LegStream* stream);
  // With a goal: the distance still to drive along the leg, from `driven_m` since its start,
  // until the estimate lies goal_arrival_margin_m inside the goal's radius; +inf when the leg's
  // line does not get there (or has passed it).
  double to_arrival(double driven_m) const;
  static void record_result(const LegResult& result, StopRecord* rec);
  // The leg's motion in the robot frame: estimated when `trusted`, else odometry, straight.
  Rigid3d leg_motion(const LegResult& result, const StopRecord& rec, bool trusted) const;
  // This stop's edge, plane and floor-boundary points in the map frame.
  void add_to_map(const LegResult& result, const StopRecord& rec);
  // decide_with_map: the decision again, with the earlier stops' plane points nearby.
  void decide_with_map(const LegResult& result, StopRecord* rec) const;
  // The floor boundary of the leg's last image: process_leg's when it ran the decision, else
  // detected here (once per stop; empty without an image).
  FloorBoundary last_floor_boundary(const Leg& leg, const LegResult& result) const;
  // decide_without_motion: the decision on the last image's floor boundary alone.
  void decide_from_floor_boundary(const FloorBoundary& last_floor, StopRecord* rec) const;
  // The turn after the leg and the rule that chose it (the heading rules, in order).
  double choose_turn(const FloorBoundary& last_floor, StopRecord* rec);
  // The look's step aside: the first stretch of a local path to `wanted_rad` over the image's
  // floor (its boundary, the trusted leg's edges standing in the way, the moving obstacles: not
  // the plane samples, whose false planes across a way the decision's sector tolerance absorbs
  // and a path's cells would not).
  std::optional<LocalPath> local_path_near(const FloorBoundary& last_floor,
                                           double wanted_rad) const;
  // The floor boundary `fb` seen at the current estimate into the occupancy grid (free out to it,
  // occupied at its feet), with `standing` (map frame: measured edges of something standing)
  // occupied too.
  void add_look_to_grid(const FloorBoundary& fb, const std::vector<Eigen::Vector2d>& standing);
  // A trusted leg's edges on something standing (OccupancyGridOptions::min_edge_height_m ...),
  // and its decision's points (LegResult::floor_points), map frame.
  std::vector<Eigen::Vector2d> standing_edges(const LegResult& result, const StopRecord& rec) const;
  // The body's swept path of the record's leg, free in the occupancy grid.
  void add_leg_to_grid(const StopRecord& rec);
  // With a goal and the planner on: the plan from the leg's end to the goal (the record's plan
  // fields).
  void plan_to_goal(StopRecord* rec) const;
  // The plan from the leg's end to within `radius_m` of `goal`, the occupied cells inflated by
  // `inflation_m`, into the record's plan fields (its time from `start`); false when there is
  // none.
  bool plan_to(const Eigen::Vector2d& goal, double radius_m, double inflation_m,
               std::chrono::steady_clock::time_point start, StopRecord* rec) const;
  // Exploring to completion: the best frontier (given up after no progress), the plan to it,
  // the record's exploration.
  void plan_to_frontier(StopRecord* rec);
  // The seen points (path_check_sees_points: `seen`, seen_points_ or seen_edges_) in the robot
  // frame at the current estimated pose (turned since they were seen), and the moving obstacles
  // remembered (MovingMemory); none when the options are off.
  std::vector<Eigen::Vector2d> seen_points_now(const std::vector<Eigen::Vector2d>& seen) const;
  // The floor boundary `fb` of image `capture`, seen at the current estimate, to the moving
  // memory; the moving obstacles it found counted in `rec`.
  void observe_floor_boundary(const FloorBoundary& fb, int capture, StopRecord* rec);

  Calibration calib_;
  RobotGeometry robot_;
  NavigatorOptions options_;
  NavigationTask task_;
  HeadingRules rules_;
  Pose2 pose_;  // map frame: the start is the origin heading along +x
  std::vector<StopRecord> stops_;
  EnvironmentMap map_;
  int captures_ = 0;
  // The last trusted leg's decision points (path_check_sees_points), robot frame at the end of
  // that leg, whose estimated heading was `seen_points_heading_rad_`.
  std::vector<Eigen::Vector2d> seen_points_;
  std::vector<Eigen::Vector2d> seen_edges_;  // ... of them, the edges standing in the way
  double seen_points_heading_rad_ = 0.0;
  // The floor points of the reflections the last leg's floor boundary left out (robot frame at
  // its last image, whose estimated heading was `reflections_heading_rad_`).
  std::vector<Eigen::Vector2d> reflections_;
  double reflections_heading_rad_ = 0.0;
  // The last leg's images behind its end (earlier_in_leg of its last image), for the parallax of
  // the looks after turns in place there; its estimated heading then, and whether its motion was
  // measured (a trusted leg).
  std::vector<EarlierView> behind_;
  double behind_heading_rad_ = 0.0;
  bool behind_measured_ = false;
  MovingMemory moving_;  // remember_moving_images
  cv::Mat last_image_;   // the last image captured (a stuck camera repeats it)
  // early_stop: the floor boundary's points that stopped the leg, robot frame at its last image.
  std::vector<Eigen::Vector2d> stopped_by_;
  // The next leg's length: leg_length_m, or a local path's first stretch (the local_path
  // rule, the look's step aside).
  std::optional<double> next_leg_m_;
  // keep_way_on when exploring: the way on and the headings it follows.
  WayOn way_on_;
  void follow_way_on();                         // the heading and position of the current estimate
  mutable PlannerWorkspace planner_workspace_;  // plan_to_goal's buffers, kept between stops
  FrontierProgress frontier_progress_;          // exploring: the frontier headed for
  PlaceMemory places_;                          // loop_candidates
  // The pose graph (NavigatorOptions::pose_graph): a node per stop whose place was described (the
  // estimate at its last image), the node of each stop (-1: none), the edges; the estimate when
  // the last node was added (or corrected), which the next increment starts from; and the
  // corrections so far (pose_ = chain_correction_ * the chained estimate).
  std::vector<Pose2> graph_nodes_;
  std::vector<int> graph_node_of_stop_;
  std::vector<PoseGraphEdge> graph_edges_;
  Pose2 last_node_pose_;
  Pose2 chain_correction_;
  // Adds the stop's node (and its increment from the last), and its accepted loop closure; when
  // that disagrees with the chain, optimises the graph, moves the estimate and re-derives the
  // grid.
  void add_to_pose_graph(bool trusted, StopRecord* rec);
  // Everything fused into the occupancy grid, in order, each anchored to the pose-graph node
  // that was the last when it was fused (in that node's frame; node -1: the map frame, before the
  // first), so that a correction re-derives the grid from the corrected nodes.
  struct GridRecord {
    enum class Kind { kLook, kLeg, kFade } kind = Kind::kLook;
    int node = -1;
    Pose2 node_from_robot;  // the robot when it was fused
    // A look: the floor boundary's bins and distances (nothing else of it kept), the points
    // standing (robot frame).
    FloorBoundary floor;
    std::vector<Eigen::Vector2d> standing;
    Eigen::Vector2d leg_start =
        Eigen::Vector2d::Zero();  // a leg: its start, robot frame at its end
  };
  std::vector<GridRecord> grid_log_;
  // The record made at the estimate now, anchored to the last node.
  GridRecord grid_record(GridRecord::Kind kind) const;
  // Fuses a record into the grid with the robot at `robot`.
  void fuse(const GridRecord& r, const Pose2& robot);
  void rebuild_grid();
  void fade_grid();        // once a stop
  double driven_m_ = 0.0;  // the odometry's distance over every leg
  int goal_index_ = 0;
  // A patrol: when the estimate at the stop's end lies inside the goal, the next waypoint.
  void next_waypoint(StopRecord* rec);
};

}  // namespace omninav
