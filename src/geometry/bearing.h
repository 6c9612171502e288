#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace omninav {

// A bearing (ray) vector: a unit 3-vector in a camera frame (OpenGV's vocabulary). Every
// geometric algorithm in omninav speaks bearings, never (u, v, 1): omnidirectional rays can point
// anywhere on the sphere, including behind the camera's xy plane.
using Bearings = std::vector<Eigen::Vector3d>;

// Angle (radians) between two directions; robust for tiny and large angles.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// An orthonormal basis (e1, e2) of the plane perpendicular to unit vector r: the tangent plane of
// the sphere at r, in which angular residuals are measured.
void tangent_basis(const Eigen::Vector3d& r, Eigen::Vector3d* e1, Eigen::Vector3d* e2);

}  // namespace omninav
