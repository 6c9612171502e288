// Issue 11's motion figures: rendered forward legs (10 images over 1.25 m, a little heading
// drift) of several cameras in several scenarios, each run through the real pipeline seam
// (process_leg, default PipelineOptions, the leg's odometry distance) and judged against the
// ground truth (this is evaluation code):
//
// - motion: the leg's status; for `ok` legs the last frame's rotation error and
//   translation-direction error against the true cam0_from_camk. A leg is *estimated* when `ok`,
//   *rejected* otherwise, and *wrong* when `ok` with rotation > 1 deg or direction > 5 deg off.
// - edge points: those of result.edges within 3 m of camera 0, taken to the world with the TRUE
//   world_from_cam0, and their distance to the true surfaces (sim::distance_to_surfaces): median
//   and share beyond 10 cm (pooled over the legs of a row).
//
// Issue 11 asks, per camera: no wrong leg; at least 90 % estimated; on those, rotation < 0.3 deg
// and direction < 2 deg (judged here on the median, with the number of legs above either bound
// shown); edge points median < 2 cm within 3 m and at most 5 % beyond 10 cm.
//
// Cameras: the built-ins and bench/cameras/*.yaml (hyperboloids of other fields of view and
// resolutions). Scenarios: the table in `all_scenarios()` below; worlds are built-ins or
// bench/worlds/*.yaml. Legs of a scenario have the same poses for every camera.
//
// ./build/release/bench/motion_study [--cameras a,b,...] [--scenarios a,b,...] [--legs N]
//     [--jobs N] [--csv FILE] [--motion NAME] [--conditions LIST] [--tilt DEG]
//
// --motion sets MotionOptions::solver (8point, planar, auto); --tilt makes every leg's robot
// pitch and roll by up to DEG (LegSpec::tilt_wobble_deg); --conditions renders every leg once
// per listed condition (sim::apply_conditions; '+' combines names, e.g. clean,noise,jpeg+gloss)
// and tabulates them per condition. --csv: one row per leg.
//
// Markdown tables go to stdout, progress to stderr. Ceres logs through glog; GLOG_minloglevel=1
// in the environment silences its warnings.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "camera/calibration.h"
#include "common/error.h"
#include "common/stats.h"
#include "pipeline/process_leg.h"
#include "sim/ground_truth.h"
#include "sim/render_conditions.h"
#include "support/rendered_leg.h"

namespace {

using namespace omninav;

// Issue 11's bounds.
constexpr double kWrongRotationDeg = 1.0;
constexpr double kWrongDirectionDeg = 5.0;
constexpr double kMinEstimatedShare = 0.9;
constexpr double kGoodRotationDeg = 0.3;
constexpr double kGoodDirectionDeg = 2.0;
constexpr double kEdgeRangeM = 3.0;
constexpr double kMaxEdgeMedianM = 0.02;
constexpr double kFarEdgeM = 0.10;
constexpr double kMaxFarEdgeShare = 0.05;

const std::string kBenchDir = OMNINAV_BENCH_DIR;

// ---- options -----------------------------------------------------------------------------------

struct Args {
  std::vector<std::string> cameras;    // empty: all
  std::vector<std::string> scenarios;  // empty: all
  std::vector<std::string> conditions;
  int legs = 10;  // per scenario, camera and condition
  int jobs = 2;
  std::string csv;
  std::string motion;
  double tilt_deg = 0.0;  // LegSpec::tilt_wobble_deg of every leg
};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "motion_study: error: " << message << "\n";
  std::exit(2);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

int parse_positive(const std::string& opt, const std::string& value) {
  size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(value, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != value.size() || n < 1) fail(opt + ": invalid value '" + value + "'");
  return n;
}

void print_usage() {
  std::cout << "usage: motion_study [--cameras a,b,...] [--scenarios a,b,...] [--legs N] "
               "[--jobs N]\n"
               "                    [--csv FILE] [--motion NAME] [--conditions LIST] [--tilt DEG]\n"
               "cameras: built-in names, calibration files, or names of bench/cameras/*.yaml\n";
}

Args parse_args(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt == "--help" || opt == "-h") {
      print_usage();
      std::exit(0);
    }
    if (i + 1 >= argc) fail(opt + ": missing value");
    const std::string value = argv[++i];
    if (opt == "--cameras") {
      args.cameras = split_list(value);
    } else if (opt == "--scenarios") {
      args.scenarios = split_list(value);
    } else if (opt == "--conditions") {
      args.conditions = split_list(value);
    } else if (opt == "--tilt") {
      try {
        args.tilt_deg = std::stod(value);
      } catch (const std::logic_error&) {
        fail("--tilt: invalid value '" + value + "'");
      }
      if (!(args.tilt_deg >= 0.0 && args.tilt_deg <= 10.0)) fail("--tilt: must be in [0, 10]");
    } else if (opt == "--legs") {
      args.legs = parse_positive(opt, value);
    } else if (opt == "--jobs") {
      args.jobs = parse_positive(opt, value);
    } else if (opt == "--csv") {
      args.csv = value;
    } else if (opt == "--motion") {
      args.motion = value;
    } else {
      fail("unknown option " + opt);
    }
  }
  return args;
}

sim::RenderOptions render_options(const std::string& condition) {
  std::string names = condition;
  std::replace(names.begin(), names.end(), '+', ',');
  return sim::apply_conditions(sim::RenderOptions{}, names);
}

// Default pipeline options, with --motion's two-view solver (8point, planar, auto); checked
// once, here (process_leg expects checked options).
PipelineOptions pipeline_options(const Args& args) {
  PipelineOptions options;
  if (!args.motion.empty()) {
    const std::optional<RelativePoseSolver> solver = parse_relative_pose_solver(args.motion);
    if (!solver) fail("--motion: unknown solver '" + args.motion + "' (8point, planar or auto)");
    options.motion.solver = *solver;
  }
  options.check();
  return options;
}

// The render conditions of --conditions, one row each; '+' combines names
// (sim::condition_names()), e.g. "clean,noise,jpeg+exposure".
std::vector<std::string> conditions(const Args& args) {
  if (args.conditions.empty()) return {"clean"};
  for (const std::string& condition : args.conditions) render_options(condition);  // checks names
  return args.conditions;
}

// ---- cameras -----------------------------------------------------------------------------------

struct CameraCase {
  std::string name;
  Calibration calib;
};

std::vector<std::string> bench_camera_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kBenchDir + "/cameras")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A built-in name, a calibration file, or the stem of a file in bench/cameras.
CameraCase load_camera(const std::string& name_or_file) {
  const std::string bench_file = kBenchDir + "/cameras/" + name_or_file + ".yaml";
  const bool builtin = !builtin_calibration_text(name_or_file).empty();
  const std::string source = builtin || std::filesystem::exists(name_or_file) ? name_or_file
                             : std::filesystem::exists(bench_file)            ? bench_file
                                                                              : name_or_file;
  return {std::filesystem::path(name_or_file).stem().string(), load_calibration(source)};
}

std::vector<CameraCase> cameras(const Args& args) {
  std::vector<std::string> names = args.cameras;
  if (names.empty()) {
    names = {"default", "mei_1280x960", "ocam_1024x768", "mei_640x480"};
    for (const std::string& file : bench_camera_files()) names.push_back(file);
  }
  std::vector<CameraCase> result;
  for (const std::string& name : names) result.push_back(load_camera(name));
  return result;
}

// ---- scenarios ---------------------------------------------------------------------------------

// Where a scenario's legs start. Leg i drives toward side s = +1 (even i) or -1 (odd i): its
// heading is 90 - s * toward_wall_deg (plus jitter), its lateral start s * x in [x_min, x_max];
// with toward_wall_deg = 0 and a symmetric range the side makes no difference.
struct Scenario {
  std::string name;
  std::string world;  // built-in name or file
  std::string what;
  double y_min_m = 0.0, y_max_m = 0.0;  // start along the corridor (+y)
  double x_min_m = 0.0, x_max_m = 0.0;
  double toward_wall_deg = 0.0;
  double heading_jitter_deg = 5.0;
  double max_drift_deg = 0.8;
};

std::vector<Scenario> all_scenarios() {
  const std::string worlds = kBenchDir + "/worlds/";
  // The T's crossing centreline is at y = 12.33, the L's branch centreline at y = 7.23 (their
  // files): T legs start 3 +- 0.25 m before the crossing, L legs end at least 3.5 m before the
  // branch.
  return {
      {.name = "corridor",
       .world = "corridor_20m",
       .what = "straight 1.8 m corridor with doors",
       .y_min_m = 1.0,
       .y_max_m = 17.5,
       .x_min_m = -0.3,
       .x_max_m = 0.3},
      {.name = "corner",
       .world = "corner",
       .what = "first stretch of the corner world (L)",
       .y_min_m = -0.3,
       .y_max_m = 2.6,
       .x_min_m = -0.3,
       .x_max_m = 0.3},
      {.name = "t_junction",
       .world = worlds + "t_junction.yaml",
       .what = "3 m before a T's crossing, near the middle",
       .y_min_m = 9.08,
       .y_max_m = 9.58,
       .x_min_m = -0.15,
       .x_max_m = 0.15,
       .heading_jitter_deg = 3.0,
       .max_drift_deg = 0.5},
      {.name = "angled",
       .world = worlds + "plain_2m.yaml",
       .what = "25 deg toward a wall, plain 2 m corridor",
       .y_min_m = 1.0,
       .y_max_m = 19.0,
       .x_min_m = -0.4,
       .x_max_m = -0.1,
       .toward_wall_deg = 25.0,
       .heading_jitter_deg = 2.0,
       .max_drift_deg = 0.5},
      {.name = "angled_door",
       .world = worlds + "plain_2m_door.yaml",
       .what = "25 deg toward a wall, plain 2 m corridor with a door on each wall",
       .y_min_m = 7.0,
       .y_max_m = 13.0,
       .x_min_m = -0.4,
       .x_max_m = -0.1,
       .toward_wall_deg = 25.0,
       .heading_jitter_deg = 2.0,
       .max_drift_deg = 0.5},
      {.name = "l_turn",
       .world = worlds + "l_turn.yaml",
       .what = "first stretch of a generated L corridor",
       .y_min_m = 0.0,
       .y_max_m = 2.5,
       .x_min_m = -0.3,
       .x_max_m = 0.3},
  };
}

std::vector<Scenario> scenarios(const Args& args) {
  const std::vector<Scenario> all = all_scenarios();
  if (args.scenarios.empty()) return all;
  std::vector<Scenario> chosen;
  for (const std::string& name : args.scenarios) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const auto& s) { return s.name == name; });
    if (it == all.end()) fail("--scenarios: unknown scenario '" + name + "'");
    chosen.push_back(*it);
  }
  return chosen;
}

// Portable uniform draws (std::uniform_real_distribution differs between standard libraries).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

testing::LegSpec leg_spec(const Scenario& scenario, int scenario_index, int leg) {
  std::mt19937_64 rng(0x11ULL << 32 | static_cast<uint64_t>(scenario_index) << 16 |
                      static_cast<uint64_t>(leg));
  const double side = leg % 2 == 0 ? 1.0 : -1.0;
  const double x = side * uniform(rng, scenario.x_min_m, scenario.x_max_m);
  const double y = uniform(rng, scenario.y_min_m, scenario.y_max_m);
  const double jitter = uniform(rng, -scenario.heading_jitter_deg, scenario.heading_jitter_deg);
  const double drift = uniform(rng, -scenario.max_drift_deg, scenario.max_drift_deg);
  testing::LegSpec spec =
      testing::corridor_leg(x, y, 90.0 - side * scenario.toward_wall_deg + jitter, drift);
  spec.world = scenario.world;
  spec.seed = 1000ULL * static_cast<uint64_t>(scenario_index + 1) + static_cast<uint64_t>(leg);
  return spec;
}

// ---- one leg -----------------------------------------------------------------------------------

struct Job {
  const CameraCase* camera;
  std::string scenario;
  std::string condition;
  int leg;
  testing::LegSpec spec;
};

struct LegOutcome {
  std::string status;
  bool ok = false;
  double rotation_err_deg = NAN, direction_err_deg = NAN;
  double yaw_err_deg = NAN;  // signed, about the robot's vertical (the rest of the error is tilt)
  std::string floor_model;   // the bundle adjustment's (level or free)
  double level_free_rms_ratio = NAN;     // the level model's final RMS over the free one's
  std::vector<double> edge_distances_m;  // edge points within kEdgeRangeM of camera 0
  double process_ms = 0.0;

  bool wrong() const {
    return ok && (rotation_err_deg > kWrongRotationDeg || direction_err_deg > kWrongDirectionDeg);
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? (1 - f) * v[i] + f * v[i + 1] : v[i];
}

double share_beyond(const std::vector<double>& v, double limit) {
  if (v.empty()) return NAN;
  return static_cast<double>(
             std::count_if(v.begin(), v.end(), [&](double d) { return d > limit; })) /
         v.size();
}

std::vector<double> edge_distances(const EdgeResult& edges, const testing::RenderedLeg& leg) {
  const Rigid3d world_from_cam0 =
      leg.poses[0].world_from_robot() * leg.calib.mount.robot_from_cam();
  std::vector<double> distances;
  for (const EdgePoint& p : edges.points) {
    if (p.position.norm() > kEdgeRangeM) continue;
    distances.push_back(sim::distance_to_surfaces(leg.world, world_from_cam0 * p.position));
  }
  return distances;
}

LegOutcome run_leg(const Job& job, const PipelineOptions& options) {
  const testing::RenderedLeg leg = testing::render_leg(job.spec, job.camera->calib);
  Leg input;
  input.images = leg.images;
  input.odometry_m = leg.odometry_m;
  for (size_t k = 0; k < leg.images.size(); ++k) input.names.push_back(std::to_string(k));
  const LegResult result = process_leg(input, leg.calib, RobotGeometry{}, options);

  LegOutcome out;
  out.status = to_string(result.motion.status);
  out.ok = result.motion.status == MotionStatus::kOk;
  out.process_ms = result.total_ms;
  out.floor_model = to_string(result.motion.floor_model);
  if (result.motion.free_rms_rad > 0.0) {
    out.level_free_rms_ratio = result.motion.level_rms_rad / result.motion.free_rms_rad;
  }
  if (!out.ok) return out;
  const Rigid3d& estimate = *result.motion.frames.back().cam0_from_camk;
  out.rotation_err_deg = testing::rotation_error_deg(estimate, leg.cam0_from_camk.back());
  const Eigen::AngleAxisd error(estimate.rotation * leg.cam0_from_camk.back().rotation.transpose());
  const Eigen::Vector3d up_cam = leg.calib.mount.up_in_cam();
  out.yaw_err_deg = error.angle() * error.axis().dot(up_cam) * 180.0 / M_PI;
  out.direction_err_deg =
      testing::translation_direction_error_deg(estimate, leg.cam0_from_camk.back());
  out.edge_distances_m = edge_distances(result.edges, leg);
  return out;
}

// Runs the jobs on `jobs` threads (each leaving the rest of the cores to the others' OpenMP).
std::vector<LegOutcome> run_all(const std::vector<Job>& work, const PipelineOptions& options,
                                int jobs) {
  std::vector<LegOutcome> outcomes(work.size());
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  std::mutex log;
  const int omp_threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / jobs);
  const auto worker = [&] {
    omp_set_num_threads(omp_threads);
    for (size_t i = next++; i < work.size(); i = next++) {
      outcomes[i] = run_leg(work[i], options);
      const std::lock_guard<std::mutex> lock(log);
      std::cerr << "[" << ++done << "/" << work.size() << "] " << work[i].camera->name << " "
                << work[i].scenario << " " << work[i].condition << " leg " << work[i].leg << ": "
                << outcomes[i].status;
      if (outcomes[i].ok) {
        std::cerr << ", rot " << outcomes[i].rotation_err_deg << " deg, dir "
                  << outcomes[i].direction_err_deg << " deg";
      }
      std::cerr << "\n";
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return outcomes;
}

// ---- tables ------------------------------------------------------------------------------------

struct Summary {
  int legs = 0, estimated = 0, wrong = 0, above_good = 0;
  std::vector<double> rotation_deg, direction_deg, edge_m;
  std::map<std::string, int> rejected;  // by status

  void add(const LegOutcome& o) {
    ++legs;
    if (!o.ok) {
      ++rejected[o.status];
      return;
    }
    ++estimated;
    if (o.wrong()) ++wrong;
    if (o.rotation_err_deg >= kGoodRotationDeg || o.direction_err_deg >= kGoodDirectionDeg) {
      ++above_good;
    }
    rotation_deg.push_back(o.rotation_err_deg);
    direction_deg.push_back(o.direction_err_deg);
    edge_m.insert(edge_m.end(), o.edge_distances_m.begin(), o.edge_distances_m.end());
  }
  double estimated_share() const { return legs ? static_cast<double>(estimated) / legs : NAN; }
  bool meets_issue_11() const {
    return wrong == 0 && estimated_share() >= kMinEstimatedShare &&
           omninav::median_or_nan(rotation_deg) < kGoodRotationDeg &&
           omninav::median_or_nan(direction_deg) < kGoodDirectionDeg &&
           omninav::median_or_nan(edge_m) < kMaxEdgeMedianM &&
           share_beyond(edge_m, kFarEdgeM) <= kMaxFarEdgeShare;
  }
};

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string rejected_text(const Summary& s) {
  std::string text;
  for (const auto& [status, count] : s.rejected) {
    text += (text.empty() ? "" : ", ") + status + " " + std::to_string(count);
  }
  return text.empty() ? "-" : text;
}

// Groups the outcomes by a key, keeping the keys' first-seen order.
std::vector<std::pair<std::string, Summary>> summarise(
    const std::vector<Job>& work, const std::vector<LegOutcome>& outcomes,
    const std::function<std::string(const Job&)>& key) {
  std::vector<std::pair<std::string, Summary>> rows;
  for (size_t i = 0; i < work.size(); ++i) {
    const std::string k = key(work[i]);
    auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.first == k; });
    if (it == rows.end()) it = rows.insert(rows.end(), {k, Summary{}});
    it->second.add(outcomes[i]);
  }
  return rows;
}

std::string quality_table(const std::string& key_name,
                          const std::vector<std::pair<std::string, Summary>>& rows) {
  std::ostringstream s;
  s << "| " << key_name
    << " | legs | estimated | rejected (status count) | ok but wrong | ok >= 0.3 deg or >= 2 deg "
       "| rot median / p95 (deg) | dir median / p95 (deg) | edge median (cm) | edge > 10 cm | "
       "issue 11 |\n"
    << "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& [key, m] : rows) {
    s << "| " << key << " | " << m.legs << " | " << fmt(100.0 * m.estimated_share(), 0) << " % | "
      << rejected_text(m) << " | " << m.wrong << " | " << m.above_good << " | "
      << fmt(omninav::median_or_nan(m.rotation_deg), 3) << " / "
      << fmt(percentile(m.rotation_deg, 0.95), 3) << " | "
      << fmt(omninav::median_or_nan(m.direction_deg), 2) << " / "
      << fmt(percentile(m.direction_deg, 0.95), 2) << " | "
      << fmt(100.0 * omninav::median_or_nan(m.edge_m), 2) << " | "
      << fmt(100.0 * share_beyond(m.edge_m, kFarEdgeM), 1) << " % | "
      << (m.meets_issue_11() ? "pass" : "FAIL") << " |\n";
  }
  return s.str();
}

// The robustness table: per condition, the errors and the shares estimated / rejected / wrong.
std::string condition_table(const std::vector<std::pair<std::string, Summary>>& rows) {
  std::ostringstream s;
  s << "| condition | legs | estimated | rejected | wrong (> 1 deg or > 5 deg) | rot median / p95 "
       "(deg) | dir median / p95 (deg) | edge median (cm) | edge > 10 cm |\n"
    << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [key, m] : rows) {
    const double n = m.legs;
    s << "| " << key << " | " << m.legs << " | " << fmt(100.0 * m.estimated / n, 0) << " % | "
      << fmt(100.0 * (m.legs - m.estimated) / n, 0) << " % | " << fmt(100.0 * m.wrong / n, 0)
      << " % | " << fmt(omninav::median_or_nan(m.rotation_deg), 3) << " / "
      << fmt(percentile(m.rotation_deg, 0.95), 3) << " | "
      << fmt(omninav::median_or_nan(m.direction_deg), 2) << " / "
      << fmt(percentile(m.direction_deg, 0.95), 2) << " | "
      << fmt(100.0 * omninav::median_or_nan(m.edge_m), 2) << " | "
      << fmt(100.0 * share_beyond(m.edge_m, kFarEdgeM), 1) << " % |\n";
  }
  return s.str();
}

// Cameras down, scenarios across: estimated / legs, and the wrong ones.
std::string matrix_table(const std::vector<Job>& work, const std::vector<LegOutcome>& outcomes) {
  const auto cells =
      summarise(work, outcomes, [](const Job& j) { return j.camera->name + "\t" + j.scenario; });
  std::vector<std::string> cams, scens;
  for (const Job& j : work) {
    if (std::find(cams.begin(), cams.end(), j.camera->name) == cams.end())
      cams.push_back(j.camera->name);
    if (std::find(scens.begin(), scens.end(), j.scenario) == scens.end())
      scens.push_back(j.scenario);
  }
  std::ostringstream s;
  s << "| camera |";
  for (const std::string& sc : scens) s << " " << sc << " |";
  s << "\n|---|";
  for (size_t i = 0; i < scens.size(); ++i) s << "---:|";
  s << "\n";
  for (const std::string& cam : cams) {
    s << "| " << cam << " |";
    for (const std::string& sc : scens) {
      const auto it = std::find_if(cells.begin(), cells.end(),
                                   [&](const auto& c) { return c.first == cam + "\t" + sc; });
      const Summary& m = it->second;
      s << " " << m.estimated << "/" << m.legs
        << (m.wrong ? " (" + std::to_string(m.wrong) + " wrong)" : "") << " |";
    }
    s << "\n";
  }
  return s.str();
}

std::string pose_text(const testing::LegSpec& spec) {
  return "x " + fmt(spec.start.position_m.x(), 2) + ", y " + fmt(spec.start.position_m.y(), 2) +
         ", heading " + fmt(spec.start.heading_rad * 180.0 / M_PI, 1) + ", drift " +
         fmt(spec.drift_deg, 2) + ", seed " + std::to_string(spec.seed);
}

std::string failure_list(const std::vector<Job>& work, const std::vector<LegOutcome>& outcomes) {
  std::ostringstream s;
  for (size_t i = 0; i < work.size(); ++i) {
    const Job& j = work[i];
    const LegOutcome& o = outcomes[i];
    if (o.ok && !o.wrong()) continue;
    s << "- " << (o.wrong() ? "**wrong** " : "") << j.camera->name << ", " << j.scenario << " leg "
      << j.leg << (j.condition == "clean" ? "" : ", " + j.condition) << " (" << pose_text(j.spec)
      << "): " << o.status;
    if (o.ok) {
      s << ", rot " << fmt(o.rotation_err_deg, 2) << " deg, dir " << fmt(o.direction_err_deg, 2)
        << " deg";
    }
    s << "\n";
  }
  return s.tellp() == 0 ? "none\n" : s.str();
}

std::string scenario_list(const std::vector<Scenario>& scens) {
  std::ostringstream s;
  for (const Scenario& sc : scens) {
    s << "- " << sc.name << ": " << sc.what << " ("
      << std::filesystem::path(sc.world).filename().string() << ")\n";
  }
  return s.str();
}

// ---- CSV ---------------------------------------------------------------------------------------

void write_csv(const std::string& file, const std::vector<Job>& work,
               const std::vector<LegOutcome>& outcomes) {
  std::ofstream out(file);
  if (!out) fail(file + ": cannot write");
  out << "camera,scenario,leg,status,rot_err_deg,dir_err_deg,yaw_err_deg,edge_median_m,edge_beyond_"
         "10cm,"
         "n_edge_points,condition,world,x_m,y_m,heading_deg,drift_deg,seed,process_ms,"
         "floor_model,level_free_rms_ratio\n";
  for (size_t i = 0; i < work.size(); ++i) {
    const Job& j = work[i];
    const LegOutcome& o = outcomes[i];
    const auto cell = [&](double v, int digits) { return o.ok ? fmt(v, digits) : std::string(); };
    out << j.camera->name << ',' << j.scenario << ',' << j.leg << ',' << o.status << ','
        << cell(o.rotation_err_deg, 4) << ',' << cell(o.direction_err_deg, 4) << ','
        << cell(o.yaw_err_deg, 4) << ',' << cell(omninav::median_or_nan(o.edge_distances_m), 4)
        << ',' << cell(share_beyond(o.edge_distances_m, kFarEdgeM), 4) << ','
        << o.edge_distances_m.size() << ',' << j.condition << ',' << j.spec.world << ','
        << fmt(j.spec.start.position_m.x(), 3) << ',' << fmt(j.spec.start.position_m.y(), 3) << ','
        << fmt(j.spec.start.heading_rad * 180.0 / M_PI, 2) << ',' << fmt(j.spec.drift_deg, 3) << ','
        << j.spec.seed << ',' << fmt(o.process_ms, 0) << ',' << o.floor_model << ','
        << fmt(o.level_free_rms_ratio, 4) << '\n';
  }
}

std::vector<Job> make_jobs(const std::vector<CameraCase>& cams, const std::vector<Scenario>& scens,
                           const std::vector<std::string>& conds, int legs, double tilt_deg) {
  const std::vector<Scenario> all = all_scenarios();
  std::vector<Job> work;
  for (const CameraCase& camera : cams) {
    for (const Scenario& scenario : scens) {
      // The index in the full table, so a leg's pose does not depend on --scenarios.
      const int index =
          static_cast<int>(std::find_if(all.begin(), all.end(),
                                        [&](const auto& s) { return s.name == scenario.name; }) -
                           all.begin());
      for (const std::string& condition : conds) {
        for (int leg = 0; leg < legs; ++leg) {
          testing::LegSpec spec = leg_spec(scenario, index, leg);
          spec.tilt_wobble_deg = tilt_deg;
          spec.render = render_options(condition);
          work.push_back({&camera, scenario.name, condition, leg, spec});
        }
      }
    }
  }
  return work;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  try {
    const auto start = std::chrono::steady_clock::now();
    const PipelineOptions options = pipeline_options(args);
    const std::vector<CameraCase> cams = cameras(args);
    const std::vector<Scenario> scens = scenarios(args);
    const std::vector<std::string> conds = conditions(args);
    const std::vector<Job> work = make_jobs(cams, scens, conds, args.legs, args.tilt_deg);
    const std::vector<LegOutcome> outcomes = run_all(work, options, args.jobs);

    std::cout << "## Scenarios (" << args.legs << " legs each per camera and condition; motion "
              << (args.motion.empty() ? "default" : args.motion) << ")\n\n"
              << scenario_list(scens) << "\n## Per camera\n\n"
              << quality_table("camera", summarise(work, outcomes,
                                                   [](const Job& j) { return j.camera->name; }))
              << "\n## Per scenario (all cameras)\n\n"
              << quality_table("scenario",
                               summarise(work, outcomes, [](const Job& j) { return j.scenario; }))
              << "\n## Estimated legs per camera and scenario\n\n"
              << matrix_table(work, outcomes) << "\n## Per condition\n\n"
              << condition_table(
                     summarise(work, outcomes, [](const Job& j) { return j.condition; }))
              << "\n## Legs not estimated, or wrong\n\n"
              << failure_list(work, outcomes);
    if (!args.csv.empty()) write_csv(args.csv, work, outcomes);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "motion_study: " << work.size() << " legs in " << fmt(seconds, 0) << " s\n";
  } catch (const InputError& e) {
    fail(e.what());
  } catch (const std::exception& e) {
    std::cerr << "motion_study: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
