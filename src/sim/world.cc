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

Box Table::footprint() const {
  Box box;
  box.center = center;
  box.size_m = size_m;
  box.height_m = height_m;
  box.yaw_rad = yaw_rad;
  box.albedo = albedo;
  return box;
}

std::vector<Cylinder> Table::legs() const {
  const Eigen::Vector2d ux(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d uy(-ux.y(), ux.x());
  const Eigen::Vector2d hx = (0.5 * size_m.x() - leg_radius_m) * ux;
  const Eigen::Vector2d hy = (0.5 * size_m.y() - leg_radius_m) * uy;
  const double leg_height = height_m - top_thickness_m;
  std::vector<Cylinder> legs;
  const std::vector<Eigen::Vector2d> centres = {center - hx - hy, center + hx - hy,
                                                center + hx + hy, center - hx + hy};
  for (const Eigen::Vector2d& c : centres) legs.push_back({c, leg_radius_m, leg_height, albedo});
  return legs;
}

double Person::path_length_m() const {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

Eigen::Vector2d Person::position_at(double time_s) const {
  if (path.empty()) return Eigen::Vector2d::Zero();
  const double length = path_length_m();
  if (!(length > 0.0)) return path.front();
  // Back and forth: the distance walked folded onto [0, L] (a round trip is 2 L).
  double s = std::fmod(start_offset_m + speed_mps * time_s, 2.0 * length);
  if (s < 0.0) s += 2.0 * length;
  if (s > length) s = 2.0 * length - s;
  for (size_t i = 1; i < path.size(); ++i) {
    const double seg = (path[i] - path[i - 1]).norm();
    if (s <= seg || i + 1 == path.size()) {
      return path[i - 1] + (seg > 0.0 ? std::min(s / seg, 1.0) : 0.0) * (path[i] - path[i - 1]);
    }
    s -= seg;
  }
  return path.back();
}

std::vector<Segment2> obstacle_segments(const World& world) {
  std::vector<Segment2> segments;
  for (const Wall& w : world.walls) segments.push_back({w.from, w.to});
  const auto add_box = [&](const Box& box) {
    const auto c = box.corners();
    for (size_t i = 0; i < 4; ++i) segments.push_back({c[i], c[(i + 1) % 4]});
  };
  for (const Box& box : world.boxes) add_box(box);
  for (const Table& t : world.tables) add_box(t.footprint());
  // A cylinder as its circumscribed 16-gon: every point of the circle is inside it, so a path
  // clear of the polygon is clear of the cylinder.
  constexpr int kSides = 16;
  for (const Cylinder& c : world.cylinders) {
    const double r = c.radius_m / std::cos(M_PI / kSides);
    for (int i = 0; i < kSides; ++i) {
      const double a0 = 2.0 * M_PI * i / kSides, a1 = 2.0 * M_PI * (i + 1) / kSides;
      segments.push_back({c.center + r * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
                          c.center + r * Eigen::Vector2d(std::cos(a1), std::sin(a1))});
    }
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
  const auto box_distance = [&](const Box& box) {
    if (inside_box(box, p)) return 0.0;
    const auto c = box.corners();
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < 4; ++i) d = std::min(d, distance_to_segment(p, c[i], c[(i + 1) % 4]));
    return d;
  };
  for (const Box& box : world.boxes) best = std::min(best, box_distance(box));
  for (const Table& t : world.tables) best = std::min(best, box_distance(t.footprint()));
  for (const Cylinder& c : world.cylinders) {
    best = std::min(best, std::max(0.0, (p - c.center).norm() - c.radius_m));
  }
  return best;
}

double people_clearance_m(const World& world, const Eigen::Vector2d& p, double time_s) {
  double best = std::numeric_limits<double>::infinity();
  for (const Person& person : world.people) {
    best = std::min(best, std::max(0.0, (p - person.position_at(time_s)).norm() - person.radius_m));
  }
  return best;
}

double clearance_m(const World& world, const Eigen::Vector2d& p, double time_s) {
  return std::min(clearance_m(world, p), people_clearance_m(world, p, time_s));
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
  for (const Table& t : world.tables) {
    for (const auto& c : t.footprint().corners()) grow(c);
  }
  for (const Cylinder& c : world.cylinders) {
    grow(c.center - Eigen::Vector2d::Constant(c.radius_m));
    grow(c.center + Eigen::Vector2d::Constant(c.radius_m));
  }
  for (const Person& person : world.people) {
    for (const auto& q : person.path) grow(q);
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
