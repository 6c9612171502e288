#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace omninav {

// The camera's image as 8-bit grey, what the tracker and the edge stages work on: colour (BGR or
// BGRA) is converted to grey, 16-bit scaled by 1/256, other depths converted as they are. A grey
// 8-bit image is returned as it is (no copy).
cv::Mat to_gray8(const cv::Mat& image);

// An image file a user gave (PNG, JPEG, PGM, ... anything OpenCV decodes), as 8-bit grey. Every
// failure is an InputError naming the file: missing, empty, larger than kMaxImageFileBytes, a
// PNG that is truncated or fails a chunk's CRC, a JPEG without its end marker or with any data
// libjpeg finds corrupt (it would fill the gap with grey), a binary PGM shorter than its header
// says, or anything the decoder refuses. The structural checks come
// first so that a damaged file is reported by omninav in one line, not by libpng or libjpeg on
// stderr (and a truncated JPEG is not decoded into a half-grey image).
inline constexpr size_t kMaxImageFileBytes = size_t{256} << 20;  // 256 MiB
cv::Mat read_grey_image(const std::filesystem::path& file);
// The same from an image file's bytes already in memory; `display_name` names it in errors.
cv::Mat decode_grey_image(std::string_view bytes, const std::string& display_name);

// The structural problem of an image file's bytes ("" when none is found); exposed for tests.
std::string image_bytes_problem(std::string_view bytes);

}  // namespace omninav
