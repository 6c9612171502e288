// The calibration readers: OpenCV FileStorage omnidir files (YAML and XML, as cv::FileStorage
// writes them), OCamCalib's calib_results.txt, omninav's YAML that wraps or inlines them, the
// YAML writer's round trip, and one-line InputErrors naming the file and field for bad input.

#include "camera/foreign_calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>

#include "camera/calibration.h"
#include "common/error.h"
#include "support/test_util.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;
using testing::input_error_of;
using testing::replace_once;

std::string ocam_sample_path() {
  return std::string(OMNINAV_SOURCE_DIR) + "/tests/data/ocam/calib_results.txt";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

MeiModel example_mei() {
  MeiModel m;
  m.xi = 1.4321;
  m.fx = 306.25;
  m.fy = 304.75;
  m.skew = 0.8125;
  m.cx = 200.5;
  m.cy = 148.25;
  m.k1 = -0.21;
  m.k2 = 0.043;
  m.p1 = 0.0012;
  m.p2 = -0.0007;
  return m;
}

// How a cv::omnidir calibration is saved: OpenCV's omni_calibration sample writes
// camera_matrix, distortion_coefficients and xi as a plain double (and no image size);
// `with_size` adds image_width / image_height the way OpenCV's calibration sample writes them.
struct OpencvWrite {
  bool with_size = true;
  bool xi_as_matrix = false;
  bool size_as_cv_size = false;  // imageSize: [w, h], as omni_calib_data.xml has it
  bool with_camera_matrix = true;
  cv::Mat camera_matrix;  // overrides the model's when not empty
  cv::Mat distortion;     // overrides the model's when not empty
};

void write_opencv_file(const std::string& path, const MeiModel& m, int width, int height,
                       const OpencvWrite& how = {}) {
  fs::create_directories(fs::path(path).parent_path());
  cv::FileStorage out(path, cv::FileStorage::WRITE);
  ASSERT_TRUE(out.isOpened()) << path;
  out << "calibration_time"
      << "Thu Jan  1 00:00:00 2025";
  out << "nFrames" << 12;
  out << "flags" << 0;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << m.fx, m.skew, m.cx, 0.0, m.fy, m.cy, 0.0, 0.0, 1.0);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << m.k1, m.k2, m.p1, m.p2);
  if (how.with_camera_matrix)
    out << "camera_matrix" << (how.camera_matrix.empty() ? K : how.camera_matrix);
  out << "distortion_coefficients" << (how.distortion.empty() ? D : how.distortion);
  if (how.xi_as_matrix) {
    out << "xi" << (cv::Mat_<double>(1, 1) << m.xi);
  } else {
    out << "xi" << m.xi;
  }
  if (how.with_size && how.size_as_cv_size) {
    out << "imageSize" << cv::Size(width, height);
  } else if (how.with_size) {
    out << "image_width" << width;
    out << "image_height" << height;
  }
  out << "rms" << 0.31;
}

void expect_same_mei(const MeiModel& a, const MeiModel& b) {
  EXPECT_EQ(a.xi, b.xi);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.skew, b.skew);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.cy, b.cy);
  EXPECT_EQ(a.k1, b.k1);
  EXPECT_EQ(a.k2, b.k2);
  EXPECT_EQ(a.p1, b.p1);
  EXPECT_EQ(a.p2, b.p2);
}

// Two cameras are the same when their images, valid regions and rays are.
void expect_same_camera(const Camera& a, const Camera& b) {
  ASSERT_EQ(a.model_name(), b.model_name());
  ASSERT_EQ(a.width_px(), b.width_px());
  ASSERT_EQ(a.height_px(), b.height_px());
  ASSERT_EQ(a.annulus().has_value(), b.annulus().has_value());
  if (a.annulus()) {
    EXPECT_EQ(a.annulus()->inner_px, b.annulus()->inner_px);
    EXPECT_EQ(a.annulus()->outer_px, b.annulus()->outer_px);
    EXPECT_LT((a.annulus()->center_px - b.annulus()->center_px).norm(), 1e-12);
  }
  EXPECT_EQ(cv::countNonZero(a.valid_mask() != b.valid_mask()), 0);
  int compared = 0;
  for (int row = 0; row < a.height_px(); row += 7) {
    for (int col = 0; col < a.width_px(); col += 7) {
      const auto ra = a.unproject(Eigen::Vector2d(col + 0.25, row - 0.25));
      const auto rb = b.unproject(Eigen::Vector2d(col + 0.25, row - 0.25));
      ASSERT_EQ(ra.has_value(), rb.has_value());
      if (!ra) continue;
      EXPECT_LT((*ra - *rb).norm(), 1e-12);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

class ForeignCalibrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("omninav_foreign_calibration_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string error_of_file(const std::string& file) const {
    return input_error_of([&] { load_calibration(file); });
  }

  fs::path dir_;
};

// ------------------------------------------------------------------------------------------------
// OpenCV FileStorage
// ------------------------------------------------------------------------------------------------

TEST_F(ForeignCalibrationTest, OpencvYamlAndXmlLoadDirectly) {
  const MeiModel m = example_mei();
  for (const char* name : {"omnidir.yaml", "omnidir.xml", "omnidir.yml"}) {
    SCOPED_TRACE(name);
    write_opencv_file(path(name), m, 400, 300);
    const std::string text = read_file(path(name));
    EXPECT_EQ(detect_calibration_kind(text), CalibrationKind::kOpencvStorage);
    const Calibration calib = load_calibration(path(name));
    ASSERT_EQ(calib.camera.model_name(), "mei");
    expect_same_mei(std::get<MeiModel>(calib.camera.model()), m);
    EXPECT_EQ(calib.camera.width_px(), 400);
    EXPECT_EQ(calib.camera.height_px(), 300);
    EXPECT_FALSE(calib.camera.annulus().has_value());
    EXPECT_EQ(calib.source, path(name));
    // The camera is the model over the image: rays as the model gives them.
    const auto ray = calib.camera.unproject({m.cx + 50.0, m.cy - 30.0});
    ASSERT_TRUE(ray.has_value());
    EXPECT_LT((*ray - *m.unproject({m.cx + 50.0, m.cy - 30.0})).norm(), 1e-15);
    EXPECT_EQ(cv::countNonZero(calib.camera.valid_mask()), 400 * 300);  // all in the domain
  }
}

TEST_F(ForeignCalibrationTest, OpencvVariantsOfXiAndImageSize) {
  const MeiModel m = example_mei();
  OpencvWrite how;
  how.xi_as_matrix = true;  // what cv::omnidir::calibrate's OutputArray xi saves as
  write_opencv_file(path("xi_matrix.yaml"), m, 400, 300, how);
  const Calibration a = load_calibration(path("xi_matrix.yaml"));
  expect_same_mei(std::get<MeiModel>(a.camera.model()), m);
  how = {};
  how.size_as_cv_size = true;
  write_opencv_file(path("size.xml"), m, 1280, 960, how);
  const OpencvOmnidirFile b = read_opencv_omnidir_file(path("size.xml"));
  ASSERT_TRUE(b.image.has_value());
  EXPECT_EQ(b.image->width_px, 1280);
  EXPECT_EQ(b.image->height_px, 960);
  expect_same_mei(b.model, m);
}

TEST_F(ForeignCalibrationTest, OpencvFileThroughOmninavYaml) {
  const MeiModel m = example_mei();
  // The sample's own output has no image size: omninav's YAML adds it, and an annulus.
  OpencvWrite how;
  how.with_size = false;
  write_opencv_file(path("cam/omnidir_sample.yaml"), m, 0, 0, how);
  write_opencv_file(path("cam/omnidir.xml"), m, 400, 300);
  const std::string wrapped = write("cam/calib.yaml",
                                    "model: mei\nopencv_file: omnidir_sample.yaml\n"
                                    "image: {width: 400, height: 300}\nvalid_radius_px: [20, 140]\n"
                                    "mount: {height_m: 0.9, yaw_deg: 30}\n");
  const Calibration calib = load_calibration(wrapped);
  ASSERT_EQ(calib.camera.model_name(), "mei");
  expect_same_mei(std::get<MeiModel>(calib.camera.model()), m);
  EXPECT_EQ(calib.camera.width_px(), 400);
  ASSERT_TRUE(calib.camera.annulus().has_value());
  EXPECT_EQ(calib.camera.annulus()->outer_px, 140.0);
  EXPECT_EQ(calib.camera.annulus()->center_px, m.center_px());
  EXPECT_DOUBLE_EQ(calib.mount.height_m, 0.9);
  // The relative path is the YAML's folder's, not the working directory's: also from a
  // subfolder, and with the image size from the (XML) file.
  const std::string nested = write("calib2.yaml", "model: mei\nopencv_file: cam/omnidir.xml\n");
  const Calibration from_xml = load_calibration(nested);
  expect_same_mei(std::get<MeiModel>(from_xml.camera.model()), m);
  EXPECT_EQ(from_xml.camera.height_px(), 300);
  // The same size given twice is fine; a different one is an error.
  EXPECT_NO_THROW(load_calibration(write("calib3.yaml",
                                         "model: mei\nopencv_file: cam/omnidir.xml\n"
                                         "image: {width: 400, height: 300}\n")));
  const std::string msg = error_of_file(write("calib4.yaml",
                                              "model: mei\nopencv_file: cam/omnidir.xml\n"
                                              "image: {width: 640, height: 300}\n"));
  EXPECT_TRUE(contains(msg, "calib4.yaml:3: image: differs from the size in opencv_file (400x300)"))
      << msg;
}

TEST_F(ForeignCalibrationTest, OpencvBadInput) {
  const MeiModel m = example_mei();
  {
    OpencvWrite how;
    how.with_camera_matrix = false;
    write_opencv_file(path("no_k.yaml"), m, 800, 600, how);
    const std::string msg = error_of_file(path("no_k.yaml"));
    EXPECT_EQ(msg, path("no_k.yaml") + ": camera_matrix: missing required key");
  }
  {
    OpencvWrite how;
    how.camera_matrix = (cv::Mat_<double>(2, 3) << 600, 0, 400, 0, 600, 300);
    write_opencv_file(path("k23.xml"), m, 800, 600, how);
    const std::string msg = error_of_file(path("k23.xml"));
    EXPECT_EQ(msg, path("k23.xml") + ": camera_matrix: expected a 3x3 matrix");
  }
  {
    OpencvWrite how;
    how.distortion = (cv::Mat_<double>(1, 5) << -0.2, 0.04, 0.001, 0.0, 0.01);
    write_opencv_file(path("d5.yaml"), m, 800, 600, how);
    const std::string msg = error_of_file(path("d5.yaml"));
    EXPECT_EQ(msg, path("d5.yaml") + ": distortion_coefficients: expected a 1x4 matrix");
  }
  {
    OpencvWrite how;
    how.camera_matrix = (cv::Mat_<double>(3, 3) << -600, 0, 400, 0, 600, 300, 0, 0, 1);
    write_opencv_file(path("negative_f.yaml"), m, 800, 600, how);
    const std::string msg = error_of_file(path("negative_f.yaml"));
    EXPECT_EQ(msg, path("negative_f.yaml") + ": camera_matrix: must be > 0");
  }
  {
    // The sample's output has no image size: loading it directly says how to give one.
    OpencvWrite how;
    how.with_size = false;
    write_opencv_file(path("no_size.yaml"), m, 0, 0, how);
    const std::string msg = error_of_file(path("no_size.yaml"));
    EXPECT_TRUE(contains(msg, path("no_size.yaml") + ": image_width: missing")) << msg;
    // ... and through omninav's YAML without `image:`, the YAML's error.
    const std::string yaml = write("wrap.yaml", "model: mei\nopencv_file: no_size.yaml\n");
    const std::string wrapped = error_of_file(yaml);
    EXPECT_TRUE(contains(wrapped, "wrap.yaml:1: image: missing required key")) << wrapped;
  }
  {
    // A camera matrix of nine numbers in one column is no 3x3 matrix.
    OpencvWrite how;
    how.camera_matrix = (cv::Mat_<double>(9, 1) << 600, 0, 400, 0, 600, 300, 0, 0, 1);
    write_opencv_file(path("k91.yaml"), m, 800, 600, how);
    EXPECT_EQ(error_of_file(path("k91.yaml")),
              path("k91.yaml") + ": camera_matrix: expected a 3x3 matrix");
  }
  {
    // The reliability cases D12 and D13: FileStorage keeps the first of two `xi` silently, and an
    // integer element type saturates cx 320.4 to 255.
    const std::string head =
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
        "   data: [ 160., 0., 320.4, 0., 160.5, 240.6, 0., 0., 1. ]\n"
        "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n"
        "   data: [ -0.01, 0.002, 0., 0. ]\nxi: 0.85\n";
    EXPECT_NO_THROW(load_calibration(write("good.yaml", head)));
    const std::string twice = write("twice.yaml", head + "xi: 0.95\n");
    EXPECT_EQ(error_of_file(twice), twice + ": xi: given twice");
    std::string saturating = head;
    saturating.replace(saturating.find("dt: d"), 5, "dt: u");
    const std::string u = write("dt_u.yaml", saturating);
    EXPECT_EQ(error_of_file(u),
              u + ": camera_matrix.dt: expected d or f (floating point), got 'u'");
    // The audit of session 22: a last row of zeros was never read, and passed.
    std::string no_last_row = head;
    no_last_row.replace(no_last_row.find("0., 0., 1. ]"), 12, "0., 0., 0. ]");
    const std::string z = write("k_zero_row.yaml", no_last_row);
    EXPECT_EQ(error_of_file(z), z + ": camera_matrix: must be [fx s cx; 0 fy cy; 0 0 1]");
  }
  {
    const std::string file = write("garbage.yml", "%YAML:1.0\n---\ncamera_matrix: [1, 2\n");
    const std::string msg = error_of_file(file);
    EXPECT_TRUE(contains(msg, file + ": not a readable OpenCV FileStorage file")) << msg;
  }
  {
    // A missing referenced file names the resolved path.
    const std::string yaml =
        write("missing.yaml", "model: mei\nopencv_file: nowhere/omnidir.yaml\n");
    const std::string msg = error_of_file(yaml);
    EXPECT_EQ(msg, path("missing.yaml") + ":2: opencv_file: no such file '" +
                       path("nowhere/omnidir.yaml") + "'");
    const std::string ocam =
        write("missing_ocam.yaml", "model: ocam\nocam_file: calib_results.txt\n");
    EXPECT_EQ(error_of_file(ocam),
              ocam + ":2: ocam_file: no such file '" + path("calib_results.txt") + "'");
  }
}

TEST_F(ForeignCalibrationTest, RealOpencvDataFileWithoutCalibration) {
  // The omnidir tutorial's data file holds corners and the image size but no calibration.
  const std::string file = testing::realdata_path("gsoc-omnidir-cata/omni_calib_data.xml");
  EXPECT_EQ(detect_calibration_kind(read_file(file)), CalibrationKind::kOpencvStorage);
  EXPECT_EQ(error_of_file(file), file + ": camera_matrix: missing required key");
}

// ------------------------------------------------------------------------------------------------
// OCamCalib
// ------------------------------------------------------------------------------------------------

// Reliability case D02: a polynomial of 5000 coefficients hung `camera info`; the toolbox writes
// some 5 (ss) and 10-20 (invpol). Refused at once, naming the polynomial.
TEST_F(ForeignCalibrationTest, OcamPolynomialsAreBounded) {
  std::string text = read_file(ocam_sample_path());
  const std::string ss = "5 -2.063866e+02 0.000000e+00 2.165610e-03 -4.495456e-06 1.810639e-08 ";
  ASSERT_NE(text.find(ss), std::string::npos);
  std::string long_ss = "5000 -2.063866e+02";
  for (int k = 1; k < 5000; ++k) long_ss += " 0";
  text.replace(text.find(ss), ss.size(), long_ss);
  const std::string msg = error_of_file(write("long_ss.txt", text));
  EXPECT_NE(msg.find("ss"), std::string::npos) << msg;
  EXPECT_NE(msg.find("32"), std::string::npos) << msg;
}

TEST_F(ForeignCalibrationTest, OcamFileLoadsDirectlyAndThroughYaml) {
  const std::string text = read_file(ocam_sample_path());
  EXPECT_EQ(detect_calibration_kind(text), CalibrationKind::kOcamResults);
  const Calibration direct = load_calibration(ocam_sample_path());
  ASSERT_EQ(direct.camera.model_name(), "ocam");
  EXPECT_EQ(direct.camera.width_px(), 748);
  EXPECT_EQ(direct.camera.height_px(), 480);
  const auto& o = std::get<OcamModel>(direct.camera.model());
  EXPECT_EQ(o.ss,
            (std::vector<double>{-2.063866e+02, 0.0, 2.165610e-03, -4.495456e-06, 1.810639e-08}));
  ASSERT_EQ(o.invpol.size(), 12u);
  EXPECT_EQ(o.invpol.front(), 293.052431);
  EXPECT_EQ(o.invpol.back(), 0.865190);
  EXPECT_EQ(o.xc_row, 241.019976);
  EXPECT_EQ(o.yc_col, 385.783141);
  EXPECT_EQ(o.c, 0.998881);
  EXPECT_EQ(o.d, -0.042038);
  EXPECT_EQ(o.e, 0.045079);
  EXPECT_GT(o.max_radius, 400.0);
  EXPECT_EQ(direct.camera.center_px(), Eigen::Vector2d(385.783141, 241.019976));

  write("data/calib_results.txt", text);
  const std::string yaml = write("calib.yaml",
                                 "model: ocam\nocam_file: data/calib_results.txt\n"
                                 "valid_radius_px: [60, 230]\nmount: {height_m: 0.7}\n");
  const Calibration wrapped = load_calibration(yaml);
  ASSERT_EQ(wrapped.camera.model_name(), "ocam");
  EXPECT_EQ(wrapped.camera.width_px(), 748);
  ASSERT_TRUE(wrapped.camera.annulus().has_value());
  EXPECT_EQ(wrapped.camera.annulus()->center_px, direct.camera.center_px());
  EXPECT_DOUBLE_EQ(wrapped.mount.height_m, 0.7);
  const auto ray_direct = direct.camera.unproject({500.0, 300.0});
  const auto ray_wrapped = wrapped.camera.unproject({500.0, 300.0});
  ASSERT_TRUE(ray_direct && ray_wrapped);
  EXPECT_EQ(*ray_direct, *ray_wrapped);
  EXPECT_FALSE(wrapped.camera.unproject({385.8, 241.0}).has_value());  // inside the inner radius
  EXPECT_TRUE(direct.camera.unproject({385.8, 241.0}).has_value());
}

TEST_F(ForeignCalibrationTest, OcamBadInput) {
  const std::string good = read_file(ocam_sample_path());
  const std::string center_line = "241.019976 385.783141";
  const std::string affine_line = "0.998881 -0.042038 0.045079";
  const std::string size_line = "480 748";
  {
    // The last line missing: named.
    const std::string file = write("no_size.txt", replace_once(good, size_line, ""));
    const std::string msg = error_of_file(file);
    EXPECT_TRUE(contains(msg, file + ":")) << msg;
    EXPECT_TRUE(contains(msg, "image size (height width): missing")) << msg;
  }
  {
    // A line in the middle missing: the count of data lines is wrong.
    const std::string file = write("no_affine.txt", replace_once(good, affine_line, ""));
    const std::string msg = error_of_file(file);
    EXPECT_TRUE(contains(msg, file + ":")) << msg;
    EXPECT_TRUE(contains(msg, "5 data lines")) << msg;
  }
  {
    // The count does not match the coefficients.
    const std::string file =
        write("count.txt", replace_once(good, "5 -2.063866e+02", "6 -2.063866e+02"));
    EXPECT_EQ(error_of_file(file),
              file + ":3: ss: the first number must be the count of the coefficients that follow");
    const std::string file2 =
        write("count2.txt", replace_once(good, "12 293.052431", "11 293.052431"));
    EXPECT_EQ(
        error_of_file(file2),
        file2 + ":7: invpol: the first number must be the count of the coefficients that follow");
  }
  {
    const std::string file =
        write("nan.txt", replace_once(good, affine_line, "0.998881 -0.042038 abc"));
    EXPECT_EQ(error_of_file(file), file + ":15: expected numbers, got '0.998881 -0.042038 abc'");
  }
  {
    const std::string file =
        write("center3.txt", replace_once(good, center_line, center_line + " 1"));
    EXPECT_EQ(error_of_file(file), file + ":11: center: expected 2 numbers");
  }
  {
    const std::string file =
        write("affine2.txt", replace_once(good, affine_line, "0.998881 -0.042038"));
    EXPECT_EQ(error_of_file(file), file + ":15: affine: expected 3 numbers");
  }
  {
    const std::string file = write("extra.txt", good + "\n1 2 3\n");
    const std::string msg = error_of_file(file);
    EXPECT_TRUE(contains(msg, "more than the 5 data lines")) << msg;
  }
  {
    const std::string file =
        write("positive_ss0.txt", replace_once(good, "5 -2.063866e+02", "5 2.063866e+02"));
    const std::string msg = error_of_file(file);
    EXPECT_TRUE(contains(msg, file + ":3: ss: ss[0] must be < 0")) << msg;
  }
  {
    const std::string file = write("zero_size.txt", replace_once(good, size_line, "0 748"));
    EXPECT_EQ(error_of_file(file), file + ":19: image size: width and height must be > 0");
  }
}

// ------------------------------------------------------------------------------------------------
// omninav's YAML: inline models, masks, errors, and the writer's round trip
// ------------------------------------------------------------------------------------------------

const char* kInlineMei = R"(model: mei
image: {width: 320, height: 240}
mei: {xi: 1.2, fx: 300, fy: 302, skew: 0.5, cx: 161.5, cy: 119.0, k1: -0.1, k2: 0.01, p1: 0.001, p2: -0.002}
valid_radius_px: [20, 100]
mount: {height_m: 0.8, yaw_deg: -45}
)";

const char* kInlineOcam = R"(model: ocam
image: {width: 748, height: 480}
ocam:
  ss: [-2.063866e+02, 0.000000e+00, 2.165610e-03, -4.495456e-06, 1.810639e-08]
  invpol: [293.052431, 151.538629, -11.130942, 27.892086, 7.952091, -1.062672, 10.373416, 1.171771, -6.054173, 0.762221, 3.136665, 0.865190]
  center_row_col: [241.019976, 385.783141]
  affine: [0.998881, -0.042038, 0.045079]
)";

std::string yaml_error(const std::string& text) {
  return input_error_of([&] { parse_calibration(text, "calib.yaml"); });
}

TEST_F(ForeignCalibrationTest, InlineMeiAndOcam) {
  const Calibration mei_calib = parse_calibration(kInlineMei, "calib.yaml");
  ASSERT_EQ(mei_calib.camera.model_name(), "mei");
  const auto& m = std::get<MeiModel>(mei_calib.camera.model());
  EXPECT_EQ(m.xi, 1.2);
  EXPECT_EQ(m.fy, 302.0);
  EXPECT_EQ(m.skew, 0.5);
  EXPECT_EQ(m.p2, -0.002);
  EXPECT_NEAR(mei_calib.mount.yaw_rad, -M_PI / 4, 1e-15);
  // Without the optional ones: zero skew and distortion.
  const Calibration bare = parse_calibration(
      "model: mei\nimage: {width: 640, height: 480}\nmei: {xi: 0.9, fx: 300, fy: 300, cx: 320, cy: "
      "240}\n",
      "calib.yaml");
  const auto& b = std::get<MeiModel>(bare.camera.model());
  EXPECT_EQ(b.skew, 0.0);
  EXPECT_EQ(b.k1, 0.0);
  EXPECT_EQ(b.p2, 0.0);

  // The inline OCam is the file's model.
  const Calibration inline_ocam = parse_calibration(kInlineOcam, "calib.yaml");
  const OcamFile file = read_ocam_file(ocam_sample_path());
  const auto& o = std::get<OcamModel>(inline_ocam.camera.model());
  EXPECT_EQ(o.ss, file.model.ss);
  EXPECT_EQ(o.invpol, file.model.invpol);
  EXPECT_EQ(o.xc_row, file.model.xc_row);
  EXPECT_EQ(o.yc_col, file.model.yc_col);
  EXPECT_EQ(o.c, file.model.c);
  EXPECT_EQ(o.d, file.model.d);
  EXPECT_EQ(o.e, file.model.e);
  EXPECT_EQ(o.max_radius, file.model.max_radius);
  EXPECT_EQ(inline_ocam.camera.width_px(), file.image.width_px);
  EXPECT_EQ(inline_ocam.camera.height_px(), file.image.height_px);
  // invpol is optional: project does not need it, and the camera is the same.
  const Calibration no_invpol = parse_calibration(
      replace_once(kInlineOcam,
                   "  invpol: [293.052431, 151.538629, -11.130942, 27.892086, 7.952091, -1.062672, "
                   "10.373416, 1.171771, -6.054173, 0.762221, 3.136665, 0.865190]\n",
                   ""),
      "calib.yaml");
  expect_same_camera(no_invpol.camera, inline_ocam.camera);
  const auto ray = no_invpol.camera.unproject({600.0, 100.0});
  ASSERT_TRUE(ray.has_value());
  const auto pixel = no_invpol.camera.project(*ray);
  ASSERT_TRUE(pixel.has_value());
  EXPECT_LT((*pixel - Eigen::Vector2d(600.0, 100.0)).norm(), 1e-6);
}

TEST_F(ForeignCalibrationTest, YamlBadInput) {
  EXPECT_TRUE(
      contains(yaml_error(replace_once(kInlineMei, "image: {width: 320, height: 240}\n", "")),
               "calib.yaml:1: image: missing required key"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "model: mei", "model: fisheye")),
                       "calib.yaml:1: model: unsupported model 'fisheye'"));
  EXPECT_TRUE(contains(yaml_error(std::string(kInlineMei) + "opencv_file: omnidir.yaml\n"),
                       "calib.yaml:1: model mei needs exactly one of opencv_file or mei"));
  EXPECT_TRUE(
      contains(yaml_error(replace_once(kInlineMei,
                                       "mei: {xi: 1.2, fx: 300, fy: 302, skew: 0.5, cx: 161.5, cy: "
                                       "119.0, k1: -0.1, k2: 0.01, p1: 0.001, p2: -0.002}\n",
                                       "")),
               "calib.yaml:1: model mei needs exactly one of opencv_file or mei"));
  EXPECT_TRUE(contains(yaml_error(std::string(kInlineOcam) + "ocam_file: calib_results.txt\n"),
                       "calib.yaml:1: model ocam needs exactly one of ocam_file or ocam"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "fx: 300", "fx: -300")),
                       "calib.yaml:3: mei.fx: must be > 0"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "fx: 300", "fx: abc")),
                       "calib.yaml:3: mei.fx: expected a finite number, got 'abc'"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "xi: 1.2", "xi: -1.2")),
                       "calib.yaml:3: mei.xi: must be >= 0"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "p2: -0.002", "p2: -0.002, k3: 0.1")),
                       "calib.yaml:3: mei.k3: unknown key"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, ", cy: 119.0", "")),
                       "calib.yaml:3: mei.cy: missing required key"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineMei, "[20, 100]", "[100, 20]")),
                       "calib.yaml:4: valid_radius_px: must be [inner, outer]"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineOcam, "[-2.063866e+02,", "[2.063866e+02,")),
                       "calib.yaml:4: ocam.ss: ss[0] must be < 0"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineOcam, "[0.998881, -0.042038, 0.045079]",
                                               "[0.998881, -0.042038]")),
                       "calib.yaml:7: ocam.affine: expected [x, y, z]"));
  EXPECT_TRUE(contains(yaml_error(replace_once(kInlineOcam, "2.165610e-03", "x")),
                       "calib.yaml:4: ocam.ss[2]: expected a finite number"));
  EXPECT_TRUE(
      contains(yaml_error(replace_once(kInlineOcam, "ocam:\n", "mirror: {a: 1, b: 1}\nocam:\n")),
               "calib.yaml:3: mirror: unknown key"));
  EXPECT_TRUE(contains(yaml_error(std::string(kInlineMei) + "mask_usable: black\n"),
                       "calib.yaml:6: mask_usable: given without a mask"));
  // A model whose domain misses the image entirely.
  EXPECT_TRUE(
      contains(yaml_error(replace_once(kInlineMei, "cx: 161.5, cy: 119.0", "cx: 5000, cy: 119.0")),
               "calib.yaml:1: no pixel is valid"));
}

TEST_F(ForeignCalibrationTest, Masks) {
  // Black = usable, as the Zaragoza toolbox's masks are: a ring of black in white.
  cv::Mat black_usable(240, 320, CV_8UC1, cv::Scalar(255));
  cv::circle(black_usable, cv::Point(161, 119), 90, cv::Scalar(0), -1);
  cv::circle(black_usable, cv::Point(161, 119), 15, cv::Scalar(255), -1);
  fs::create_directories(dir_ / "masks");
  ASSERT_TRUE(cv::imwrite(path("masks/ring_black.png"), black_usable));
  const cv::Mat white_usable = 255 - black_usable;
  ASSERT_TRUE(cv::imwrite(path("masks/ring_white.png"), white_usable));
  const std::string base = replace_once(kInlineMei, "valid_radius_px: [20, 100]\n", "");
  const Calibration black = load_calibration(
      write("black.yaml", base + "mask: masks/ring_black.png\nmask_usable: black\n"));
  const Calibration white =
      load_calibration(write("white.yaml", base + "mask: masks/ring_white.png\n"));
  const Calibration white2 = load_calibration(
      write("white2.yaml", base + "mask: masks/ring_white.png\nmask_usable: white\n"));
  const Calibration none = parse_calibration(base, "none.yaml");
  const cv::Mat domain = none.camera.valid_mask();
  const cv::Mat expected = domain & (black_usable == 0);
  EXPECT_GT(cv::countNonZero(expected), 20000);
  EXPECT_EQ(cv::countNonZero(black.camera.valid_mask() != expected), 0);
  EXPECT_EQ(cv::countNonZero(white.camera.valid_mask() != expected), 0);
  EXPECT_EQ(cv::countNonZero(white2.camera.valid_mask() != expected), 0);
  EXPECT_FALSE(black.camera.unproject({161.0, 119.0}).has_value());  // the ring's hole
  EXPECT_TRUE(black.camera.unproject({161.0, 169.0}).has_value());
  EXPECT_FALSE(black.camera.unproject({161.0, 219.0}).has_value());  // outside the ring

  // Errors: a missing file, an unreadable one, the wrong size, a bad mask_usable.
  std::string msg = error_of_file(write("m1.yaml", base + "mask: masks/none.png\n"));
  EXPECT_TRUE(contains(msg, "m1.yaml:5: mask: no such file '" + path("masks/none.png") + "'"))
      << msg;
  write("masks/not_an_image.png", "hello");
  msg = error_of_file(write("m2.yaml", base + "mask: masks/not_an_image.png\n"));
  EXPECT_TRUE(contains(msg, "m2.yaml:5: mask: cannot read image")) << msg;
  ASSERT_TRUE(cv::imwrite(path("masks/small.png"), cv::Mat(120, 160, CV_8UC1, cv::Scalar(255))));
  msg = error_of_file(write("m3.yaml", base + "mask: masks/small.png\n"));
  EXPECT_TRUE(contains(msg, "m3.yaml:5: mask: is 160x120, the image is 320x240")) << msg;
  msg = error_of_file(write("m4.yaml", base + "mask: masks/ring_black.png\nmask_usable: grey\n"));
  EXPECT_TRUE(contains(msg, "m4.yaml:6: mask_usable: must be white or black (got 'grey')")) << msg;
}

TEST_F(ForeignCalibrationTest, FormatRoundTrips) {
  write_opencv_file(path("omnidir.yaml"), example_mei(), 400, 300);
  write("wrap.yaml",
        "model: ocam\nocam_file: " + ocam_sample_path() + "\nvalid_radius_px: [60, 230]\n");
  // Each model (the OCam one with every field of the file), with and without an annulus.
  std::vector<Calibration> calibs = {
      load_calibration("default"),
      parse_calibration(kInlineMei, "calib.yaml"),
      load_calibration(path("omnidir.yaml")),
      load_calibration(path("wrap.yaml")),
  };
  for (const Calibration& calib : calibs) {
    SCOPED_TRACE(calib.source);
    const std::string text = format_calibration_yaml(calib);
    const Calibration again = parse_calibration(text, "formatted.yaml");
    expect_same_camera(calib.camera, again.camera);
    EXPECT_NEAR(again.mount.height_m, calib.mount.height_m, 1e-15);
    EXPECT_NEAR(again.mount.yaw_rad, calib.mount.yaw_rad, 1e-15);
    // And it is a fixed point: formatting the parsed text again gives the same text.
    EXPECT_EQ(format_calibration_yaml(again), text);
  }
  // With a mask file: referenced by path.
  cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(0, 0, 320, 50)).setTo(0);
  ASSERT_TRUE(cv::imwrite(path("mask.png"), mask));
  const Calibration masked =
      load_calibration(write("masked.yaml", std::string(kInlineMei) + "mask: mask.png\n"));
  const std::string text = format_calibration_yaml(masked, "mask.png");
  EXPECT_TRUE(contains(text, "mask: mask.png\n")) << text;
  const Calibration again = parse_calibration(text, "formatted.yaml", dir_.string());
  expect_same_camera(masked.camera, again.camera);
}

TEST(CalibrationKind, FromContent) {
  EXPECT_EQ(detect_calibration_kind("model: mei\n"), CalibrationKind::kOmninavYaml);
  EXPECT_EQ(detect_calibration_kind("# a comment\nmodel: mei\n"), CalibrationKind::kOmninavYaml);
  EXPECT_EQ(detect_calibration_kind(""), CalibrationKind::kOmninavYaml);
  EXPECT_EQ(detect_calibration_kind("%YAML:1.0\n---\nxi: 1.0\n"), CalibrationKind::kOpencvStorage);
  EXPECT_EQ(detect_calibration_kind("<?xml version=\"1.0\"?>\n<opencv_storage>\n"),
            CalibrationKind::kOpencvStorage);
  EXPECT_EQ(detect_calibration_kind("#polynomial coefficients\n\n5 -206 0 0.002 0 0\n"),
            CalibrationKind::kOcamResults);
}

}  // namespace
}  // namespace omninav
