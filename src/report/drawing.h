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
// "#rrggbb", as SVG and HTML take it.
std::string hex(const Rgb& c);
// Text for an XML or HTML element or attribute: & < > " escaped (a world's name is free text).
std::string xml_text(const std::string& text);
// One line of text, anti-aliased, its baseline's left end at `at`.
void put_text(cv::Mat& img, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& colour);

}  // namespace omninav::report
