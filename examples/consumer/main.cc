// omninav as a library: load a calibration, unproject pixels, process one recorded leg.
//   omninav_consumer unproject CALIB U V         -> "x y z" (the unit ray) or "invalid"
//   omninav_consumer process CALIB DIR METRES    -> the leg's motion status and last pose
// CALIB is a calibration YAML file or a built-in name ("default"); DIR a folder of the leg's
// images in order; METRES the odometry's distance from the first image to the last.
#include <cstdio>
#include <exception>
#include <string>

#include "camera/calibration.h"
#include "common/error.h"
#include "pipeline/leg_io.h"
#include "pipeline/process_leg.h"

namespace {

int unproject(const omninav::Calibration& calib, double u, double v) {
  const auto ray = calib.camera.unproject({u, v});
  if (!ray) {
    std::printf("invalid\n");
    return 1;
  }
  std::printf("%.17g %.17g %.17g\n", ray->x(), ray->y(), ray->z());
  return 0;
}

int process(const omninav::Calibration& calib, const std::string& dir, double metres) {
  omninav::Leg leg = omninav::load_leg_images(dir, calib.camera);
  leg.odometry_m = omninav::equally_spaced_odometry(metres, static_cast<int>(leg.images.size()));
  omninav::PipelineOptions options;  // the defaults, as `omninav process` uses them
  options.check();
  const omninav::RobotGeometry robot;
  robot.check();
  const omninav::LegResult result = omninav::process_leg(leg, calib, robot, options);
  const omninav::LegMotion& motion = result.motion;
  std::printf("status %s\n", omninav::to_string(motion.status).c_str());
  const auto& last = motion.frames.back().cam0_from_camk;
  if (!last) return 1;
  const Eigen::Vector3d& t = last->translation;
  std::printf("t %.17g %.17g %.17g\n", t.x(), t.y(), t.z());
  std::printf("edge_points %zu\n", result.edges.points.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string command = argc > 1 ? argv[1] : "";
    if (command == "unproject" && argc == 5) {
      return unproject(omninav::load_calibration(argv[2]), std::stod(argv[3]), std::stod(argv[4]));
    }
    if (command == "process" && argc == 5) {
      return process(omninav::load_calibration(argv[2]), argv[3], std::stod(argv[4]));
    }
    std::fprintf(stderr,
                 "usage: omninav_consumer unproject CALIB U V | process CALIB DIR METRES\n");
    return 2;
  } catch (const omninav::InputError& e) {
    std::fprintf(stderr, "omninav_consumer: error: %s\n", e.what());
    return 2;
  }
}
