#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera/camera.h"
#include "common/options.h"
#include "geometry/rigid3.h"

namespace omninav {

// Spatial _px extents are at the reference scale (camera/pixel_scale.h); precisions in pixels.
struct EdgeOptions {
  double canny_low = 10.0;  // hysteresis thresholds on the Sobel gradient magnitude
  double canny_high = 30.0;
  int pixel_step = 2;           // use every n-th edge pixel (row-major), bounding the cost
  double mask_margin_px = 6.0;  // edge pixels this close to the annulus edges are ignored
  int patch_radius_px = 3;      // (2r+1)^2 template
  double min_depth_m = 0.3;     // depth range searched along the epipolar curve
  double max_depth_m = 30.0;
  double sample_spacing_px = 0.5;  // spacing of the candidate positions along the curve
  double search_px = 3.0;          // after the first match, the search window along the curve
  double min_score = 0.75;         // ZNCC below this ends the point's track
  double hypothesis_margin = 0.1;  // first frame: every peak within this of the best is followed
  int max_hypotheses = 6;          // more such peaks than this: ambiguous (repetitive pattern)
  double ambiguity_margin = 0.05;  // later frames: a second peak within this of the best: ambiguous
  double ambiguity_separation_px = 2.0;  // ... at least this far from the best along the curve
  double min_edge_curve_angle_deg =
      12.0;                            // edges closer than this to the epipolar curve: ambiguous
  double min_parallax_deg = 1.0;       // between the first and the last supporting ray
  int min_frames = 3;                  // frames a point must be followed through
  double localization_sigma_px = 0.3;  // matching precision, for the depth uncertainty
  // Angular uncertainty of the estimated motion (rotation and direction of travel), also in the
  // depth uncertainty: it shifts the parallax by about this much, a relative depth error of
  // sigma / parallax, which dominates near the direction of travel and for far points.
  double motion_angle_sigma_deg = 0.15;
  // Streaming (EdgeStream): an edge followed during the leg along the curves of the running
  // motion is kept when, at every frame it was matched in, the final motion's curve passes within
  // this of the running one (across it, at the matched depth); otherwise it is followed again
  // after the leg along the final curves.
  double running_curve_tolerance_px = 1.0;

  void check() const;  // throws InputError naming the option
  // The options for a camera of this pixel scale: extents (and the edge-pixel step, so that the
  // candidates per radian of edge stay the same) scaled, precisions unchanged.
  EdgeOptions at_scale(double pixel_scale) const;
};
void declare_options(OptionTable& t, EdgeOptions& o);

// A measured 3-D edge point, in the first camera's frame (frame 0 of the leg).
struct EdgePoint {
  Eigen::Vector3d position;   // in the unit of the motion's translations (metres)
  Eigen::Vector2d pixel;      // where it was detected in frame 0
  Eigen::Vector2d gradient;   // unit image gradient direction there
  double depth = 0.0;         // along the frame-0 ray
  double depth_sigma = 0.0;   // 1-sigma uncertainty of the depth (same unit): matching and
                              // the motion's direction
  double parallax_deg = 0.0;  // angle between the frame-0 ray and the last supporting ray
  float score = 0.0f;         // ZNCC of the last match
  int num_frames = 0;         // frames where the point was matched, including frame 0
};

// Why an edge pixel of frame 0 gave no 3-D point.
enum class EdgeOutcome : unsigned char {
  kKept,         // measured (not listed among the unmeasured)
  kAlongCurve,   // the edge runs within min_edge_curve_angle_deg of its epipolar curve
  kAmbiguous,    // matching could not tell two positions apart
  kLost,         // not followed through min_frames frames
  kLowParallax,  // followed, but with less than min_parallax_deg of parallax
};

struct EdgeResult {
  std::vector<EdgePoint> points;
  // Frame-0 rays of the edge pixels that gave no 3-D point (ambiguous, lost or without parallax):
  // something is there (typically a floor-wall boundary parallel to the motion, [Textureless-Nav]
  // Fig. 9), its depth is unknown.
  std::vector<Eigen::Vector3d> unmeasured_rays;
  std::vector<Eigen::Vector2d> unmeasured_pixels;  // the same edge pixels, in frame 0
  std::vector<EdgeOutcome> unmeasured_outcomes;    // and why each gave no point
  int detected = 0;                                // Canny edge pixels used (after pixel_step)
  int ambiguous = 0;  // dropped: the edge runs along its epipolar curve, or two matches score alike
  int matched = 0;    // followed through at least min_frames frames
  int triangulated = 0;  // kept: enough parallax
  // Edge pixels EdgeStream followed from the start after the leg, along the final motion's
  // curves: the running motion's curves were too far from them, its frames not the final
  // motion's, or rule 0's screening during the leg had left the pixel out.
  int refollowed = 0;
  double ms = 0.0;             // after the last image (EdgeStream::finish)
  double during_leg_ms = 0.0;  // as the images arrived (EdgeStream::add)
};

// Measures 3-D edge points of one leg ([Textureless-Nav] §III.B): Canny edges of frame 0, each
// followed frame by frame along its epipolar curve (the rays of its epipolar plane, projected
// through the camera model, sampled in inverse depth) by ZNCC template matching against its
// appearance in the previous frame, refined to sub-pixel, then triangulated (the steps:
// edges/edge_steps.h). `cam0_from_camk[k]` is the leg's motion, translations in metres (process_leg
// scales a leg without odometry to an assumed length); frames without one are skipped. This is an
// EdgeStream fed the leg with the final motion as its running one.
EdgeResult measure_edges(const std::vector<cv::Mat>& images, const Camera& camera,
                         const std::vector<std::optional<Rigid3d>>& cam0_from_camk,
                         const EdgeOptions& options);

// measure_edges while the robot drives: each image is added as it arrives with the running
// motion's estimate of its pose (LegMotionStream::running_pose), and the edges of frame 0 are
// followed into it along that motion's curves. finish() takes the final motion: each edge's
// matches are checked against it (EdgeOptions::running_curve_tolerance_px), its last frame is
// matched again along the final curve (its depth rests on that match, as measure_edges' does),
// and the edges the running motion could not follow are followed after the leg. Checks the
// options (InputError); `camera` must outlive the stream.
class EdgeStream {
 public:
  EdgeStream(const Camera& camera, const EdgeOptions& options);
  ~EdgeStream();
  EdgeStream(EdgeStream&&) noexcept;
  EdgeStream& operator=(EdgeStream&&) noexcept;

  // The next image (frame 0 first; empty when missing) and its pose in frame 0 under the running
  // motion (nullopt when unknown: the frame is not followed during the leg). InputError when the
  // image's size is not the camera's.
  void add(const cv::Mat& image, const std::optional<Rigid3d>& running_cam0_from_camk);
  int frames() const;
  double during_leg_ms() const;  // spent in add() so far
  // Once, with the leg's final motion (one entry per image added; std::invalid_argument
  // otherwise).
  EdgeResult finish(const std::vector<std::optional<Rigid3d>>& cam0_from_camk);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace omninav
