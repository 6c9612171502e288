#include "report/evaluation.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "report/run_outputs.h"
#include "sim/world_io.h"

namespace omninav::report {
namespace {

EvalRecord record(const EvalConfig& c, bool success, bool collision, double spl, double clearance,
                  int stops) {
  EvalRecord r;
  r.world = "w";
  r.config = c;
  r.success = success;
  r.collision = collision;
  r.spl = spl;
  r.min_clearance_m = clearance;
  r.stops = stops;
  r.decisions = 4;
  r.parallel_headings = success ? 3 : 1;
  r.median_stop_ms = 100.0 * stops;
  r.median_latency_ms = 10.0 * stops;
  r.max_latency_ms = 20.0 * stops;
  return r;
}

TEST(Evaluation, SummaryRatesAndMediansPerConfiguration) {
  EvalOptions options;
  const EvalConfig sectors{DecisionStrategy::kSectors, 2.0}, lines{DecisionStrategy::kLines, 2.0};
  options.configs = {sectors, lines};
  std::vector<EvalRecord> records = {
      record(sectors, true, false, 0.9, 0.5, 10), record(sectors, true, false, 0.7, 0.3, 12),
      record(sectors, false, true, 0.0, 0.25, 3), record(lines, true, false, 0.8, 0.6, 9)};
  EvalRecord failed = record(lines, false, false, 0.0, 0.0, 0);
  failed.error = "world.yaml:3: walls: bad";
  records.push_back(failed);
  const std::vector<EvalSummary> s = summarize(records, options);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].runs, 3);
  EXPECT_EQ(s[0].successes, 2);
  EXPECT_EQ(s[0].collisions, 1);
  EXPECT_NEAR(s[0].success_rate, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s[0].mean_spl, (0.9 + 0.7) / 3.0, 1e-12);  // a failure counts as SPL 0
  EXPECT_NEAR(s[0].median_min_clearance_m, 0.3, 1e-12);
  EXPECT_NEAR(s[0].worst_min_clearance_m, 0.25, 1e-12);
  EXPECT_NEAR(s[0].parallel_heading_rate, 7.0 / 12.0, 1e-12);
  EXPECT_NEAR(s[0].median_stop_ms, 1000.0, 1e-9);
  EXPECT_NEAR(s[0].median_latency_ms, 100.0, 1e-9);  // the median of the runs' medians
  EXPECT_NEAR(s[0].max_latency_ms, 240.0, 1e-9);     // the worst stop of any run
  // An error is a run that counts as not successful, never a hidden one.
  EXPECT_EQ(s[1].runs, 2);
  EXPECT_EQ(s[1].errors, 1);
  EXPECT_NEAR(s[1].success_rate, 0.5, 1e-12);

  const std::string csv = eval_csv(records);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);  // header + 5 runs
  EXPECT_NE(csv.find("world.yaml:3: walls: bad"), std::string::npos);
  const nlohmann::json doc = nlohmann::json::parse(eval_json(records, s, options));
  EXPECT_EQ(doc["summary"].size(), 2u);
  EXPECT_EQ(doc["runs"].size(), 5u);
  EXPECT_EQ(doc["summary"][0]["config"], "sectors@2m");
  const std::string md = eval_markdown(s, records, options);
  EXPECT_NE(md.find("| sectors@2m | 3 | 66.7 % | 33.3 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("collision"), std::string::npos);
  EXPECT_NE(md.find("| 1000 | 100 / 240 |"), std::string::npos) << md;
  EXPECT_EQ(doc["summary"][0]["max_latency_ms"], 240.0);
}

// --method seeds,full: each method is a configuration of its own, named apart, in every table.
TEST(Evaluation, MethodsAreConfigurationsOfTheirOwn) {
  EvalOptions options;
  const EvalConfig seeds{DecisionStrategy::kSectors, 2.0, Method::kSeeds}, full;
  options.configs = {seeds, full};
  EXPECT_EQ(seeds.label(), "seeds-sectors@2m");
  EXPECT_EQ(full.label(), "sectors@2m");
  const std::vector<EvalRecord> records = {record(seeds, false, true, 0.0, 0.1, 3),
                                           record(full, true, false, 0.9, 0.5, 10)};
  const std::vector<EvalSummary> s = summarize(records, options);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].collisions, 1);
  EXPECT_EQ(s[1].successes, 1);
  const std::string md = eval_markdown(s, records, options);
  EXPECT_NE(md.find("| seeds-sectors@2m | 1 | 0.0 % | 100.0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sectors@2m | 1 | 100.0 % | 0.0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("Method seeds"), std::string::npos) << md;
  const std::string csv = eval_csv(records);
  EXPECT_NE(csv.find(",range_m,method,seed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",seeds-sectors@2m,sectors,2,seeds,"), std::string::npos) << csv;
  const nlohmann::json doc = nlohmann::json::parse(eval_json(records, s, options));
  EXPECT_EQ(doc["summary"][0]["method"], "seeds");
  EXPECT_EQ(doc["summary"][1]["method"], "full");
  EXPECT_EQ(doc["runs"][0]["method"], "seeds");
  EXPECT_TRUE(doc["motion"].is_null());  // each method's own
  // The options each configuration runs with come from apply_method.
  EXPECT_EQ(run_options_for(seeds, 0).method, Method::kSeeds);
  EXPECT_FALSE(run_options_for(seeds, 0).navigator.early_stop);
  EXPECT_EQ(run_options_for(seeds, 0).navigator.pipeline.motion.solver,
            RelativePoseSolver::kEightPoint);
  MotionOptions planar;
  set_motion_solver(RelativePoseSolver::kPlanar, &planar);
  EXPECT_EQ(run_options_for(seeds, 0, planar).navigator.pipeline.motion.solver,
            RelativePoseSolver::kPlanar);
  EXPECT_TRUE(run_options_for(full, 0).navigator.early_stop);
}

// Faults are tallied per kind over a configuration's runs, and the markdown shows each kind that
// was asked for.
TEST(Evaluation, FaultsTalliedPerKind) {
  EvalOptions options;
  options.faults = sim::parse_fault_spec("drop=0.1,slip=0.05,bump=0.01", "faults");
  const EvalConfig c;
  const auto fault = [](sim::FaultKind kind, bool noticed, bool trusted, bool wrong) {
    JudgedFault f;
    f.fault.kind = kind;
    f.noticed = noticed;
    f.trusted = trusted;
    f.wrong = wrong;
    return f;
  };
  EvalRecord a = record(c, true, false, 0.9, 0.5, 10), b = record(c, true, false, 0.8, 0.5, 11);
  a.faults = {fault(sim::FaultKind::kDrop, true, true, false),
              fault(sim::FaultKind::kSlip, false, true, true)};
  b.faults = {fault(sim::FaultKind::kDrop, true, false, false),
              fault(sim::FaultKind::kSlip, false, false, false)};
  a.trusted_legs = 9;
  a.wrong_trusted_legs = 1;
  b.trusted_legs = 10;
  const std::vector<EvalSummary> s = summarize({a, b}, options);
  ASSERT_EQ(s.size(), 1u);
  const FaultTally& drop = s[0].faults[static_cast<int>(sim::FaultKind::kDrop)];
  const FaultTally& slip = s[0].faults[static_cast<int>(sim::FaultKind::kSlip)];
  EXPECT_EQ(drop.injected, 2);
  EXPECT_EQ(drop.noticed, 2);
  EXPECT_EQ(drop.trusted, 1);
  EXPECT_EQ(slip.injected, 2);
  EXPECT_EQ(slip.wrong, 1);
  EXPECT_EQ(s[0].trusted_legs, 19);
  EXPECT_EQ(s[0].wrong_trusted_legs, 1);
  const std::string md = eval_markdown(s, {a, b}, options);
  EXPECT_NE(md.find("| sectors@2m | drop | 2 | 2 | 1 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sectors@2m | slip | 2 | 0 | 1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sectors@2m | bump | 0 | 0 | 0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sectors@2m | all legs | | | 19 | 1 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| black |"), std::string::npos) << md;
  const nlohmann::json doc = nlohmann::json::parse(eval_json({a, b}, s, options));
  EXPECT_EQ(doc["faults"], "drop=0.1,slip=0.05,bump=0.01");
  EXPECT_EQ(doc["summary"][0]["faults"]["slip"]["leg_wrong"], 1);
}

TEST(Evaluation, UnlimitedRangeKeepsTheDefaultWidthAndFloorReach) {
  const RunOptions o = run_options_for({DecisionStrategy::kSectors, std::nullopt}, 3);
  EXPECT_EQ(o.seed, 3u);
  EXPECT_GT(o.navigator.pipeline.decision.range_m, 100.0);
  EXPECT_NEAR(o.navigator.pipeline.decision.min_width_rad({}), DecisionOptions{}.min_width_rad({}),
              1e-12);
  ASSERT_TRUE(o.navigator.pipeline.floor_boundary_range_m);
  EXPECT_DOUBLE_EQ(*o.navigator.pipeline.floor_boundary_range_m, DecisionOptions{}.range_m);
  EXPECT_EQ((EvalConfig{DecisionStrategy::kLines, std::nullopt}.label()), "lines@unlimited");
  EXPECT_EQ((EvalConfig{DecisionStrategy::kLines, 3.5}.label()), "lines@3.5m");
}

TEST(Evaluation, JudgeComputesSplAgainstTheShortestFreePath) {
  const sim::World world = sim::load_world("corridor_20m");
  RunResult run;
  run.success = true;
  run.path_length_m = 25.0;
  const EvalRecord r = judge_run(world, EvalConfig{}, run, 10.0);
  ASSERT_TRUE(r.shortest_path_m.has_value());
  EXPECT_NEAR(*r.shortest_path_m, 18.75, 0.1);  // start to the goal disk's edge
  EXPECT_NEAR(r.spl, *r.shortest_path_m / 25.0, 1e-12);
  run.success = false;
  EXPECT_EQ(judge_run(world, EvalConfig{}, run, 10.0).spl, 0.0);
}

// With a goal, SPL's shortest path is to that goal (not the world's): (0, 10) is 9.25 m away
// (start (0, 0), radius 0.75); early stops are counted per run and per configuration.
TEST(Evaluation, GoalRunsJudgedAgainstTheirGoalAndEarlyStopsCounted) {
  const sim::World world = sim::load_world("corridor_20m");
  ASSERT_TRUE(nearest_goal(world));
  EXPECT_NEAR(nearest_goal(world)->position.y(), 19.5, 1e-12);
  RunResult run;
  run.success = true;
  run.path_length_m = 10.0;
  run.goal = sim::Goal{Eigen::Vector2d(0.0, 10.0), 0.75};
  for (int i = 0; i < 3; ++i) {
    JudgedStop s;
    s.stop.early_stop = i == 1;
    run.stops.push_back(s);
  }
  const EvalRecord r = judge_run(world, EvalConfig{}, run, 10.0);
  ASSERT_TRUE(r.shortest_path_m.has_value());
  EXPECT_NEAR(*r.shortest_path_m, 9.25, 0.1);
  EXPECT_NEAR(r.spl, *r.shortest_path_m / 10.0, 1e-12);
  EXPECT_EQ(r.early_stops, 1);
  EvalOptions options;
  options.goal_world = true;
  const std::vector<EvalSummary> s = summarize({r}, options);
  EXPECT_EQ(s[0].early_stops, 1);
  EXPECT_EQ(s[0].legs, 3);
  const nlohmann::json doc = nlohmann::json::parse(eval_json({r}, s, options));
  EXPECT_EQ(doc["goal"], "world");
  EXPECT_EQ(doc["summary"][0]["early_stops"], 1);
  EXPECT_EQ(doc["runs"][0]["early_stops"], 1);
  const std::string md = eval_markdown(s, {r}, options);
  EXPECT_NE(md.find("sectors@2m 1 of 3 stops"), std::string::npos) << md;
  // run.json names the goal and counts the early stops.
  const RunOptions default_options;  // (a temporary here trips GCC 12's -Wmaybe-uninitialized)
  const nlohmann::json run_doc = nlohmann::json::parse(run_json(run, default_options));
  EXPECT_NEAR(run_doc["goal"]["y"].get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(run_doc["goal"]["radius_m"].get<double>(), 0.75, 1e-12);
  EXPECT_EQ(run_doc["early_stops"], 1);
  EXPECT_EQ(run_doc["per_stop"][1]["early_stop"]["stopped"], true);
  EXPECT_EQ(run_doc["per_stop"][1]["decided_by"], "fixed_turn");
  RunResult exploring;
  EXPECT_TRUE(nlohmann::json::parse(run_json(exploring, default_options))["goal"].is_null());
  // The judged world keeps that goal only.
  EXPECT_EQ(world_for_goal(world, run.goal).goals.size(), 1u);
  EXPECT_EQ(world_for_goal(world, std::nullopt).goals.size(), world.goals.size());
}

// A world's name is free text: in the SVG's title it is escaped, so the file stays XML.
TEST(TopViewSvg, EscapesTheWorldsName) {
  sim::World world = sim::load_world("corridor_20m");
  world.name = "hall <B> & co";
  const std::string svg = topview_svg(RunResult{}, world);
  EXPECT_NE(svg.find("hall &lt;B&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(svg.find("<B>"), std::string::npos);
}

// The library names its own fields (the CLI maps them to its flags: app/cli_test.cc).
TEST(Evaluation, BadOptionsAreNamed) {
  EvalOptions o;
  o.seeds = 0;
  try {
    o.check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "eval options: seeds: must be >= 1");
    EXPECT_EQ(e.field(), "seeds");
  }
  o = EvalOptions{};
  o.configs.clear();
  EXPECT_THROW(o.check(), InputError);
  // The motion options of every run are checked once, before the first.
  o = EvalOptions{};
  o.motion.emplace().min_tracks = 3;
  try {
    o.check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "motion options: min_tracks: must be in [8, 100000] (got 3)");
  }
}

}  // namespace
}  // namespace omninav::report

namespace omninav::report {
namespace {

// An error writing a run's files (a full disk under --keep-runs) reaches the caller as the error
// it is, after every job has stopped: it was thrown on a worker thread and terminated the process.
TEST(RunEvaluation, AnErrorOfOnRunIsRethrownAfterTheJobsStop) {
  sim::World world = sim::load_world("corridor_20m");
  world.max_stops = 1;
  EvalOptions options;
  options.seeds = 3;
  options.jobs = 2;
  int calls = 0;
  try {
    run_evaluation({world}, load_calibration("default"), options, {},
                   [&](const sim::World&, const EvalRecord&, const RunResult&) {
                     ++calls;
                     throw_input_error("runs/x/run.json", 0, "", "cannot write file");
                   });
    FAIL() << "the error was lost";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "runs/x/run.json: cannot write file");
  }
  EXPECT_EQ(calls, 1);  // no run is reported after the first failure
}

}  // namespace
}  // namespace omninav::report

namespace omninav::report {
namespace {

// --explore: two stops are not enough to explore the corner, and the eval says so in words and in
// its shares; exploring with a goal or with the seeds' method (no planner) is refused, named.
TEST(RunEvaluation, ExploringRunsAreJudgedByTheFloorTheySaw) {
  EvalOptions options;
  options.seeds = 1;
  options.explore = true;
  options.max_stops = 2;
  const std::vector<EvalRecord> records =
      run_evaluation({sim::load_world("corner")}, load_calibration("default"), options);
  ASSERT_EQ(records.size(), 1u);
  const EvalRecord& r = records[0];
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.stops, 2);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.explored);
  ASSERT_TRUE(r.free_share.has_value());
  EXPECT_GT(*r.free_share, 0.05);
  EXPECT_LT(*r.free_share, 0.9);
  EXPECT_FALSE(r.shortest_path_m.has_value());  // no goal, no SPL
  EXPECT_EQ(outcome_text(r), "stops used up");
  const std::string md = eval_markdown(summarize(records, options), records, options);
  EXPECT_NE(md.find("Explored to completion"), std::string::npos);
  EXPECT_NE(md.find("Runs that did not explore their floor"), std::string::npos);
  EvalOptions both = options;
  both.goal_world = true;
  EXPECT_THROW(both.check(), InputError);
  EvalOptions seeds = options;
  seeds.configs = {EvalConfig{}};
  seeds.configs[0].method = Method::kSeeds;
  EXPECT_THROW(seeds.check(), InputError);
  EvalOptions zero = options;
  zero.max_stops = 0;
  EXPECT_THROW(zero.check(), InputError);
}

}  // namespace
}  // namespace omninav::report
