#include "sim/free_path.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace omninav::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMaxCells = 8'000'000;

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

double squared_distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const double d = distance_to_segment(p, a, b);
  return d * d;
}

// Distance between segments ab and cd: 0 when they cross properly, otherwise attained at one of
// the four end points (touching and collinear overlaps give 0 there too).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  if (((o1 < 0.0 && o2 > 0.0) || (o1 > 0.0 && o2 < 0.0)) &&
      ((o3 < 0.0 && o4 > 0.0) || (o3 > 0.0 && o4 < 0.0))) {
    return 0.0;
  }
  return std::sqrt(
      std::min({squared_distance_to_segment(a, c, d), squared_distance_to_segment(b, c, d),
                squared_distance_to_segment(c, a, b), squared_distance_to_segment(d, a, b)}));
}

// Smallest s in [0, 1] with |p + s (q - p) - g| <= radius, if any.
std::optional<double> first_entry(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                  const Goal& goal) {
  const Eigen::Vector2d d = q - p, f = p - goal.position;
  const double r2 = goal.radius_m * goal.radius_m;
  if (f.squaredNorm() <= r2) return 0.0;
  const double a = d.squaredNorm(), b = f.dot(d), c = f.squaredNorm() - r2;
  const double disc = b * b - a * c;
  if (a <= 0.0 || disc < 0.0) return std::nullopt;
  const double s = (-b - std::sqrt(disc)) / a;
  if (s < 0.0 || s > 1.0) return std::nullopt;
  return s;
}

struct Grid {
  Eigen::Vector2d origin;  // centre of cell (0, 0)
  double cell_m = 0.0;
  int nx = 0;
  int ny = 0;

  Eigen::Vector2d centre(int index) const {
    return origin + cell_m * Eigen::Vector2d(index % nx, index / nx);
  }
};

}  // namespace

bool segment_is_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const std::vector<Segment2>& obstacles, double radius_m) {
  for (const Segment2& s : obstacles) {
    if (segment_distance(a, b, s.a, s.b) < radius_m) return false;
  }
  return true;
}

std::optional<double> shortest_free_path_m(const World& world, const Eigen::Vector2d& start,
                                           double robot_radius_m, double cell_m) {
  const std::string field = "shortest free path";
  if (!(cell_m > 0.0)) throw_input_error(world.source, 0, field, "cell size must be > 0");
  if (!(robot_radius_m > 0.0))
    throw_input_error(world.source, 0, field, "robot radius must be > 0");
  if (world.goals.empty() || clearance_m(world, start) < robot_radius_m) return std::nullopt;
  for (const Goal& g : world.goals) {
    if ((start - g.position).norm() <= g.radius_m) return 0.0;
  }
  const std::vector<Segment2> obstacles = obstacle_segments(world);

  auto [lo, hi] = floor_plan_bounds(world);
  lo = lo.cwiseMin(start) - Eigen::Vector2d::Constant(robot_radius_m + 2.0 * cell_m);
  hi = hi.cwiseMax(start) + Eigen::Vector2d::Constant(robot_radius_m + 2.0 * cell_m);
  const double nx_d = std::ceil((hi.x() - lo.x()) / cell_m);
  const double ny_d = std::ceil((hi.y() - lo.y()) / cell_m);
  if (nx_d * ny_d > static_cast<double>(kMaxCells)) {
    throw_input_error(world.source, 0, field,
                      "the floor plan needs " +
                          std::to_string(static_cast<std::int64_t>(nx_d * ny_d)) +
                          " grid cells at " + std::to_string(cell_m) + " m (limit " +
                          std::to_string(kMaxCells) + "); use larger cells");
  }
  Grid grid;
  grid.cell_m = cell_m;
  grid.nx = static_cast<int>(nx_d);
  grid.ny = static_cast<int>(ny_d);
  grid.origin = lo + Eigen::Vector2d::Constant(0.5 * cell_m);
  const std::size_t cells = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);

  // A cell is free when its centre keeps clearance >= sqrt(r^2 + (l/2)^2), l = sqrt(5) cell the
  // longest step: for any obstacle point q at distance >= that from both ends of a step, the
  // distance from q to the step is >= r (see the header). Evaluated lazily: 0 unknown, 1 free,
  // 2 blocked.
  const double free2 = robot_radius_m * robot_radius_m + 1.25 * cell_m * cell_m;
  std::vector<std::uint8_t> state(cells, 0);
  const auto is_free = [&](int index) {
    if (state[index] == 0) {
      const Eigen::Vector2d p = grid.centre(index);
      bool free = true;
      for (const Segment2& s : obstacles) {
        if (squared_distance_to_segment(p, s.a, s.b) < free2) {
          free = false;
          break;
        }
      }
      state[index] = free ? 1 : 2;
    }
    return state[index] == 1;
  };
  const auto in_goal = [&](const Eigen::Vector2d& p) {
    for (const Goal& g : world.goals) {
      if ((p - g.position).squaredNorm() <= g.radius_m * g.radius_m) return true;
    }
    return false;
  };
  // Straight-line distance to the nearest goal disk: admissible and consistent for A*.
  const auto heuristic = [&](const Eigen::Vector2d& p) {
    double h = kInf;
    for (const Goal& g : world.goals)
      h = std::min(h, std::max(0.0, (p - g.position).norm() - g.radius_m));
    return h;
  };

  std::vector<double> cost(cells, kInf);
  std::vector<std::int32_t> parent(cells, -1);  // -1: reached directly from the start
  std::vector<std::uint8_t> closed(cells, 0);
  using Entry = std::pair<double, std::int32_t>;  // (cost + heuristic, cell)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;

  // Seeds: free cells around the start that it sees with clearance (the start itself need not
  // lie on a free cell centre).
  const int si = static_cast<int>(std::floor((start.x() - lo.x()) / cell_m));
  const int sj = static_cast<int>(std::floor((start.y() - lo.y()) / cell_m));
  for (int j = std::max(0, sj - 2); j <= std::min(grid.ny - 1, sj + 2); ++j) {
    for (int i = std::max(0, si - 2); i <= std::min(grid.nx - 1, si + 2); ++i) {
      const int index = j * grid.nx + i;
      const Eigen::Vector2d c = grid.centre(index);
      if (!is_free(index) || !segment_is_clear(start, c, obstacles, robot_radius_m)) continue;
      cost[index] = (c - start).norm();
      open.emplace(cost[index] + heuristic(c), index);
    }
  }

  struct Step {
    int di, dj;
    double length_m;
  };
  std::vector<Step> steps;
  for (int dj = -2; dj <= 2; ++dj) {
    for (int di = -2; di <= 2; ++di) {
      const int a = std::abs(di), b = std::abs(dj);
      // 16-connectivity: the 8 neighbours and the 8 knight moves.
      if ((a <= 1 && b <= 1 && a + b > 0) || (a + b == 3 && a > 0 && b > 0)) {
        steps.push_back({di, dj, cell_m * std::hypot(di, dj)});
      }
    }
  }

  int reached = -1;
  while (!open.empty()) {
    const auto [f, index] = open.top();
    open.pop();
    if (closed[index]) continue;
    closed[index] = 1;
    const Eigen::Vector2d c = grid.centre(index);
    if (in_goal(c)) {
      reached = index;
      break;
    }
    const int i = index % grid.nx, j = index / grid.nx;
    for (const Step& s : steps) {
      const int ni = i + s.di, nj = j + s.dj;
      if (ni < 0 || nj < 0 || ni >= grid.nx || nj >= grid.ny) continue;
      const int next = nj * grid.nx + ni;
      if (closed[next] || !is_free(next)) continue;
      const double g = cost[index] + s.length_m;
      if (g < cost[next]) {
        cost[next] = g;
        parent[next] = index;
        open.emplace(g + heuristic(grid.centre(next)), next);
      }
    }
  }
  if (reached < 0) return std::nullopt;

  std::vector<Eigen::Vector2d> path;
  for (int index = reached; index >= 0; index = parent[index]) path.push_back(grid.centre(index));
  path.push_back(start);
  std::reverse(path.begin(), path.end());

  // Greedy string pulling: keep a vertex only where the straight shortcut past it is not clear.
  // Every kept segment is either a grid step or tested exactly, so the path stays valid.
  std::vector<Eigen::Vector2d> pulled{path.front()};
  std::size_t anchor = 0;
  for (std::size_t k = 1; k + 1 < path.size(); ++k) {
    if (!segment_is_clear(path[anchor], path[k + 1], obstacles, robot_radius_m)) {
      pulled.push_back(path[k]);
      anchor = k;
    }
  }
  pulled.push_back(path.back());

  // Length up to where the path first enters a goal disk.
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < pulled.size(); ++k) {
    double entry = kInf;
    for (const Goal& g : world.goals) {
      if (const auto s = first_entry(pulled[k], pulled[k + 1], g)) entry = std::min(entry, *s);
    }
    const double step = (pulled[k + 1] - pulled[k]).norm();
    if (entry <= 1.0) return length + entry * step;
    length += step;
  }
  return length;  // not reached: the last vertex is a goal cell centre
}

}  // namespace omninav::sim
