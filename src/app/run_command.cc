#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>

#include "app/cli.h"
#include "app/conditions_flag.h"
#include "camera/calibration.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "common/text_parse.h"
#include "common/units.h"
#include "report/run_outputs.h"
#include "report/run_report.h"
#include "report/sim_run.h"
#include "robot/robot_geometry.h"
#include "sim/world_io.h"

namespace omninav::app {
namespace {

struct RunArgs {
  std::string world = "corridor_20m";
  std::string calib = "default";
  std::string out = "out/run";
  std::string strategy = "sectors";
  double range_m = DecisionOptions{}.range_m;
  int max_stops = 0;
  uint64_t seed = 0;
  std::string conditions = "clean";
  std::string faults;
  std::string method = "full";
  std::optional<std::string> motion;  // unset: the method's (auto for full, 8point for seeds)
  std::vector<std::string> goals;     // empty: explore; more than one: a patrol
  bool explore = false;               // explore to completion (frontiers), not with --goal
  std::string start;                  // empty: the world's
  SettingsFlags settings;
};

// --start X,Y,HEADING_DEG (world frame; simulation only): the robot's start instead of the
// world's, on its floor plan and at least the robot's radius from everything.
sim::World with_start_flag(sim::World world, const std::string& text) {
  if (text.empty()) return world;
  const auto v = split_commas(text).size() == 3 ? parse_numbers(text, 3) : std::nullopt;
  if (!v || !std::isfinite((*v)[0]) || !std::isfinite((*v)[1]) || !std::isfinite((*v)[2]))
    throw InputError("--start: expected X,Y,HEADING_DEG (metres, degrees), got '" + text + "'");
  if (std::abs((*v)[2]) > sim::kMaxAngleDeg)  // as a world's heading_deg
    throw InputError("--start: the heading's magnitude must be at most 360 degrees, got '" + text +
                     "'");
  const Eigen::Vector2d p((*v)[0], (*v)[1]);
  const auto [lo, hi] = sim::floor_plan_bounds(world);
  if (!((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()))
    throw InputError("--start: (" + text + ") lies outside world '" + world.name + "'");
  if (!(sim::clearance_m(world, p) >= world.robot_radius_m)) {
    throw InputError("--start: (" + text + ") is nearer than the robot's radius (" +
                     std::to_string(world.robot_radius_m) + " m) to a wall or an obstacle");
  }
  world.start.position_m = p;
  world.start.heading_rad = wrap_angle((*v)[2] * kRadPerDeg);
  return world;
}

// --goal X,Y[,R] (world frame, metres; R default 0.75 m) or 'world' (the world's goal nearest to
// its start).
std::optional<sim::Goal> goal_flag(const std::string& text, const sim::World& world) {
  if (text.empty()) throw InputError("--goal: expected X,Y[,R] or 'world', got ''");
  if (text == "world") {
    const std::optional<sim::Goal> g = report::nearest_goal(world);
    if (!g) throw InputError("--goal world: world '" + world.name + "' has no goals");
    return g;
  }
  const size_t fields = split_commas(text).size();
  const auto v = fields == 2 || fields == 3 ? parse_numbers(text, fields) : std::nullopt;
  if (!v || !std::isfinite((*v)[0]) || !std::isfinite((*v)[1]) ||
      (fields == 3 && !((*v)[2] > 0.0 && std::isfinite((*v)[2])))) {
    throw InputError("--goal: expected X,Y[,R] (metres, R > 0) or 'world', got '" + text + "'");
  }
  sim::Goal g;
  g.position = {(*v)[0], (*v)[1]};
  if (fields == 3) g.radius_m = (*v)[2];
  // A goal the robot could reach: on the world's floor plan (within a metre of it), a radius no
  // larger than the world.
  const auto [lo, hi] = sim::floor_plan_bounds(world);
  const Eigen::Vector2d margin(1.0, 1.0);
  if (!((g.position.array() >= (lo - margin).array()).all() &&
        (g.position.array() <= (hi + margin).array()).all())) {
    throw InputError("--goal: (" + text + ") lies outside world '" + world.name +
                     "' (its floor plan spans x " + std::to_string(lo.x()) + " to " +
                     std::to_string(hi.x()) + ", y " + std::to_string(lo.y()) + " to " +
                     std::to_string(hi.y()) + ")");
  }
  if (!(g.radius_m <= sim::kMaxWorldSpanM))
    throw InputError("--goal: the radius must be at most the world's largest span, " +
                     quantity(sim::kMaxWorldSpanM, "m"));
  if (!(g.radius_m >= kMinGoalRadiusM))
    throw InputError("--goal: the radius must be at least " + quantity(kMinGoalRadiusM, "m"));
  return g;
}

// --goal given once or more: the goal, then a patrol's waypoints in order ('world' alone only).
void patrol_flags(const std::vector<std::string>& goals, const sim::World& world,
                  report::RunOptions* options) {
  if (goals.empty()) return;
  if (goals.size() > 1 && std::find(goals.begin(), goals.end(), "world") != goals.end())
    throw InputError("--goal world: given alone only, not in a patrol of several --goal");
  options->goal = goal_flag(goals.front(), world);
  for (size_t i = 1; i < goals.size(); ++i) options->patrol.push_back(*goal_flag(goals[i], world));
}

// The run's options from the flags: the method, then the other flags, then --options and --set.
report::RunOptions run_options_of(const RunArgs& args) {
  report::RunOptions options;
  options.seed = args.seed;
  if (args.max_stops > 0) options.max_stops = args.max_stops;
  if (args.max_stops < 0 || args.max_stops > sim::kMaxStops) {
    throw InputError("--max-stops: must be >= 0 (0: the world's max_stops) and at most " +
                     std::to_string(sim::kMaxStops));
  }
  if (args.strategy == "sectors") {
    options.navigator.pipeline.decision.strategy = DecisionStrategy::kSectors;
  } else if (args.strategy == "lines") {
    options.navigator.pipeline.decision.strategy = DecisionStrategy::kLines;
  } else {
    throw InputError("--strategy: expected sectors or lines, got '" + args.strategy + "'");
  }
  if (!(args.range_m >= kMinRangeM && args.range_m <= kMaxRangeM))
    throw InputError("--range-m: must be in [0.1, 1000] m");
  options.navigator.pipeline.decision.range_m = args.range_m;
  options.method = method_flag(args.method);
  apply_method(options.method, &options.navigator);
  if (args.motion) apply_motion_flag(*args.motion, &options.navigator.pipeline.motion);
  apply_settings(option_table(&options.navigator), args.settings.settings());
  options.navigator.check();
  options.navigator.keep_stop_snapshots = true;  // report.html shows each stop's last image
  options.render = conditions_flag(sim::RenderOptions{}, args.conditions);
  options.faults = sim::parse_fault_spec(args.faults, "--faults");
  return options;
}

// The line printed after each stop.
void print_stop(const report::JudgedStop& s, int max, std::ostream& out) {
  const StopRecord& r = s.stop;
  out << "stop " << std::setw(2) << r.index + 1 << "/" << max << ": ";
  if (std::abs(r.pre_turn_rad) > 0.0) {
    out << "path not seen free, turned " << std::fixed << std::setprecision(1)
        << r.pre_turn_rad * kDegPerRad << " deg first, ";
  }
  if (!r.image_events.empty()) out << r.image_events.size() << " unusable images, ";
  if (!r.odometry_events.empty()) {
    out << r.odometry_events.size() << " odometry readings disbelieved, ";
  }
  if (r.bumped) out << "bumped, ";
  if (r.early_stop) out << "stopped early, ";
  if (r.arrived) out << "arrived (estimate), ";
  out << "motion " << to_string(r.motion_status) << ", " << r.edge_points
      << " edge points, decision " << to_string(r.decision_status) << ", turn " << std::fixed
      << std::setprecision(1) << r.executed_turn_rad * kDegPerRad << " deg (" << r.decided_by
      << "), at (" << std::setprecision(2) << s.true_end.position_m.x() << ", "
      << s.true_end.position_m.y() << ") estimated (" << s.estimated_end.position_m.x() << ", "
      << s.estimated_end.position_m.y() << "), clearance " << s.clearance_m << " m, "
      << std::setprecision(0) << r.total_ms << " ms\n"
      << std::flush;
}

// --explore: to completion over frontiers, which the grid planner finds (not with a goal, nor
// with the planner off: the seeds' method, planner.enabled=false).
void explore_flag(bool explore, report::RunOptions* options) {
  if (!explore) return;
  if (options->goal) throw InputError("--explore: explores to completion; not with --goal");
  if (!options->navigator.planner.enabled)
    throw InputError(
        "--explore: needs the grid planner (not with --method seeds or "
        "planner.enabled=false)");
  options->explore = true;
}

// The run's files, all or none (`outputs`, which made the directory).
void write_run_outputs(const std::filesystem::path& dir, const report::RunResult& run,
                       const report::RunOptions& options, const sim::World& world,
                       OutputBatch& outputs) {
  outputs.add_text(dir / "run.json", report::run_json(run, options));
  outputs.add_text(dir / "map.ply", report::map_ply(run));
  sim::World judged = report::world_for_goal(world, options.goal);  // its goals drawn
  judged.goals.insert(judged.goals.end(), options.patrol.begin(), options.patrol.end());
  report::add_topview_png(outputs, dir / "topview.png", run, judged);
  outputs.add_text(dir / "topview.svg", report::topview_svg(run, judged));
  outputs.add_text(dir / "floor_boundary.csv", report::floor_boundary_csv(run));
  report::add_occupancy_map(outputs, dir, run);
  report::add_occupancy_png(outputs, dir / "occupancy.png", run);
  report::add_floor_boundary_png(outputs, dir / "floor_boundary.png", run, judged);
  report::add_floor_boundary_edge_points_png(outputs, dir / "floor_boundary_edge_points.png", run);
  outputs.add_text(dir / "report.html", report::run_report_html(run, options, judged));
  outputs.commit();
}

void run_run(const RunArgs& args, const Streams& io) {
  report::RunOptions options = run_options_of(args);
  const sim::World world = with_start_flag(sim::load_world(args.world), args.start);
  patrol_flags(args.goals, world, &options);
  explore_flag(args.explore, &options);
  const Calibration calib = load_calibration(args.calib);
  OutputBatch outputs;  // the directory before the run: a bad --out is told at once
  make_out_directory(outputs, args.out, "--out");

  const report::RunResult run = report::run_simulation(
      world, calib, options,
      [&](const report::JudgedStop& s, int max) { print_stop(s, max, io.out); });
  const std::filesystem::path dir(args.out);
  write_run_outputs(dir, run, options, world, outputs);
  if (options.goal) {
    io.out << "goal (" << std::setprecision(2) << std::fixed << options.goal->position.x() << ", "
           << options.goal->position.y() << ") radius " << options.goal->radius_m << " m: ";
  }
  if (!options.patrol.empty()) {
    io.out << "patrol of " << options.patrol.size() + 1 << " goals, " << run.goals_reached
           << " reached in order: ";
  }
  if (run.exploration) {
    io.out << "explore: " << (run.exploration->explored ? "no frontier left" : "frontiers left")
           << ", " << std::setprecision(0) << std::fixed << run.exploration->free_m2
           << " m^2 free, " << run.exploration->given_up
           << " frontiers given up; the judge: " << std::setprecision(1)
           << 100.0 * run.exploration->judged.free_share << " % of " << std::setprecision(0)
           << run.exploration->judged.reachable_floor_m2 << " m^2 reachable floor free: ";
  }
  io.out << (run.success       ? "success"
             : run.collision   ? "collision"
             : run.exploration ? "not explored"
                               : "goal not reached")
         << ": " << run.stops.size() << " stops, path " << std::setprecision(1) << std::fixed
         << run.path_length_m << " m, min clearance " << std::setprecision(2) << run.min_clearance_m
         << " m, map drift " << run.final_position_drift_m << " m / " << std::setprecision(1)
         << run.final_heading_drift_deg << " deg, " << run.wall_time_s << " s\n";
  if (options.faults.any()) {
    int noticed = 0;
    for (const report::JudgedFault& f : run.faults) noticed += f.noticed;
    io.out << "faults: " << run.faults.size() << " injected (" << options.faults.text() << "), "
           << noticed << " noticed by the navigator; " << run.wrong_trusted_legs
           << " trusted legs wrong (run.json \"faults\")\n";
  }
  io.out << "wrote " << (dir / "report.html").string()
         << " (open it in a browser), run.json, topview.png, topview.svg, floor_boundary.csv, "
         << "floor_boundary.png, floor_boundary_edge_points.png, map.ply, occupancy.pgm + "
         << "occupancy.yaml (ROS map_server), occupancy.png\n";
  if (!run.success) io.status = 1;
}

}  // namespace

void add_run_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd =
      app.add_subcommand("run", "Drive the simulated robot with the navigator (the closed loop)");
  cmd->add_option("--world", args->world, "Built-in world name or world YAML file")
      ->capture_default_str();
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the simulation (odometry and image noise)")
      ->check(seed_value())
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Run directory")->capture_default_str();
  cmd->add_option("--strategy", args->strategy, "Empty-area strategy: sectors or lines")
      ->capture_default_str();
  cmd->add_option("--range-m", args->range_m, "Search range of the decision, metres")
      ->capture_default_str();
  cmd->add_option("--max-stops", args->max_stops, "Stops at most (0: the world's max_stops)")
      ->capture_default_str();
  cmd->add_option("--conditions", args->conditions, conditions_flag_help())->capture_default_str();
  cmd->add_option("--faults", args->faults, kFaultsFlagHelp);
  cmd->add_option("--method", args->method, kMethodFlagHelp)->capture_default_str();
  cmd->add_option_function<std::string>(
      "--motion", [args](const std::string& v) { args->motion = v; }, kMotionFlagMethodHelp);
  cmd->add_option("--goal", args->goals,
                  "Goal X,Y[,R] in the world frame (metres; R default 0.75), or 'world' (the "
                  "world's goal nearest to the start); given several times, a patrol: each in "
                  "order; default: explore, any goal counts")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_flag("--explore", args->explore,
                "Explore to completion: head for the occupancy grid's frontiers until none is "
                "left (success: explored, 90 % of the reachable floor seen free); default without "
                "--goal: wander by the heading rules, any goal counts");
  cmd->add_option("--start", args->start,
                  "Start X,Y,HEADING_DEG in the world frame (metres, degrees CCW from +x) instead "
                  "of the world's (simulation only)");
  add_settings_flags(cmd, &args->settings);
  cmd->callback([args, &io]() { run_run(*args, io); });
}

}  // namespace omninav::app
