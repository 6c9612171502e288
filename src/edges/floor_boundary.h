#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"
#include "edges/floor_parallax.h"
#include "edges/floor_reflections.h"

namespace omninav {

// The floor's boundary seen in one omnidirectional image ([Textureless-Nav] Fig. 16, as an
// image-side measurement): the floor is textureless, so looking outward from the robot along any
// azimuth the floor ends at the first edge. For every azimuth bin this finds the nearest Canny edge
// pixel below the horizon and places it where its ray meets the floor (the camera's height is
// known). The distance is exact for an obstacle's foot and an over-estimate for an edge above the
// floor, so it bounds the free floor from above: nothing is claimed free that was not seen to be
// floor.
struct FloorBoundaryOptions {
  double bin_deg = 1.0;     // azimuth resolution
  double canny_low = 10.0;  // as the edge stage
  double canny_high = 30.0;
  double mask_margin_px = 10.0;     // edge pixels this close to the annulus edges are ignored
  double min_depression_deg = 0.5;  // edges closer to the horizon than this are not floor evidence
  // Edge chains (8-connected) of fewer pixels (at the reference 300 px/rad: about 6 deg of
  // curve) are not floor evidence: a wall's foot or an obstacle's outline is a long curve;
  // specks are noise, compression blotches or floor texture (with noise of 3 grey levels and
  // JPEG at quality 75 their chains reach 25 px: at 20, 27 of 308 floor bins were seen too near).
  int min_edge_pixels = 30;
  // Edges explained as the floor's mirror images (edges/floor_reflections.h) are not floor
  // evidence: a polished floor's reflections of the lamps and the ceiling's edges lie nearer
  // than the wall's foot.
  ReflectionOptions reflections;
  // With an earlier image (FloorLook::earlier), edges that move between the two as points below
  // the floor do are not floor evidence either (edges/floor_parallax.h), and edges on the floor
  // or above it are, whatever the mirror test said.
  ParallaxOptions parallax;
  // Remembered reflections (FloorLook::reflections) match an edge whose floor point is this near
  // (metres, plus `remembered_fraction` of its distance: the turn's odometry error).
  // At most this many edges are left out per bin (the walk outward along it, each edge tested,
  // stops there: the next is the boundary).
  int max_left_out_per_bin = 64;
  double remembered_tolerance_m = 0.03;
  double remembered_fraction = 0.03;

  void check() const;                                       // throws InputError naming the option
  FloorBoundaryOptions at_scale(double pixel_scale) const;  // the margin scaled (pixel_scale.h)
};
void declare_options(OptionTable& t, FloorBoundaryOptions& o);

struct FloorBoundary {
  double bin_rad = 0.0;
  // Per azimuth bin i (robot frame, counter-clockwise from forward, bin i covers
  // [-pi + i*bin, -pi + (i+1)*bin)): the floor distance of the nearest edge, metres, or a
  // negative value when no edge below the horizon was seen in the bin (the floor's extent there
  // is unknown: a closed door whose foot does not contrast with the floor, the image's blind
  // spots).
  std::vector<double> distance_m;
  std::vector<Eigen::Vector2d> points;  // the seen boundary points, robot frame, metres
  // The mirror test (FloorBoundaryOptions::reflections): the edge pixels it explains as mirror
  // images and the heights of what they mirror. One image alone cannot refute a chance
  // explanation (floor_reflections.h): they are left out only with an earlier image that does
  // not put them on the floor or above (FloorLook::earlier).
  int mirror_pixels = 0;
  std::vector<double> reflection_heights_m;
  // The edges left out as reflections: their count, and those with the mirror images (255).
  int reflection_pixels = 0;
  cv::Mat reflection_mask;  // CV_8UC1; empty when none
  // The floor points (robot frame) of the edges left out that were looked at (the walk along a
  // bin stops at its boundary): what a look after a turn in place remembers (FloorLook).
  std::vector<Eigen::Vector2d> reflection_points;
  int parallax_below = 0;  // edges looked at that the earlier images put below the floor
  // Bins whose nearest edge the earlier images put on the floor (the motion's check).
  int parallax_floor_bins = 0;
  double ms = 0.0;

  int unseen_bins() const;
  // The bins' azimuths (robot frame, counter-clockwise from forward): bin i's centre, and the bin
  // an azimuth in [-pi, pi] falls in.
  double bin_centre_rad(int i) const { return -M_PI + (i + 0.5) * bin_rad; }
  int bin_of(double azimuth_rad) const;
  // Every bin's distance with the unseen ones filled: a run of unseen bins takes the nearer of the
  // distances seen at its two ends (a wall whose foot did not show continues between its seen
  // parts, as a closed door between its jambs); `fallback_m` when no bin was seen.
  std::vector<double> filled_distance_m(double fallback_m) const;
  // Every bin's distance with the unseen ones at `unseen_m` (infinity: no evidence of anything;
  // near: free means seen to be floor).
  std::vector<double> seen_distance_m(double unseen_m) const;
};

// What the floor boundary may use besides the image: earlier images with the motion since
// (parallax), and the floor points of reflections found before (robot frame now: a look after a
// turn in place sees the same reflections on the same rays).
struct FloorLook {
  const std::vector<EarlierView>* earlier = nullptr;  // empty or null: none
  const std::vector<Eigen::Vector2d>* reflections = nullptr;
  // The motion since the earlier images was measured (a leg's motion estimated `ok`), not only
  // counted by the odometry: the parallax needs no confirmation from the floor then (a straight
  // corridor's floor edges, its walls' feet, run along the way and tell nothing).
  bool motion_measured = false;
};

FloorBoundary detect_floor_boundary(const cv::Mat& image, const Calibration& calib,
                                    const FloorBoundaryOptions& options = {},
                                    const FloorLook& look = {});
// The edge map the floor boundary looks at (Canny, short chains removed), for an image of the
// calibration's size; `options` at the camera's scale (FloorBoundaryOptions::at_scale).
cv::Mat floor_edge_map(const cv::Mat& image, const Calibration& calib,
                       const FloorBoundaryOptions& scaled_options);

}  // namespace omninav
