#include "report/evaluation.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iomanip>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/json_text.h"
#include "common/stats.h"
#include "common/text_parse.h"
#include "sim/free_path.h"
#include "sim/render_conditions.h"

namespace omninav::report {
namespace {

constexpr double kUnlimitedRangeM = 1000.0;

// The direction (mod 180 deg) of the wall or box side nearest to p.
std::optional<double> nearest_wall_direction(const std::vector<sim::Segment2>& segments,
                                             const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<double> dir;
  for (const sim::Segment2& s : segments) {
    const double d = distance_to_segment(p, s.a, s.b);
    if (d < best) {
      best = d;
      dir = std::atan2(s.b.y() - s.a.y(), s.b.x() - s.a.x());
    }
  }
  return dir;
}

double axial_difference_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d) * 180.0 / M_PI;
}

}  // namespace

std::string EvalConfig::label() const {
  std::ostringstream s;
  if (method != Method::kFull) s << to_string(method) << "-";
  s << to_string(strategy) << "@";
  if (range_m) {
    s << *range_m << "m";
  } else {
    s << "unlimited";
  }
  return s.str();
}

void EvalOptions::check() const {
  if (seeds < 1) throw_input_error("eval options", 0, "seeds", "must be >= 1");
  if (jobs < 1) throw_input_error("eval options", 0, "jobs", "must be >= 1");
  if (configs.empty()) {
    throw_input_error("eval options", 0, "configs", "at least one configuration is needed");
  }
  if (max_stops && (*max_stops < 1 || *max_stops > sim::kMaxStops))
    throw_input_error("eval options", 0, "max_stops",
                      "must be in [1, " + std::to_string(sim::kMaxStops) + "]");
  if (explore && goal_world)
    throw_input_error("eval options", 0, "explore", "explores, or heads for a goal: not both");
  if (explore && std::any_of(configs.begin(), configs.end(),
                             [](const EvalConfig& c) { return c.method == Method::kSeeds; }))
    throw_input_error("eval options", 0, "explore",
                      "needs the grid planner, which the seeds' method has not");
  if (!(parallel_tolerance_deg > 0.0 && parallel_tolerance_deg < 90.0)) {
    throw_input_error("eval options", 0, "parallel_tolerance_deg", "must be in (0, 90)");
  }
  sim::apply_conditions(sim::RenderOptions{}, conditions);  // throws naming "conditions"
  if (motion) motion->check();  // before any run, not once per run (each Navigator checks it again)
  // The settings name options and give values of their types, and the options they make pass
  // their checks, before any run.
  for (const EvalConfig& config : configs)
    run_options_for(config, 0, motion, settings).navigator.check();
}

RunOptions run_options_for(const EvalConfig& config, uint64_t seed,
                           const std::optional<MotionOptions>& motion,
                           const std::vector<Setting>& settings) {
  RunOptions options;
  options.seed = seed;
  options.method = config.method;
  apply_method(config.method, &options.navigator);
  if (motion) options.navigator.pipeline.motion = *motion;
  DecisionOptions& d = options.navigator.pipeline.decision;
  d.strategy = config.strategy;
  if (config.range_m) {
    d.range_m = *config.range_m;
  } else {
    // Unlimited: every point counts; an empty area keeps the width the default range gives, and
    // the floor must still be seen to the default range.
    const DecisionOptions defaults;
    d.min_width_deg = defaults.min_width_rad(RobotGeometry{}) * 180.0 / M_PI;
    d.range_m = kUnlimitedRangeM;
    options.navigator.pipeline.floor_boundary_range_m = defaults.range_m;
  }
  apply_settings(option_table(&options.navigator), settings);
  return options;
}

std::string outcome_text(const EvalRecord& r) {
  if (!r.error.empty()) return "error: " + r.error;
  if (r.success) return "success";
  if (r.collision) return "collision";
  if (r.explored && r.free_share) {
    std::ostringstream s;
    s << "explored, " << std::fixed << std::setprecision(1) << 100 * *r.free_share
      << " % of the floor free";
    return s.str();
  }
  return "stops used up";
}

EvalRecord judge_run(const sim::World& world, const EvalConfig& config, const RunResult& run,
                     double parallel_tolerance_deg) {
  EvalRecord r;
  r.world = world.name;
  r.source = world.source;
  r.seed = run.seed;
  r.config = config;
  r.success = run.success;
  r.collision = run.collision;
  r.collision_with_person = run.collision_with_person;
  r.stops = static_cast<int>(run.stops.size());
  r.path_length_m = run.path_length_m;
  r.min_clearance_m = run.min_clearance_m;
  r.map_drift_m = run.final_position_drift_m;
  r.wall_time_s = run.wall_time_s;
  r.wrong_trusted_legs = run.wrong_trusted_legs;
  r.faults = run.faults;
  if (run.exploration) {  // no goal: no shortest path, no SPL
    r.free_share = run.exploration->judged.free_share;
    r.occupied_near_share = run.exploration->judged.occupied_near_obstacle_share;
    r.explored = run.exploration->explored;
  } else {
    r.shortest_path_m = sim::shortest_free_path_m(world_for_goal(world, run.goal),
                                                  world.start.position_m, world.robot_radius_m);
  }
  if (r.success && r.shortest_path_m) {
    r.spl = *r.shortest_path_m / std::max(r.path_length_m, *r.shortest_path_m);
  }
  const std::vector<sim::Segment2> segments = sim::obstacle_segments(world);
  std::vector<double> motion, edges, planes, decision, total, latency;
  for (size_t i = 0; i < run.stops.size(); ++i) {
    const JudgedStop& s = run.stops[i];
    r.trusted_legs += s.trusted;
    latency.push_back(s.stop.latency_ms);
    r.max_latency_ms = std::max(r.max_latency_ms, s.stop.latency_ms);
    r.early_stops += s.stop.early_stop;
    motion.push_back(s.stop.motion_ms);
    edges.push_back(s.stop.edges_ms);
    planes.push_back(s.stop.planes_ms);
    decision.push_back(s.stop.decision_ms);
    total.push_back(s.stop.total_ms);
    if (s.stop.decision_status != DecisionStatus::kOk) continue;
    // The heading the robot took: where the next leg started, or the last turn's odometry.
    const double heading = i + 1 < run.stops.size()
                               ? run.stops[i + 1].true_start.heading_rad
                               : s.true_end.heading_rad + s.stop.executed_turn_rad;
    const auto wall = nearest_wall_direction(segments, s.true_end.position_m);
    if (!wall) continue;
    ++r.decisions;
    r.parallel_headings += axial_difference_deg(heading, *wall) <= parallel_tolerance_deg;
  }
  r.median_motion_ms = median(motion);
  r.median_edges_ms = median(edges);
  r.median_planes_ms = median(planes);
  r.median_decision_ms = median(decision);
  r.median_stop_ms = median(total);
  r.median_latency_ms = median(latency);
  return r;
}

std::vector<EvalRecord> run_evaluation(
    const std::vector<sim::World>& worlds, const Calibration& calib, const EvalOptions& options,
    const std::function<void(int, int, const EvalRecord&)>& progress,
    const std::function<void(const sim::World&, const EvalRecord&, const RunResult&)>& on_run) {
  options.check();
  struct Task {
    size_t world;
    EvalConfig config;
    uint64_t seed;
  };
  std::vector<Task> tasks;
  for (size_t w = 0; w < worlds.size(); ++w) {
    for (const EvalConfig& c : options.configs) {
      for (int s = 0; s < options.seeds; ++s) tasks.push_back({w, c, static_cast<uint64_t>(s)});
    }
  }
  const sim::RenderOptions render = sim::apply_conditions(sim::RenderOptions{}, options.conditions);
  std::vector<EvalRecord> records(tasks.size());
  std::atomic<size_t> next{0};
  std::mutex report_mutex;
  int done = 0;
  const int jobs = std::min<int>(options.jobs, std::max<size_t>(1, tasks.size()));
  // Each job gets its share of the cores for the runs' parallel stages (rendering, planes):
  // more threads than cores only trade places.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads_per_job = std::max(1, cores / jobs);
  // The first exception of on_run or progress (a full disk under --keep-runs): no task starts
  // after it, and it is rethrown once every thread has joined (it terminated the process).
  std::exception_ptr failure;
  const auto worker = [&]() {
    omp_set_num_threads(threads_per_job);
    for (size_t i = next++; i < tasks.size(); i = next++) {
      const Task& t = tasks[i];
      const sim::World& world = worlds[t.world];
      EvalRecord record;
      RunResult run;
      try {
        RunOptions run_options =
            run_options_for(t.config, t.seed, options.motion, options.settings);
        run_options.render = render;
        run_options.faults = options.faults;
        if (options.goal_world) run_options.goal = nearest_goal(world);
        run_options.explore = options.explore;
        run_options.max_stops = options.max_stops;
        run = run_simulation(world, calib, run_options);
        record = judge_run(world, t.config, run, options.parallel_tolerance_deg);
      } catch (const std::exception& e) {
        record.world = world.name;
        record.source = world.source;
        record.seed = t.seed;
        record.config = t.config;
        record.error = e.what();
      }
      records[i] = record;
      const std::lock_guard<std::mutex> lock(report_mutex);
      ++done;
      try {
        if (failure) break;
        if (on_run && record.error.empty()) on_run(world, record, run);
        if (progress) progress(done, static_cast<int>(tasks.size()), record);
      } catch (...) {
        failure = std::current_exception();
        next = tasks.size();
        break;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return records;
}

std::vector<EvalSummary> summarize(const std::vector<EvalRecord>& records,
                                   const EvalOptions& options) {
  std::vector<EvalSummary> out;
  for (const EvalConfig& c : options.configs) {
    EvalSummary s;
    s.config = c;
    std::vector<double> clearance, motion, edges, planes, decision, total, latency;
    double spl = 0.0, stops = 0.0;
    int decisions = 0, parallel = 0, explored_runs = 0;
    s.worst_min_clearance_m = std::numeric_limits<double>::infinity();
    for (const EvalRecord& r : records) {
      if (r.config.label() != c.label()) continue;
      ++s.runs;
      if (!r.error.empty()) {
        ++s.errors;
        continue;
      }
      s.successes += r.success;
      s.collisions += r.collision;
      s.person_collisions += r.collision && r.collision_with_person;
      spl += r.spl;
      stops += r.stops;
      decisions += r.decisions;
      parallel += r.parallel_headings;
      s.trusted_legs += r.trusted_legs;
      s.wrong_trusted_legs += r.wrong_trusted_legs;
      s.early_stops += r.early_stops;
      s.legs += r.stops;
      for (const JudgedFault& f : r.faults) {
        FaultTally& t = s.faults[static_cast<int>(f.fault.kind)];
        ++t.injected;
        t.noticed += f.noticed;
        t.trusted += f.trusted;
        t.wrong += f.wrong;
      }
      clearance.push_back(r.min_clearance_m);
      s.worst_min_clearance_m = std::min(s.worst_min_clearance_m, r.min_clearance_m);
      motion.push_back(r.median_motion_ms);
      edges.push_back(r.median_edges_ms);
      planes.push_back(r.median_planes_ms);
      decision.push_back(r.median_decision_ms);
      total.push_back(r.median_stop_ms);
      latency.push_back(r.median_latency_ms);
      s.max_latency_ms = std::max(s.max_latency_ms, r.max_latency_ms);
      if (r.free_share) {
        ++explored_runs;
        s.mean_free_share += *r.free_share;
        s.mean_occupied_near_share += r.occupied_near_share.value_or(0.0);
      }
    }
    if (explored_runs > 0) {
      s.mean_free_share /= explored_runs;
      s.mean_occupied_near_share /= explored_runs;
    }
    if (s.runs > 0) {
      s.success_rate = static_cast<double>(s.successes) / s.runs;
      s.collision_rate = static_cast<double>(s.collisions) / s.runs;
      s.mean_spl = spl / s.runs;
      s.mean_stops = stops / std::max(1, s.runs - s.errors);
    }
    if (clearance.empty()) s.worst_min_clearance_m = 0.0;
    s.parallel_heading_rate = decisions ? static_cast<double>(parallel) / decisions : 0.0;
    s.median_min_clearance_m = median(clearance);
    s.median_motion_ms = median(motion);
    s.median_edges_ms = median(edges);
    s.median_planes_ms = median(planes);
    s.median_decision_ms = median(decision);
    s.median_stop_ms = median(total);
    s.median_latency_ms = median(latency);
    out.push_back(s);
  }
  return out;
}

namespace {

nlohmann::json fault_tally_json(const EvalSummary& s) {
  nlohmann::json out = nlohmann::json::object();
  for (int k = 0; k < sim::kNumFaultKinds; ++k) {
    const FaultTally& t = s.faults[k];
    if (t.injected == 0) continue;
    out[to_string(static_cast<sim::FaultKind>(k))] = {{"injected", t.injected},
                                                      {"noticed", t.noticed},
                                                      {"leg_trusted", t.trusted},
                                                      {"leg_wrong", t.wrong}};
  }
  return out;
}

// Per configuration and fault: how often it struck, how often the navigator noticed it, how
// often the leg it struck was trusted nonetheless, and how often such a leg was wrong.
std::string fault_markdown(const std::vector<EvalSummary>& summary, const EvalOptions& options) {
  std::ostringstream o;
  o << "\n## Faults\n\nInjected: " << options.faults.text()
    << ". Noticed: the navigator recorded the fault (an unusable image retaken, an odometry "
       "reading read again, a bump); trusted: the leg it struck was still taken as good; wrong: "
       "such a leg's estimate was off by more than "
    << kWrongLegPositionM * 100 << " cm + " << kWrongLegFraction * 100 << " % of the leg or "
    << kWrongLegHeadingDeg << " deg.\n\n"
    << "| configuration | fault | injected | noticed | leg trusted | leg wrong |\n"
    << "|---|---|---|---|---|---|\n";
  for (const EvalSummary& s : summary) {
    for (int k = 0; k < sim::kNumFaultKinds; ++k) {
      const FaultTally& t = s.faults[k];
      if (options.faults.probability[k] <= 0.0) continue;
      o << "| " << s.config.label() << " | " << to_string(static_cast<sim::FaultKind>(k)) << " | "
        << t.injected << " | " << t.noticed << " | " << t.trusted << " | " << t.wrong << " |\n";
    }
    o << "| " << s.config.label() << " | all legs | | | " << s.trusted_legs << " | "
      << s.wrong_trusted_legs << " |\n";
  }
  return o.str();
}

}  // namespace

std::string eval_csv(const std::vector<EvalRecord>& records) {
  std::ostringstream o;
  o << "world,source,config,strategy,range_m,method,seed,success,collision,stops,path_length_m,"
       "shortest_"
       "path_m,spl,"
       "min_clearance_m,decisions,parallel_headings,median_motion_ms,median_edges_ms,median_planes_"
       "ms,"
       "median_decision_ms,median_stop_ms,median_latency_ms,max_latency_ms,map_drift_m,wall_time_s,"
       "error\n";
  o << std::setprecision(6);
  for (const EvalRecord& r : records) {
    o << csv_field(r.world) << "," << csv_field(r.source) << "," << r.config.label() << ","
      << to_string(r.config.strategy) << "," << r.config.range_m.value_or(0.0) << ","
      << to_string(r.config.method) << "," << r.seed << "," << r.success << "," << r.collision
      << "," << r.stops << "," << r.path_length_m << ","
      << (r.shortest_path_m ? std::to_string(*r.shortest_path_m) : "") << "," << r.spl << ","
      << r.min_clearance_m << "," << r.decisions << "," << r.parallel_headings << ","
      << r.median_motion_ms << "," << r.median_edges_ms << "," << r.median_planes_ms << ","
      << r.median_decision_ms << "," << r.median_stop_ms << "," << r.median_latency_ms << ","
      << r.max_latency_ms << "," << r.map_drift_m << "," << r.wall_time_s << ","
      << csv_field(r.error) << "\n";
  }
  return o.str();
}

std::string eval_json(const std::vector<EvalRecord>& records,
                      const std::vector<EvalSummary>& summary, const EvalOptions& options) {
  using nlohmann::json;
  json runs = json::array();
  for (const EvalRecord& r : records) {
    runs.push_back(
        {{"world", r.world},
         {"source", r.source},
         {"config", r.config.label()},
         {"method", to_string(r.config.method)},
         {"seed", r.seed},
         {"success", r.success},
         {"collision", r.collision},
         {"collision_with",
          !r.collision ? json(nullptr) : json(r.collision_with_person ? "person" : "obstacle")},
         {"stops", r.stops},
         {"path_length_m", r.path_length_m},
         {"shortest_path_m", r.shortest_path_m ? json(*r.shortest_path_m) : json(nullptr)},
         {"spl", r.spl},
         {"min_clearance_m", r.min_clearance_m},
         {"decisions", r.decisions},
         {"parallel_headings", r.parallel_headings},
         {"median_ms",
          {{"motion", r.median_motion_ms},
           {"edges", r.median_edges_ms},
           {"planes", r.median_planes_ms},
           {"decision", r.median_decision_ms},
           {"stop", r.median_stop_ms},
           {"latency", r.median_latency_ms}}},
         {"max_latency_ms", r.max_latency_ms},
         {"map_drift_m", r.map_drift_m},
         {"reachable_floor_free_share", r.free_share ? json(*r.free_share) : json(nullptr)},
         {"occupied_near_obstacle_share",
          r.occupied_near_share ? json(*r.occupied_near_share) : json(nullptr)},
         {"wall_time_s", r.wall_time_s},
         {"trusted_legs", r.trusted_legs},
         {"wrong_trusted_legs", r.wrong_trusted_legs},
         {"early_stops", r.early_stops},
         {"faults_injected", r.faults.size()},
         {"error", r.error}});
  }
  json configs = json::array();
  for (const EvalSummary& s : summary) {
    configs.push_back({{"config", s.config.label()},
                       {"strategy", to_string(s.config.strategy)},
                       {"range_m", s.config.range_m ? json(*s.config.range_m) : json("unlimited")},
                       {"method", to_string(s.config.method)},
                       {"runs", s.runs},
                       {"successes", s.successes},
                       {"collisions", s.collisions},
                       {"errors", s.errors},
                       {"success_rate", s.success_rate},
                       {"collision_rate", s.collision_rate},
                       {"person_collisions", s.person_collisions},
                       {"mean_spl", s.mean_spl},
                       {"mean_stops", s.mean_stops},
                       {"median_min_clearance_m", s.median_min_clearance_m},
                       {"worst_min_clearance_m", s.worst_min_clearance_m},
                       {"parallel_heading_rate", s.parallel_heading_rate},
                       {"trusted_legs", s.trusted_legs},
                       {"wrong_trusted_legs", s.wrong_trusted_legs},
                       {"early_stops", s.early_stops},
                       {"faults", fault_tally_json(s)},
                       {"median_ms",
                        {{"motion", s.median_motion_ms},
                         {"edges", s.median_edges_ms},
                         {"planes", s.median_planes_ms},
                         {"decision", s.median_decision_ms},
                         {"stop", s.median_stop_ms},
                         {"latency", s.median_latency_ms}}},
                       {"max_latency_ms", s.max_latency_ms}});
  }
  json doc;
  doc["seeds"] = options.seeds;
  doc["parallel_tolerance_deg"] = options.parallel_tolerance_deg;
  doc["conditions"] = options.conditions;
  doc["faults"] = options.faults.text();
  doc["goal"] = options.goal_world ? "world"
                : options.explore  ? "explore_to_completion"
                                   : "explore";
  // The motion every run was given, or null: each method's own (auto for full, 8point for seeds).
  doc["motion"] = options.motion ? json{{"solver", to_string(options.motion->solver)},
                                        {"floor_prior", options.motion->floor_prior}}
                                 : json(nullptr);
  doc["summary"] = configs;
  doc["runs"] = runs;
  return json_text(doc);
}

std::string eval_markdown(const std::vector<EvalSummary>& summary,
                          const std::vector<EvalRecord>& records, const EvalOptions& options) {
  std::ostringstream o;
  o << std::fixed;
  o << "# omninav evaluation\n\n"
    << records.size() << " runs, seeds 0-" << options.seeds - 1
    << " per world and configuration. SPL: Anderson et al. 2018 (success x shortest free path / "
       "max(path, "
       "shortest)). Parallel headings: chosen headings within "
    << std::setprecision(0) << options.parallel_tolerance_deg
    << " deg of the nearest wall's direction ([Textureless-Nav] Fig. 11). Times: medians of the "
       "runs' "
       "per-stop medians.\n\n";
  if (options.conditions != "clean") o << "Imaging conditions: " << options.conditions << ".\n\n";
  if (options.motion && options.motion->solver != RelativePoseSolver::kAuto) {
    o << "Motion solver: " << to_string(options.motion->solver) << ".\n\n";
  }
  if (std::any_of(options.configs.begin(), options.configs.end(),
                  [](const EvalConfig& c) { return c.method == Method::kSeeds; })) {
    o << "Method seeds (configurations named seeds-...): the papers' pipeline alone, every "
         "extension off (no look before the leg, no early stop, no decision without motion, no "
         "unmeasured floor edges, no floor boundary or edge points in the decision, no "
         "floor-triangle refutation, no floor check), motion "
      << (options.motion ? to_string(options.motion->solver) : std::string("8point")) << ".\n\n";
  }
  o << "| configuration | runs | success | collision | errors | SPL | stops | min clearance median "
       "/ worst (m) "
       "| parallel headings | motion ms | edges ms | planes ms | decision ms | stop ms | latency "
       "ms "
       "median / worst |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const EvalSummary& s : summary) {
    o << "| " << s.config.label() << " | " << s.runs << " | " << std::setprecision(1)
      << 100 * s.success_rate << " % | " << 100 * s.collision_rate << " % | " << s.errors << " | "
      << std::setprecision(3) << s.mean_spl << " | " << std::setprecision(1) << s.mean_stops
      << " | " << std::setprecision(2) << s.median_min_clearance_m << " / "
      << s.worst_min_clearance_m << " | " << std::setprecision(1) << 100 * s.parallel_heading_rate
      << " % | " << std::setprecision(0) << s.median_motion_ms << " | " << s.median_edges_ms
      << " | " << s.median_planes_ms << " | " << std::setprecision(1) << s.median_decision_ms
      << " | " << std::setprecision(0) << s.median_stop_ms << " | " << s.median_latency_ms << " / "
      << s.max_latency_ms << " |\n";
  }
  if (options.goal_world) {
    o << "\nGoal: each world's goal nearest to its start (success and SPL mean that goal).\n";
  }
  if (options.explore) {
    o << "\nExplored to completion (success: no frontier left and " << std::setprecision(0)
      << 100 * kExploredFreeShare
      << " % of the reachable floor seen free; no SPL). Mean share of the reachable floor seen "
         "free, and of the occupied cells within "
      << 100 * kNearObstacleM << " cm of an obstacle:";
    for (const EvalSummary& s : summary) {
      o << " " << s.config.label() << " " << std::setprecision(1) << 100 * s.mean_free_share
        << " % / " << 100 * s.mean_occupied_near_share << " %;";
    }
    o << "\n";
  }
  o << "\nCollisions with a person walking (of all the collisions):";
  for (const EvalSummary& s : summary) {
    o << " " << s.config.label() << " " << s.person_collisions << " of " << s.collisions << ";";
  }
  o << "\n";
  o << "\nEarly stops (a leg ended when its floor boundary showed something in the path ahead):";
  for (const EvalSummary& s : summary) {
    o << " " << s.config.label() << " " << s.early_stops << " of " << s.legs << " stops;";
  }
  o << "\n";
  if (options.faults.any()) o << fault_markdown(summary, options);
  bool header = false;
  for (const EvalRecord& r : records) {
    if (r.success) continue;
    if (!header) {
      o << (options.explore ? "\n## Runs that did not explore their floor\n\n"
                            : "\n## Runs that did not reach a goal\n\n")
        << "| world | configuration | seed | outcome | "
           "stops | min clearance (m) |\n|---|---|---|---|---|---|\n";
      header = true;
    }
    o << "| " << r.world << " | " << r.config.label() << " | " << r.seed << " | " << outcome_text(r)
      << " | " << r.stops << " | " << std::setprecision(2) << r.min_clearance_m << " |\n";
  }
  return o.str();
}

}  // namespace omninav::report
