#include "sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omninav::sim {
namespace {

// Vertical rectangle over floor segment a -> b, z in [0, height].
struct VQuad {
  Eigen::Vector2d a, b;
  double height;
};

std::vector<VQuad> vertical_quads(const World& world) {
  std::vector<VQuad> quads;
  for (const Wall& w : world.walls) quads.push_back({w.from, w.to, w.height_m});
  for (const Box& box : world.boxes) {
    const auto c = box.corners();
    for (size_t i = 0; i < 4; ++i) quads.push_back({c[i], c[(i + 1) % 4], box.height_m});
  }
  return quads;
}

bool inside_box_top(const Box& box, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - box.center;
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  return std::abs(c * d.x() + s * d.y()) <= 0.5 * box.size_m.x() &&
         std::abs(-s * d.x() + c * d.y()) <= 0.5 * box.size_m.y();
}

}  // namespace

std::optional<double> ray_depth(const World& world, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  if (d.z() < 0) best = -o.z() / d.z();
  if (d.z() > 0) best = (world.ceiling_height_m - o.z()) / d.z();
  for (const VQuad& q : vertical_quads(world)) {
    const Eigen::Vector2d e = q.b - q.a;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (denom == 0.0) continue;
    const Eigen::Vector2d w = q.a - o.head<2>();
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double s = (w.x() * d.y() - w.y() * d.x()) / denom;
    const double z = o.z() + t * d.z();
    if (t > 0 && t < best && s >= 0 && s <= 1 && z >= 0 && z <= q.height) best = t;
  }
  for (const Box& box : world.boxes) {
    if (d.z() == 0.0) continue;
    const double t = (box.height_m - o.z()) / d.z();
    if (t > 0 && t < best && inside_box_top(box, (o + t * d).head<2>())) best = t;
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

double distance_to_surfaces(const World& world, const Eigen::Vector3d& p) {
  double best = std::min(std::abs(p.z()), std::abs(world.ceiling_height_m - p.z()));
  for (const VQuad& q : vertical_quads(world)) {
    const double horizontal = distance_to_segment(p.head<2>(), q.a, q.b);
    const double vertical = p.z() < 0 ? -p.z() : (p.z() > q.height ? p.z() - q.height : 0.0);
    best = std::min(best, std::hypot(horizontal, vertical));
  }
  for (const Box& box : world.boxes) {
    // Top face: distance to the rectangle at the box height.
    const Eigen::Vector2d d = p.head<2>() - box.center;
    const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
    const double lx = std::max(0.0, std::abs(c * d.x() + s * d.y()) - 0.5 * box.size_m.x());
    const double ly = std::max(0.0, std::abs(-s * d.x() + c * d.y()) - 0.5 * box.size_m.y());
    best = std::min(best, std::sqrt(lx * lx + ly * ly + std::pow(p.z() - box.height_m, 2)));
  }
  return best;
}

}  // namespace omninav::sim
