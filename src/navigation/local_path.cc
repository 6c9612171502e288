#include "navigation/local_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "common/error.h"
#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav {

void declare_options(OptionTable& t, LocalPathOptions& o) {
  t.add("cell_m", &o.cell_m, "the grid's resolution", Bounds::in(0.005, 0.5));
  t.add("reach_m", &o.reach_m, "the path searched reaches this far from the robot (> 2 cell_m)",
        Bounds::above_to(0, 10));
  t.add("max_offset_deg", &o.max_offset_deg,
        "the path may end on the ring within this of the wanted bearing", Bounds::above_to(0, 180));
  t.add("min_leg_m", &o.min_leg_m, "a first straight stretch shorter than this is no leg",
        Bounds::in(0.0, 100.0));
}

void LocalPathOptions::check() const {
  check_declared(*this, "local path options");
  // A relation between fields (the bound above, 0 < reach_m, follows from it):
  if (!(reach_m > 2.0 * cell_m)) {
    throw_input_error("local path options", 0, "reach_m", "must be in (2 cell_m, 10]");
  }
}

namespace {

// A square grid centred on the robot, `half` cells each way.
struct Grid {
  double cell = 0.0;
  int half = 0;
  int side() const { return 2 * half + 1; }
  int index(int ix, int iy) const { return (iy + half) * side() + (ix + half); }
  bool inside(int ix, int iy) const { return std::abs(ix) <= half && std::abs(iy) <= half; }
  Eigen::Vector2d centre(int ix, int iy) const { return cell * Eigen::Vector2d(ix, iy); }
};

// Free cells: inside the seen floor and at least `half_width` from its boundary and from the
// obstacles (each boundary point and obstacle stamps its disk out).
std::vector<char> free_cells(const FloorView& view, const Grid& g, double half_width) {
  std::vector<char> free(g.side() * g.side(), 0);
  const int bins = static_cast<int>(view.floor_m.size());
  for (int iy = -g.half; iy <= g.half; ++iy) {
    for (int ix = -g.half; ix <= g.half; ++ix) {
      const Eigen::Vector2d c = g.centre(ix, iy);
      const int bin =
          std::clamp(static_cast<int>(std::floor((std::atan2(c.y(), c.x()) + M_PI) / view.bin_rad)),
                     0, bins - 1);
      free[g.index(ix, iy)] = c.norm() < view.floor_m[bin];
    }
  }
  std::vector<Eigen::Vector2d> blocking = view.obstacles;
  for (int i = 0; i < bins; ++i) {
    const double az = -M_PI + (i + 0.5) * view.bin_rad;
    blocking.push_back(view.floor_m[i] * Eigen::Vector2d(std::cos(az), std::sin(az)));
  }
  const int r = static_cast<int>(std::ceil(half_width / g.cell));
  for (const Eigen::Vector2d& p : blocking) {
    const int px = static_cast<int>(std::lround(p.x() / g.cell));
    const int py = static_cast<int>(std::lround(p.y() / g.cell));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (!g.inside(px + dx, py + dy)) continue;
        if ((g.centre(px + dx, py + dy) - p).norm() < half_width)
          free[g.index(px + dx, py + dy)] = 0;
      }
    }
  }
  return free;
}

// Path lengths from the robot's cell over 8-connected free cells (Dijkstra), and each cell's
// predecessor; -1 where unreached.
void shortest_paths(const std::vector<char>& free, const Grid& g, std::vector<double>* dist,
                    std::vector<int>* from) {
  const double inf = std::numeric_limits<double>::infinity();
  dist->assign(free.size(), inf);
  from->assign(free.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int start = g.index(0, 0);
  (*dist)[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > (*dist)[i]) continue;
    const int ix = i % g.side() - g.half, iy = i / g.side() - g.half;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !g.inside(ix + dx, iy + dy)) continue;
        const int j = g.index(ix + dx, iy + dy);
        const double nd = d + g.cell * std::hypot(dx, dy);
        if (!free[j] || nd >= (*dist)[j]) continue;
        (*dist)[j] = nd;
        (*from)[j] = i;
        open.push({nd, j});
      }
    }
  }
}

// Whether every cell the straight line from the origin to `p` crosses is free.
bool line_free(const std::vector<char>& free, const Grid& g, const Eigen::Vector2d& p) {
  const int steps = static_cast<int>(std::ceil(2.0 * p.norm() / g.cell));
  for (int s = 1; s <= steps; ++s) {
    const Eigen::Vector2d q = p * s / steps;
    const int ix = static_cast<int>(std::lround(q.x() / g.cell));
    const int iy = static_cast<int>(std::lround(q.y() / g.cell));
    if (!g.inside(ix, iy) || !free[g.index(ix, iy)]) return false;
  }
  return true;
}

}  // namespace

std::optional<LocalPath> plan_local_path(const FloorView& view, double wanted_rad,
                                         double half_width_m, double max_leg_m,
                                         const LocalPathOptions& o) {
  if (view.floor_m.empty() || !(view.bin_rad > 0.0)) return std::nullopt;
  const Grid g{o.cell_m, static_cast<int>(std::ceil(o.reach_m / o.cell_m)) + 1};
  std::vector<char> free = free_cells(view, g, half_width_m);
  free[g.index(0, 0)] = 1;  // the robot stands there
  std::vector<double> dist;
  std::vector<int> from;
  shortest_paths(free, g, &dist, &from);
  // The cheapest end on the ring.
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(free.size()); ++i) {
    if (!std::isfinite(dist[i])) continue;
    const Eigen::Vector2d c = g.centre(i % g.side() - g.half, i / g.side() - g.half);
    const double r = c.norm();
    if (r < o.reach_m || r >= o.reach_m + g.cell) continue;
    const double offset = std::abs(wrap_angle(std::atan2(c.y(), c.x()) - wanted_rad));
    if (offset > o.max_offset_deg * kRadPerDeg) continue;
    const double cost = (dist[i] - r) + offset * r;
    if (cost < best_cost) best_cost = cost, best = i;
  }
  if (best < 0) return std::nullopt;
  LocalPath path;
  for (int i = best; i >= 0; i = from[i])
    path.points.push_back(g.centre(i % g.side() - g.half, i / g.side() - g.half));
  std::reverse(path.points.begin(), path.points.end());
  // The first straight stretch: toward the farthest path point the line from the robot reaches
  // (not the grid's own zigzag), at most max_leg_m of it.
  for (const Eigen::Vector2d& p : path.points) {
    if (p.norm() > 0.0 && line_free(free, g, p)) {
      path.leg_m = std::min(p.norm(), max_leg_m);
      path.heading_rad = std::atan2(p.y(), p.x());
    }
  }
  if (path.leg_m < o.min_leg_m) return std::nullopt;
  return path;
}

}  // namespace omninav
