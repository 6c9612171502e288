#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "app/cli.h"
#include "camera/calibration.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "pipeline/leg_io.h"
#include "pipeline/process_leg.h"

namespace omninav::app {
namespace {

struct ProcessArgs {
  std::string calib = "default";
  std::string images;
  std::string out;
  double distance = std::nan("");
  uint64_t seed = 0;
  std::string motion = "auto";
  double robot_radius_m = RobotGeometry{}.radius_m;
  bool no_floor_check = false;
};

void run_process(const ProcessArgs& args, const Streams& io) {
  PipelineOptions options;
  apply_motion_flag(args.motion, &options.motion);
  options.floor_check.enabled = !args.no_floor_check;
  options.motion.ransac.seed = args.seed;
  options.check();  // once, here: process_leg expects checked options
  if (args.images.empty()) throw InputError("process: --images DIR is required");
  if (args.out.empty()) throw InputError("process: --out DIR is required");
  const RobotGeometry robot{args.robot_radius_m};
  naming_flags({{"robot", "radius_m", "--robot-radius"}}, [&] { robot.check(); });
  // A leg shorter than a millimetre has no parallax to measure (the seeds' legs are 1.25 m).
  constexpr double kMinDistanceM = 1e-3;
  if (!std::isnan(args.distance) &&
      !(args.distance >= kMinDistanceM && std::isfinite(args.distance))) {
    std::ostringstream got;
    got << args.distance;
    throw InputError("--distance: must be at least 0.001 metres, got " + got.str());
  }
  const Calibration calib = load_calibration(args.calib);
  Leg leg = load_leg_images(args.images, calib.camera);
  if (!std::isnan(args.distance)) {
    leg.odometry_m = equally_spaced_odometry(args.distance, static_cast<int>(leg.images.size()));
  }
  // The output directory before the work: a bad --out is reported before the pipeline runs.
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (!std::filesystem::is_directory(args.out)) {
    throw InputError("--out: cannot create directory '" + args.out + "'");
  }

  io.err << "process: " << leg.images.size() << " images from " << args.images << "\n";
  const LegResult result = process_leg(leg, calib, robot, options);

  const std::filesystem::path out(args.out);
  OutputBatch outputs;
  outputs.add_text(out / "motion.json", motion_json(leg, result));
  if (result.motion.status == MotionStatus::kOk) {
    outputs.add_text(out / "edges.ply", edges_ply(result.edges));
    outputs.add_text(out / "planes.ply", planes_ply(result));
  } else {
    outputs.remove_stale(out / "edges.ply");
    outputs.remove_stale(out / "planes.ply");
  }
  outputs.add_text(out / "decision.json", decision_json(result));
  outputs.commit();

  const LegMotion& m = result.motion;
  int estimated = 0;
  for (const FrameMotion& f : m.frames) estimated += f.cam0_from_camk.has_value();
  io.out << "motion: " << to_string(m.status) << ", " << estimated << "/" << m.frames.size()
         << " frames, " << m.tracking.tracks.size() << " tracks, " << m.points.size()
         << " points, scale " << (m.metric ? "metric" : "unit") << ", " << std::fixed
         << std::setprecision(0) << result.total_ms << " ms\n";
  if (m.status == MotionStatus::kOk) {
    const EdgeResult& e = result.edges;
    io.out << "edges: " << e.detected << " detected, " << e.ambiguous << " ambiguous, " << e.matched
           << " matched, " << e.triangulated << " triangulated\n";
    io.out << "planes: " << result.planes.candidates.size() << " candidates, "
           << result.planes.kept.size() << " kept\n";
    io.out << "decision: " << to_string(result.decision.status) << ", heading change "
           << std::setprecision(1) << result.decision.heading_change_rad * 180.0 / M_PI << " deg\n";
    io.out << "wrote " << (out / "motion.json").string() << ", " << (out / "edges.ply").string()
           << ", " << (out / "planes.ply").string() << ", " << (out / "decision.json").string()
           << "\n";
  } else {
    io.out << "wrote " << (out / "motion.json").string() << ", " << (out / "decision.json").string()
           << "\n";
  }
  // A leg whose motion could not be estimated is a failed run of the command, not bad input.
  if (m.status != MotionStatus::kOk) io.status = 1;
}

}  // namespace

void add_process_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<ProcessArgs>();
  CLI::App* cmd = app.add_subcommand(
      "process", "Run the perception pipeline on the recorded images of one forward leg");
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  cmd->add_option("--images", args->images,
                  "Directory of the leg's images (PNG/JPEG/PGM, in file-name order)");
  cmd->add_option("--distance", args->distance,
                  "Odometry: metres driven from the first to the last image (metric scale)")
      ->check(finite_number());
  cmd->add_option("--out", args->out, "Output directory (motion.json, ...)");
  cmd->add_option("--seed", args->seed, "RANSAC seed")->check(seed_value())->capture_default_str();
  cmd->add_option("--motion", args->motion, kMotionFlagHelp)->capture_default_str();
  cmd->add_option("--robot-radius", args->robot_radius_m,
                  "The robot's radius, metres: the decision keeps it clear of what it sees")
      ->check(finite_number())
      ->capture_default_str();
  cmd->add_flag("--no-floor-check", args->no_floor_check,
                "Keep metric legs whose points lie below the floor (glossy floors: reflections)");
  cmd->callback([args, &io]() {
    naming_flags({{"", "images folder", "--images"}}, [&] { run_process(*args, io); });
  });
}

}  // namespace omninav::app
