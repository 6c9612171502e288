#pragma once

#include <optional>
#include <string>

#include "camera/mei_model.h"
#include "camera/ocam_model.h"

namespace omninav {

struct ImageSize {
  int width_px = 0;
  int height_px = 0;
};

// The largest image omninav takes: 16384 px a side and 64 Mpx in all (beyond it an image of
// 2e9 px would be allocated, not refused).
inline constexpr double kMaxImageSidePx = 16384;
inline constexpr double kMaxImagePixels = 64.0 * 1024 * 1024;

// Why width x height, as read from a file, cannot be an image size ("" when it can): not whole
// numbers, not > 0, or beyond the limits above.
std::string image_size_problem(double width_px, double height_px);

// A Mei calibration as OpenCV writes it (cv::FileStorage, YAML or XML): `camera_matrix` (3x3),
// `distortion_coefficients` (k1 k2 p1 p2), `xi`, and optionally `image_width` / `image_height`
// (or `imageSize`). What OpenCV's omnidir calibration sample writes.
struct OpencvOmnidirFile {
  MeiModel model;
  std::optional<ImageSize> image;
};
OpencvOmnidirFile read_opencv_omnidir_file(const std::string& path);

// OCamCalib's calib_results.txt exactly as the toolbox writes it and its C reader
// (get_ocam_model) reads it: comment lines start with '#'; the data lines are, in order,
//   <n> ss0 .. ss(n-1)        direct polynomial
//   <m> invpol0 .. invpol(m-1) inverse polynomial
//   xc yc                      centre, row then column (C convention, from 0)
//   c d e                      affine parameters
//   height width               image size
struct OcamFile {
  OcamModel model;
  ImageSize image;
};
OcamFile read_ocam_file(const std::string& path);
OcamFile parse_ocam_text(const std::string& text, const std::string& display_name);

// What kind of calibration a file holds, from its content.
enum class CalibrationKind { kOmninavYaml, kOpencvStorage, kOcamResults };
CalibrationKind detect_calibration_kind(const std::string& text);

}  // namespace omninav
