#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"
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
  // The edges taken for the floor's reflections and left out (FloorBoundaryOptions::reflections):
  // their pixels, and the heights of what they mirror.
  int reflection_pixels = 0;
  std::vector<double> reflection_heights_m;
  cv::Mat reflection_mask;  // CV_8UC1, 255 = left out; empty when none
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

FloorBoundary detect_floor_boundary(const cv::Mat& image, const Calibration& calib,
                                    const FloorBoundaryOptions& options = {});

}  // namespace omninav
