#include "navigator/path_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace omninav {
namespace {

// Bin i's floor boundary point at `floor_m[i]`, robot frame.
Eigen::Vector2d floor_point(const FloorBoundary& fb, const std::vector<double>& floor_m, size_t i) {
  const double az = fb.bin_centre_rad(static_cast<int>(i));
  return floor_m[i] * Eigen::Vector2d(std::cos(az), std::sin(az));
}

}  // namespace

bool in_swept_path(const Eigen::Vector2d& p_robot, double heading_rad, double length_m,
                   double half_width_m) {
  const Eigen::Vector2d p = Eigen::Rotation2Dd(-heading_rad) * p_robot;
  return p.x() > 0.0 && p.x() < length_m && std::abs(p.y()) < half_width_m;
}

std::vector<Eigen::Vector2d> floor_in_path(const FloorBoundary& fb,
                                           const std::vector<double>& floor_m, double heading_rad,
                                           double length_m, double half_width_m) {
  std::vector<Eigen::Vector2d> in;
  for (size_t i = 0; i < floor_m.size(); ++i) {
    const Eigen::Vector2d p = floor_point(fb, floor_m, i);
    if (in_swept_path(p, heading_rad, length_m, half_width_m)) in.push_back(p);
  }
  return in;
}

bool path_free(const PathView& view, double heading_rad, double length_m, double half_width_m) {
  const auto inside = [&](const Eigen::Vector2d& p) {
    return in_swept_path(p, heading_rad, length_m, half_width_m);
  };
  for (size_t i = 0; i < view.floor_m.size(); ++i) {
    if (inside(floor_point(view.fb, view.floor_m, i))) return false;
  }
  return std::count_if(view.points.begin(), view.points.end(), inside) <= view.max_points;
}

std::optional<double> nearest_free_heading(const PathView& view, double step_rad, double length_m,
                                           double half_width_m) {
  for (int k = 1; k * step_rad <= M_PI + 1e-9; ++k) {
    if (path_free(view, k * step_rad, length_m, half_width_m)) return k * step_rad;
    if (path_free(view, -k * step_rad, length_m, half_width_m)) return -k * step_rad;
  }
  return std::nullopt;
}

std::optional<LocalPath> local_path_over(const FloorBoundary& fb, double unseen_floor_m,
                                         std::vector<Eigen::Vector2d> points, double wanted_rad,
                                         double half_width_m, double max_leg_m,
                                         const LocalPathOptions& options) {
  const FloorView view{fb.bin_rad, fb.filled_distance_m(unseen_floor_m), std::move(points)};
  return plan_local_path(view, wanted_rad, half_width_m, max_leg_m, options);
}

bool in_empty_area(const std::vector<EmptyArea>& areas, double heading_rad) {
  const auto ccw = [](double a) {  // in [0, 2 pi)
    const double r = std::fmod(a, 2.0 * M_PI);
    return r < 0.0 ? r + 2.0 * M_PI : r;
  };
  return std::any_of(areas.begin(), areas.end(), [&](const EmptyArea& a) {
    return ccw(heading_rad - a.start_rad) <= ccw(a.end_rad - a.start_rad);
  });
}

std::vector<Eigen::Vector2d> grid_obstacles(const OccupancyGrid& grid, const Pose2& pose,
                                            double range_m, double min_log_odds) {
  std::vector<Eigen::Vector2d> points;
  if (grid.empty()) return points;
  const Eigen::Vector2d reach(range_m, range_m);
  const Eigen::Vector2i lo = grid.cell_of(pose.position_m - reach);
  const Eigen::Vector2i hi = grid.cell_of(pose.position_m + reach);
  const Pose2 robot_from_map = pose.inverse();
  for (int y = lo.y(); y <= hi.y(); ++y) {
    for (int x = lo.x(); x <= hi.x(); ++x) {
      const Eigen::Vector2i cell(x, y);
      if (grid.log_odds(cell) < min_log_odds) continue;
      const Eigen::Vector2d p = robot_from_map * grid.centre(cell);
      if (p.norm() <= range_m) points.push_back(p);
    }
  }
  return points;
}

}  // namespace omninav
