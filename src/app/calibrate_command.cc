#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>

#include "app/cli.h"
#include "calibrate/calibrate.h"
#include "common/error.h"

namespace omninav::app {
namespace {

struct CalibrateArgs {
  std::string images;
  std::string board;
  double square_m = std::nan("");
  std::string model = "mei";
  std::string out;
};

CalibrateOptions options_from(const CalibrateArgs& args) {
  if (args.images.empty()) throw InputError("calibrate: --images DIR is required");
  if (args.board.empty())
    throw InputError("calibrate: --board COLSxROWS is required (inner corners)");
  if (std::isnan(args.square_m)) throw InputError("calibrate: --square METRES is required");
  if (args.out.empty()) throw InputError("calibrate: --out FILE.yaml is required");
  const std::string ext = std::filesystem::path(args.out).extension().string();
  if (ext != ".yaml" && ext != ".yml") {
    throw InputError("--out: expected a .yaml file, got '" + args.out + "'");
  }
  // Before minutes of detection, not after.
  const std::filesystem::path out_dir = std::filesystem::path(args.out).parent_path();
  std::error_code ec;
  if (!out_dir.empty() && !std::filesystem::is_directory(out_dir, ec)) {
    throw InputError("--out: directory '" + out_dir.string() + "' does not exist");
  }
  CalibrateOptions options;
  const auto [cols, rows] = parse_board_size(args.board, "--board");
  options.board = {cols, rows, args.square_m};
  options.model = parse_calibrated_model(args.model, "--model");
  options.check();
  return options;
}

void run_calibrate(const CalibrateArgs& args, const Streams& io) {
  const CalibrateOptions options = options_from(args);
  const CalibrationImages images = load_calibration_images(args.images);
  io.err << "calibrate: " << images.names.size() << " images from " << args.images << ", board "
         << options.board.cols << "x" << options.board.rows << "\n";
  const CalibrationOutcome outcome = calibrate_from_images(
      images, options, [&](const std::string& line) { io.err << line << "\n"
                                                             << std::flush; });
  if (!outcome.run) {
    // The images were fine but the fit failed: a failed run, not bad input; nothing is written.
    io.err << "omninav: error: calibrate: " << outcome.failure << "\n";
    io.status = 1;
    return;
  }
  write_calibration_outputs(*outcome.run, args.out);
  io.err << "calibrate: " << outcome.run->summary << "\n";
  io.out << "wrote " << args.out << " and " << report_path_for(args.out) << "\n";
}

}  // namespace

void add_calibrate_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Calibrate the camera from checkerboard images: YAML calibration and a report PNG");
  cmd->add_option("--images", args->images,
                  "Directory of checkerboard images (one camera, one size)");
  cmd->add_option("--board", args->board, "Inner corners COLSxROWS (width x height, e.g. 6x7)");
  cmd->add_option("--square", args->square_m, "Square size in metres");
  cmd->add_option("--model", args->model, "Camera model: mei or hyperboloid")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Calibration YAML to write; FILE.report.png goes beside it");
  cmd->callback([args, &io]() {
    naming_flags({{"", "images folder", "--images"},
                  {"board", "cols x rows", "--board"},
                  {"board", "square_m", "--square"}},
                 [&] { run_calibrate(*args, io); });
  });
}

}  // namespace omninav::app
