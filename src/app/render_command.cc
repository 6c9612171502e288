#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "app/cli.h"
#include "app/conditions_flag.h"
#include "camera/calibration.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "common/text_parse.h"
#include "common/units.h"
#include "report/run_outputs.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav::app {
namespace {

struct RenderArgs {
  std::string world = "corridor_20m";
  std::string calib = "default";
  std::string pose;
  std::string poses_csv;
  std::string out;
  double noise = sim::RenderOptions{}.noise_sigma;
  double blur = sim::RenderOptions{}.blur_sigma_px;
  int spp = sim::RenderOptions{}.samples_per_pixel;
  uint64_t seed = 0;
  double time_s = 0.0;  // where the world's people are
  std::string conditions = "clean";
  bool noise_given = false;  // --noise on the line: it overrides the conditions' noise
};

void run_render(const RenderArgs& args, const Streams& io) {
  if (args.out.empty()) throw InputError("render: --out is required");
  if (args.pose.empty() == args.poses_csv.empty()) {
    throw InputError("render: give exactly one of --pose X,Y,HEADING_DEG or --poses FILE.csv");
  }
  if (!(args.time_s >= 0.0 && args.time_s <= 1e7)) {
    throw InputError("render: --time: must be in [0, 1e7] seconds");
  }
  sim::RenderOptions options = conditions_flag(sim::RenderOptions{}, args.conditions);
  if (args.noise_given) options.noise_sigma = args.noise;
  options.blur_sigma_px = args.blur;
  options.samples_per_pixel = args.spp;
  try {
    options.check();
  } catch (const InputError& e) {
    throw InputError(std::string("render: ") + e.what());
  }

  std::vector<Pose2> poses;
  if (!args.pose.empty()) {
    poses.push_back(sim::parse_pose(args.pose, "", 0, "--pose"));
    const std::filesystem::path out(args.out);
    if (out.extension() != ".png")
      throw InputError("--out: expected a .png file, got '" + args.out + "'");
  } else {
    poses = sim::parse_poses_csv(read_text_file(args.poses_csv), args.poses_csv);
  }

  const sim::World world = sim::load_world(args.world);
  const Calibration calib = load_calibration(args.calib);
  for (size_t i = 0; i < poses.size(); ++i) {
    if (sim::clearance_m(world, poses[i].position_m) <= 0.0) {
      io.err << "omninav: warning: pose " << i << " is on or inside a wall\n";
    }
  }
  const sim::Renderer renderer(world, calib, options);

  if (!args.pose.empty()) {
    OutputBatch outputs;
    report::add_png(outputs, args.out, renderer.render(poses[0], args.seed, args.time_s));
    outputs.commit();
    io.out << "wrote " << args.out << "\n";
    return;
  }
  OutputBatch outputs;  // all the images or none, in a directory made for them or there before
  make_out_directory(outputs, args.out, "--out");
  // The count as it goes, on a terminal only: in a log or a pipe, stderr holds nothing but a
  // failure's one line.
  const bool progress = &io.err == &std::cerr && ::isatty(2);
  for (size_t i = 0; i < poses.size(); ++i) {
    std::ostringstream name;
    name << std::setw(6) << std::setfill('0') << i << ".png";
    // Each image gets its own noise; the sequence is reproducible from --seed.
    report::add_png(outputs, std::filesystem::path(args.out) / name.str(),
                    renderer.render(poses[i], args.seed + i, args.time_s));
    if (progress)
      io.err << "\rrender: " << (i + 1) << "/" << poses.size() << " images" << std::flush;
  }
  if (progress) io.err << "\n";
  outputs.commit();
  io.out << "wrote " << poses.size() << " images to " << args.out << "\n";
}

}  // namespace

void add_render_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render the omnidirectional image(s) the camera sees from robot pose(s)");
  cmd->add_option("--world", args->world, "Built-in world name or world YAML file")
      ->capture_default_str();
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  cmd->add_option("--pose", args->pose, "Robot pose X,Y,HEADING_DEG (metres, degrees CCW from +x)");
  cmd->add_option("--poses", args->poses_csv, "CSV of poses, one 'x,y,heading_deg' per line");
  // --out is checked in run_render rather than marked required, so that a mistyped option is
  // reported as such instead of as a missing --out.
  cmd->add_option("--out", args->out, "Output .png (with --pose) or directory (with --poses)");
  cmd->add_option(
         "--noise", args->noise,
         "Gaussian sensor noise sigma, grey levels (0 = off; wins over --conditions noise)")
      ->capture_default_str();
  cmd->add_option("--blur", args->blur, "Gaussian optical blur sigma, pixels (0 = off)")
      ->capture_default_str();
  cmd->add_option("--spp", args->spp, "Samples per pixel: 1, 4 or 16")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Noise seed (image i of --poses uses seed + i)")
      ->check(seed_value())
      ->capture_default_str();
  cmd->add_option(
         "--time", args->time_s,
         "Simulation time, seconds: where the world's people are (docs/reference/world-format.md)")
      ->capture_default_str();
  cmd->add_option("--conditions", args->conditions, conditions_flag_help())->capture_default_str();
  cmd->callback([args, cmd, &io]() {
    args->noise_given = cmd->count("--noise") > 0;
    run_render(*args, io);
  });
}

}  // namespace omninav::app
