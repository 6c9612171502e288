#include "camera/foreign_calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/text_parse.h"

namespace omninav {
std::string image_size_problem(double width_px, double height_px) {
  if (!(width_px > 0 && height_px > 0)) return "width and height must be > 0";
  if (width_px != std::floor(width_px) || height_px != std::floor(height_px)) {
    return "width and height must be whole pixels";
  }
  std::ostringstream out;
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx) {
    out << "at most " << kMaxImageSidePx << " px a side (got " << width_px << " x " << height_px
        << ")";
  } else if (width_px * height_px > kMaxImagePixels) {
    out << "at most " << kMaxImagePixels / (1024 * 1024) << " Mpx (got " << width_px << " x "
        << height_px << ")";
  }
  return out.str();
}

namespace {

ImageSize checked_image_size(double width_px, double height_px, const std::string& file, int line,
                             const std::string& field) {
  const std::string problem = image_size_problem(width_px, height_px);
  if (!problem.empty()) throw_input_error(file, line, field, problem);
  return {static_cast<int>(width_px), static_cast<int>(height_px)};
}

// The numbers of one whitespace-separated line; nullopt when a token is not a finite number.
std::optional<std::vector<double>> numbers_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> out;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
  }
  return out;
}

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path, const char* key, int rows,
                    int cols) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw_input_error(path, 0, key, "missing required key");
  cv::Mat m;
  if (node.isReal() || node.isInt()) {
    // A bare number: OpenCV's omnidir calibration sample writes `fs << "xi" << xi` (a double).
    m = cv::Mat(1, 1, CV_64F, cv::Scalar(static_cast<double>(node)));
  } else if (node.isSeq()) {
    // A list of numbers: how FileStorage writes a cv::Size (`imageSize: [ 1280, 960 ]`).
    std::vector<double> values;
    for (const cv::FileNode& item : node) {
      if (!item.isReal() && !item.isInt()) throw_input_error(path, 0, key, "not a list of numbers");
      values.push_back(static_cast<double>(item));
    }
    m = cv::Mat(values, true).reshape(1, 1);
  } else {
    // The header first: OpenCV would allocate what `rows` and `cols` say before reading `data`
    // (cols: 1e9 took seconds and gigabytes to be refused).
    const auto dimension = [&](const char* name) {
      const cv::FileNode d = node[name];
      return d.isInt() ? static_cast<int>(d) : -1;
    };
    // A vector may be written as a row or a column; a matrix has its own shape (a 9x1 matrix is
    // no camera matrix).
    const int r = dimension("rows"), c = dimension("cols");
    const bool vector = rows == 1 || cols == 1;
    const bool shaped = vector ? (r == 1 || c == 1) && r * static_cast<long>(c) == rows * cols
                               : r == rows && c == cols;
    if (!node.isMap() || !shaped) {
      throw_input_error(
          path, 0, key,
          "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
    }
    // Integer element types truncate or saturate what the file says (dt: u read cx 320.4 as 255).
    const cv::FileNode dt = node["dt"];
    const std::string type = dt.isString() ? static_cast<std::string>(dt) : "";
    if (type != "d" && type != "f") {
      throw_input_error(path, 0, std::string(key) + ".dt",
                        "expected d or f (floating point), got '" + type + "'");
    }
    try {
      node >> m;
    } catch (const cv::Exception&) {
      throw_input_error(path, 0, key, "not a matrix");
    }
  }
  if (m.empty() || m.total() != static_cast<size_t>(rows * cols) || m.channels() != 1) {
    throw_input_error(
        path, 0, key,
        "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
  }
  m.convertTo(m, CV_64F);
  return m.reshape(1, rows);
}

}  // namespace

CalibrationKind detect_calibration_kind(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return CalibrationKind::kOmninavYaml;
  if (text.compare(first, 5, "<?xml") == 0 || text.compare(first, 6, "%YAML:") == 0 ||
      text.find("!!opencv-matrix") != std::string::npos ||
      text.find("<opencv_storage>") != std::string::npos) {
    return CalibrationKind::kOpencvStorage;
  }
  // OCamCalib's file opens with a comment line and then a line of bare numbers.
  if (text[first] == '#') {
    std::istringstream in(text.substr(first));
    std::string line;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
      const auto numbers = numbers_of(line);
      return numbers && !numbers->empty() ? CalibrationKind::kOcamResults
                                          : CalibrationKind::kOmninavYaml;
    }
  }
  return CalibrationKind::kOmninavYaml;
}

namespace {

OpencvOmnidirFile parse_opencv_omnidir(const cv::FileStorage& fs, const std::string& path) {
  if (!fs.root().isMap()) throw_input_error(path, 0, "", "expected a map of named values");
  // FileStorage keeps the first of two equal keys silently; omninav's own YAML refuses them.
  std::vector<std::string> keys;
  for (const cv::FileNode& node : fs.root()) {
    const std::string name = node.name();
    if (std::find(keys.begin(), keys.end(), name) != keys.end())
      throw_input_error(path, 0, name, "given twice");
    keys.push_back(name);
  }
  OpencvOmnidirFile out;
  const cv::Mat K = read_matrix(fs, path, "camera_matrix", 3, 3);
  const cv::Mat D = read_matrix(fs, path, "distortion_coefficients", 1, 4);
  const cv::Mat xi = read_matrix(fs, path, "xi", 1, 1);
  // A pinhole matrix: [fx s cx; 0 fy cy; 0 0 1] (its other entries were never read, so a last row
  // of zeros passed).
  if (K.at<double>(1, 0) != 0.0 || K.at<double>(2, 0) != 0.0 || K.at<double>(2, 1) != 0.0 ||
      K.at<double>(2, 2) != 1.0) {
    throw_input_error(path, 0, "camera_matrix", "must be [fx s cx; 0 fy cy; 0 0 1]");
  }
  MeiModel& m = out.model;
  m.fx = K.at<double>(0, 0);
  m.skew = K.at<double>(0, 1);
  m.cx = K.at<double>(0, 2);
  m.fy = K.at<double>(1, 1);
  m.cy = K.at<double>(1, 2);
  m.k1 = D.at<double>(0);
  m.k2 = D.at<double>(1);
  m.p1 = D.at<double>(2);
  m.p2 = D.at<double>(3);
  m.xi = xi.at<double>(0);
  if (!fs["image_width"].empty() || !fs["image_height"].empty()) {
    out.image = checked_image_size(static_cast<double>(fs["image_width"]),
                                   static_cast<double>(fs["image_height"]), path, 0,
                                   "image_width, image_height");
  } else if (!fs["imageSize"].empty()) {
    const cv::Mat s = read_matrix(fs, path, "imageSize", 1, 2);
    out.image = checked_image_size(s.at<double>(0), s.at<double>(1), path, 0, "imageSize");
  }
  if (const auto problem = m.find_problem()) {
    const std::string& f = problem->field;
    const std::string field = f == "mei.xi" ? "xi"
                              : f == "mei"  ? "distortion_coefficients"
                                            : "camera_matrix";
    throw_input_error(path, 0, field, problem->reason);
  }
  return out;
}

}  // namespace

OpencvOmnidirFile read_opencv_omnidir_file(const std::string& path) {
  const std::string text = read_text_file(path);  // a clear error for a missing file first
  const std::string unreadable = "not a readable OpenCV FileStorage file (YAML or XML)";
  // OpenCV's parser answers malformed input with assertions (cv::Exception) and, for some,
  // std::length_error from its own string handling: all of them are this file's fault.
  try {
    cv::FileStorage fs;
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) throw_input_error(path, 0, "", unreadable);
    return parse_opencv_omnidir(fs, path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception&) {
    throw_input_error(path, 0, "", unreadable);
  }
}

OcamFile parse_ocam_text(const std::string& text, const std::string& display_name) {
  struct DataLine {
    int line;
    std::vector<double> numbers;
  };
  std::vector<DataLine> lines;
  for (const auto& [line_no, line] : data_lines(text)) {
    const auto numbers = numbers_of(line);
    if (!numbers)
      throw_input_error(display_name, line_no, "", "expected numbers, got '" + line + "'");
    lines.push_back({line_no, *numbers});
  }
  static const char* kFields[] = {"ss (direct polynomial)", "invpol (inverse polynomial)",
                                  "center (row col)", "affine (c d e)",
                                  "image size (height width)"};
  if (lines.size() != 5) {
    const size_t missing = std::min<size_t>(lines.size(), 4);
    throw_input_error(display_name, lines.empty() ? 0 : lines.back().line,
                      lines.size() < 5 ? kFields[missing] : "",
                      lines.size() < 5
                          ? "missing (an OCamCalib calib_results.txt has 5 data lines)"
                          : "more than the 5 data lines of an OCamCalib calib_results.txt");
  }
  const auto polynomial = [&](const DataLine& l, const char* field) {
    const double count = l.numbers.front();
    if (count != std::floor(count) || count < 1 ||
        static_cast<size_t>(count) + 1 != l.numbers.size()) {
      throw_input_error(display_name, l.line, field,
                        "the first number must be the count of the coefficients that follow");
    }
    return std::vector<double>(l.numbers.begin() + 1, l.numbers.end());
  };
  const auto exactly = [&](const DataLine& l, size_t n, const char* field) {
    if (l.numbers.size() != n) {
      throw_input_error(display_name, l.line, field, "expected " + std::to_string(n) + " numbers");
    }
  };
  OcamFile out;
  OcamModel& m = out.model;
  m.ss = polynomial(lines[0], "ss");
  m.invpol = polynomial(lines[1], "invpol");
  exactly(lines[2], 2, "center");
  m.xc_row = lines[2].numbers[0];
  m.yc_col = lines[2].numbers[1];
  exactly(lines[3], 3, "affine");
  m.c = lines[3].numbers[0];
  m.d = lines[3].numbers[1];
  m.e = lines[3].numbers[2];
  exactly(lines[4], 2, "image size");
  out.image = checked_image_size(lines[4].numbers[1], lines[4].numbers[0], display_name,
                                 lines[4].line, "image size");
  if (const auto problem = m.find_problem()) {
    const int at = problem->field == "ocam.ss"       ? 0
                   : problem->field == "ocam.invpol" ? 1
                   : problem->field == "ocam.center" ? 2
                                                     : 3;
    throw_input_error(display_name, lines[at].line, problem->field.substr(5), problem->reason);
  }
  m.set_domain(out.image.width_px, out.image.height_px);
  return out;
}

OcamFile read_ocam_file(const std::string& path) {
  return parse_ocam_text(read_text_file(path), path);
}

}  // namespace omninav
