#pragma once

#include <filesystem>
#include <string>

#include "report/sim_run.h"

namespace omninav::sim {

// run.json (README.md, "Run outputs").
std::string run_json(const RunResult& run, const RunOptions& options);
// map.ply: the map's edge points (blue) and plane points (orange), world frame, ASCII PLY.
std::string map_ply(const RunResult& run);
// topview.png in the style of seed 000 Fig. 15/17: map points, stops, current (green) and chosen
// (red) headings, start (triangle) and end (square), the true walls faintly. Written atomically.
void write_topview_png(const std::filesystem::path& file, const RunResult& run, const World& world);

}  // namespace omninav::sim
