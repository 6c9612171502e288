#include "tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "camera/image.h"
#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, TrackerOptions& o) {
  t.add("max_features", &o.max_features, "Shi-Tomasi corners kept per detection, strongest first",
        Bounds::in(8, 100000));
  t.add("quality_level", &o.quality_level,
        "corner strength relative to the frame's strongest corner", Bounds::between(0, 1));
  t.add("min_corner_strength", &o.min_corner_strength,
        "corner strength in absolute terms (cv::cornerMinEigenVal units)", Bounds::in(0, 1e9));
  t.add("min_distance_px", &o.min_distance_px,
        "between corners, and from live tracks when replenishing (px, reference scale)",
        Bounds::in(0, 1000));
  t.add("block_size", &o.block_size, "corner detection block size (px, reference scale)",
        Bounds::in(3, 99));
  t.add("mask_margin_px", &o.mask_margin_px,
        "corners stay this far inside the mirror's annulus (px, reference scale)",
        Bounds::in(0, 1000));
  t.add("window_px", &o.window_px, "Lucas-Kanade window, odd (px, reference scale)",
        Bounds::in(5, 201));
  t.add("pyramid_levels", &o.pyramid_levels, "Lucas-Kanade pyramid levels", Bounds::in(0, 8));
  t.add("max_forward_backward_px", &o.max_forward_backward_px,
        "forward-backward check: largest round-trip error (px)", Bounds::above_to(0, 100));
  t.add("replenish", &o.replenish, "detect new corners where tracks died");
  t.add("subpixel_window_px", &o.subpixel_window_px,
        "> 0: refine every position with cv::cornerSubPix, this half window (0: off)",
        Bounds::in(0, 100));
  t.add("max_subpixel_shift_px", &o.max_subpixel_shift_px,
        "a refinement moving a point further ends its track (px)", Bounds::above_to(0, 100));
  t.add("exposure_compensation_threshold", &o.exposure_compensation_threshold,
        "a frame's mean grey level differing from the previous one's by more than this fraction "
        "is scaled to it before tracking (0: never)",
        Bounds::in(0, 10));
}

void TrackerOptions::check() const {
  check_declared(*this, "tracker options");
  // What Bounds cannot say:
  if (window_px % 2 == 0)
    throw_input_error("tracker options", 0, "window_px", "must be odd and >= 5");
}

TrackerOptions TrackerOptions::at_scale(double s) const {
  TrackerOptions o = *this;
  o.min_distance_px = scale_px(min_distance_px, s);
  o.block_size = scale_odd_px(block_size, s, 3);
  o.mask_margin_px = scale_px(mask_margin_px, s);
  o.window_px = scale_odd_px(window_px, s, 5);
  o.subpixel_window_px = subpixel_window_px > 0 ? scale_px(subpixel_window_px, s, 1) : 0;
  return o;
}

int Track::index_of(int frame) const {
  const auto it = std::lower_bound(frames.begin(), frames.end(), frame);
  return it != frames.end() && *it == frame ? static_cast<int>(it - frames.begin()) : -1;
}

namespace {

// The frame scaled to the previous frame's mean grey level over the mask, when they differ by
// more than the options' threshold (an automatic exposure change); otherwise unchanged.
cv::Mat match_exposure(const cv::Mat& gray, const cv::Mat& prev, const cv::Mat& mask,
                       const TrackerOptions& options) {
  if (!(options.exposure_compensation_threshold > 0.0)) return gray;
  const double mean = cv::mean(gray, mask)[0], prev_mean = cv::mean(prev, mask)[0];
  if (!(mean > 0.0)) return gray;
  const double gain = prev_mean / mean;
  if (std::abs(gain - 1.0) <= options.exposure_compensation_threshold) return gray;
  cv::Mat scaled;
  gray.convertTo(scaled, CV_8U, gain);
  return scaled;
}

}  // namespace

namespace {

// The options checked (InputError naming the field), at the camera's pixel scale.
TrackerOptions checked_at_scale(const TrackerOptions& reference, const Camera& camera) {
  reference.check();
  return reference.at_scale(camera.pixel_scale());
}

}  // namespace

FeatureTracker::FeatureTracker(const Camera& camera, const TrackerOptions& reference_options)
    : camera_(&camera), options_(checked_at_scale(reference_options, camera)) {}

void FeatureTracker::add(const cv::Mat& image, bool usable) {
  const int k = frames_++;
  result_.features_per_frame.push_back(0);
  if (image.empty() || !usable) return;  // bridge it: the next usable frame is tracked from prev_
  if (mask_.empty()) mask_ = camera_->valid_mask(options_.mask_margin_px);
  cv::Mat gray = to_gray8(image);
  if (gray.cols != camera_->width_px() || gray.rows != camera_->height_px()) {
    throw_input_error("image " + std::to_string(k), 0, "",
                      "size " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                          " does not match the calibration's " +
                          std::to_string(camera_->width_px()) + "x" +
                          std::to_string(camera_->height_px()));
  }
  if (!prev_.empty()) gray = match_exposure(gray, prev_, mask_, options_);
  if (!prev_.empty() && !live_points_.empty()) follow(gray, k);
  const bool first = prev_.empty();
  const int wanted = options_.max_features - static_cast<int>(live_.size());
  if ((first || options_.replenish) && wanted > 0) detect(gray, k, wanted);
  result_.features_per_frame[k] = static_cast<int>(live_.size());
  prev_ = gray;
}

void FeatureTracker::follow(const cv::Mat& gray, int k) {
  const cv::Size window(options_.window_px, options_.window_px);
  std::vector<cv::Point2f> next, back;
  std::vector<unsigned char> status, status_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev_, gray, live_points_, next, status, err, window,
                           options_.pyramid_levels, kCriteria);
  cv::calcOpticalFlowPyrLK(gray, prev_, next, back, status_back, err, window,
                           options_.pyramid_levels, kCriteria);
  const std::vector<cv::Point2f> flow = next;
  if (options_.subpixel_window_px > 0 && !next.empty()) {
    const int w = options_.subpixel_window_px;
    cv::cornerSubPix(gray, next, cv::Size(w, w), cv::Size(-1, -1), kCriteria);
  }
  std::vector<int> kept;
  std::vector<cv::Point2f> kept_points;
  for (size_t i = 0; i < live_.size(); ++i) {
    if (!status[i] || !status_back[i]) continue;
    const cv::Point2f d = back[i] - live_points_[i];
    if (std::hypot(d.x, d.y) > options_.max_forward_backward_px) continue;
    const cv::Point2f shift = next[i] - flow[i];
    if (std::hypot(shift.x, shift.y) > options_.max_subpixel_shift_px) continue;
    const int col = static_cast<int>(std::lround(next[i].x));
    const int row = static_cast<int>(std::lround(next[i].y));
    if (col < 0 || row < 0 || col >= mask_.cols || row >= mask_.rows ||
        !mask_.at<unsigned char>(row, col)) {
      continue;
    }
    const Eigen::Vector2d pixel(next[i].x, next[i].y);
    const auto ray = camera_->unproject(pixel);
    if (!ray) continue;
    Track& track = result_.tracks[live_[i]];
    track.frames.push_back(k);
    track.pixels.push_back(pixel);
    track.bearings.push_back(*ray);
    kept.push_back(live_[i]);
    kept_points.push_back(next[i]);
  }
  live_ = std::move(kept);
  live_points_ = std::move(kept_points);
}

void FeatureTracker::detect(const cv::Mat& gray, int k, int wanted) {
  cv::Mat detect_mask = mask_.clone();
  for (const cv::Point2f& p : live_points_) {
    cv::circle(detect_mask, p, static_cast<int>(std::ceil(options_.min_distance_px)), cv::Scalar(0),
               cv::FILLED);
  }
  // One corner-strength threshold per frame, from the whole annulus: the quality level of
  // cv::goodFeaturesToTrack is relative to the strongest corner *inside the mask*, so masking
  // out the live tracks would otherwise admit ever weaker corners at each replenishment.
  cv::Mat strength;
  cv::cornerMinEigenVal(gray, strength, options_.block_size, 3);
  double strongest = 0.0, strongest_free = 0.0;
  cv::minMaxLoc(strength, nullptr, &strongest, nullptr, nullptr, mask_);
  cv::minMaxLoc(strength, nullptr, &strongest_free, nullptr, nullptr, detect_mask);
  const double threshold =
      std::max(options_.quality_level * strongest, options_.min_corner_strength);
  std::vector<cv::Point2f> corners;
  if (strongest_free > threshold) {
    cv::goodFeaturesToTrack(gray, corners, wanted, threshold / strongest_free,
                            options_.min_distance_px, detect_mask, options_.block_size);
  }
  if (options_.subpixel_window_px > 0 && !corners.empty()) {
    const int w = options_.subpixel_window_px;
    cv::cornerSubPix(gray, corners, cv::Size(w, w), cv::Size(-1, -1), kCriteria);
  }
  int rank = 0;
  for (const cv::Point2f& c : corners) {
    const Eigen::Vector2d pixel(c.x, c.y);
    const auto ray = camera_->unproject(pixel);
    if (!ray) continue;
    Track track;
    track.frames.push_back(k);
    track.strength_rank = rank++;
    track.pixels.push_back(pixel);
    track.bearings.push_back(*ray);
    live_.push_back(static_cast<int>(result_.tracks.size()));
    live_points_.push_back(c);
    result_.tracks.push_back(std::move(track));
  }
}

TrackingResult track_features(const std::vector<cv::Mat>& images, const std::vector<char>& usable,
                              const Camera& camera, const TrackerOptions& options) {
  FeatureTracker tracker(camera, options);
  for (size_t k = 0; k < images.size(); ++k) tracker.add(images[k], usable.empty() || usable[k]);
  return tracker.take();
}

}  // namespace omninav
