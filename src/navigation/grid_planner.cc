#include "navigation/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, GridPlannerOptions& o) {
  t.add("enabled", &o.enabled, "with a goal, plan on the occupancy grid at every stop");
  t.add("unknown_cost", &o.unknown_cost, "a metre through unknown cells costs this many",
        Bounds::in(1.0, 100.0));
  t.add("near_margin_m", &o.near_margin_m,
        "cells this much beyond the robot's radius from an obstacle cost extra",
        Bounds::in(0.0, 5.0));
  t.add("near_cost", &o.near_cost, "the extra cost per metre next to an obstacle",
        Bounds::in(0.0, 100.0));
  t.add("window_margin_m", &o.window_margin_m,
        "the plan's window: the grid, the start and the goal with this margin",
        Bounds::in(0.5, 50.0));
  t.add("heuristic_weight", &o.heuristic_weight,
        "A*'s heuristic weight (1: optimal; more: faster, at most that much longer)",
        Bounds::in(1.0, 5.0));
}

void GridPlannerOptions::check() const {
  check_declared(*this, "grid planner options");
}

namespace {

constexpr float kBlocked = std::numeric_limits<float>::infinity();
// A blocked cell next to the start (the robot stands there) costs this much per metre.
constexpr float kStartBlockedCost = 20.0f;

struct Offset {
  Eigen::Vector2i d;
  double distance_m;
};
// The cells within `radius_m` of a cell (centre to centre).
std::vector<Offset> disk(double radius_m, double cell_m) {
  const int r = static_cast<int>(std::ceil(radius_m / cell_m));
  std::vector<Offset> out;
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      const double d = cell_m * std::hypot(x, y);
      if (d <= radius_m) out.push_back({{x, y}, d});
    }
  }
  return out;
}

CostWindow window_over(const OccupancyGrid& grid, const Eigen::Vector2i& start,
                       const Eigen::Vector2i& goal, double margin_m, std::vector<float>* cost) {
  const int margin = static_cast<int>(std::ceil(margin_m / grid.cell_m()));
  Eigen::Vector2i lo = start.cwiseMin(goal), hi = start.cwiseMax(goal);
  if (!grid.empty()) {
    lo = lo.cwiseMin(grid.min_cell());
    hi = hi.cwiseMax(grid.min_cell() + grid.size() - Eigen::Vector2i::Ones());
  }
  CostWindow w{lo - Eigen::Vector2i::Constant(margin),
               hi - lo + Eigen::Vector2i::Constant(2 * margin + 1), *cost};
  w.cost.assign(static_cast<size_t>(w.size.x()) * w.size.y(), 1.0f);
  return w;
}

// Unknown cells cost unknown_cost; every occupied cell blocks the cells within the robot's
// radius and makes those within near_margin_m beyond it dearer.
void add_costs(const OccupancyGrid& grid, double robot_radius_m, const GridPlannerOptions& o,
               std::vector<float>* extra_buffer, CostWindow* w) {
  for (int y = 0; y < w->size.y(); ++y) {
    for (int x = 0; x < w->size.x(); ++x) {
      if (grid.state(w->min_cell + Eigen::Vector2i(x, y)) == CellState::kUnknown)
        w->cost[static_cast<size_t>(y) * w->size.x() + x] = static_cast<float>(o.unknown_cost);
    }
  }
  std::vector<float>& extra = *extra_buffer;
  extra.assign(w->cost.size(), 0.0f);
  const std::vector<Offset> stencil = disk(robot_radius_m + o.near_margin_m, grid.cell_m());
  for (const Eigen::Vector2i& occupied : grid.cells(CellState::kOccupied)) {
    for (const Offset& s : stencil) {
      const Eigen::Vector2i c = occupied + s.d;
      if (!w->inside(c)) continue;
      float& e = extra[w->index(c)];
      if (s.distance_m <= robot_radius_m) {
        e = kBlocked;
      } else if (o.near_margin_m > 0.0) {
        const double fall = 1.0 - (s.distance_m - robot_radius_m) / o.near_margin_m;
        e = std::max(e, static_cast<float>(o.near_cost * fall));
      }
    }
  }
  for (size_t i = 0; i < w->cost.size(); ++i) w->cost[i] += extra[i];
}

// The robot stands at the start: the blocked cells under it are passable, dearly.
void unblock_start(const Eigen::Vector2d& start, double robot_radius_m, double cell_m,
                   CostWindow* w) {
  const Eigen::Vector2i s = (start / cell_m).array().floor().cast<int>();
  for (const Offset& o : disk(robot_radius_m, cell_m)) {
    const Eigen::Vector2i c = s + o.d;
    if (w->inside(c) && std::isinf(w->cost[w->index(c)])) w->cost[w->index(c)] = kStartBlockedCost;
  }
}

std::vector<Eigen::Vector2i> path_cells(const CostWindow& w, const std::vector<int>& parent,
                                        int end) {
  std::vector<Eigen::Vector2i> cells;
  for (int i = end; i >= 0; i = parent[i]) cells.push_back(w.cell(i));
  std::reverse(cells.begin(), cells.end());
  return cells;
}

// The largest cost per metre along the segment between two cells' centres (+inf: blocked).
float segment_cost(const CostWindow& w, const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
  const Eigen::Vector2d d = (b - a).cast<double>();
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * d.norm())));
  float worst = 0.0f;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a.cast<double>() + d * (double(k) / steps);
    const Eigen::Vector2i c = p.array().round().cast<int>();
    if (!w.inside(c)) return kBlocked;
    worst = std::max(worst, w.cost[w.index(c)]);
  }
  return worst;
}

// GridPlan::waypoint: the path's points from the start on while the straight line to each is no
// dearer than the path's own cells up to it (a tolerance of kSmoothingSlack a metre).
constexpr float kSmoothingSlack = 0.25f;
Eigen::Vector2i waypoint_of(const CostWindow& w, const std::vector<Eigen::Vector2i>& cells) {
  Eigen::Vector2i best = cells.size() > 1 ? cells[1] : cells[0];
  float path_worst = w.cost[w.index(cells[0])];
  for (size_t j = 1; j < cells.size(); ++j) {
    path_worst = std::max(path_worst, w.cost[w.index(cells[j])]);
    if (segment_cost(w, cells[0], cells[j]) > path_worst + kSmoothingSlack) break;
    best = cells[j];
  }
  return best;
}

GridPlan plan_of(const std::vector<Eigen::Vector2i>& cells, const OccupancyGrid& grid,
                 const CostWindow& w, double cost, int expanded) {
  GridPlan plan;
  plan.waypoint = grid.centre(waypoint_of(w, cells));
  plan.cost = cost;
  plan.expanded = expanded;
  for (const Eigen::Vector2i& c : cells) {
    if (!plan.points.empty()) plan.length_m += (grid.centre(c) - plan.points.back()).norm();
    plan.points.push_back(grid.centre(c));
    plan.unknown_cells += grid.state(c) == CellState::kUnknown;
  }
  return plan;
}

}  // namespace

double step_cost(const CostWindow& w, int from, int to, bool diagonal, double cell_m) {
  static const double kDiagonal = std::sqrt(2.0);
  return cell_m * (diagonal ? kDiagonal : 1.0) * 0.5 * (w.cost[from] + w.cost[to]);
}

CostWindow cost_window(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, double robot_radius_m,
                       const GridPlannerOptions& options, PlannerWorkspace* workspace) {
  CostWindow w = window_over(grid, grid.cell_of(start), grid.cell_of(goal), options.window_margin_m,
                             &workspace->cost);
  add_costs(grid, robot_radius_m, options, &workspace->extra, &w);
  unblock_start(start, robot_radius_m, grid.cell_m(), &w);
  return w;
}

std::optional<GridPlan> plan_on_grid(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                                     const Eigen::Vector2d& goal, double goal_radius_m,
                                     double robot_radius_m, const GridPlannerOptions& options,
                                     PlannerWorkspace* workspace) {
  PlannerWorkspace local;
  PlannerWorkspace& ws = workspace ? *workspace : local;
  const double cell = grid.cell_m();
  const Eigen::Vector2i start_cell = grid.cell_of(start);
  const CostWindow w = cost_window(grid, start, goal, robot_radius_m, options, &ws);
  // The goal in cell units (cell centres at integer + 0.5).
  const Eigen::Vector2d goal_cells = goal / cell - Eigen::Vector2d::Constant(0.5);
  const double goal_radius_cells = goal_radius_m / cell;
  const auto to_goal_cells = [&](const Eigen::Vector2i& c) {
    return (c.cast<double>() - goal_cells).norm();
  };
  const auto h = [&](const Eigen::Vector2i& c) {
    return options.heuristic_weight * cell * std::max(0.0, to_goal_cells(c) - goal_radius_cells);
  };
  std::vector<double>& g = ws.g;
  g.assign(w.cost.size(), std::numeric_limits<double>::infinity());
  std::vector<int>& parent = ws.parent;
  parent.assign(w.cost.size(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int s = w.index(start_cell);
  g[s] = 0.0;
  open.push({h(start_cell), s});
  int expanded = 0;
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const Eigen::Vector2i c = w.cell(i);
    if (f > g[i] + h(c) + 1e-9) continue;  // a stale entry
    ++expanded;
    if (to_goal_cells(c) <= goal_radius_cells)
      return plan_of(path_cells(w, parent, i), grid, w, g[i], expanded);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector2i n = c + Eigen::Vector2i(dx, dy);
        if ((dx == 0 && dy == 0) || !w.inside(n)) continue;
        const int j = w.index(n);
        if (std::isinf(w.cost[j])) continue;
        const double step = step_cost(w, i, j, dx != 0 && dy != 0, cell);
        if (g[i] + step < g[j]) {
          g[j] = g[i] + step;
          parent[j] = i;
          open.push({g[j] + h(n), j});
        }
      }
    }
  }
  return std::nullopt;
}

Eigen::Vector2d first_stretch_end(const GridPlan& plan, const Eigen::Vector2d& from, double max_m) {
  const Eigen::Vector2d to = plan.waypoint - from;
  const double d = to.norm();
  return d <= max_m ? plan.waypoint : Eigen::Vector2d(from + to * (max_m / d));
}

}  // namespace omninav
