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
#include "report/evaluation.h"
#include "report/run_outputs.h"
#include "report/run_report.h"
#include "sim/world_io.h"

namespace omninav::app {
namespace {

struct EvalArgs {
  std::string worlds;
  std::string calib = "default";
  std::string out = "out/eval";
  std::string strategy = "sectors";
  std::string ranges = "2";
  int seeds = 2;
  int jobs = 1;
  int limit = 0;
  bool keep_runs = true;
  std::string conditions = "clean";
  std::string faults;
  std::string methods = "full";
  std::optional<std::string> motion;  // unset: each method's (auto for full, 8point for seeds)
  std::string goal;      // empty: explore; "world": each world's goal nearest to its start
  bool explore = false;  // explore to completion
  int max_stops = 0;     // 0: each world's
  SettingsFlags settings;
};

// The worlds: every *.yaml of a directory (in name order), or a comma-separated list of files and
// built-in names.
std::vector<sim::World> load_worlds(const std::string& spec, int limit) {
  std::vector<std::string> names;
  std::error_code ec;
  if (std::filesystem::is_directory(spec, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(spec, ec)) {
      if (entry.path().extension() != ".yaml") continue;
      // A .yaml that is no file (a link loop, a dangling link, a FIFO, a folder) is refused, as
      // --images does: dropped silently it would change the set evaluated.
      std::error_code file_ec;
      if (!entry.is_regular_file(file_ec)) {
        throw InputError(entry.path().string() + ": --worlds: not a regular file" +
                         (file_ec ? " (" + file_ec.message() + ")" : ""));
      }
      names.push_back(entry.path().string());
    }
    if (ec) throw InputError(spec + ": --worlds: cannot read directory: " + ec.message());
    std::sort(names.begin(), names.end());
    if (names.empty())
      throw InputError("--worlds: no .yaml world files in directory '" + spec + "'");
  } else {
    for (const std::string& item : split_commas(spec)) {
      if (!item.empty()) names.push_back(item);
    }
    if (names.empty())
      throw InputError("--worlds: expected a directory, world files or built-in names");
  }
  if (limit > 0 && static_cast<int>(names.size()) > limit) names.resize(limit);
  std::vector<sim::World> worlds;
  for (const std::string& n : names) {
    worlds.push_back(sim::load_world(n));
    // Each world's runs go to runs/<its name>: two worlds of one name would share them.
    for (size_t k = 0; k + 1 < worlds.size(); ++k) {
      if (worlds[k].name == worlds.back().name) {
        throw InputError("--worlds: '" + names[k] + "' and '" + n + "' are both named '" +
                         worlds.back().name + "' (their runs would share runs/" +
                         worlds.back().name + ")");
      }
    }
  }
  return worlds;
}

// --method: a comma-separated list of method names (each once), in the order given.
std::vector<Method> parse_methods(const std::string& list) {
  std::vector<Method> methods;
  for (const std::string& item : split_commas(list)) {
    const Method m = method_flag(item);
    if (std::find(methods.begin(), methods.end(), m) != methods.end())
      throw InputError("--method: '" + item + "' given twice");
    methods.push_back(m);
  }
  return methods;
}

std::vector<report::EvalConfig> parse_configs(const std::string& methods,
                                              const std::string& strategy,
                                              const std::string& ranges) {
  std::vector<DecisionStrategy> strategies;
  if (strategy == "sectors" || strategy == "both") strategies.push_back(DecisionStrategy::kSectors);
  if (strategy == "lines" || strategy == "both") strategies.push_back(DecisionStrategy::kLines);
  if (strategies.empty())
    throw InputError("--strategy: expected sectors, lines or both, got '" + strategy + "'");
  std::vector<std::optional<double>> values;
  for (const std::string& item : split_commas(ranges)) {
    if (item == "unlimited") {
      if (std::find(values.begin(), values.end(), std::nullopt) != values.end())
        throw InputError("--range-m: unlimited given twice");
      values.push_back(std::nullopt);
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v >= kMinRangeM && v <= kMaxRangeM)) {
      throw InputError("--range-m: expected metres in [0.1, 1000] or 'unlimited', got '" + item +
                       "'");
    }
    if (std::find(values.begin(), values.end(), std::optional<double>(v)) != values.end())
      throw InputError("--range-m: " + item + " given twice");
    values.push_back(v);
  }
  std::vector<report::EvalConfig> configs;
  for (Method m : parse_methods(methods)) {
    for (DecisionStrategy s : strategies) {
      for (const std::optional<double>& r : values) configs.push_back({s, r, m});
    }
  }
  return configs;
}

void run_eval(const EvalArgs& args, const Streams& io) {
  report::EvalOptions options;
  options.seeds = args.seeds;
  options.jobs = args.jobs;
  options.configs = parse_configs(args.methods, args.strategy, args.ranges);
  if (args.limit < 0) throw InputError("--limit: must be >= 0 (0: all worlds)");
  conditions_flag(sim::RenderOptions{}, args.conditions);  // bad names: an error naming the flag
  options.conditions = args.conditions;
  options.faults = sim::parse_fault_spec(args.faults, "--faults");
  if (args.motion) apply_motion_flag(*args.motion, &options.motion.emplace());
  if (!args.goal.empty() && args.goal != "world")
    throw InputError("--goal: expected 'world' (each world's goal nearest to its start), got '" +
                     args.goal + "'");
  options.goal_world = args.goal == "world";
  if (args.explore && options.goal_world)
    throw InputError("--explore: explores to completion; not with --goal");
  options.explore = args.explore;
  if (args.max_stops < 0 || args.max_stops > sim::kMaxStops)
    throw InputError("--max-stops: must be >= 0 (0: each world's max_stops) and at most " +
                     std::to_string(sim::kMaxStops));
  if (args.max_stops > 0) options.max_stops = args.max_stops;
  options.settings = args.settings.settings();
  options.check();
  const Calibration calib = load_calibration(args.calib);
  const std::vector<sim::World> worlds = load_worlds(args.worlds, args.limit);
  const std::filesystem::path dir(args.out);
  // Every file of the evaluation in one commit at the end: stopped or failed half-way, the folder
  // keeps the earlier evaluation whole (its runs/ with its eval.*).
  OutputBatch outputs;
  make_out_directory(outputs, args.out, "--out");
  make_out_directory(outputs, (dir / "runs").string(), "--out");

  const int total = static_cast<int>(worlds.size() * options.configs.size() * options.seeds);
  io.out << "evaluating " << worlds.size() << " worlds x " << options.configs.size()
         << " configurations x " << options.seeds << " seeds = " << total << " runs, "
         << options.jobs << " at a time\n"
         << std::flush;
  int successes = 0;
  const auto progress = [&](int done, int n, const report::EvalRecord& r) {
    successes += r.success;
    const int width = 30, filled = width * done / n;
    io.out << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
           << std::setw(4) << done << "/" << n << "  " << r.world << " " << r.config.label()
           << " seed " << r.seed << ": " << report::outcome_text(r) << ", " << r.stops << " stops, "
           << std::fixed << std::setprecision(1) << r.wall_time_s << " s (" << successes
           << " successes so far)\n"
           << std::flush;
  };
  const auto on_run = [&](const sim::World& world, const report::EvalRecord& r,
                          const report::RunResult& run) {
    if (!args.keep_runs) return;
    const std::filesystem::path run_dir =
        dir / "runs" /
        safe_file_name(r.world + "_" + r.config.label() + "_s" + std::to_string(r.seed));
    outputs.make_directories(run_dir);
    report::RunOptions run_options =
        report::run_options_for(r.config, r.seed, options.motion, options.settings);
    run_options.goal = run.goal;
    outputs.add_text(run_dir / "run.json", report::run_json(run, run_options));
    report::add_topview_png(outputs, run_dir / "topview.png", run,
                            report::world_for_goal(world, run.goal));
  };
  const std::vector<report::EvalRecord> records =
      report::run_evaluation(worlds, calib, options, progress, on_run);
  const std::vector<report::EvalSummary> summary = report::summarize(records, options);
  const std::string md = report::eval_markdown(summary, records, options);
  outputs.add_text(dir / "eval.csv", report::eval_csv(records));
  outputs.add_text(dir / "eval.json", report::eval_json(records, summary, options));
  outputs.add_text(dir / "eval.md", md);
  outputs.add_text(dir / "report.html", report::eval_report_html(md));
  outputs.commit();
  io.out << md << "wrote " << (dir / "eval.csv").string() << ", " << (dir / "eval.json").string()
         << ", " << (dir / "eval.md").string() << ", " << (dir / "report.html").string() << "\n";
}

}  // namespace

void add_eval_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Run the closed loop over many worlds and seeds; tables of the outcomes");
  cmd->add_option(
         "--worlds", args->worlds,
         "Directory of world YAML files, or a comma-separated list of files / built-in names")
      ->required();
  cmd->add_option("--seeds", args->seeds, "Seeds per world and configuration (0 .. K-1)")
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Runs in parallel")->capture_default_str();
  cmd->add_option("--strategy", args->strategy, "sectors, lines or both")->capture_default_str();
  cmd->add_option("--range-m", args->ranges, "Search ranges, comma-separated metres or 'unlimited'")
      ->capture_default_str();
  cmd->add_option("--max-stops", args->max_stops,
                  "Stops at most per run (0: each world's max_stops)")
      ->capture_default_str();
  cmd->add_option("--limit", args->limit, "Only the first N worlds (0: all)")
      ->capture_default_str();
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output directory (eval.csv, eval.json, eval.md, runs/)")
      ->capture_default_str();
  cmd->add_flag("!--no-runs", args->keep_runs, "Do not write each run's run.json and topview.png");
  cmd->add_option("--conditions", args->conditions, conditions_flag_help())->capture_default_str();
  cmd->add_option("--faults", args->faults, kFaultsFlagHelp);
  cmd->add_option("--method", args->methods,
                  "Comma-separated methods, each a configuration: full (every extension to the "
                  "seeds) or seeds (the papers' pipeline alone)")
      ->capture_default_str();
  cmd->add_option_function<std::string>(
      "--motion", [args](const std::string& v) { args->motion = v; }, kMotionFlagMethodHelp);
  cmd->add_option("--goal", args->goal,
                  "'world': each world's goal nearest to its start is the goal (success and SPL "
                  "mean it); default: explore, any goal counts");
  cmd->add_flag("--explore", args->explore,
                "Each run explores to completion over the occupancy grid's frontiers (success: "
                "explored, 90 % of the reachable floor seen free; with --method full)");
  add_settings_flags(cmd, &args->settings);
  cmd->callback([args, &io]() {
    naming_flags({{"eval options", "seeds", "--seeds"},
                  {"eval options", "jobs", "--jobs"},
                  {"eval options", "configs", "--strategy"}},
                 [&] { run_eval(*args, io); });
  });
}

}  // namespace omninav::app
