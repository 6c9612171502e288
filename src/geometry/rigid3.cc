#include "geometry/rigid3.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omninav {

Eigen::Matrix3d rotation_z(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double cos_angle = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cos_angle);
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) return std::numeric_limits<double>::infinity();
  double nearest = (p - points.front()).norm();
  for (size_t i = 1; i < points.size(); ++i)
    nearest = std::min(nearest, distance_to_segment(p, points[i - 1], points[i]));
  return nearest;
}

double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Rigid3d Pose2::world_from_robot() const {
  return {rotation_z(heading_rad), Eigen::Vector3d(position_m.x(), position_m.y(), 0.0)};
}

Pose2 Pose2::operator*(const Pose2& b_from_c) const {
  return {*this * b_from_c.position_m, wrap_angle(heading_rad + b_from_c.heading_rad)};
}

Pose2 Pose2::inverse() const {
  return {Eigen::Rotation2Dd(-heading_rad) * -position_m, wrap_angle(-heading_rad)};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& point) const {
  return position_m + Eigen::Rotation2Dd(heading_rad) * point;
}

Pose2 Pose2::planar_part(const Rigid3d& a_from_b) {
  return {a_from_b.translation.head<2>(),
          std::atan2(a_from_b.rotation(1, 0), a_from_b.rotation(0, 0))};
}

Eigen::Vector2d Pose2::forward() const {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}

}  // namespace omninav
