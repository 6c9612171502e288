#include "tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "camera/image.h"
#include "common/error.h"

namespace omninav {

void TrackerOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw_input_error("tracker options", 0, field, why);
  };
  if (max_features < 8) bad("max_features", "must be >= 8");
  if (!(quality_level > 0.0 && quality_level < 1.0)) bad("quality_level", "must be in (0, 1)");
  if (!(min_corner_strength >= 0.0)) bad("min_corner_strength", "must be >= 0");
  if (!(min_distance_px >= 0.0)) bad("min_distance_px", "must be >= 0");
  if (block_size < 3) bad("block_size", "must be >= 3");
  if (!(mask_margin_px >= 0.0)) bad("mask_margin_px", "must be >= 0");
  if (window_px < 5 || window_px % 2 == 0) bad("window_px", "must be odd and >= 5");
  if (pyramid_levels < 0 || pyramid_levels > 8) bad("pyramid_levels", "must be in [0, 8]");
  if (!(max_forward_backward_px > 0.0)) bad("max_forward_backward_px", "must be > 0");
  if (subpixel_window_px < 0) bad("subpixel_window_px", "must be >= 0");
  if (!(max_subpixel_shift_px > 0.0)) bad("max_subpixel_shift_px", "must be > 0");
  if (!(exposure_compensation_threshold >= 0.0)) {
    bad("exposure_compensation_threshold", "must be >= 0");
  }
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

TrackingResult track_features(const std::vector<cv::Mat>& images, const std::vector<char>& usable,
                              const Camera& camera, const TrackerOptions& reference_options) {
  reference_options.check();
  const TrackerOptions options = reference_options.at_scale(camera.pixel_scale());
  TrackingResult result;
  result.features_per_frame.assign(images.size(), 0);
  const cv::Mat mask = camera.valid_mask(options.mask_margin_px);
  const cv::Size window(options.window_px, options.window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);

  std::vector<int> live;                 // indices into result.tracks
  std::vector<cv::Point2f> live_points;  // their pixels in the previous frame
  cv::Mat prev;
  for (size_t k = 0; k < images.size(); ++k) {
    const bool ok_frame = !images[k].empty() && (usable.empty() || usable[k]);
    if (!ok_frame) continue;  // bridge it: the next usable frame is tracked from `prev`
    cv::Mat gray = to_gray8(images[k]);
    if (gray.cols != camera.width_px() || gray.rows != camera.height_px()) {
      throw_input_error("image " + std::to_string(k), 0, "",
                        "size " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                            " does not match the calibration's " +
                            std::to_string(camera.width_px()) + "x" +
                            std::to_string(camera.height_px()));
    }

    if (!prev.empty()) gray = match_exposure(gray, prev, mask, options);
    if (!prev.empty() && !live_points.empty()) {
      std::vector<cv::Point2f> next, back;
      std::vector<unsigned char> status, status_back;
      std::vector<float> err;
      cv::calcOpticalFlowPyrLK(prev, gray, live_points, next, status, err, window,
                               options.pyramid_levels, criteria);
      cv::calcOpticalFlowPyrLK(gray, prev, next, back, status_back, err, window,
                               options.pyramid_levels, criteria);
      const std::vector<cv::Point2f> flow = next;
      if (options.subpixel_window_px > 0 && !next.empty()) {
        const int w = options.subpixel_window_px;
        cv::cornerSubPix(gray, next, cv::Size(w, w), cv::Size(-1, -1), criteria);
      }
      std::vector<int> kept;
      std::vector<cv::Point2f> kept_points;
      for (size_t i = 0; i < live.size(); ++i) {
        if (!status[i] || !status_back[i]) continue;
        const cv::Point2f d = back[i] - live_points[i];
        if (std::hypot(d.x, d.y) > options.max_forward_backward_px) continue;
        const cv::Point2f shift = next[i] - flow[i];
        if (std::hypot(shift.x, shift.y) > options.max_subpixel_shift_px) continue;
        const int col = static_cast<int>(std::lround(next[i].x));
        const int row = static_cast<int>(std::lround(next[i].y));
        if (col < 0 || row < 0 || col >= mask.cols || row >= mask.rows ||
            !mask.at<unsigned char>(row, col)) {
          continue;
        }
        const Eigen::Vector2d pixel(next[i].x, next[i].y);
        const auto ray = camera.unproject(pixel);
        if (!ray) continue;
        Track& track = result.tracks[live[i]];
        track.frames.push_back(static_cast<int>(k));
        track.pixels.push_back(pixel);
        track.bearings.push_back(*ray);
        kept.push_back(live[i]);
        kept_points.push_back(next[i]);
      }
      live = std::move(kept);
      live_points = std::move(kept_points);
    }

    const bool first = prev.empty();
    const int wanted = options.max_features - static_cast<int>(live.size());
    if ((first || options.replenish) && wanted > 0) {
      cv::Mat detect_mask = mask.clone();
      for (const cv::Point2f& p : live_points) {
        cv::circle(detect_mask, p, static_cast<int>(std::ceil(options.min_distance_px)),
                   cv::Scalar(0), cv::FILLED);
      }
      // One corner-strength threshold per frame, from the whole annulus: the quality level of
      // cv::goodFeaturesToTrack is relative to the strongest corner *inside the mask*, so masking
      // out the live tracks would otherwise admit ever weaker corners at each replenishment.
      cv::Mat strength;
      cv::cornerMinEigenVal(gray, strength, options.block_size, 3);
      double strongest = 0.0, strongest_free = 0.0;
      cv::minMaxLoc(strength, nullptr, &strongest, nullptr, nullptr, mask);
      cv::minMaxLoc(strength, nullptr, &strongest_free, nullptr, nullptr, detect_mask);
      const double threshold =
          std::max(options.quality_level * strongest, options.min_corner_strength);
      std::vector<cv::Point2f> corners;
      if (strongest_free > threshold) {
        cv::goodFeaturesToTrack(gray, corners, wanted, threshold / strongest_free,
                                options.min_distance_px, detect_mask, options.block_size);
      }
      if (options.subpixel_window_px > 0 && !corners.empty()) {
        const int w = options.subpixel_window_px;
        cv::cornerSubPix(gray, corners, cv::Size(w, w), cv::Size(-1, -1), criteria);
      }
      int rank = 0;
      for (const cv::Point2f& c : corners) {
        const Eigen::Vector2d pixel(c.x, c.y);
        const auto ray = camera.unproject(pixel);
        if (!ray) continue;
        Track track;
        track.frames.push_back(static_cast<int>(k));
        track.strength_rank = rank++;
        track.pixels.push_back(pixel);
        track.bearings.push_back(*ray);
        live.push_back(static_cast<int>(result.tracks.size()));
        live_points.push_back(c);
        result.tracks.push_back(std::move(track));
      }
    }
    result.features_per_frame[k] = static_cast<int>(live.size());
    prev = gray;
  }
  return result;
}

}  // namespace omninav
