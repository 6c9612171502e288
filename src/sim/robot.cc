#include "sim/robot.h"

#include <cmath>

#include "common/error.h"

namespace omninav::sim {

void MotionNoiseOptions::check() const {
  const auto nonneg = [](double v, const char* field) {
    if (!(v >= 0.0 && v < 1.0)) throw_input_error("motion noise", 0, field, "must be in [0, 1)");
  };
  nonneg(distance_sigma_fraction, "distance_sigma_fraction");
  nonneg(drift_sigma_rad_per_m, "drift_sigma_rad_per_m");
  nonneg(rotation_sigma_fraction, "rotation_sigma_fraction");
  nonneg(odometry_distance_sigma_fraction, "odometry_distance_sigma_fraction");
  nonneg(odometry_rotation_sigma_fraction, "odometry_rotation_sigma_fraction");
}

bool disk_collides(const World& world, const Eigen::Vector2d& p, double radius_m) {
  return clearance_m(world, p) < radius_m;
}

bool disk_collides(const World& world, const Eigen::Vector2d& p, double radius_m, double time_s) {
  return disk_collides(world, p, radius_m) || people_clearance_m(world, p, time_s) < radius_m;
}

SimRobot::SimRobot(const World& world, const MotionNoiseOptions& noise, uint64_t seed)
    : world_(world), noise_(noise), rng_(seed), pose_(world.start) {
  noise_.check();
  collided_ = disk_collides(world_, pose_.position_m, world_.robot_radius_m);
}

MotionOutcome SimRobot::advance(double distance_m) {
  if (collided_ || distance_m == 0.0) return MotionOutcome{0.0, collided_};
  std::normal_distribution<double> unit(0.0, 1.0);
  const double true_distance = distance_m * (1.0 + noise_.distance_sigma_fraction * unit(rng_));
  const double curvature = noise_.drift_sigma_rad_per_m * unit(rng_);  // rad per metre
  const MotionOutcome outcome = sweep(true_distance, curvature);
  odometry_.distance_m +=
      outcome.executed * (1.0 + noise_.odometry_distance_sigma_fraction * unit(rng_));
  return outcome;
}

MotionErrors SimRobot::draw_motion_errors() {
  std::normal_distribution<double> unit(0.0, 1.0);
  MotionErrors e;
  e.distance_scale = 1.0 + noise_.distance_sigma_fraction * unit(rng_);
  e.curvature_rad_per_m = noise_.drift_sigma_rad_per_m * unit(rng_);
  e.rotation_scale = 1.0 + noise_.rotation_sigma_fraction * unit(rng_);
  e.odometry_distance_scale = 1.0 + noise_.odometry_distance_sigma_fraction * unit(rng_);
  e.odometry_rotation_scale = 1.0 + noise_.odometry_rotation_sigma_fraction * unit(rng_);
  return e;
}

MotionOutcome SimRobot::advance_with(double distance_m, const MotionErrors& errors) {
  if (collided_ || distance_m == 0.0) return MotionOutcome{0.0, collided_};
  const MotionOutcome outcome =
      sweep(distance_m * errors.distance_scale, errors.curvature_rad_per_m);
  odometry_.distance_m += outcome.executed * errors.odometry_distance_scale;
  return outcome;
}

MotionOutcome SimRobot::rotate_with(double angle_rad, const MotionErrors& errors) {
  if (collided_) return MotionOutcome{0.0, true};
  turn_by(angle_rad * errors.rotation_scale, errors.odometry_rotation_scale);
  return MotionOutcome{angle_rad * errors.rotation_scale, false};
}

void SimRobot::turn_by(double true_angle, double odometry_scale) {
  time_s_ += std::abs(true_angle) / world_.robot_turn_rate_rad_s;
  pose_.heading_rad = wrap_angle(pose_.heading_rad + true_angle);
  true_rotation_rad_ += true_angle;
  odometry_.rotation_rad += true_angle * odometry_scale;
}

MotionOutcome SimRobot::sweep(double true_distance, double curvature) {
  MotionOutcome outcome;
  const double radius = world_.robot_radius_m;

  // Pose after driving `s` metres along the arc from `start`.
  const Pose2 start = pose_;
  const auto pose_at = [&](double s) {
    Pose2 p = start;
    const double dtheta = curvature * s;
    if (std::abs(dtheta) < 1e-9) {
      p.position_m += s * start.forward();
    } else {
      const double r = s / dtheta;
      const Eigen::Vector2d left(-std::sin(start.heading_rad), std::cos(start.heading_rad));
      const Eigen::Vector2d centre = start.position_m + r * left;
      const double h = start.heading_rad + dtheta;
      p.position_m = centre - r * Eigen::Vector2d(-std::sin(h), std::cos(h));
    }
    p.heading_rad = wrap_angle(start.heading_rad + dtheta);
    return p;
  };

  const double sign = true_distance < 0.0 ? -1.0 : 1.0;
  const double length = std::abs(true_distance);
  // At s metres into the drive the clock reads t0 + s / speed; the people are where they are then.
  const double t0 = time_s_;
  const auto collides = [&](double s) {
    const Eigen::Vector2d p = pose_at(sign * s).position_m;
    return world_.people.empty()
               ? disk_collides(world_, p, radius)
               : disk_collides(world_, p, radius, t0 + s / world_.robot_speed_mps);
  };
  constexpr double kStep = 0.01;
  double free_s = 0.0;
  bool hit = false;
  for (double s = std::min(kStep, length);; s = std::min(s + kStep, length)) {
    if (collides(s)) {
      // Refine the contact to a millimetre between the last free and the first colliding point.
      double lo = free_s, hi = s;
      while (hi - lo > 1e-3) {
        const double mid = 0.5 * (lo + hi);
        (collides(mid) ? hi : lo) = mid;
      }
      free_s = lo;
      hit = true;
      outcome.with_person = !disk_collides(world_, pose_at(sign * hi).position_m, radius);
      break;
    }
    free_s = s;
    if (s >= length) break;
  }
  pose_ = pose_at(sign * free_s);
  time_s_ = t0 + free_s / world_.robot_speed_mps;
  outcome.executed = sign * free_s;
  outcome.collided = hit;
  collided_ = hit;
  collided_with_person_ = outcome.with_person;
  return outcome;
}

MotionOutcome SimRobot::rotate(double angle_rad) {
  MotionOutcome outcome;
  outcome.collided = collided_;
  if (collided_) return outcome;
  std::normal_distribution<double> unit(0.0, 1.0);
  const double true_angle = angle_rad * (1.0 + noise_.rotation_sigma_fraction * unit(rng_));
  turn_by(true_angle, 1.0 + noise_.odometry_rotation_sigma_fraction * unit(rng_));
  outcome.executed = true_angle;
  return outcome;
}

}  // namespace omninav::sim
