#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "report/drawing.h"
#include "report/sim_run.h"
#include "sim/world.h"

namespace omninav::report {

// The frame of a top view: the world's floor plan padded by 0.5 m, scaled to about 1000 px,
// x right and y up.
struct TopViewFrame {
  Eigen::Vector2d lo, hi;  // world frame, metres
  double px_per_m = 1.0;
  int width_px = 0, height_px = 0;

  explicit TopViewFrame(const sim::World& world);
  Eigen::Vector2d to_px(const Eigen::Vector2d& p_world) const;  // image x right, y down
  cv::Point pixel(const Eigen::Vector2d& p_world) const;        // to_px truncated
};

// One layer of a top view: shapes of one kind drawn in one style.
struct TopViewLayer {
  enum class Shape {
    kSegments,  // points[2i] to points[2i + 1], stroked size_px wide
    kDots,      // filled disks of radius size_px at points
    kRings,     // circles of radius radii_m[i] about points[i], stroked size_px wide
    kMarkers,   // the polygon marker_px (pixel offsets, y down) filled at each of points
  };
  std::string name;  // what the layer shows; the SVG group's title
  Shape shape = Shape::kDots;
  Rgb colour;
  double size_px = 1.0;
  std::vector<Eigen::Vector2d> points;     // world frame, metres
  std::vector<double> radii_m;             // kRings: one per point
  std::vector<Eigen::Vector2d> marker_px;  // kMarkers
};

// What topview.png and topview.svg show, built once: the layers are drawn in order, the first
// at the bottom, so a layer added here appears in both files.
struct TopViewScene {
  explicit TopViewScene(const sim::World& world) : frame(world) {}
  TopViewFrame frame;
  std::string title;  // the SVG's title (free text: escaped there)
  std::vector<TopViewLayer> layers;
};

// The top view of a run in the style of [Textureless-Nav] Fig. 15/17: the true walls faintly, the
// map's edge and plane points, each stop's leg (grey) with its current (green) and chosen (red)
// headings, the start (triangle), the end (square) and the goals.
TopViewScene topview_scene(const RunResult& run, const sim::World& world);

// floor_boundary.png ([Textureless-Nav] Fig. 16): the true walls faintly, the floor boundary seen
// in the last image of each stop and each stop's estimated end, coloured by stop.
TopViewScene floor_boundary_scene(const RunResult& run, const sim::World& world);
// The colour of stop k's layers (eight, cycling).
Rgb stop_colour(int stop);

// The scene as a BGR image of frame.width_px x frame.height_px.
cv::Mat draw_topview_png(const TopViewScene& scene);
// The scene as SVG text, one group per non-empty layer; dots are thinned to one per 2 cm cell
// (a map holds far more points than a vector file needs).
std::string draw_topview_svg(const TopViewScene& scene);

}  // namespace omninav::report
