#pragma once

#include <algorithm>
#include <cmath>

namespace omninav {

// Camera-independent pixel parameters. Options whose names end in _px and that are spatial
// extents (windows, template radii, spacings, search lengths, margins, distances between
// features) are given for a camera of this local scale, about the default camera's median
// (301 px/rad). Each stage multiplies them by its camera's `Camera::pixel_scale()` at entry.
// Precisions (tracking and matching errors) stay in pixels: they are the image's noise.
constexpr double kReferencePixelsPerRadian = 300.0;

// The scale factor for a camera of `pixels_per_radian` (median over its valid region). A finer
// camera gets proportionally larger windows, so the defaults cover the same angles of the scene.
// A coarser one keeps the reference sizes: a Lucas-Kanade window or a matching template needs its
// number of pixels for a reliable statistic, whatever angle they cover. (Measured: a 640 x 480 Mei
// camera of 176 px/rad reached the goal in 20 of 20 corridor and corner runs with this rule, 19 of
// 20 with the windows shrunk in proportion, where a 5 x 5 template matched badly;
// docs/experiments/2026-12-15-cameras-and-calibration.md.)
inline double pixel_scale_for(double pixels_per_radian) {
  return pixels_per_radian > 0.0 ? std::max(1.0, pixels_per_radian / kReferencePixelsPerRadian)
                                 : 1.0;
}

inline double scale_px(double px, double scale) {
  return px * scale;
}

// An integer extent, rounded, at least `min_px`.
inline int scale_px(int px, double scale, int min_px) {
  return std::max(min_px, static_cast<int>(std::lround(px * scale)));
}

// An odd window size (OpenCV's Lucas-Kanade and corner windows), at least `min_px`.
inline int scale_odd_px(int px, double scale, int min_px) {
  const int n = scale_px(px, scale, min_px);
  return n % 2 == 1 ? n : n + 1;
}

}  // namespace omninav
