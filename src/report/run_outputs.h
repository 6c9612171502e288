#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "common/atomic_write.h"
#include "report/bar_chart.h"
#include "report/sim_run.h"

namespace omninav::report {

// A PNG file in `batch` (zlib `compression` 0-9; OpenCV's default 1 is fast).
void add_png(OutputBatch& batch, const std::filesystem::path& file, const cv::Mat& image,
             int compression = 1);

// run.json (docs/reference/outputs.md, "run.json").
std::string run_json(const RunResult& run, const RunOptions& options);
// occupancy.pgm + occupancy.yaml: the navigator's occupancy grid in its map frame, in ROS
// map_server's format (navigation/occupancy_grid.h; run.json's map_frame_in_world places it).
void add_occupancy_map(OutputBatch& batch, const std::filesystem::path& dir, const RunResult& run);
// occupancy.png: that grid for people (free white, occupied black, unknown grey; north up, the map
// frame's y), with the estimated path (blue), the stops and the goal (green).
void add_occupancy_png(OutputBatch& batch, const std::filesystem::path& file, const RunResult& run);
// map.ply: the map's edge points (blue) and plane points (orange), world frame, ASCII PLY.
std::string map_ply(const RunResult& run);
// topview.png: the run's top view (report/top_view.h, topview_scene) drawn by draw_topview_png.
void add_topview_png(OutputBatch& batch, const std::filesystem::path& file, const RunResult& run,
                     const sim::World& world);
// topview.svg: the same scene as vectors (draw_topview_svg: map points thinned to one per 2 cm
// cell), metres in the world frame scaled to about 1000 px; opens in any browser or Inkscape.
std::string topview_svg(const RunResult& run, const sim::World& world);
// floor_boundary.csv: the floor boundary seen at each stop ([Textureless-Nav] Fig. 16), world
// frame, one row "stop,x_m,y_m" per point, after a header line.
std::string floor_boundary_csv(const RunResult& run);
// floor_boundary.png: those points coloured by stop over the faint true walls, with the stops.
void add_floor_boundary_png(OutputBatch& batch, const std::filesystem::path& file,
                            const RunResult& run, const sim::World& world);
// [Textureless-Nav] Fig. 16 as the seed draws it: per stop (x, numbered from 1), the measured edge
// points on the floor's boundary (StopRecord::floor_boundary_edge_points, run.json's per-stop
// field).
BarChart floor_boundary_edge_points_chart(const RunResult& run);
// floor_boundary_edge_points.png: that chart (draw_bar_chart_png).
void add_floor_boundary_edge_points_png(OutputBatch& batch, const std::filesystem::path& file,
                                        const RunResult& run);

}  // namespace omninav::report
