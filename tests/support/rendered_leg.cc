#include "support/rendered_leg.h"

#include <Eigen/Geometry>
#include <cmath>

#include "geometry/bearing.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav::testing {

LegSpec corridor_leg(double x, double y, double heading_deg, double drift_deg) {
  LegSpec spec;
  spec.start.position_m = {x, y};
  spec.start.heading_rad = heading_deg * M_PI / 180.0;
  spec.drift_deg = drift_deg;
  return spec;
}

namespace {

// The wobble of frame k (LegSpec::tilt_wobble_deg): a rotation about the robot's y (pitch) and
// x (roll) axes.
Rigid3d tilt(const LegSpec& spec, int k) {
  const double a = spec.tilt_wobble_deg * M_PI / 180.0;
  const double phase = static_cast<double>(k) / (spec.num_images - 1);
  const double pitch = a * std::sin(2.5 * M_PI * phase);
  const double roll = 0.5 * a * std::sin(1.5 * M_PI * phase);
  Rigid3d out;
  out.rotation = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  return out;
}

}  // namespace

RenderedLeg render_leg(const LegSpec& spec) {
  return render_leg(spec, load_calibration(spec.calib));
}

RenderedLeg render_leg(const LegSpec& spec, const Calibration& calib) {
  RenderedLeg leg;
  leg.calib = calib;
  leg.world = sim::load_world(spec.world);
  const sim::Renderer renderer(leg.world, leg.calib, spec.render);
  // Drive along a gentle arc: the heading turns by drift_deg over the leg.
  const double step = spec.length_m / (spec.num_images - 1);
  const double dtheta = spec.drift_deg * M_PI / 180.0 / (spec.num_images - 1);
  Pose2 pose = spec.start;
  const Rigid3d robot_from_cam = leg.calib.mount.robot_from_cam();
  Rigid3d cam0_from_world;
  for (int k = 0; k < spec.num_images; ++k) {
    if (k > 0) {
      const double this_step = k == spec.num_images - 1 ? step * spec.last_step_fraction : step;
      pose.heading_rad += 0.5 * dtheta;
      pose.position_m += this_step * pose.forward();
      pose.heading_rad += 0.5 * dtheta;
      leg.distance_m += this_step;
    }
    leg.odometry_m.push_back(leg.distance_m);
    leg.poses.push_back(pose);
    const Rigid3d world_from_robot = pose.world_from_robot() * tilt(spec, k);
    const double time_s =
        spec.start_time_s ? *spec.start_time_s + leg.distance_m / leg.world.robot_speed_mps : 0.0;
    leg.images.push_back(renderer.render(world_from_robot, spec.seed * 1000 + k, time_s));
    const Rigid3d world_from_cam = world_from_robot * robot_from_cam;
    if (k == 0) cam0_from_world = world_from_cam.inverse();
    leg.cam0_from_camk.push_back(cam0_from_world * world_from_cam);
  }
  return leg;
}

double rotation_error_deg(const Rigid3d& estimate, const Rigid3d& truth) {
  return rotation_angle_between(estimate.rotation, truth.rotation) * 180.0 / M_PI;
}

double translation_direction_error_deg(const Rigid3d& estimate, const Rigid3d& truth) {
  return angle_between(estimate.translation, truth.translation) * 180.0 / M_PI;
}

}  // namespace omninav::testing
