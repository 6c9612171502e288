#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omninav::sim {

std::vector<Eigen::Vector2d> Box::corners() const {
  const Eigen::Vector2d ux(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d uy(-ux.y(), ux.x());
  const Eigen::Vector2d hx = 0.5 * size_m.x() * ux;
  const Eigen::Vector2d hy = 0.5 * size_m.y() * uy;
  return {center - hx - hy, center + hx - hy, center + hx + hy, center - hx + hy};
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

std::vector<Segment2> obstacle_segments(const World& world) {
  std::vector<Segment2> segments;
  for (const Wall& w : world.walls) segments.push_back({w.from, w.to});
  for (const Box& box : world.boxes) {
    const auto c = box.corners();
    for (size_t i = 0; i < 4; ++i) segments.push_back({c[i], c[(i + 1) % 4]});
  }
  return segments;
}

namespace {
bool inside_box(const Box& box, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - box.center;
  const double cx = std::cos(box.yaw_rad), sx = std::sin(box.yaw_rad);
  const double lx = cx * d.x() + sx * d.y();
  const double ly = -sx * d.x() + cx * d.y();
  return std::abs(lx) <= 0.5 * box.size_m.x() && std::abs(ly) <= 0.5 * box.size_m.y();
}
}  // namespace

double clearance_m(const World& world, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : world.walls) best = std::min(best, distance_to_segment(p, w.from, w.to));
  for (const Box& box : world.boxes) {
    if (inside_box(box, p)) return 0.0;
    const auto c = box.corners();
    for (size_t i = 0; i < 4; ++i)
      best = std::min(best, distance_to_segment(p, c[i], c[(i + 1) % 4]));
  }
  return best;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> floor_plan_bounds(const World& world) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  const auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Wall& w : world.walls) {
    grow(w.from);
    grow(w.to);
  }
  for (const Box& box : world.boxes) {
    for (const auto& c : box.corners()) grow(c);
  }
  grow(world.start.position_m);
  for (const Goal& g : world.goals) grow(g.position);
  return {lo, hi};
}

namespace {

// Whether walls surround p: a ray along each axis direction meets a wall or box edge.
bool enclosed(const World& world, const Eigen::Vector2d& p) {
  const std::vector<Segment2> segments = obstacle_segments(world);
  for (const Eigen::Vector2d& dir : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0),
                                     Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)}) {
    bool hit = false;
    for (const Segment2& s : segments) {
      const Eigen::Vector2d e = s.b - s.a;
      const double denom = dir.x() * e.y() - dir.y() * e.x();
      if (std::abs(denom) < 1e-12) continue;
      const Eigen::Vector2d w = s.a - p;
      const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
      const double u = (w.x() * dir.y() - w.y() * dir.x()) / denom;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) {
        hit = true;
        break;
      }
    }
    if (!hit) return false;
  }
  return true;
}

}  // namespace

std::vector<Light> default_lights(const World& world) {
  const auto [lo, hi] = floor_plan_bounds(world);
  const Eigen::Vector2d extent = hi - lo;
  // A lamp every 2.5 m, sparser on floor plans so large that this would exceed kMaxLights.
  double spacing = 2.5;
  const auto count = [&](double e) { return std::max(1L, std::lround(e / spacing)); };
  while (count(extent.x()) * count(extent.y()) > static_cast<long>(kMaxLights)) spacing *= 1.05;
  const int nx = static_cast<int>(count(extent.x()));
  const int ny = static_cast<int>(count(extent.y()));
  std::vector<Light> lights;
  const double z = std::max(0.1, world.ceiling_height_m - 0.1);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = lo.x() + (i + 0.5) * extent.x() / nx;
      const double y = lo.y() + (j + 0.5) * extent.y() / ny;
      const Eigen::Vector2d p(x, y);
      if (clearance_m(world, p) < 0.3 || !enclosed(world, p)) continue;
      lights.push_back({Eigen::Vector3d(x, y, z), 1.0, 0.6});
    }
  }
  return lights;
}

}  // namespace omninav::sim
