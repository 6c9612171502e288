#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace omninav::report {

// The small pieces every PNG of the reports is drawn with (top views, overlays, charts).
struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};
// The map's points in every drawing and in map.ply.
inline constexpr Rgb kEdgePointRgb{40, 90, 230};    // blue
inline constexpr Rgb kPlanePointRgb{250, 150, 30};  // orange

// OpenCV's colour order.
cv::Scalar bgr(const Rgb& c);
// One line of text, anti-aliased, its baseline's left end at `at`.
void put_text(cv::Mat& img, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& colour);

}  // namespace omninav::report
