#include "navigation/frontiers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, FrontierOptions& o) {
  t.add("min_length_m", &o.min_length_m, "a frontier shorter than this is not headed for",
        Bounds::in(0.0, 100.0));
  t.add("gain_weight", &o.gain_weight, "a metre of frontier is worth this many metres of path",
        Bounds::in(0.0, 100.0));
  t.add("max_gain_m", &o.max_gain_m, "... up to this much frontier", Bounds::in(0.0, 1000.0));
  t.add("keep_bonus_m", &o.keep_bonus_m,
        "the frontier headed for is kept unless another is this much cheaper",
        Bounds::in(0.0, 1000.0));
  t.add("keep_radius_m", &o.keep_radius_m,
        "a frontier whose target lies this near the last one's is the one headed for",
        Bounds::in(0.0, 100.0));
  t.add("patience_stops", &o.patience_stops,
        "a frontier headed for this many stops without progress is given up",
        Bounds::in(1, 100000));
  t.add("progress_m", &o.progress_m, "... progress: its path this much shorter",
        Bounds::in(0.0, 100.0));
  t.add("radius_share", &o.radius_share,
        "reaching a frontier inflates obstacles by this share of the robot's radius",
        Bounds::above_to(0.0, 1.0));
  t.add("give_up_radius_m", &o.give_up_radius_m,
        "frontiers this near a given-up one are not headed for again", Bounds::in(0.0, 100.0));
}

void FrontierOptions::check() const {
  check_declared(*this, "frontier options");
}

namespace {

bool near_any(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points, double r) {
  return std::any_of(points.begin(), points.end(),
                     [&](const Eigen::Vector2d& q) { return (p - q).norm() <= r; });
}

// The cheapest cost from the start to every cell reachable over free cells (the start's disk
// passable whatever it holds): Dijkstra over the window, 8-connected. +inf: not reachable.
void reach_over_free(const OccupancyGrid& grid, const CostWindow& w, const Eigen::Vector2d& start,
                     double robot_radius_m, std::vector<double>* g_out) {
  std::vector<double>& g = *g_out;
  g.assign(w.cost.size(), std::numeric_limits<double>::infinity());
  const double cell = grid.cell_m();
  const auto passable = [&](const Eigen::Vector2i& c) {
    if (!w.inside(c) || std::isinf(w.cost[w.index(c)])) return false;
    return grid.state(c) == CellState::kFree || (grid.centre(c) - start).norm() <= robot_radius_m;
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const Eigen::Vector2i s = grid.cell_of(start);
  if (!w.inside(s)) return;
  g[w.index(s)] = 0.0;
  open.push({0.0, w.index(s)});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > g[i]) continue;
    const Eigen::Vector2i c = w.cell(i);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector2i n = c + Eigen::Vector2i(dx, dy);
        if ((dx == 0 && dy == 0) || !passable(n)) continue;
        const int j = w.index(n);
        const double step = step_cost(w, i, j, dx != 0 && dy != 0, cell);
        if (g[i] + step < g[j]) {
          g[j] = g[i] + step;
          open.push({g[j], j});
        }
      }
    }
  }
}

// A reachable free cell with a 4-neighbour no look ever reached.
bool is_frontier_cell(const OccupancyGrid& grid, const Eigen::Vector2i& c) {
  if (grid.state(c) != CellState::kFree) return false;
  static const Eigen::Vector2i kNeighbours[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const Eigen::Vector2i& d : kNeighbours)
    if (!grid.observed(c + d)) return true;
  return false;
}

// The frontier cells' 8-connected runs, each with its cheapest cell.
std::vector<Frontier> frontier_runs(const OccupancyGrid& grid, const CostWindow& w,
                                    const std::vector<double>& g) {
  std::vector<uint8_t> state(g.size(), 0);  // 1 frontier cell, 2 taken into a run
  for (size_t i = 0; i < g.size(); ++i)
    if (std::isfinite(g[i]) && is_frontier_cell(grid, w.cell(static_cast<int>(i)))) state[i] = 1;
  std::vector<Frontier> runs;
  for (size_t first = 0; first < g.size(); ++first) {
    if (state[first] != 1) continue;
    Frontier f;
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    std::vector<int> stack = {static_cast<int>(first)};
    state[first] = 2;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const Eigen::Vector2i c = w.cell(i);
      sum += grid.centre(c);
      ++count;
      if (g[i] < best) {
        best = g[i];
        f.target = grid.centre(c);
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector2i n = c + Eigen::Vector2i(dx, dy);
          if (!w.inside(n) || state[w.index(n)] != 1) continue;
          state[w.index(n)] = 2;
          stack.push_back(w.index(n));
        }
      }
    }
    f.centroid = sum / count;
    f.length_m = count * grid.cell_m();
    f.path_cost_m = best;
    runs.push_back(f);
  }
  return runs;
}

}  // namespace

FrontierSearch find_frontiers(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                              double robot_radius_m, const GridPlannerOptions& planner,
                              const FrontierOptions& options,
                              const std::optional<Eigen::Vector2d>& kept,
                              const std::vector<Eigen::Vector2d>& given_up,
                              PlannerWorkspace* workspace) {
  FrontierSearch out;
  if (grid.empty()) return out;
  PlannerWorkspace local;
  PlannerWorkspace& ws = workspace ? *workspace : local;
  const CostWindow w = cost_window(grid, start, start, robot_radius_m, planner, &ws);
  reach_over_free(grid, w, start, robot_radius_m, &ws.g);
  const double cell_area = grid.cell_m() * grid.cell_m();
  for (size_t i = 0; i < ws.g.size(); ++i)
    if (std::isfinite(ws.g[i])) out.reachable_free_m2 += cell_area;
  for (Frontier& f : frontier_runs(grid, w, ws.g)) {
    if (f.length_m < options.min_length_m) continue;
    if (near_any(f.target, given_up, options.give_up_radius_m)) {
      ++out.given_up_skipped;
      continue;
    }
    f.score = f.path_cost_m - options.gain_weight * std::min(f.length_m, options.max_gain_m);
    if (kept && (f.target - *kept).norm() <= options.keep_radius_m) f.score -= options.keep_bonus_m;
    out.frontiers.push_back(f);
  }
  std::sort(out.frontiers.begin(), out.frontiers.end(),
            [](const Frontier& a, const Frontier& b) { return a.score < b.score; });
  return out;
}

bool FrontierProgress::head_for(const Frontier& frontier) {
  target_ = frontier.target;
  const auto same = [&](const Attempt& a) {
    return (frontier.target - a.anchor).norm() <= options_.give_up_radius_m;
  };
  auto it = std::find_if(attempts_.begin(), attempts_.end(), same);
  if (it == attempts_.end()) {  // a new place: its first stop
    attempts_.push_back({frontier.target, frontier.path_cost_m, 0});
    return false;
  }
  if (frontier.path_cost_m < it->best_cost_m - options_.progress_m) {
    it->best_cost_m = frontier.path_cost_m;
    it->stalled_stops = 0;
    return false;
  }
  if (++it->stalled_stops < options_.patience_stops) return false;
  give_up(frontier.target);
  return true;
}

void FrontierProgress::give_up(const Eigen::Vector2d& target) {
  given_up_.push_back(target);
  attempts_.erase(std::remove_if(attempts_.begin(), attempts_.end(),
                                 [&](const Attempt& a) {
                                   return (target - a.anchor).norm() <= options_.give_up_radius_m;
                                 }),
                  attempts_.end());
  target_.reset();
}

}  // namespace omninav
