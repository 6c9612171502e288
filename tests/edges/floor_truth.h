#pragma once

#include <Eigen/Core>
#include <cmath>

#include "geometry/rigid3.h"
#include "sim/ground_truth.h"
#include "sim/world.h"

namespace omninav {

// The true free floor along a robot-frame azimuth: distance at floor level to the first wall
// (1e9 where none is). The floor boundary tests' ground truth.
inline double true_floor_run(const sim::World& world, const Pose2& pose, double azimuth) {
  const double yaw = pose.heading_rad + azimuth;
  const auto d =
      sim::ray_depth(world, Eigen::Vector3d(pose.position_m.x(), pose.position_m.y(), 0.003),
                     Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0));
  return d ? *d : 1e9;
}

}  // namespace omninav
