#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"

namespace omninav {

// Reflections on a glossy floor, found in one image (an extension to the papers, whose floors are
// matte). A polished floor mirrors what stands above it: the camera, `h` above the floor, sees a
// point at height H and horizontal distance D directly at elevation atan((H - h) / D) and its
// reflection, the mirror image at -H, at depression atan((H + h) / D), on the same azimuth. The
// ratio of the two tangents, (H - h) / (H + h), does not depend on D: for a hypothesised height H,
// every edge pixel below the horizon has one place above the horizon where its source must show
// as an edge. Over a glossy floor the lamps, the ceiling's edges and the tops of doors all explain
// their reflections at a few heights, and a vote over H finds them; over a matte floor the votes
// are chance coincidences spread over every height, and nothing is found.
//
// A chain of edge pixels (8-connected) below the horizon is a reflection when most of its pixels
// are explained at the heights the vote found. Vertical edges (radial in the image) are left out
// of the vote and the test: a vertical edge explains itself at every height (its upper part lies on
// the azimuth of its lower part), so a person or a chair's leg can never be taken for a reflection;
// a reflection's radial pixels are removed with its chain, its unexplained non-radial pixels never
// (a wall's foot touching its own reflection stays). Only sources above the camera are looked for:
// what is lower (a box's top) is seen below the horizon itself, and its reflection, nearer than its
// foot, stays an obstacle.
//
// Off by default: on matte floors a chain can be explained by chance (in a cluttered world of
// seed 7778 a bin's round outline was, at 1.7 m, and left out); the parallax of the leg is to
// confirm it first (issue 32).
struct ReflectionOptions {
  bool enabled = true;
  // The heights H looked for: from min_height_above_camera_m above the camera to max_height_m
  // above the floor, in steps of height_step_m.
  double min_height_above_camera_m = 0.2;
  double max_height_m = 5.0;
  double height_step_m = 0.05;
  // The source table's cells (azimuth and elevation): its tolerance is one cell either way.
  double cell_deg = 0.25;
  // Only edge pixels whose ray meets the floor within this distance are tested.
  double max_floor_distance_m = 4.0;
  // A pixel is radial when its edge runs within this angle of the radial direction.
  double radial_deg = 30.0;
  // Feet are edge pixels below the horizon within this distance on the floor (the far end of a
  // corridor, where everything meets, would explain anything), less radial than foot_radial_deg
  // (a door frame's vertical edge lies on every height's place along its azimuth).
  double max_foot_distance_m = 6.0;
  double foot_radial_deg = 10.0;
  // A height is found when its votes are at least `min_votes` (reference scale) and
  // `peak_over_median` times the median over all heights; heights within `peak_fraction` of the
  // best are found with it.
  int min_votes = 40;
  double peak_over_median = 3.0;
  double peak_fraction = 0.5;
  // A chain is a reflection when this fraction of its non-radial pixels (at least
  // `min_chain_pixels`) is explained.
  double min_explained_fraction = 0.6;
  int min_chain_pixels = 10;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, ReflectionOptions& o);

struct FloorReflections {
  cv::Mat mask;                   // CV_8UC1, 255: an edge pixel taken for a floor reflection
  std::vector<double> heights_m;  // the heights found (above the floor), ascending
  int pixels = 0;                 // pixels in the mask
  int chains = 0;                 // chains taken for reflections
};

// The reflections among `edges` (the floor boundary's edge map: CV_8UC1, 255 = edge) of `image`
// (8-bit grey, for the edges' directions). Edge pixels outside `valid` and less than
// `min_depression_rad` below the horizon are not tested. Empty mask when disabled or nothing found.
FloorReflections find_floor_reflections(const cv::Mat& image, const cv::Mat& edges,
                                        const cv::Mat& valid, const Calibration& calib,
                                        double min_depression_rad,
                                        const ReflectionOptions& options);

}  // namespace omninav
