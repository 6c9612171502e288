#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "app/cli.h"
#include "camera/calibration.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "pipeline/drive_legs.h"
#include "pipeline/leg_io.h"
#include "pipeline/process_leg.h"
#include "report/run_report.h"
#if OMNINAV_HAVE_ROS
#include "bag/process_bag.h"
#endif

namespace omninav::app {
namespace {

struct ProcessArgs {
  std::string calib = "default";
  std::string images;
  std::string bag;
  std::string video;
  std::string image_topic;
  std::string odom_topic;
  double leg_length_m = DriveSplitOptions{}.leg_length_m;
  int frames_per_leg = 0;
  int every = 1;
  std::string out;
  double distance = std::nan("");
  uint64_t seed = 0;
  std::string motion = "auto";
  double robot_radius_m = RobotGeometry{}.radius_m;
  bool no_floor_check = false;
  bool no_swept_body = false;
  SettingsFlags settings;  // of the pipeline's options (pipeline.*, as run names them)
};

// One leg (a folder of images, a video) through the pipeline into --out.
void process_one_leg(const ProcessArgs& args, const Leg& leg, const std::string& source,
                     const Calibration& calib, const RobotGeometry& robot,
                     const PipelineOptions& options, const Streams& io) {
  OutputBatch outputs;  // the directory before the work: a bad --out is told at once
  make_out_directory(outputs, args.out, "--out");
  // On stdout, with the results: stderr holds nothing but a failure's one line.
  io.out << "process: " << leg.images.size() << " images from " << source << "\n";
  const LegResult result = process_leg(leg, calib, robot, options);

  const std::filesystem::path out(args.out);
  add_leg_outputs(out, leg, result, &outputs);
  outputs.add_text(out / "report.html", report::leg_report_html(leg, result, calib, source));
  outputs.commit();

  const LegMotion& m = result.motion;
  io.out << "motion: " << to_string(m.status) << ", " << m.frames_estimated() << "/"
         << m.frames.size() << " frames, " << m.tracking.tracks.size() << " tracks, "
         << m.points.size() << " points, scale " << (m.metric ? "metric" : "unit") << ", "
         << std::fixed << std::setprecision(0) << result.total_ms << " ms\n";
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
           << ", " << (out / "report.html").string() << "\n";
  } else {
    io.out << "wrote " << (out / "motion.json").string() << ", " << (out / "decision.json").string()
           << ", " << (out / "report.html").string() << "\n";
  }
  // A leg whose motion could not be estimated is a failed run of the command, not bad input.
  if (m.status != MotionStatus::kOk) io.status = 1;
}

#if OMNINAV_HAVE_ROS
// A drive's legs from a bag into --out/leg_NNN and --out/summary.json.
void run_bag(const ProcessArgs& args, const Calibration& calib, const RobotGeometry& robot,
             const PipelineOptions& options, const Streams& io) {
  BagProcessOptions bag_options;
  bag_options.topics.images = args.image_topic;
  bag_options.topics.odometry = args.odom_topic;
  bag_options.split.leg_length_m = args.leg_length_m;
  bag_options.frames_per_leg = args.frames_per_leg;
  if (!std::isnan(args.distance)) bag_options.distance_m = args.distance;
  bag_options.every = args.every;
  const std::vector<BagLegOutcome> legs =
      process_bag(args.bag, args.out, calib, robot, options, bag_options, io.err);
  const auto ok = std::count_if(legs.begin(), legs.end(), [](const BagLegOutcome& leg) {
    return leg.motion_status == MotionStatus::kOk;
  });
  const std::filesystem::path out(args.out);
  io.out << "process: " << legs.size() << (legs.size() == 1 ? " leg" : " legs")
         << ", the motion of " << ok << " estimated; wrote " << (out / "summary.json").string()
         << " and " << (out / "leg_000").string();
  if (legs.size() > 1) io.out << " to leg_" << std::setw(3) << std::setfill('0') << legs.size() - 1;
  io.out << "\n";
  // As for one leg: a leg whose motion could not be estimated fails the run.
  if (ok != static_cast<long>(legs.size())) io.status = 1;
}
#endif

void run_process(const ProcessArgs& args, const Streams& io) {
  PipelineOptions options;
  apply_motion_flag(args.motion, &options.motion);
  options.floor_check.enabled = !args.no_floor_check;
  options.swept_body.enabled = !args.no_swept_body;
  {
    OptionTable table;
    table.nest("pipeline", &options);
    apply_settings(table, args.settings.settings());
  }
  if (args.images.empty() && args.bag.empty() && args.video.empty()) {
    throw InputError("process: one of --images DIR, --bag FILE or --video FILE is required");
  }
  if (args.out.empty()) throw InputError("process: --out DIR is required");
  const RobotGeometry robot{args.robot_radius_m};
  naming_flags({{"robot", "radius_m", "--robot-radius"}}, [&] { robot.check(); });
  if (!std::isnan(args.distance)) check_leg_distance(args.distance, "--distance");
  if (!args.video.empty() && std::isnan(args.distance)) {
    throw InputError(
        "--video: needs --distance M, the metres driven from the first to the last frame");
  }
  options.motion.ransac.seed = args.seed;
  options.check();  // once, here: process_leg expects checked options
#if !OMNINAV_HAVE_ROS
  if (!args.bag.empty()) {
    throw InputError("--bag: this omninav was built without ROS, so it cannot read '" + args.bag +
                     "' (scripts/deps.sh installs ROS 1; then rebuild)");
  }
#endif
  const Calibration calib = load_calibration(args.calib);
#if OMNINAV_HAVE_ROS
  if (!args.bag.empty()) return run_bag(args, calib, robot, options, io);
#endif

  Leg leg = args.video.empty() ? load_leg_images(args.images, calib.camera)
                               : load_video_leg(args.video, calib.camera, args.every);
  if (!std::isnan(args.distance)) {
    leg.odometry_m = equally_spaced_odometry(args.distance, static_cast<int>(leg.images.size()));
  }
  process_one_leg(args, leg, args.video.empty() ? args.images : args.video, calib, robot, options,
                  io);
}

}  // namespace

void add_process_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<ProcessArgs>();
  CLI::App* cmd = app.add_subcommand(
      "process",
      "Run the perception pipeline on recorded images: one forward leg (a folder, a video) or a "
      "drive's legs (a ROS bag)");
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  CLI::Option* images = cmd->add_option(
      "--images", args->images, "Directory of the leg's images (PNG/JPEG/PGM, in file-name order)");
  CLI::Option* bag = cmd->add_option(
      "--bag", args->bag,
      "A ROS 1 bag of a drive: cut into legs by its odometry, each processed into --out/leg_NNN");
  CLI::Option* video = cmd->add_option(
      "--video", args->video, "A video file of one leg (every --every-th frame; needs --distance)");
  images->excludes(bag)->excludes(video);
  bag->excludes(video);
  cmd->add_option("--image-topic", args->image_topic,
                  "The bag's image topic (sensor_msgs/Image or CompressedImage; default: its only "
                  "one)")
      ->needs(bag);
  CLI::Option* odom_topic =
      cmd->add_option("--odom-topic", args->odom_topic,
                      "The bag's odometry topic (nav_msgs/Odometry; default: its only one)")
          ->needs(bag);
  CLI::Option* leg_length =
      cmd->add_option("--leg-length", args->leg_length_m,
                      "Metres per leg: a straight stretch of S metres becomes round(S / this) legs")
          ->needs(bag)
          ->check(finite_number())
          ->capture_default_str();
  cmd->add_option("--frames-per-leg", args->frames_per_leg,
                  "A bag without odometry: legs of N consecutive images (--distance M each)")
      ->needs(bag)
      ->excludes(odom_topic)
      ->excludes(leg_length)
      ->check(CLI::Range(2, 1000000));
  cmd->add_option("--every", args->every,
                  "Keep every N-th frame (--video) or every N-th image of each leg and its last "
                  "(--bag)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--distance", args->distance,
                  "Odometry: metres driven from the first to the last image (metric scale); with "
                  "--bag --frames-per-leg, per leg")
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
  cmd->add_flag("--no-swept-body", args->no_swept_body,
                "Keep edge points inside the body the robot swept (a camera carried, not driven)");
  add_settings_flags(cmd, &args->settings);
  cmd->callback([args, &io]() {
    if (args->every != 1 && args->bag.empty() && args->video.empty()) {
      throw CLI::ValidationError("--every", "is for --bag and --video");
    }
    naming_flags({{"", "images folder", "--images"},
                  {"", "bag file", "--bag"},
                  {"", "video file", "--video"},
                  {"", "image topic", "--image-topic"},
                  {"", "odometry topic", "--odom-topic"},
                  {"", "frames per leg", "--frames-per-leg"},
                  {"", "distance", "--distance"},
                  {"", "every", "--every"},
                  {"", "output directory", "--out"},
                  {"drive split options", "leg_length_m", "--leg-length"}},
                 [&] { run_process(*args, io); });
  });
}

}  // namespace omninav::app
