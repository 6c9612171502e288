#include "pipeline/swept_body.h"

#include <algorithm>
#include <limits>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, SweptBodyOptions& o) {
  t.add("enabled", &o.enabled, "remove a metric leg's edge points inside the body the robot swept");
  t.add("margin_m", &o.margin_m, "the body carved is the robot's radius less this",
        Bounds::in(0, 10));
}

void SweptBodyOptions::check() const {
  check_declared(*this, "swept body options");
}

bool SweptBody::contains(const Eigen::Vector3d& p, double min_height_m, double max_height_m) const {
  if (!(p.z() > min_height_m && p.z() <= max_height_m)) return false;
  return distance_to_polyline(p.head<2>(), path) < radius_m;
}

SweptBody swept_body(const std::vector<Rigid3d>& cam0_from_camk, const Rigid3d& robot_from_cam,
                     double robot_radius_m, const SweptBodyOptions& options) {
  SweptBody body;
  body.radius_m = std::max(0.0, robot_radius_m - options.margin_m);
  const Rigid3d cam_from_robot = robot_from_cam.inverse();
  for (const Rigid3d& cam0_from_cam : cam0_from_camk) {
    const Rigid3d robot0_from_robot = robot_from_cam * cam0_from_cam * cam_from_robot;
    body.path.push_back(robot0_from_robot.translation.head<2>());
  }
  return body;
}

int remove_swept_points(const SweptBody& body, const Rigid3d& robot_from_cam, double min_height_m,
                        double max_height_m, std::vector<EdgePoint>* points) {
  const auto before = points->size();
  points->erase(std::remove_if(points->begin(), points->end(),
                               [&](const EdgePoint& e) {
                                 return body.contains(robot_from_cam * e.position, min_height_m,
                                                      max_height_m);
                               }),
                points->end());
  return static_cast<int>(before - points->size());
}

}  // namespace omninav
