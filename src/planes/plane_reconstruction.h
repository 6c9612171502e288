#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"

namespace omninav {

// Lengths are in metres, the points' unit (process_leg scales a leg without odometry to metres
// before any stage measures).
struct PlaneOptions {
  // Candidate triangles: Delaunay triangulations of the points' directions (azimuth, elevation)
  // seen from each listed camera, at each grid density: one point per cell of this many degrees
  // (0 = every point).
  std::vector<double> density_cells_deg = {0.0, 3.0, 8.0};
  double max_side_m = 3.0;  // longer sides are not considered
  // Slivers (three points of nearly one line, such as one door jamb) span no plane: a candidate
  // whose height over its longest side is less than this fraction of that side is not considered.
  double min_height_ratio = 0.0;  // 0: off (the default; slivers still carry the edges' lines)
  // Fit / density ([Textureless-Nav] §II, §VI): a side is dense when at least `min_side_density` of
  // the samples along it (every `side_sample_m`) have an edge point within
  // max(min_support_radius_m, support_radius_per_m * distance from the camera).
  double side_sample_m = 0.05;
  double min_support_radius_m = 0.03;
  double support_radius_per_m = 0.015;
  double min_side_density = 0.7;
  int min_dense_sides = 2;  // of the three
  // Visibility: a point seen through a triangle (the segment from a camera to the point crosses
  // the triangle this far in front of the point) rejects the triangle.
  double visibility_margin_m = 0.08;
  double visibility_margin_per_m = 0.03;  // grows with the point's distance (depth uncertainty)
  int grid_cells_per_deg = 1;  // resolution of the direction grid used to find such points
  double interpolation_spacing_m = 0.05;  // sampling of kept triangles for the dense map
  // Run the visibility test on every candidate, also those the density test already rejected
  // (for statistics of each stage); otherwise only on the dense ones, which is faster.
  bool test_every_candidate = false;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, PlaneOptions& o);

struct Triangle {
  std::array<int, 3> vertices;  // indices into the input points
  Eigen::Vector3d normal;       // unit
  double area = 0.0;
};

struct PlaneResult {
  std::vector<Triangle> candidates;      // after de-duplication
  std::vector<char> visible_ok;          // per candidate: passes the visibility constraint
                                         // (0 when not tested, see test_every_candidate)
  std::vector<char> dense_ok;            // per candidate: passes the side-density test
  std::vector<Triangle> kept;            // both
  std::vector<Eigen::Vector3d> samples;  // points sampled on kept triangles (dense map)
  std::vector<int> support;              // edge points lying on a side of a kept triangle
                                         // (both: plane_map_points of `kept`, camera 0)
  double ms = 0.0;
};

// The dense map of some triangles ([IAS-12] §1): points sampled on each every
// `interpolation_spacing_m`, and the input points lying on their sides (within the side-density
// test's support radius, which grows with the distance from `first_centre`).
struct PlaneMapPoints {
  std::vector<Eigen::Vector3d> samples;
  std::vector<int> support;  // indices into the input points, ascending
};
PlaneMapPoints plane_map_points(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Triangle>& triangles,
                                const Eigen::Vector3d& first_centre, const PlaneOptions& options);

// Reconstructs planes from 3-D edge points (frame 0 of the leg) observed from `cameras`
// (cam0_from_camk of the leg's frames: their centres are the viewpoints for the candidate
// triangulations and the visibility constraint).
PlaneResult reconstruct_planes(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<Rigid3d>& cameras, const PlaneOptions& options);

}  // namespace omninav
