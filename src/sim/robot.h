#pragma once

#include <cstdint>
#include <random>

#include "geometry/rigid3.h"
#include "sim/world.h"

namespace omninav::sim {

// Errors of the simulated differential-drive base. The true motion deviates from the command
// (wheel slip: distance scale error and a slow heading drift while driving straight); odometry
// reports the executed motion corrupted by its own, independent noise.
struct MotionNoiseOptions {
  double distance_sigma_fraction = 0.005;          // true distance = commanded * (1 + N(0, s))
  double drift_sigma_rad_per_m = 0.01;             // true heading drift per metre driven, N(0, s)
  double rotation_sigma_fraction = 0.01;           // true rotation = commanded * (1 + N(0, s))
  double odometry_distance_sigma_fraction = 0.01;  // odometry reading = true * (1 + N(0, s))
  double odometry_rotation_sigma_fraction = 0.01;

  void check() const;  // throws InputError on negative values
};

// Cumulative odometry: what the wheels say, not the truth.
struct Odometry {
  double distance_m = 0.0;    // total forward distance driven
  double rotation_rad = 0.0;  // total in-place rotation, counter-clockwise positive
};

struct MotionOutcome {
  double executed = 0.0;     // metres or radians actually moved (true)
  bool collided = false;     // the robot disk touched an obstacle or a person and stopped there
  bool with_person = false;  // ... a person, the static obstacles clear where it touched
};

// One motion's errors (MotionNoiseOptions), for a simulation that moves the robot in small
// increments (the ROS simulator): drawn once when a motion starts and applied to each increment,
// so a motion driven in a hundred steps errs like one driven at once.
struct MotionErrors {
  double distance_scale = 1.0;       // true distance per commanded distance
  double curvature_rad_per_m = 0.0;  // heading drift while driving straight
  double rotation_scale = 1.0;       // true rotation per commanded rotation
  double odometry_distance_scale = 1.0, odometry_rotation_scale = 1.0;  // reading per true
};

// The simulated robot: a disk of the world's robot radius driving in the world. It owns the true
// pose and the simulation clock; perception code never sees them (it gets images and odometry
// only). Driving takes |distance| / robot_speed_mps, turning |angle| / robot_turn_rate_rad_s
// (the world's `robot:` block); wait() adds the rest (a stop's measuring). The world's people
// walk in this time; touching one counts only while driving (a disk turning in place sweeps no
// new area, and a person who walks into a robot standing still is not the robot's collision).
class SimRobot {
 public:
  SimRobot(const World& world, const MotionNoiseOptions& noise, uint64_t seed);

  const Pose2& true_pose() const { return pose_; }
  const Odometry& odometry() const { return odometry_; }
  bool collided() const { return collided_; }
  bool collided_with_person() const { return collided_with_person_; }
  double true_rotation_rad() const { return true_rotation_rad_; }  // turned in place, in all
  double time_s() const { return time_s_; }                        // simulation time
  void wait(double seconds) { time_s_ += seconds; }
  // For a simulation that keeps its own clock (the ROS simulator, moving in physics ticks).
  void set_time_s(double time_s) { time_s_ = time_s; }

  // Drives straight ahead (with the noise model's drift); stops at the first contact.
  MotionOutcome advance(double distance_m);
  // Turns in place (a disk turning in place sweeps no new area, so it cannot collide).
  MotionOutcome rotate(double angle_rad);

  // The same motions in increments with one motion's errors (draw_motion_errors).
  MotionErrors draw_motion_errors();
  MotionOutcome advance_with(double distance_m, const MotionErrors& errors);
  MotionOutcome rotate_with(double angle_rad, const MotionErrors& errors);

 private:
  // Drives `true_distance` along an arc of `curvature` (rad/m), stopping at the first contact.
  MotionOutcome sweep(double true_distance, double curvature);
  void turn_by(double true_angle, double odometry_scale);

  World world_;
  MotionNoiseOptions noise_;
  std::mt19937_64 rng_;
  Pose2 pose_;
  Odometry odometry_;
  bool collided_ = false;
  bool collided_with_person_ = false;
  double true_rotation_rad_ = 0.0;
  double time_s_ = 0.0;
};

// True when a disk of `radius_m` centred at p overlaps a static obstacle (wall, box, cylinder,
// table footprint).
bool disk_collides(const World& world, const Eigen::Vector2d& p, double radius_m);
// The same, or a person where the people are at `time_s`.
bool disk_collides(const World& world, const Eigen::Vector2d& p, double radius_m, double time_s);

}  // namespace omninav::sim
