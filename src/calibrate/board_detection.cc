#include "calibrate/board_detection.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "common/error.h"

namespace omninav {

void BoardSpec::check() const {
  // findChessboardCornersSB needs at least 3 x 3 inner corners to tell the board's axes apart.
  if (cols < 3 || rows < 3) {
    throw_input_error("board", 0, "cols x rows",
                      "needs at least 3x3 inner corners (got " + std::to_string(cols) + "x" +
                          std::to_string(rows) + ")");
  }
  if (!(square_m >= kMinSquareM && square_m <= kMaxSquareM)) {
    std::ostringstream got;
    got << square_m;
    throw_input_error("board", 0, "square_m",
                      "must be a square size from 0.001 to 10 metres (got " + got.str() + ")");
  }
}

std::vector<Eigen::Vector3d> BoardSpec::corners_in_board() const {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(corner_count());
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) corners.emplace_back(i * square_m, j * square_m, 0.0);
  }
  return corners;
}

std::pair<int, int> parse_board_size(const std::string& text, const std::string& field) {
  static const std::regex kSize(R"(\s*(\d{1,4})\s*[xX]\s*(\d{1,4})\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, kSize)) {
    throw_input_error(field, 0, "",
                      "expected COLSxROWS inner corners (e.g. 6x7), got '" + text + "'");
  }
  return {std::stoi(m[1]), std::stoi(m[2])};
}

void DetectionOptions::check() const {
  if (max_detection_side_px < 64) {
    throw_input_error("detection options", 0, "max_detection_side_px", "must be >= 64");
  }
}

namespace {

// EXHAUSTIVE: the catadioptric board is strongly curved and its squares vary in size, so the
// detector's quick reject is too strict; ACCURACY: the corners feed a calibration.
constexpr int kDetectorFlags = cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY;

std::optional<std::vector<cv::Point2f>> find_corners(const cv::Mat& image, const BoardSpec& board) {
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCornersSB(image, cv::Size(board.cols, board.rows), corners,
                                   kDetectorFlags) ||
      static_cast<int>(corners.size()) != board.corner_count()) {
    return std::nullopt;
  }
  return corners;
}

}  // namespace

std::optional<std::vector<Eigen::Vector2d>> detect_board(const cv::Mat& gray,
                                                         const BoardSpec& board,
                                                         const DetectionOptions& options,
                                                         std::string* attempt) {
  CV_Assert(gray.type() == CV_8UC1);
  cv::Mat small = gray;
  double scale = 1.0;  // full-resolution pixels per detection pixel
  while (std::max(small.cols, small.rows) > options.max_detection_side_px) {
    cv::Mat half;
    cv::pyrDown(small, half);  // pixel i of the half image is centred on pixel 2i
    small = half;
    scale *= 2.0;
  }
  struct Attempt {
    const char* name;
    bool enabled;
    const cv::Mat* image;
    double scale;
    cv::Mat (*prepare)(const cv::Mat&);
  };
  const auto as_is = [](const cv::Mat& m) { return m; };
  const Attempt attempts[] = {
      {"plain", true, &small, scale, as_is},
      {"equalized", options.equalized_retry, &small, scale,
       [](const cv::Mat& m) {
         cv::Mat e;
         cv::equalizeHist(m, e);
         return e;
       }},
      {"blurred", options.blurred_retry, &small, scale,
       [](const cv::Mat& m) {
         cv::Mat b;
         cv::GaussianBlur(m, b, cv::Size(0, 0), 1.0);
         return b;
       }},
      // A board too small for the reduced image; only the plain image, full size is slow.
      {"full size", scale > 1.0, &gray, 1.0, as_is},
  };
  for (const Attempt& a : attempts) {
    if (!a.enabled) continue;
    const auto corners = find_corners(a.prepare(*a.image), board);
    if (!corners) continue;
    if (attempt != nullptr) *attempt = a.name;
    std::vector<Eigen::Vector2d> out;
    out.reserve(corners->size());
    for (const cv::Point2f& c : *corners) out.emplace_back(a.scale * c.x, a.scale * c.y);
    return out;
  }
  return std::nullopt;
}

}  // namespace omninav
