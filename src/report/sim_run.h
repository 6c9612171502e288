#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mapping/navigator.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace omninav::report {

struct RunOptions {
  NavigatorOptions navigator;
  int max_stops = 0;  // 0: the world's max_stops
  uint64_t seed = 0;
  sim::RenderOptions render;  // the robot's camera images (sim/render_conditions.h: named presets)
};

// What the judge saw at one stop (truth), beside what the navigator estimated.
struct JudgedStop {
  StopRecord stop;
  Pose2 true_start, true_end;            // world frame
  Pose2 estimated_start, estimated_end;  // the navigator's map frame placed at the true start
  double clearance_m = 0.0;              // at the end of the leg
};

struct RunResult {
  std::string world;
  uint64_t seed = 0;
  bool success = false;
  bool collision = false;
  std::vector<JudgedStop> stops;
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;
  double final_position_drift_m = 0.0;
  double final_heading_drift_deg = 0.0;
  EnvironmentMap map_world;  // the navigator's map, placed in the world by the true start pose
  double wall_time_s = 0.0;
};

// Drives the simulated robot with the navigator until a goal is reached, a collision happens or
// the stops run out. `progress` (optional) is called after every stop.
RunResult run_simulation(
    const sim::World& world, const Calibration& calib, const RunOptions& options,
    const std::function<void(const JudgedStop&, int max_stops)>& progress = {});

}  // namespace omninav::report
