#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/options.h"

namespace omninav {

// The occupancy grid the navigator keeps (extension to the papers, whose map is points only): a
// 2-D grid of log-odds cells in the navigator's map frame, fused from every stop's look at the
// floor (free out to the floor's boundary along each azimuth bin, occupied at the boundary's
// feet and at the measured edges standing in the way) and from the body's swept path (free). It
// grows with the area seen, not with time. Written in ROS map_server's format
// (map_server_yaml / map_server_pgm) and planned on (navigation/grid_planner.h).
struct OccupancyGridOptions {
  double cell_m = 0.05;
  // One stop's evidence: an occupied observation adds hit_log_odds (p = 0.80), a free one
  // subtracts miss_log_odds (p = 0.30), each cell at most once per stop; clamped to the bounds so
  // that a changed world is seen again within a few stops.
  double hit_log_odds = 1.4;
  double miss_log_odds = 0.85;
  double min_log_odds = -2.5;
  double max_log_odds = 3.5;
  // The floor boundary marks free and occupied out to this far from the robot: farther, a bin
  // is wider than a cell and a pixel's error longer than a cell.
  double max_range_m = 3.0;
  // Occupied cells fade toward unknown with this half-life in stops (0: never), so that a person
  // who stood in the way and walked on does not stay an obstacle where no look passes again.
  int occupied_half_life_stops = 60;
  // A trusted leg's measured edge points (depth sigma at most max_edge_sigma_m) between these
  // heights above the floor mark their cells occupied: in a building an edge that is neither on
  // the floor nor on the ceiling is on something standing (a wall's door frame and poster, a
  // closed door's top, an obstacle). Below max_edge_height_m, and the lamps 0.1 m under a 2.4 m
  // ceiling stay out.
  double min_edge_height_m = 0.1;
  double max_edge_height_m = 2.2;
  double max_edge_sigma_m = 0.05;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, OccupancyGridOptions& o);

enum class CellState { kUnknown, kFree, kOccupied };

// A cell's state from its log-odds: occupied above kOccupiedProbability, free below
// kFreeProbability (the thresholds the grid is planned with and written by).
inline constexpr double kOccupiedProbability = 0.65;
inline constexpr double kFreeProbability = 0.35;
CellState cell_state(float log_odds);

// One look's evidence, gathered before it is applied: each cell at most once, occupied winning
// over free (a boundary's foot lies at the end of the ray that frees the floor before it), and a
// ray ends at the first cell the look holds occupied: the floor boundary places what stands
// above the floor too far (a closed door as dark as the floor is seen as floor up to its top
// edge), so floor seen beyond something measured standing there is not believed.
class GridEvidence {
 public:
  explicit GridEvidence(double cell_m) : cell_m_(cell_m) {}
  // Free cells along the segment from `from` to `to` (map frame, metres), `to`'s cell excluded,
  // up to the first occupied cell of this evidence.
  void free_ray(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  // Free cells within `radius_m` of the segment from `a` to `b`: the body's swept path.
  void free_swept(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius_m);
  void occupied(const Eigen::Vector2d& at);

  double cell_m() const { return cell_m_; }
  // The cells, each once, occupied removed from free.
  std::vector<Eigen::Vector2i> free_cells() const;
  std::vector<Eigen::Vector2i> occupied_cells() const;

 private:
  double cell_m_;
  std::vector<int64_t> free_, occupied_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> rays_;
};

class OccupancyGrid {
 public:
  OccupancyGrid() : OccupancyGrid(OccupancyGridOptions{}) {}
  explicit OccupancyGrid(const OccupancyGridOptions& options);

  // Applies one look's evidence (made with this grid's cell size).
  void add(const GridEvidence& evidence);
  // Fades the occupied cells by one stop of the half-life (the navigator: once a stop).
  void fade();

  double cell_m() const { return options_.cell_m; }
  const OccupancyGridOptions& options() const { return options_; }
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p_m) const;
  Eigen::Vector2d centre(const Eigen::Vector2i& cell) const;
  float log_odds(const Eigen::Vector2i& cell) const;  // 0 (unknown) outside the stored cells
  CellState state(const Eigen::Vector2i& cell) const { return cell_state(log_odds(cell)); }
  // Whether any look's evidence ever reached the cell (free or occupied): a faded wall is unknown
  // to the planner but observed, so that exploring does not take it for a frontier.
  bool observed(const Eigen::Vector2i& cell) const;
  // The stored cells: [min_cell, min_cell + size), empty before the first evidence.
  Eigen::Vector2i min_cell() const { return min_cell_; }
  Eigen::Vector2i size() const { return size_; }
  bool empty() const { return size_.x() == 0; }
  // The map area seen free and occupied, m^2.
  double area_m2(CellState state) const;
  std::vector<Eigen::Vector2i> cells(CellState state) const;

 private:
  void cover(const Eigen::Vector2i& lo, const Eigen::Vector2i& hi);  // grows to hold [lo, hi]
  // The cell's index into log_odds_ and observed_; nullopt outside the stored cells.
  std::optional<size_t> index_of(const Eigen::Vector2i& cell) const;

  OccupancyGridOptions options_;
  Eigen::Vector2i min_cell_ = Eigen::Vector2i::Zero();
  Eigen::Vector2i size_ = Eigen::Vector2i::Zero();
  std::vector<float> log_odds_;    // row-major, y rows from min_cell_.y()
  std::vector<uint8_t> observed_;  // the same cells: 1 once evidence reached it
};

// The grid in ROS map_server's format (docs/reference/outputs.md, "occupancy.pgm"): a binary
// PGM (P5), row 0 the map's top (largest y), free 254, occupied 0, unknown 205; and its YAML
// (image, resolution, origin of the lower-left pixel [x, y, yaw], negate 0, occupied_thresh 0.65,
// free_thresh 0.196, mode trinary), `image` naming `pgm_name`. A grid with no cell is one
// unknown cell at the origin.
std::string map_server_pgm(const OccupancyGrid& grid);
std::string map_server_yaml(const OccupancyGrid& grid, const std::string& pgm_name);

}  // namespace omninav
