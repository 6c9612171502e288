#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "motion/leg_motion.h"
#include "navigation/heading_decision.h"
#include "report/sim_run.h"
#include "sim/world.h"

namespace omninav::report {

// One configuration the harness compares: a decision strategy at a search range, by a method.
struct EvalConfig {
  DecisionStrategy strategy = DecisionStrategy::kSectors;
  // Unset: unlimited (every point counts; empty areas keep the 2 m width).
  std::optional<double> range_m = 2.0;
  Method method = Method::kFull;
  std::string label() const;  // "sectors@2m", "lines@unlimited", "seeds-sectors@2m"
};

struct EvalOptions {
  // The motion stage of every run (solver, floor prior, ...); unset: each method's own
  // (apply_method).
  std::optional<MotionOptions> motion;
  int seeds = 2;  // seeds 0 .. seeds-1 per world and configuration
  int jobs = 1;   // runs in parallel
  std::vector<EvalConfig> configs = {EvalConfig{}};
  double parallel_tolerance_deg =
      10.0;  // [Textureless-Nav] Fig. 11: a heading this close to a wall's direction
  // The imaging conditions of every run (sim::apply_conditions on the default RenderOptions).
  std::string conditions = "clean";
  sim::FaultSpec faults;  // injected in every run (sim/faults.h)
  // Goal-directed runs: each world's goal nearest to its start (report::nearest_goal) is the goal,
  // success and SPL mean that goal. False: explore, any goal counts.
  bool goal_world = false;
  // Explore to completion (RunOptions::explore; not with goal_world): success means explored.
  bool explore = false;
  std::optional<int> max_stops;  // every run's (RunOptions::max_stops); unset: each world's
  // The user's settings of the declared options (common/options.h: `--set`, `--options`), applied
  // to every run after its configuration's method and strategy.
  std::vector<Setting> settings;
  void check() const;  // throws InputError naming the option (the motion's too)
};

// One run of the harness, judged.
struct EvalRecord {
  std::string world;   // the world's name
  std::string source;  // its file
  uint64_t seed = 0;
  EvalConfig config;
  bool success = false, collision = false;
  bool collision_with_person = false;
  int stops = 0;
  double path_length_m = 0.0;
  std::optional<double> shortest_path_m;  // the shortest free path (sim::shortest_free_path_m)
  double spl = 0.0;  // success * shortest / max(path, shortest) (Anderson et al. 2018)
  double min_clearance_m = 0.0;
  int decisions = 0;          // stops whose decision chose a heading
  int parallel_headings = 0;  // ... within parallel_tolerance_deg of the nearest wall's direction
  double median_motion_ms = 0, median_edges_ms = 0, median_planes_ms = 0, median_decision_ms = 0,
         median_stop_ms = 0;
  double median_latency_ms = 0, max_latency_ms = 0;  // StopRecord::latency_ms over the stops
  double map_drift_m = 0.0;
  double wall_time_s = 0.0;
  int trusted_legs = 0, wrong_trusted_legs = 0;  // JudgedStop::trusted, ::wrong
  int early_stops = 0;                           // legs that stopped early (StopRecord::early_stop)
  std::vector<JudgedFault> faults;               // injected, with the navigator's response
  std::string error;                             // a run that threw (reported, never hidden)
  // Exploring to completion (EvalOptions::explore): the share of the reachable floor its grid
  // marks free, and of its occupied cells near an obstacle (GridJudgement).
  std::optional<double> free_share, occupied_near_share;
  bool explored = false;  // ... and the navigator found no frontier left
};

// A run's outcome in words: "success", "collision", "stops used up", "error: ..."; exploring,
// "explored, N % of the floor free" when it said explored short of the share success needs.
std::string outcome_text(const EvalRecord& r);

// The faults of one kind over a configuration's runs.
struct FaultTally {
  int injected = 0, noticed = 0, trusted = 0, wrong = 0;  // as JudgedFault counts them
};

// A configuration's figures over all its runs.
struct EvalSummary {
  EvalConfig config;
  int runs = 0, successes = 0, collisions = 0, errors = 0;
  int person_collisions = 0;  // of the collisions, those with a person walking
  double success_rate = 0, collision_rate = 0, mean_spl = 0, mean_stops = 0;
  double median_min_clearance_m = 0, worst_min_clearance_m = 0;
  double parallel_heading_rate = 0;  // over all decisions
  int trusted_legs = 0, wrong_trusted_legs = 0;
  int early_stops = 0, legs = 0;  // legs stopped early, of all stops
  FaultTally faults[sim::kNumFaultKinds];
  double median_motion_ms = 0, median_edges_ms = 0, median_planes_ms = 0, median_decision_ms = 0,
         median_stop_ms = 0;
  double median_latency_ms = 0, max_latency_ms = 0;  // of the runs' medians; the worst stop
  // Exploring: the means of EvalRecord::free_share and occupied_near_share (0 without).
  double mean_free_share = 0, mean_occupied_near_share = 0;
};

// The options a configuration runs with (its method's, apply_method; the navigator's defaults
// otherwise), with `motion` (EvalOptions::motion) when given.
// The user's `settings` (EvalOptions::settings) come last.
RunOptions run_options_for(const EvalConfig& config, uint64_t seed,
                           const std::optional<MotionOptions>& motion = std::nullopt,
                           const std::vector<Setting>& settings = {});

// Judges one finished run (SPL, Fig. 11 parallel headings, median stage times). With a goal
// (RunResult::goal), SPL's shortest path is to that goal.
EvalRecord judge_run(const sim::World& world, const EvalConfig& config, const RunResult& run,
                     double parallel_tolerance_deg);

// Runs every world x configuration x seed, `jobs` at a time; `progress(done, total, record)` is
// called as each run finishes (from the worker threads, serialised). Records come back in a
// fixed order whatever the jobs.
std::vector<EvalRecord> run_evaluation(
    const std::vector<sim::World>& worlds, const Calibration& calib, const EvalOptions& options,
    const std::function<void(int, int, const EvalRecord&)>& progress = {},
    const std::function<void(const sim::World&, const EvalRecord&, const RunResult&)>& on_run = {});

std::vector<EvalSummary> summarize(const std::vector<EvalRecord>& records,
                                   const EvalOptions& options);

std::string eval_csv(const std::vector<EvalRecord>& records);
std::string eval_json(const std::vector<EvalRecord>& records,
                      const std::vector<EvalSummary>& summary, const EvalOptions& options);
std::string eval_markdown(const std::vector<EvalSummary>& summary,
                          const std::vector<EvalRecord>& records, const EvalOptions& options);

}  // namespace omninav::report
