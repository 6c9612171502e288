#include "calibrate/calibrate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "app/cli.h"
#include "support/test_util.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;

constexpr double kRadToDeg = 180.0 / M_PI;

// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("omninav_calibrate_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct RayAgreement {
  double median_deg = 0.0;
  double max_deg = 0.0;
  int pixels = 0;
};

RayAgreement summarise(std::vector<double> angles_deg) {
  RayAgreement out;
  out.pixels = static_cast<int>(angles_deg.size());
  if (angles_deg.empty()) return out;
  out.max_deg = *std::max_element(angles_deg.begin(), angles_deg.end());
  std::nth_element(angles_deg.begin(), angles_deg.begin() + angles_deg.size() / 2,
                   angles_deg.end());
  out.median_deg = angles_deg[angles_deg.size() / 2];
  return out;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}

// The two cameras' rays over a grid of pixels valid in both.
void ray_pairs(const Camera& a, const Camera& b, int step_px, std::vector<Eigen::Vector3d>* rays_a,
               std::vector<Eigen::Vector3d>* rays_b) {
  for (int row = 0; row < a.height_px(); row += step_px) {
    for (int col = 0; col < a.width_px(); col += step_px) {
      const auto ra = a.unproject(Eigen::Vector2d(col, row));
      const auto rb = b.unproject(Eigen::Vector2d(col, row));
      if (!ra || !rb) continue;
      rays_a->push_back(*ra);
      rays_b->push_back(*rb);
    }
  }
}

// Angles between the rays two cameras give the same pixels.
RayAgreement compare_rays(const Camera& a, const Camera& b, int step_px = 6) {
  std::vector<Eigen::Vector3d> ra, rb;
  ray_pairs(a, b, step_px, &ra, &rb);
  std::vector<double> angles;
  for (size_t i = 0; i < ra.size(); ++i) angles.push_back(angle_deg(ra[i], rb[i]));
  return summarise(angles);
}

// The same after the best rotation between the two camera frames (Wahba's problem by SVD). Two
// models that express the lens's tilt differently (Mei's tangential terms, or none: the
// hyperboloid) differ by such a rotation, which the board poses absorb: it moves no pixel of any
// board, and no angle between two rays.
RayAgreement compare_rays_up_to_rotation(const Camera& a, const Camera& b, int step_px = 6) {
  std::vector<Eigen::Vector3d> ra, rb;
  ray_pairs(a, b, step_px, &ra, &rb);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < ra.size(); ++i) m += ra[i] * rb[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0.0 ? 1.0 : -1.0;
  const Eigen::Matrix3d a_from_b = svd.matrixU() * d * svd.matrixV().transpose();
  std::vector<double> angles;
  for (size_t i = 0; i < ra.size(); ++i) angles.push_back(angle_deg(ra[i], a_from_b * rb[i]));
  return summarise(angles);
}

// cv::omnidir::calibrate called directly on corner sets, as an independent reference. Mei's
// model in our frame is the same parameters (camera/mei_model.h).
MeiModel omnidir_reference(const std::vector<cv::Mat>& object_points,
                           const std::vector<cv::Mat>& image_points, cv::Size size, int flags) {
  cv::Mat k, xi, d, used;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::omnidir::calibrate(
      object_points, image_points, size, k, xi, d, rvecs, tvecs, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-9), used);
  MeiModel m;
  m.xi = xi.at<double>(0);
  m.fx = k.at<double>(0, 0);
  m.fy = k.at<double>(1, 1);
  m.skew = k.at<double>(0, 1);
  m.cx = k.at<double>(0, 2);
  m.cy = k.at<double>(1, 2);
  m.k1 = d.at<double>(0);
  m.k2 = d.at<double>(1);
  m.p1 = d.at<double>(2);
  m.p2 = d.at<double>(3);
  return m;
}

// The same corners our calibration used, through cv::omnidir::calibrate directly with `flags`.
MeiModel omnidir_on_boards(const std::vector<std::optional<BoardView>>& boards,
                           const BoardSpec& board, cv::Size size, int flags) {
  std::vector<cv::Mat> object_points, image_points;
  const std::vector<Eigen::Vector3d> corners = board.corners_in_board();
  for (const auto& view : boards) {
    if (!view) continue;
    cv::Mat obj(static_cast<int>(corners.size()), 1, CV_64FC3),
        img(static_cast<int>(corners.size()), 1, CV_64FC2);
    for (size_t k = 0; k < corners.size(); ++k) {
      obj.at<cv::Vec3d>(static_cast<int>(k)) = {corners[k].x(), corners[k].y(), corners[k].z()};
      img.at<cv::Vec2d>(static_cast<int>(k)) = {view->corners_px[k].x(), view->corners_px[k].y()};
    }
    object_points.push_back(obj);
    image_points.push_back(img);
  }
  return omnidir_reference(object_points, image_points, size, flags);
}

size_t count_boards(const std::vector<std::optional<BoardView>>& boards) {
  return static_cast<size_t>(
      std::count_if(boards.begin(), boards.end(), [](const auto& b) { return b.has_value(); }));
}

CalibrationRun calibrate_or_fail(const CalibrationImages& images,
                                 const std::vector<std::optional<BoardView>>& boards,
                                 const BoardSpec& board, CalibratedModel model) {
  CalibrateOptions options;
  options.board = board;
  options.model = model;
  CalibrationOutcome outcome = calibrate_from_boards(images, boards, options);
  EXPECT_TRUE(outcome.run) << outcome.failure;
  return outcome.run ? *outcome.run : CalibrationRun{};
}

// What a calibration is checked for on a real set: sub-pixel RMS, every image's RMS, rays that
// agree with independent calibrations of the same corners, and YAML + report that load.
struct SetExpectations {
  double max_hyperboloid_rms_px = 1.0;
  // The hyperboloid against its independent reference without a rotation between the frames too
  // (not in gsoc, whose lens tilt the two models place differently).
  bool hyperboloid_same_frame = true;
  size_t image_stride = 1;  // every image, or every n-th (test time)
};

// The set's images, every `stride`-th of them.
CalibrationImages every_nth(CalibrationImages images, size_t stride) {
  CalibrationImages out;
  out.dir = images.dir;
  for (size_t i = 0; i < images.names.size(); i += stride) {
    out.names.push_back(images.names[i]);
    out.grays.push_back(images.grays[i]);
  }
  return out;
}

std::string agreement_text(const RayAgreement& a) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << "median " << a.median_deg << " max " << a.max_deg
      << " deg";
  return out.str();
}

void check_real_set(const std::string& folder, const BoardSpec& board, size_t min_boards,
                    const SetExpectations& expect = {}) {
  const CalibrationImages images =
      every_nth(load_calibration_images(testing::realdata_path(folder)), expect.image_stride);
  const auto boards = detect_boards(images, board, DetectionOptions{}, 0, nullptr);
  ASSERT_GE(count_boards(boards), min_boards);
  const cv::Size size = images.grays.front().size();

  const CalibrationRun mei = calibrate_or_fail(images, boards, board, CalibratedModel::kMei);
  const CalibrationRun hyp =
      calibrate_or_fail(images, boards, board, CalibratedModel::kHyperboloid);
  EXPECT_LT(mei.rms_px_overall, 1.0);
  EXPECT_LT(hyp.rms_px_overall, expect.max_hyperboloid_rms_px);
  for (size_t i = 0; i < boards.size(); ++i) {
    if (boards[i]) {
      EXPECT_LT(mei.rms_px[i], 1.5) << images.names[i];
    }
  }

  // The same model with skew free (ours holds it at 0): the same rays, frame and all.
  const Camera skew_free(omnidir_on_boards(boards, board, size, 0), size.width, size.height);
  const RayAgreement vs_skew_free = compare_rays(mei.calibration.camera, skew_free);
  EXPECT_GT(vs_skew_free.pixels, 1000);
  EXPECT_LT(vs_skew_free.median_deg, 0.5);
  // Our hyperboloid has no tangential terms: its reference is OpenCV's Mei fit without them,
  // which agrees up to a rotation of the frame (the lens's tilt, which poses absorb, goes into
  // the centre and the frame differently). Against our Mei fit (tangential terms free) even that
  // leaves ~0.4 deg in VMR: per-view board poses absorb any change of the rays that is locally a
  // rotation over each board, so the rays' elevation is pinned only weakly by boards that do not
  // span the field of view.
  const Camera no_tangential(
      omnidir_on_boards(boards, board, size, cv::omnidir::CALIB_FIX_P1 | cv::omnidir::CALIB_FIX_P2),
      size.width, size.height);
  EXPECT_LT(compare_rays_up_to_rotation(hyp.calibration.camera, no_tangential).median_deg, 0.5);
  if (expect.hyperboloid_same_frame) {
    EXPECT_LT(compare_rays(hyp.calibration.camera, no_tangential).median_deg, 0.5);
  }
  std::cout << folder << ": " << count_boards(boards) << "/" << images.names.size()
            << " boards; RMS mei " << mei.rms_px_overall << " px, hyperboloid "
            << hyp.rms_px_overall << " px; annulus mei ["
            << mei.calibration.camera.annulus()->inner_px << ", "
            << mei.calibration.camera.annulus()->outer_px << "] hyperboloid ["
            << hyp.calibration.camera.annulus()->inner_px << ", "
            << hyp.calibration.camera.annulus()->outer_px << "] px\n";
  const auto print = [](const char* what, const Camera& a, const Camera& b) {
    std::cout << "  " << what << ": " << agreement_text(compare_rays(a, b)) << ", up to a rotation "
              << agreement_text(compare_rays_up_to_rotation(a, b)) << "\n";
  };
  print("mei vs omnidir skew free", mei.calibration.camera, skew_free);
  print("mei vs omnidir without p1, p2", mei.calibration.camera, no_tangential);
  print("hyperboloid vs mei", hyp.calibration.camera, mei.calibration.camera);
  print("hyperboloid vs omnidir without p1, p2", hyp.calibration.camera, no_tangential);

  // Both YAMLs load back to the same rays; the reports are written beside them.
  const TempDir dir;
  for (const CalibrationRun* run : {&mei, &hyp}) {
    const std::string yaml =
        (dir.path() / (std::string(run->calibration.camera.model_name()) + ".yaml")).string();
    write_calibration_outputs(*run, yaml);
    const Calibration loaded = load_calibration(yaml);
    EXPECT_EQ(loaded.camera.model_name(), run->calibration.camera.model_name());
    EXPECT_LT(compare_rays(loaded.camera, run->calibration.camera, 16).max_deg, 1e-6);
    const cv::Mat report = cv::imread(report_path_for(yaml));
    EXPECT_GT(report.cols, 640);
  }
}

TEST(CalibrateRealData, OcamcalibVmr) {
  check_real_set("ocamcalib-vmr", BoardSpec{6, 7, 0.03}, 10);
}

// The realdata README's 6x7 is a part of the board: findChessboardCornersSB finds any 6x7 patch of
// it (in two images only); the whole board is 7x11.
TEST(CalibrateRealData, OcamcalibMiniOmni) {
  check_real_set("ocamcalib-miniomni", BoardSpec{7, 11, 0.03}, 13);
}

// The person's board: 6x9 inner corners are found (the outermost row and column touch the frame).
// The lens is tilted against the mirror (Mei's p1 ~ 0.02): the hyperboloid, which has no
// tangential terms, fits to ~2 px. (omni_calib_data.xml's corners are not of these images: none of
// its 21 sets lies within 10 px of a board found here, and they calibrate to another centre.)
TEST(CalibrateRealData, GsocOmnidir) {
  SetExpectations expect;
  expect.max_hyperboloid_rms_px = 2.5;
  expect.hyperboloid_same_frame = false;
  expect.image_stride = 2;  // 9 of the 18 images: detection at 1280x960 is the slow part
  check_real_set("gsoc-omnidir-cata/images", BoardSpec{6, 9, 0.03}, 8, expect);
}

TEST(CalibrateUnits, HyperboloidFromMeiInvertsMeiXiAndGamma) {
  MeiModel mei;
  mei.xi = 0.83;
  mei.fx = mei.fy = 290.0;
  mei.k1 = 0.05;
  const auto h = hyperboloid_from_mei(mei, 0.02);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->mei_xi(), 0.83, 1e-12);
  EXPECT_NEAR(h->mei_gamma_px(), 290.0, 1e-9);
  EXPECT_DOUBLE_EQ(h->b_m, 0.02);
  // Same pixels for the same rays (distortion rescaled to the hyperboloid's rho).
  for (const Eigen::Vector3d& ray : {Eigen::Vector3d(1, 0, -0.2), Eigen::Vector3d(0.3, -1, 0.1)}) {
    const auto pm = mei.project(ray);
    const auto ph = h->project(ray);
    ASSERT_TRUE(pm && ph);
    EXPECT_LT((*pm - *ph).norm(), 1e-9);
  }
  mei.xi = 1.1;
  EXPECT_FALSE(hyperboloid_from_mei(mei, 0.02));
}

// Board views of a known hyperboloid camera (the built-in default's), corners with 0.1 px noise.
std::vector<BoardView> synthetic_views(const HyperboloidModel& truth, const BoardSpec& board,
                                       std::vector<Rigid3d>* cam_from_board_truth = nullptr) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<BoardView> views;
  // Elevations from 65 deg below the horizon to 10 deg above it, distances 0.25 to 0.5 m: boards
  // over the whole annulus pin the ray's elevation down (see CalibrateRealData).
  for (int k = 0; k < 16; ++k) {
    const double azimuth = 2.0 * M_PI * k / 16.0 + 0.3 * (k % 2);
    const double elevation = (-65.0 + 75.0 * (k % 4) / 3.0) * M_PI / 180.0;
    const double distance_m = 0.25 + 0.25 * ((k / 4) % 2);
    const Eigen::Vector3d towards(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    // The board faces the camera, turned and tilted a little; its centre on the ray `towards`.
    const Eigen::Vector3d normal = -towards;
    const Eigen::Vector3d x_axis = Eigen::Vector3d::UnitZ().cross(normal).normalized();
    Eigen::Matrix3d rotation;
    rotation << x_axis, normal.cross(x_axis), normal;
    rotation = rotation * Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitX()) *
               Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitY());
    const Eigen::Vector3d centre_in_board((board.cols - 1) * board.square_m / 2,
                                          (board.rows - 1) * board.square_m / 2, 0);
    const Rigid3d cam_from_board{rotation, distance_m * towards - rotation * centre_in_board};
    BoardView view{"synthetic" + std::to_string(k), {}};
    for (const Eigen::Vector3d& x : board.corners_in_board()) {
      const auto pixel = truth.project(cam_from_board * x);
      EXPECT_TRUE(pixel);
      view.corners_px.push_back(*pixel + Eigen::Vector2d(noise(rng), noise(rng)));
    }
    views.push_back(std::move(view));
    if (cam_from_board_truth != nullptr) cam_from_board_truth->push_back(cam_from_board);
  }
  return views;
}

TEST(CalibrateUnits, FitsRecoverASyntheticHyperboloid) {
  const HyperboloidModel truth =
      std::get<HyperboloidModel>(load_calibration("default").camera.model());
  const BoardSpec board{6, 7, 0.03};
  const std::vector<BoardView> views = synthetic_views(truth, board);
  const auto mei = fit_mei(views, board, 800, 800, MeiFitOptions{});
  ASSERT_TRUE(mei);
  EXPECT_EQ(mei->views_used, 16);
  EXPECT_LT(mei->rms_px_overall, 0.08);
  const auto hyp = fit_hyperboloid(views, board, *mei, HyperboloidFitOptions{});
  ASSERT_TRUE(hyp);
  EXPECT_LT(hyp->rms_px_overall, 0.08);  // the noise (0.05 px per axis): the model is exact
  EXPECT_DOUBLE_EQ(hyp->model.b_m, 0.02);
  EXPECT_LT((hyp->model.principal_point_px - truth.principal_point_px).norm(), 0.5);
  // The parameters themselves are not pinned: xi trades against k1 and k2 (the fit lands near
  // xi 0.92 with a ~ 0.023 m, f ~ 640 px where the truth has 0.85, 0.03 m, 450 px and no
  // distortion), but the rays are the truth's.
  const Annulus annulus{truth.principal_point_px, 60.0, 380.0};
  const RayAgreement rays =
      compare_rays(Camera(hyp->model, 800, 800, annulus), Camera(truth, 800, 800, annulus));
  std::cout << "synthetic: mei xi " << mei->model.xi << " rms " << mei->rms_px_overall
            << "; hyperboloid a " << hyp->model.a_m << " f " << hyp->model.focal_px << " rms "
            << hyp->rms_px_overall << "; rays vs truth median " << rays.median_deg << " max "
            << rays.max_deg << "\n";
  EXPECT_LT(rays.median_deg, 0.1);
  EXPECT_LT(rays.max_deg, 0.3);
}

// The pose of views OpenCV's initialisation drops comes from the rays of the corners.
TEST(CalibrateUnits, BoardPoseFromAKnownModel) {
  const HyperboloidModel truth =
      std::get<HyperboloidModel>(load_calibration("default").camera.model());
  const BoardSpec board{6, 7, 0.03};
  std::vector<Rigid3d> poses;
  const std::vector<BoardView> views = synthetic_views(truth, board, &poses);
  for (size_t k = 0; k < views.size(); ++k) {
    const auto pose = fit_board_pose(truth, views[k], board);
    ASSERT_TRUE(pose) << k;
    EXPECT_LT(rotation_angle_between(pose->rotation, poses[k].rotation), 0.01) << k;  // 0.6 deg
    EXPECT_LT((pose->translation - poses[k].translation).norm(), 1e-3) << k;          // metres
    EXPECT_LT(reprojection_rms_px(truth, *pose, board, views[k]), 0.1) << k;
  }
}

// A mirror image: bright textured ring between the camera's dark reflection (r < 60) and the
// dark border (r > 220).
TEST(CalibrateUnits, AnnulusFromTheRimAndTheCamerasReflection) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> grey(110, 200);
  cv::Mat image(480, 640, CV_8UC1);
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const double r = std::hypot(col - 330.0, row - 235.0);
      image.at<uchar>(row, col) = r < 60.0 ? 15 : r < 220.0 ? grey(rng) : 25;
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  const cv::Mat mean = mean_image({image, image});
  const AnnulusEstimate found =
      estimate_annulus(mean, {330.0, 235.0}, 80.0, 200.0, AnnulusOptions{});
  EXPECT_TRUE(found.rim_found);
  EXPECT_TRUE(found.blob_found);
  EXPECT_NEAR(found.rim_px, 220.0, 3.0);
  EXPECT_NEAR(found.blob_px, 60.0, 3.0);
  EXPECT_GT(found.annulus.inner_px, 60.0);
  EXPECT_LT(found.annulus.inner_px, 70.0);
  EXPECT_LT(found.annulus.outer_px, 220.0);
  EXPECT_GT(found.annulus.outer_px, 210.0);
  // Nothing stands out in a blank image: the whole image, from the centre out.
  const AnnulusEstimate blank = estimate_annulus(mean_image({cv::Mat(480, 640, CV_8UC1, 90)}),
                                                 {330.0, 235.0}, 80.0, 200.0, AnnulusOptions{});
  EXPECT_FALSE(blank.rim_found);
  EXPECT_FALSE(blank.blob_found);
  EXPECT_EQ(blank.annulus.inner_px, 0.0);
  EXPECT_GT(blank.annulus.outer_px, 400.0);
}

// The library names the board's own fields (the CLI maps them to --board and --square).
TEST(CalibrateUnits, BoardSpecNamesItsFields) {
  EXPECT_EQ(testing::input_error_of([] {
              BoardSpec{2, 7, 0.03}.check();
            }),
            "board: cols x rows: needs at least 3x3 inner corners (got 2x7)");
  EXPECT_EQ(testing::input_error_of([] {
              BoardSpec{6, 7, 0.0}.check();
            }),
            "board: square_m: must be a square size from 0.001 to 10 metres (got 0)");
  EXPECT_EQ(testing::input_error_of([] {
              BoardSpec{6, 7, 1e308}.check();
            }),
            "board: square_m: must be a square size from 0.001 to 10 metres (got 1e+308)");
  EXPECT_NO_THROW((BoardSpec{6, 7, 0.03}.check()));
  EXPECT_NO_THROW((BoardSpec{6, 7, kMaxSquareM}.check()));
}

TEST(CalibrateUnits, BoardSizeAndReportPath) {
  EXPECT_EQ(parse_board_size("6x7", "--board"), std::make_pair(6, 7));
  EXPECT_EQ(parse_board_size("11X7", "--board"), std::make_pair(11, 7));
  for (const char* bad : {"6", "6x", "x7", "6*7", "-6x7", "6x7x8", "6.5x7", ""}) {
    const std::string msg = testing::input_error_of([&] { parse_board_size(bad, "--board"); });
    EXPECT_EQ(msg.rfind("--board: ", 0), 0u) << msg;
  }
  EXPECT_EQ(report_path_for("out/calib.yaml"), "out/calib.report.png");
  EXPECT_EQ(report_path_for("calib.yml"), "calib.report.png");
}

// The CLI on real and blank images.
struct CliResult {
  int status;
  std::string out;
  std::string err;
};

CliResult run_cli(std::vector<std::string> args) {
  args.insert(args.begin(), "omninav");
  std::ostringstream out, err;
  std::istringstream in;
  const int status = app::run_cli(args, out, err, in);
  return {status, out.str(), err.str()};
}

size_t file_count(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

void expect_one_line_error(const CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.status, 2) << r.err;
  const size_t at = r.err.find("omninav: error: ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << r.err;
  EXPECT_NE(line.find(needle), std::string::npos) << r.err;
}

TEST(CalibrateCli, WritesCalibrationAndReport) {
  const TempDir dir;
  const fs::path images = dir.path() / "images";
  fs::create_directories(images);
  for (const char* name : {"VMRImage0.jpg", "VMRImage3.jpg", "VMRImage5.jpg", "VMRImage8.jpg"}) {
    fs::copy_file(testing::realdata_path(std::string("ocamcalib-vmr/") + name), images / name);
  }
  const std::string out = (dir.path() / "vmr.yaml").string();
  const CliResult r = run_cli({"calibrate", "--images", images.string(), "--board", "6x7",
                               "--square", "0.03", "--model", "hyperboloid", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("VMRImage3.jpg: board found (42 corners)\n"), std::string::npos) << r.err;
  const Calibration calib = load_calibration(out);
  EXPECT_EQ(calib.camera.model_name(), "hyperboloid");
  EXPECT_EQ(calib.camera.width_px(), 1024);
  ASSERT_TRUE(calib.camera.annulus());
  const cv::Mat report = cv::imread((dir.path() / "vmr.report.png").string());
  EXPECT_FALSE(report.empty());
  EXPECT_EQ(file_count(dir.path()), 3u);  // images/, the YAML, the report: no temporaries
}

TEST(CalibrateCli, NoBoardExits2WritingNothing) {
  const TempDir dir;
  const fs::path images = dir.path() / "images";
  fs::create_directories(images);
  for (int i = 0; i < 4; ++i) {
    cv::imwrite((images / ("blank" + std::to_string(i) + ".png")).string(),
                cv::Mat(240, 320, CV_8UC1, cv::Scalar(128)));
  }
  const std::string out = (dir.path() / "calib.yaml").string();
  const CliResult r = run_cli({"calibrate", "--images", images.string(), "--board", "6x7",
                               "--square", "0.03", "--out", out});
  expect_one_line_error(r, "only 0 of 4 images");
  EXPECT_NE(r.err.find("blank2.png: no board\n"), std::string::npos) << r.err;
  EXPECT_EQ(file_count(dir.path()), 1u);  // images/ only
}

TEST(CalibrateCli, TooFewBoardsExits2WritingNothing) {
  const TempDir dir;
  const fs::path images = dir.path() / "images";
  fs::create_directories(images);
  fs::copy_file(testing::realdata_path("ocamcalib-vmr/VMRImage1.jpg"), images / "a.jpg");
  fs::copy_file(testing::realdata_path("ocamcalib-vmr/VMRImage4.jpg"), images / "b.jpg");
  const std::string out = (dir.path() / "calib.yaml").string();
  const CliResult r = run_cli({"calibrate", "--images", images.string(), "--board", "6x7",
                               "--square", "0.03", "--out", out});
  expect_one_line_error(r, "only 2 of 2 images");
  EXPECT_EQ(file_count(dir.path()), 1u);
}

TEST(CalibrateCli, BadArgumentsExit2) {
  const TempDir dir;
  const std::string images = dir.path().string();  // exists, but nothing is read before the checks
  const std::string out = (dir.path() / "c.yaml").string();
  const auto with = [&](std::vector<std::string> changes) {
    std::vector<std::string> args = {"calibrate", "--images", images,  "--board", "6x7",
                                     "--square",  "0.03",     "--out", out};
    for (size_t i = 0; i + 1 < changes.size(); i += 2) {
      const auto at = std::find(args.begin(), args.end(), changes[i]);
      if (at == args.end()) {
        args.push_back(changes[i]);
        args.push_back(changes[i + 1]);
      } else {
        *(at + 1) = changes[i + 1];
      }
    }
    return run_cli(args);
  };
  expect_one_line_error(with({"--board", "6by7"}), "--board");
  expect_one_line_error(with({"--board", "2x7"}), "--board: needs at least 3x3 inner corners");
  expect_one_line_error(with({"--square", "-0.03"}),
                        "--square: must be a square size from 0.001 to 10 metres (got -0.03)");
  expect_one_line_error(with({"--square", "0"}), "--square");
  expect_one_line_error(with({"--square", "abc"}), "--square");
  // Refused at once, before any board is searched for (1e308 searched for 15 s), and NaN is not
  // taken for a missing value.
  expect_one_line_error(with({"--square", "1e308"}), "--square: must be a square size from");
  expect_one_line_error(with({"--square", "nan"}),
                        "--square: expected a finite decimal number, got 'nan'");
  expect_one_line_error(with({"--model", "fisheye"}), "--model");
  expect_one_line_error(with({"--out", (dir.path() / "c.txt").string()}), "--out");
  expect_one_line_error(with({"--out", (dir.path() / "missing" / "c.yaml").string()}), "--out");
  expect_one_line_error(with({"--images", (dir.path() / "missing").string()}),
                        "missing: --images: not a directory");
  expect_one_line_error(with({"--images", images}), "--images: no JPEG");  // an empty folder
  expect_one_line_error(run_cli({"calibrate", "--images", images, "--board", "6x7", "--out", out}),
                        "--square");
  EXPECT_EQ(file_count(dir.path()), 0u);
}

}  // namespace
}  // namespace omninav
