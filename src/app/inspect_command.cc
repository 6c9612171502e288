#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "app/cli.h"
#include "camera/calibration.h"
#include "camera/image.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "report/image_overlay.h"
#include "report/run_outputs.h"

namespace omninav::app {
namespace {

struct InspectArgs {
  std::string image;
  std::string calib = "default";
  std::string out;
  std::optional<double> mount_height;  // unset: the calibration's
  int max_width = 0;
  std::vector<std::string> earlier;  // FILE@METRES: an image taken that far straight behind
  bool measured = false;             // FloorLook::motion_measured
  SettingsFlags settings;            // of the pipeline's options (pipeline.*, as run names them)
};

// The image as `process` reads it (pipeline/leg_io.cc: 8-bit grey), checked against the camera.
cv::Mat load_image(const std::string& path, const Camera& camera) {
  const cv::Mat image = read_grey_image(path);
  if (image.cols != camera.width_px() || image.rows != camera.height_px()) {
    throw_input_error(path, 0, "--image",
                      "the image is " + std::to_string(image.cols) + "x" +
                          std::to_string(image.rows) + ", the calibration's camera " +
                          std::to_string(camera.width_px()) + "x" +
                          std::to_string(camera.height_px()));
  }
  return image;
}

// `--earlier FILE@METRES`: the image and the robot's place then, METRES straight behind (as a
// leg's earlier images are, pipeline/process_leg.h earlier_in_leg).
EarlierView load_earlier(const std::string& arg, const Camera& camera) {
  const size_t at = arg.rfind('@');
  double behind_m = std::nan("");
  if (at != std::string::npos) {
    try {
      size_t used = 0;
      behind_m = std::stod(arg.substr(at + 1), &used);
      if (used != arg.size() - at - 1) behind_m = std::nan("");
    } catch (const std::exception&) {
    }
  }
  if (!(behind_m > 0.0 && behind_m <= 10.0)) {
    throw InputError("--earlier: '" + arg +
                     "' must be FILE@METRES, the metres driven since (in (0, 10])");
  }
  return {load_image(arg.substr(0, at), camera),
          {Eigen::Matrix3d::Identity(), Eigen::Vector3d(behind_m, 0.0, 0.0)}};
}

void run_inspect(const InspectArgs& args, const Streams& io) {
  if (args.image.empty()) throw InputError("inspect: --image FILE is required");
  if (args.out.empty()) throw InputError("inspect: --out FILE.png is required");
  std::string extension = std::filesystem::path(args.out).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".png")
    throw InputError("--out: must name a .png file (got '" + args.out + "')");
  if (args.mount_height &&
      !(*args.mount_height >= kMinMountHeightM && *args.mount_height <= kMaxMountHeightM)) {
    throw InputError("--mount-height: must be a number of metres between 0.05 and " +
                     std::to_string(static_cast<int>(kMaxMountHeightM)));
  }
  if (args.max_width != 0 && args.max_width < 64) {
    throw InputError("--max-width: must be 0 (full size) or at least 64 pixels");
  }
  report::OverlayOptions overlay;
  overlay.max_width_px = args.max_width;
  overlay.check();

  Calibration calib = load_calibration(args.calib);
  if (args.mount_height) calib.mount.height_m = *args.mount_height;
  const cv::Mat image = load_image(args.image, calib.camera);
  std::vector<EarlierView> earlier;
  for (const std::string& e : args.earlier) earlier.push_back(load_earlier(e, calib.camera));

  PipelineOptions options;
  {
    OptionTable table;
    table.nest("pipeline", &options);
    apply_settings(table, args.settings.settings());
  }
  const report::ImageStage stage =
      report::run_image_stage(image, calib, options, FloorLook{&earlier, nullptr, args.measured});
  const cv::Mat drawing = report::draw_image_overlay(image, stage, overlay);
  {
    OutputBatch outputs;
    report::add_png(outputs, args.out, drawing, 9);
    outputs.commit();
  }

  const FloorBoundary& fb = stage.floor_boundary;
  const int bins = static_cast<int>(fb.distance_m.size());
  io.out << "inspect: " << stage.edge_pixels << " edge pixels in the valid region ("
         << stage.valid_pixels << " px), floor boundary seen in " << bins - fb.unseen_bins() << "/"
         << bins << " bins, median distance ";
  if (stage.median_boundary_m >= 0.0) {
    io.out << std::fixed << std::setprecision(2) << stage.median_boundary_m << " m";
  } else {
    io.out << "none";
  }
  io.out << ", " << fb.mirror_pixels << " edge pixels mirror images";
  if (!fb.reflection_heights_m.empty()) {
    io.out << " of things " << std::setprecision(1) << fb.reflection_heights_m.front() << "-"
           << fb.reflection_heights_m.back() << " m high";
  }
  if (!earlier.empty()) {
    io.out << ", " << fb.reflection_pixels << " left out as reflections (" << fb.parallax_floor_bins
           << " bins seen on the floor by the parallax)";
  }
  io.out << " (mount height " << std::setprecision(2) << calib.mount.height_m << " m); wrote "
         << args.out << "\n";
}

}  // namespace

void add_inspect_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "inspect",
      "Draw the first, image-only stage of process on one image: valid region, Canny edges, "
      "floor boundary");
  cmd->add_option("--image", args->image, "The image (PNG/JPEG/PGM, read as 8-bit grey)");
  cmd->add_option("--calib", args->calib, "Calibration YAML file or built-in name")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "The overlay to write (PNG)");
  cmd->add_option_function<double>(
         "--mount-height", [args](double v) { args->mount_height = v; },
         "Camera (mirror focus) height above the floor, metres; overrides the calibration's "
         "mount.height_m")
      ->check(finite_number());
  cmd->add_option("--max-width", args->max_width,
                  "Scale the overlay down to at most this many pixels wide (0: full size)")
      ->capture_default_str();
  cmd->add_option("--earlier", args->earlier,
                  "FILE@METRES: an image taken METRES straight behind (repeatable): the floor "
                  "boundary's parallax tells reflections below the floor from obstacles");
  cmd->add_flag("--measured", args->measured,
                "The motion since the --earlier images was measured, as a leg's estimated motion "
                "is: the parallax needs no confirmation from the floor's own edges")
      ->needs(cmd->get_option("--earlier"));
  add_settings_flags(cmd, &args->settings);
  cmd->callback([args, &io]() { run_inspect(*args, io); });
}

}  // namespace omninav::app
