#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/options.h"
#include "navigation/occupancy_grid.h"

namespace omninav {

// The global planner (extension to the papers, whose robot turns to the empty area nearest its
// heading): A* over the occupancy grid (navigation/occupancy_grid.h) with the occupied cells
// inflated by the robot's radius, unknown cells allowed at a higher cost, so that it plans
// optimistically into the unseen and replans as the robot sees more (in the spirit of Nav2's
// global planner over its costmap). The navigator's rules stay the local layer under it.
struct GridPlannerOptions {
  bool enabled = true;  // with a goal, plan on the grid at every stop
  // A metre through unknown cells costs this many metres through free ones.
  double unknown_cost = 1.5;
  // Cells within the robot's radius plus this of an occupied one cost extra (up to
  // near_cost per metre, falling off linearly): the plan keeps to the middle of a corridor.
  double near_margin_m = 0.3;
  double near_cost = 3.0;
  // The plan's window: the grid's cells and the start and the goal, with this margin round them.
  double window_margin_m = 3.0;
  // The heuristic's weight (1: A*, optimal; more: faster, the path at most this much longer).
  double heuristic_weight = 1.2;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, GridPlannerOptions& o);

struct GridPlan {
  std::vector<Eigen::Vector2d> points;  // map frame, cell centres from the start's to the goal's
  // The farthest point of the path the straight line from the start reaches through cells no
  // dearer than the path's own up to there (no nearer a wall, not into the unknown where the path
  // kept to seen floor): the grid's 8 directions smoothed out of the plan's first stretch.
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();
  double length_m = 0.0;
  double cost = 0.0;
  int unknown_cells = 0;  // cells of the path through unknown
  int expanded = 0;       // cells A* expanded
};

// The planner's buffers, kept between plans so that a plan at every stop does not allocate (and
// page in) a window's worth of memory each time.
struct PlannerWorkspace {
  std::vector<float> cost, extra;
  std::vector<double> g;
  std::vector<int> parent;
};

// The cells a plan is searched over: the grid's and `start`'s and `goal`'s cells with
// window_margin_m round them, each with its cost per metre (1 on free floor, unknown_cost on
// unknown, more near an occupied cell, +inf within `robot_radius_m` of one; the blocked cells
// under the robot at `start` passable dearly). Its costs live in the workspace.
struct CostWindow {
  Eigen::Vector2i min_cell, size;
  std::vector<float>& cost;
  bool inside(const Eigen::Vector2i& c) const {
    const Eigen::Vector2i r = c - min_cell;
    return r.x() >= 0 && r.y() >= 0 && r.x() < size.x() && r.y() < size.y();
  }
  int index(const Eigen::Vector2i& c) const {
    const Eigen::Vector2i r = c - min_cell;
    return r.y() * size.x() + r.x();
  }
  Eigen::Vector2i cell(int index) const {
    return min_cell + Eigen::Vector2i(index % size.x(), index / size.x());
  }
};
CostWindow cost_window(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, double robot_radius_m,
                       const GridPlannerOptions& options, PlannerWorkspace* workspace);
// The cost of the step between two 8-neighbour cells of the window (indices; `diagonal` when they
// differ in x and y): its length times the mean of their costs per metre.
double step_cost(const CostWindow& w, int from, int to, bool diagonal, double cell_m);

// The cheapest path from `start` to within `goal_radius_m` of `goal` (map frame, metres) through
// cells farther than `robot_radius_m` from every occupied cell (blocked cells within
// `robot_radius_m` of the start are passable at a high cost: the robot stands there). nullopt when
// no such path exists in the window.
std::optional<GridPlan> plan_on_grid(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                                     const Eigen::Vector2d& goal, double goal_radius_m,
                                     double robot_radius_m, const GridPlannerOptions& options,
                                     PlannerWorkspace* workspace = nullptr);

// The plan's first straight stretch from `from` (the robot's position, in the plan's first
// cell): toward the waypoint, at most `max_m` long.
Eigen::Vector2d first_stretch_end(const GridPlan& plan, const Eigen::Vector2d& from, double max_m);

}  // namespace omninav
