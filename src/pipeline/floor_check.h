#pragma once

#include <vector>

#include "common/options.h"
#include "edges/edge_points.h"

namespace omninav {

// A second metric reference beside the odometry: the camera's height above the floor. Nothing
// the robot sees lies below the floor, so a leg whose well-measured points below the horizon
// reach far beneath it was scaled too large: the odometry counted more distance than was driven
// (the wheels slipped, or the robot was held back). The test is one-sided: too small a scale
// lifts the points off the floor, which is also what a scene without edges at floor level gives.
struct FloorCheckOptions {
  bool enabled = true;
  // A point is below the floor when it lies more than this fraction of the camera's height
  // beneath it (the depth of a well-measured point is good to a few per cent).
  double tolerance = 0.15;
  // The leg fails when more than this fraction of the points looking down is below the floor
  // (a stray mismatch or two must not fail a leg; a scale 1.5 times too large sinks a third of
  // them in the corridors measured).
  double max_below_fraction = 0.1;
  int min_points = 20;  // fewer points looking down: the test cannot tell
  // Points deeper than this many camera heights below the floor are mirror images (a glossy
  // floor's reflections lie as deep as what they mirror is high) and count neither way: a wrong
  // scale sinks the floor's own points by its excess (a scale 1.5 times too large: half a camera
  // height), never by more than the odometry's own bounds allow.
  double mirror_depth_heights = 1.0;
  // A mirroring floor (its reflections found in the leg's first image) sinks the mirror images of
  // what stands lower than the camera (a door's handle, a baseboard) within those depths too, each
  // as deep as it is high: spread below the floor, while the floor's own edges (the walls' feet)
  // stay in one layer at the camera's height. A wrong scale moves that layer with everything
  // else. So over a mirroring floor the leg also passes when the floor layer (within
  // floor_layer_tolerance of the camera's height) holds at least `mirror_floor_ratio` times the
  // points below the floor.
  double floor_layer_tolerance = 0.05;
  double mirror_floor_ratio = 1.0;
  // Points at least this far below the horizon are the ones that can reach the floor.
  double min_depression_deg = 10.0;
  // Only points whose depth sigma is at most this fraction of their distance count: relative, so
  // that a wrong scale, which scales the sigmas too, does not hide its own points.
  double max_relative_sigma = 0.05;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, FloorCheckOptions& o);

struct FloorCheck {
  int points = 0;    // well-measured points looking down
  int below = 0;     // ... of those below the floor
  int on_floor = 0;  // ... of those in the floor's layer (floor_layer_tolerance)
  int deep = 0;  // well-measured points looking down deeper than mirror_depth_heights (not counted
                 // in `points`)
  bool mirrored = false;  // passed because a mirroring floor explains the points below it
  bool checked = false;   // enough points to tell
  bool passed = true;     // not checked, or not too many below the floor
};

// The test on the leg's edge points (frame 0 of a z-up camera, metres); `floor_mirrors`: the
// leg's first image shows a glossy floor's reflections.
FloorCheck check_floor(const std::vector<EdgePoint>& points, double camera_height_m,
                       bool floor_mirrors, const FloorCheckOptions& options);

}  // namespace omninav
