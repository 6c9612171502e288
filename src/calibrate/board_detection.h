#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace omninav {

// A board's square size, metres: from a printed board's millimetre to a wall-sized one's.
inline constexpr double kMinSquareM = 0.001;
inline constexpr double kMaxSquareM = 10.0;

// A checkerboard: `cols` x `rows` inner corners (OpenCV's pattern size, width x height) on
// squares `square_m` wide. Corner (i, j) (column i, row j) is at (i, j, 0) * square_m in the
// board frame, in the order findChessboardCornersSB returns them (row by row).
struct BoardSpec {
  int cols = 0;
  int rows = 0;
  double square_m = 0.0;  // kMinSquareM to kMaxSquareM

  void check() const;  // InputError naming "board" and cols x rows or square_m
  int corner_count() const { return cols * rows; }
  std::vector<Eigen::Vector3d> corners_in_board() const;
};

// "COLSxROWS" (e.g. "6x7") -> (cols, rows); InputError naming `field` on anything else.
std::pair<int, int> parse_board_size(const std::string& text, const std::string& field);

struct DetectionOptions {
  // Images whose longer side exceeds this are halved (pyramid) before detection, and the corners
  // scaled back: the sector-based detector's cost grows with the pixel count, and on these
  // catadioptric images it finds boards as often or more often at half size (its kernels suit
  // squares of 10-40 px), with the same calibration RMS (VMR: 0.350 vs 0.346 px at full size) in a
  // third of the time. The full-size image is tried last.
  int max_detection_side_px = 800;
  // Retries when the plain image gives no board, in this order: histogram-equalised (dim mirror
  // images), then a Gaussian blur of 1 px (JPEG ringing and moire on the small squares near the
  // mirror's centre).
  bool equalized_retry = true;
  bool blurred_retry = true;

  void check() const;
};

// The board's inner corners in a grey image (pixel centres at integers), or nullopt when the
// whole board is not found. `attempt` (optional) receives which image found it: "plain",
// "equalized", "blurred" or "full size".
std::optional<std::vector<Eigen::Vector2d>> detect_board(const cv::Mat& gray,
                                                         const BoardSpec& board,
                                                         const DetectionOptions& options,
                                                         std::string* attempt = nullptr);

}  // namespace omninav
