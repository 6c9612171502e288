#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace omninav {

// A rigid transform named after the frames it connects: `b_from_a` maps a point expressed in
// frame a to frame b, x_b = rotation * x_a + translation (COLMAP's convention).
struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_a) const {
    return rotation * x_a + translation;
  }
  // c_from_a = c_from_b * b_from_a
  Rigid3d operator*(const Rigid3d& b_from_a) const {
    return {rotation * b_from_a.rotation, rotation * b_from_a.translation + translation};
  }
  Rigid3d inverse() const {
    const Eigen::Matrix3d rt = rotation.transpose();
    return {rt, -(rt * translation)};
  }
};

// Rotation by `angle_rad` counter-clockwise about +z.
Eigen::Matrix3d rotation_z(double angle_rad);

// Geodesic angle between two rotations, radians in [0, pi].
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Wraps an angle to (-pi, pi].
double wrap_angle(double angle_rad);

// Distance from `p` to the segment a-b (2-D).
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b);
// Distance from `p` to the polyline through `points` (2-D; one point: the distance to it; none:
// infinity).
double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points);

// A robot pose on the floor: position in the world frame (x right, y forward, z up, metres) and
// heading counter-clockwise from world +x. As a transform it is `world_from_robot`, the robot
// frame having x forward, y left, z up, origin on the floor.
struct Pose2 {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;

  Rigid3d world_from_robot() const;
  Eigen::Vector2d forward() const;  // unit heading direction in the world

  // Composition, read as frames: (a_from_b * b_from_c) is a_from_c.
  Pose2 operator*(const Pose2& b_from_c) const;
  Pose2 inverse() const;  // b_from_a of this a_from_b
  // A point given in this pose's frame, in the frame the pose is given in.
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;
  // The planar part of a transform between z-up frames: its translation's x, y and its yaw.
  static Pose2 planar_part(const Rigid3d& a_from_b);
};

}  // namespace omninav
