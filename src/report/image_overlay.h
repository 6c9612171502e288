#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "edges/floor_boundary.h"
#include "pipeline/process_leg.h"

namespace omninav::report {

// The first, image-only stage of `omninav process` on one image, kept for looking at: where the
// camera sees, the Canny edges the edge stage starts from, and the floor boundary
// (edges/floor_boundary.h) with the pixel each of its points came from. `omninav inspect`.
struct ImageStage {
  cv::Mat valid;  // CV_8UC1, 255 = the camera's valid region (image, annulus, mask, domain)
  // CV_8UC1, 255 = a Canny edge pixel the edge stage considers: its thresholds, inside the valid
  // region shrunk by its mask margin at the camera's pixel scale (measure_edges then follows
  // every pixel_step-th of them).
  cv::Mat edges;
  int valid_pixels = 0;
  int edge_pixels = 0;           // non-zero pixels of `edges`
  FloorBoundary floor_boundary;  // detect_floor_boundary with the pipeline's options
  // Per point of floor_boundary.points (same order): the edge pixel it was placed from, found by
  // projecting the floor point back through the camera (NaN if that fails, which only rounding
  // at the valid region's border could cause).
  std::vector<Eigen::Vector2d> boundary_pixels;
  double median_boundary_m = -1.0;  // over the seen bins; negative when no bin was seen
};

// Runs the stage with `options.edges` (Canny thresholds, mask margin) and
// `options.floor_boundary`, the options `process` uses (both at the camera's pixel scale, as the
// stages apply them). The image must have the camera's size
// (an InputError otherwise); any depth and channel count `to_gray8` accepts.
// `look`: what else the floor boundary sees (earlier images for the parallax).
ImageStage run_image_stage(const cv::Mat& image, const Calibration& calib,
                           const PipelineOptions& options = {}, const FloorLook& look = {});

struct OverlayOptions {
  int max_width_px = 0;        // the drawing is scaled down to at most this width; 0: full size
  double inset_range_m = 0.0;  // half-width of the top view; 0: the seen distances' 90th
                               // percentile rounded up to whole metres, in [2, 10]
  void check() const;          // throws InputError naming the option
};

// The overlay `omninav inspect` writes (BGR, 8 bit): the image in grey with the invalid region
// darkened, the Canny edges in cyan, the floor boundary's pixels in red, and beside it a top
// view of the boundary points (robot frame, forward up, the robot at the centre, a 1 m grid).
cv::Mat draw_image_overlay(const cv::Mat& image, const ImageStage& stage,
                           const OverlayOptions& options = {});

}  // namespace omninav::report
