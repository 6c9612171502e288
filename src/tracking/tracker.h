#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/camera.h"
#include "common/options.h"

namespace omninav {

// Spatial _px extents are at the reference scale (camera/pixel_scale.h); precisions in pixels.
struct TrackerOptions {
  int max_features = 400;            // Shi-Tomasi corners kept per detection, strongest first
  double quality_level = 0.03;       // corner strength relative to the frame's strongest corner ...
  double min_corner_strength = 0.0;  // ... and in absolute terms (cv::cornerMinEigenVal units)
  double min_distance_px = 8.0;      // between corners, and from live tracks when replenishing
  int block_size = 7;
  double mask_margin_px = 12.0;  // stay this far inside the mirror's annulus
  int window_px = 21;            // Lucas-Kanade window
  int pyramid_levels = 3;
  double max_forward_backward_px = 0.5;  // forward-backward check
  bool replenish = true;                 // detect new corners where tracks died
  int subpixel_window_px = 5;  // > 0: refine every position with cv::cornerSubPix (half window)
  double max_subpixel_shift_px = 1.0;  // a refinement moving a point further ends its track
  // Automatic exposure: Lucas-Kanade assumes constant brightness, so a frame whose mean grey
  // level over the valid region differs from the previous (compensated) frame's by more than
  // this fraction is scaled to it before tracking (0: never). The scene's own change over a
  // step of a leg is well under 1 %.
  double exposure_compensation_threshold = 0.02;

  void check() const;  // throws InputError naming the option
  // The options for a camera of this pixel scale: extents scaled, precisions unchanged.
  TrackerOptions at_scale(double pixel_scale) const;
};
void declare_options(OptionTable& t, TrackerOptions& o);

// One feature followed through a leg: its pixel and ray vector in each frame where it was seen.
// Frames are increasing; unusable frames (missing, blank) are bridged, so they may be absent in
// the middle. `strength_rank` orders tracks by the Shi-Tomasi response at detection (0 = the
// strongest among those detected in the same frame).
struct Track {
  int strength_rank = 0;
  std::vector<int> frames;
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> bearings;

  int first_frame() const { return frames.front(); }
  int last_frame() const { return frames.back(); }
  // Position of `frame` in the arrays, or -1 when the feature was not seen there.
  int index_of(int frame) const;
  bool seen_in(int frame) const { return index_of(frame) >= 0; }
  bool spans(int a, int b) const { return seen_in(a) && seen_in(b); }
};

struct TrackingResult {
  std::vector<Track> tracks;
  std::vector<int> features_per_frame;  // live tracks in each frame
};

// Shi-Tomasi corners inside the mirror's annulus, tracked frame to frame as the frames arrive
// (add one, and it is tracked from the last usable one), with pyramidal Lucas-Kanade and a
// forward-backward check, replenished where tracks die. An empty frame, or one added as not
// usable, is bridged: tracks continue from the previous usable frame.
class FeatureTracker {
 public:
  // Checks the options (InputError naming the field); `camera` must outlive the tracker.
  FeatureTracker(const Camera& camera, const TrackerOptions& options);

  // The next frame (InputError when its size is not the calibration's).
  void add(const cv::Mat& image, bool usable = true);
  int frames() const { return frames_; }
  const TrackingResult& result() const { return result_; }
  TrackingResult take() { return std::move(result_); }

 private:
  // Follows the live tracks from prev_ into frame k.
  void follow(const cv::Mat& gray, int k);
  // Detects up to `wanted` new corners in frame k away from the live tracks.
  void detect(const cv::Mat& gray, int k, int wanted);

  static inline const cv::TermCriteria kCriteria{cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                                 30, 0.01};
  const Camera* camera_;
  TrackerOptions options_;  // at the camera's pixel scale
  cv::Mat mask_;            // the annulus less the margin, at the first usable frame
  TrackingResult result_;
  int frames_ = 0;
  std::vector<int> live_;                 // indices into result_.tracks
  std::vector<cv::Point2f> live_points_;  // their pixels in prev_
  cv::Mat prev_;                          // the last usable frame, grey (exposure matched)
};

// A whole leg at once (a FeatureTracker fed every frame): frames that are empty or marked
// `usable[k] == false` are bridged.
TrackingResult track_features(const std::vector<cv::Mat>& images, const std::vector<char>& usable,
                              const Camera& camera, const TrackerOptions& options);

}  // namespace omninav
