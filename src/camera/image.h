#pragma once

#include <opencv2/core.hpp>

namespace omninav {

// The camera's image as 8-bit grey, what the tracker and the edge stages work on: colour (BGR or
// BGRA) is converted to grey, 16-bit scaled by 1/256, other depths converted as they are. A grey
// 8-bit image is returned as it is (no copy).
cv::Mat to_gray8(const cv::Mat& image);

}  // namespace omninav
