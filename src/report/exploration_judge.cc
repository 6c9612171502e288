#include "report/exploration_judge.h"

#include <cmath>
#include <vector>

namespace omninav::report {
namespace {

// The world's floor plan in cells of kJudgeCellM, clearances computed as they are needed.
class JudgeRaster {
 public:
  JudgeRaster(const sim::World& world, double margin_m) : world_(world) {
    const auto [lo, hi] = sim::floor_plan_bounds(world);
    origin_ = lo - Eigen::Vector2d::Constant(margin_m);
    nx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin_m) / kJudgeCellM)) + 1;
    ny_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin_m) / kJudgeCellM)) + 1;
    clearance_.assign(static_cast<size_t>(nx_) * ny_, -1.0f);
  }
  int size() const { return nx_ * ny_; }
  int width() const { return nx_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < nx_ && y < ny_; }
  int index(int x, int y) const { return y * nx_ + x; }
  Eigen::Vector2d centre(int i) const {
    return origin_ + kJudgeCellM * Eigen::Vector2d(i % nx_ + 0.5, i / nx_ + 0.5);
  }
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const {
    return ((p - origin_) / kJudgeCellM).array().floor().cast<int>();
  }
  double clearance(int i) {
    if (clearance_[i] < 0.0f)
      clearance_[i] = static_cast<float>(sim::clearance_m(world_, centre(i)));
    return clearance_[i];
  }

 private:
  const sim::World& world_;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<float> clearance_;
};

// The cells whose centres the robot's centre can reach from the start, 4-connected.
std::vector<uint8_t> reachable_centres(JudgeRaster* raster, const Eigen::Vector2d& start,
                                       double radius_m) {
  std::vector<uint8_t> reached(raster->size(), 0);
  const Eigen::Vector2i s = raster->cell_of(start);
  if (!raster->inside(s.x(), s.y())) return reached;
  std::vector<Eigen::Vector2i> stack = {s};
  reached[raster->index(s.x(), s.y())] = 1;
  static const Eigen::Vector2i kSteps[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!stack.empty()) {
    const Eigen::Vector2i c = stack.back();
    stack.pop_back();
    for (const Eigen::Vector2i& d : kSteps) {
      const Eigen::Vector2i n = c + d;
      if (!raster->inside(n.x(), n.y())) continue;
      const int i = raster->index(n.x(), n.y());
      if (reached[i] || raster->clearance(i) < radius_m) continue;
      reached[i] = 1;
      stack.push_back(n);
    }
  }
  return reached;
}

// The reachable centres widened by the robot's radius: the floor its body covers.
std::vector<uint8_t> reachable_floor(const JudgeRaster& raster, const std::vector<uint8_t>& centres,
                                     double radius_m) {
  const int nx = raster.width();
  const int r = static_cast<int>(std::ceil(radius_m / kJudgeCellM));
  std::vector<uint8_t> floor(centres.size(), 0);
  for (int i = 0; i < static_cast<int>(centres.size()); ++i) {
    if (!centres[i]) continue;
    const int x = i % nx, y = i / nx;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (kJudgeCellM * std::hypot(dx, dy) > radius_m || !raster.inside(x + dx, y + dy)) continue;
        floor[raster.index(x + dx, y + dy)] = 1;
      }
    }
  }
  return floor;
}

}  // namespace

GridJudgement judge_grid(const OccupancyGrid& grid, const Pose2& world_from_map,
                         const sim::World& world, double robot_radius_m) {
  GridJudgement out;
  JudgeRaster raster(world, robot_radius_m + kJudgeCellM);
  const std::vector<uint8_t> centres =
      reachable_centres(&raster, world.start.position_m, robot_radius_m);
  const std::vector<uint8_t> floor = reachable_floor(raster, centres, robot_radius_m);
  const Pose2 map_from_world = world_from_map.inverse();
  int floor_cells = 0, free_cells = 0;
  for (int i = 0; i < raster.size(); ++i) {
    // The strip within kNearObstacleM of an obstacle is where its own cells lie: neither way.
    if (!floor[i] || raster.clearance(i) < kNearObstacleM) continue;
    ++floor_cells;
    free_cells += grid.state(grid.cell_of(map_from_world * raster.centre(i))) == CellState::kFree;
  }
  out.reachable_floor_m2 = floor_cells * kJudgeCellM * kJudgeCellM;
  out.free_share = floor_cells > 0 ? double(free_cells) / floor_cells : 0.0;
  int near = 0;
  for (const Eigen::Vector2i& c : grid.cells(CellState::kOccupied)) {
    ++out.occupied_cells;
    near += sim::clearance_m(world, world_from_map * grid.centre(c)) <= kNearObstacleM;
  }
  out.occupied_near_obstacle_share =
      out.occupied_cells > 0 ? double(near) / out.occupied_cells : 0.0;
  return out;
}

}  // namespace omninav::report
