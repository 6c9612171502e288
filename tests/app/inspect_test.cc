// `omninav inspect` and the library stage it draws (report/image_overlay.h): rendered images with
// known walls, the command's input errors, and a real hyperboloid-mirror still with its mask.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "app/cli.h"
#include "camera/calibration.h"
#include "edges/floor_boundary.h"
#include "report/image_overlay.h"
#include "support/test_util.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
  std::string err;
};

Result run(std::vector<std::string> args) {
  args.insert(args.begin(), "omninav");
  std::ostringstream out, err;
  std::istringstream in;
  const int status = app::run_cli(args, out, err, in);
  return {status, out.str(), err.str()};
}

// The numbers of the summary line: edge pixels, seen bins, bins, median distance (m), edge pixels
// taken for floor reflections.
struct Summary {
  int edges = -1, seen = -1, bins = -1, reflections = -1;
  double median_m = -1.0;
};

Summary parse_summary(const std::string& out) {
  static const std::regex re(
      R"(^inspect: (\d+) edge pixels in the valid region \(\d+ px\), floor boundary seen in )"
      R"((\d+)/(\d+) bins, median distance ([0-9.]+) m, (\d+) edge pixels mirror images)"
      R"(( of things [0-9.]+-[0-9.]+ m high)? \(mount height [0-9.]+ m\); wrote .+\n$)");
  std::smatch m;
  Summary s;
  if (!std::regex_match(out, m, re)) {
    ADD_FAILURE() << "unexpected summary: " << out;
    return s;
  }
  s.edges = std::stoi(m[1]);
  s.seen = std::stoi(m[2]);
  s.bins = std::stoi(m[3]);
  s.median_m = std::stod(m[4]);
  s.reflections = std::stoi(m[5]);
  return s;
}

class InspectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("omninav_inspect_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  // An image of the default camera in the corridor (1.8 m wide), 0.9 m from both side walls.
  std::string render_corridor() const {
    const std::string image = path("corridor.png");
    const Result r = run({"render", "--world", "corridor_20m", "--pose", "0,2,90", "--out", image});
    EXPECT_EQ(r.status, 0) << r.err;
    return image;
  }
  size_t files_in_dir() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  static void expect_one_line_error(const Result& r, const std::string& needle) {
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("omninav: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
  fs::path dir_;
};

TEST_F(InspectTest, DrawsARenderedImageAndSummarisesIt) {
  const std::string image = render_corridor();
  const std::string out = path("overlay.png");
  const Result r = run({"inspect", "--image", image, "--out", out, "--set",
                        "pipeline.floor_boundary.reflections.enabled=true"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Summary s = parse_summary(r.out);
  EXPECT_GT(s.edges, 1000);
  EXPECT_EQ(s.bins, 360);
  EXPECT_GE(s.seen, 350);
  // Side walls 0.9 m away, the end wall 3 m behind, the far end beyond 18 m ahead.
  EXPECT_GT(s.median_m, 0.9);
  EXPECT_LT(s.median_m, 2.0);
  EXPECT_EQ(s.reflections, 0);  // a matte floor
  const cv::Mat drawing = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(drawing.empty());
  EXPECT_EQ(drawing.type(), CV_8UC3);
  EXPECT_EQ(drawing.rows, 800);        // the image at full size
  EXPECT_EQ(drawing.cols, 800 + 400);  // and the top-view column beside it
  EXPECT_EQ(files_in_dir(), 2u);       // the image and the overlay: no temporary file left
}

TEST_F(InspectTest, MaxWidthScalesTheDrawing) {
  const std::string image = render_corridor();
  const std::string out = path("small.png");
  const Result r = run({"inspect", "--image", image, "--out", out, "--max-width", "600"});
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat drawing = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(drawing.empty());
  EXPECT_LE(drawing.cols, 600);
  EXPECT_GE(drawing.cols, 595);
  EXPECT_EQ(drawing.rows, 400);
}

// A camera of 24 x 24 px: the top view (at least 32 px) is taller than the image; inspect exited 3
// on 16 and 24 px images (an OpenCV roi assertion; the audit of session 22).
TEST_F(InspectTest, TinyImagesAreDrawnToo) {
  const std::string tiny =
      write("c24.yaml",
            "model: hyperboloid\nimage: {width: 24, height: 24}\nmirror: {a: 0.030, b: 0.020}\n"
            "focal_px: 13.5\nprincipal_point: [11.5, 11.5]\nvalid_radius_px: [1.5, 11.5]\n"
            "mount: {height_m: 1.0}\n");
  const std::string image = path("tiny.png");
  ASSERT_EQ(run({"render", "--pose", "0,2,90", "--calib", tiny, "--out", image}).status, 0);
  const std::string out = path("tiny_overlay.png");
  const Result r = run({"inspect", "--image", image, "--calib", tiny, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat drawing = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(drawing.empty());
  EXPECT_EQ(drawing.cols, 24 + 32);
  EXPECT_EQ(drawing.rows, 32);
}

TEST_F(InspectTest, MountHeightScalesTheDistances) {
  const std::string image = render_corridor();
  const Result low = run({"inspect", "--image", image, "--out", path("a.png")});
  const Result high =
      run({"inspect", "--image", image, "--out", path("b.png"), "--mount-height", "2"});
  ASSERT_EQ(low.status, 0) << low.err;
  ASSERT_EQ(high.status, 0) << high.err;
  // The calibration's camera is 1.0 m high: every floor distance doubles at 2 m.
  EXPECT_NEAR(parse_summary(high.out).median_m, 2.0 * parse_summary(low.out).median_m, 0.011);
  EXPECT_NE(high.out.find("(mount height 2.00 m)"), std::string::npos) << high.out;
}

// The drawn stage is the pipeline's: the floor boundary is detect_floor_boundary's own, and each of
// its points sits on an edge pixel of the edge map drawn (both stages' Canny agree).
TEST_F(InspectTest, StageIsThePipelinesFloorBoundaryOnItsEdges) {
  const Calibration calib = load_calibration("default");
  const cv::Mat image = cv::imread(render_corridor(), cv::IMREAD_GRAYSCALE);
  const PipelineOptions options;
  const report::ImageStage stage = report::run_image_stage(image, calib, options);
  const FloorBoundary direct = detect_floor_boundary(image, calib, options.floor_boundary);
  ASSERT_EQ(stage.floor_boundary.distance_m, direct.distance_m);
  ASSERT_EQ(stage.boundary_pixels.size(), direct.points.size());
  ASSERT_GT(direct.points.size(), 300u);
  for (const Eigen::Vector2d& p : stage.boundary_pixels) {
    ASSERT_TRUE(p.allFinite());
    const cv::Point q(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    EXPECT_LT((p - Eigen::Vector2d(q.x, q.y)).norm(), 1e-3);  // back onto the pixel it came from
    EXPECT_EQ(stage.edges.at<unsigned char>(q), 255) << q;
  }
  // The side walls' feet: 0.9 m (bins 90 deg either side of forward).
  const int bins = static_cast<int>(direct.distance_m.size());
  for (double az_deg : {-90.0, 90.0}) {
    const int i = static_cast<int>((az_deg + 180.0) / 360.0 * bins);
    EXPECT_NEAR(direct.distance_m[i], 0.9, 0.05) << az_deg;
  }
  EXPECT_EQ(cv::countNonZero(stage.edges & ~stage.valid), 0);
}

TEST_F(InspectTest, MissingImageIsAnInputErrorAndWritesNothing) {
  const Result r = run({"inspect", "--image", path("nope.png"), "--out", path("o.png")});
  expect_one_line_error(r, "nope.png");
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(InspectTest, CorruptImageIsAnInputErrorAndWritesNothing) {
  const std::string bad = write("bad.png", "not a png at all\n");
  const Result r = run({"inspect", "--image", bad, "--out", path("o.png")});
  expect_one_line_error(r, "bad.png: not a PNG file");
  EXPECT_FALSE(fs::exists(path("o.png")));
}

TEST_F(InspectTest, ImageOfAnotherSizeIsAnInputErrorAndWritesNothing) {
  const std::string small = path("small.png");
  ASSERT_TRUE(cv::imwrite(small, cv::Mat(60, 80, CV_8UC1, cv::Scalar(100))));
  const Result r = run({"inspect", "--image", small, "--out", path("o.png")});
  expect_one_line_error(r, "the image is 80x60, the calibration's camera 800x800");
  EXPECT_FALSE(fs::exists(path("o.png")));
}

TEST_F(InspectTest, BadOptionsAreInputErrors) {
  const std::string image = render_corridor();
  expect_one_line_error(run({"inspect", "--image", image, "--out", path("o.jpg")}), "--out");
  expect_one_line_error(
      run({"inspect", "--image", image, "--out", path("o.png"), "--mount-height", "-1"}),
      "--mount-height");
  expect_one_line_error(
      run({"inspect", "--image", image, "--out", path("o.png"), "--max-width", "10"}),
      "--max-width");
  expect_one_line_error(run({"inspect", "--out", path("o.png")}), "--image");
  expect_one_line_error(run({"inspect", "--image", image}), "--out");
  expect_one_line_error(run({"inspect", "--image", image, "--out", path("missing_dir/o.png")}),
                        "o.png");
  EXPECT_EQ(files_in_dir(), 1u);  // only the rendered image
}

// A real hyperboloid-mirror still (zaragoza-hypercat _02, the near-upright one) with the
// approximate calibration of tests/data/zaragoza and the image's own mask. The committed YAML
// has an annulus and no mask; here the annulus is left out, so the valid region is the mask's.
class RealHypercatTest : public InspectTest {
 protected:
  void SetUp() override {
    InspectTest::SetUp();
    image_ = testing::realdata_path("zaragoza-hypercat/hypercat_1280x1024_02.jpg");
    mask_ = testing::realdata_path("zaragoza-hypercat/hypercat_1280x1024_02.mask.pbm");
    std::ifstream in(std::string(OMNINAV_SOURCE_DIR) +
                     "/tests/data/zaragoza/hypercat_1280x1024.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    ASSERT_NE(yaml.find("\nvalid_radius_px: "), std::string::npos);
    yaml = std::regex_replace(yaml, std::regex("\nvalid_radius_px: [^\n]*"), "");
    yaml += "mask: " + mask_ + "\nmask_usable: black\n";
    calib_file_ = write("hypercat.yaml", yaml);
  }
  std::string image_, mask_, calib_file_;
};

TEST_F(RealHypercatTest, ValidRegionIsTheMaskRingAndEdgesStayInIt) {
  const Calibration calib = load_calibration(calib_file_);
  const cv::Mat image = cv::imread(image_, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const report::ImageStage stage = report::run_image_stage(image, calib);
  const cv::Mat ring = cv::imread(mask_, cv::IMREAD_GRAYSCALE) <= 127;  // black = usable
  EXPECT_EQ(cv::countNonZero(stage.valid != ring), 0);
  EXPECT_GT(stage.valid_pixels, 1000000);
  EXPECT_GT(stage.edge_pixels, 20000);
  EXPECT_EQ(cv::countNonZero(stage.edges & ~stage.valid), 0);
  // Not next to the ring's edges either: the inner one is the camera's own reflection.
  EXPECT_EQ(cv::countNonZero(stage.edges & ~calib.camera.valid_mask(5.0)), 0);
  // The floor ends at an edge in nearly every direction (walls, the holder, floor reflections),
  // and each boundary point is an edge pixel drawn.
  EXPECT_GE(360 - stage.floor_boundary.unseen_bins(), 340);
  for (const Eigen::Vector2d& p : stage.boundary_pixels) {
    ASSERT_TRUE(p.allFinite());
    EXPECT_EQ(stage.edges.at<unsigned char>(static_cast<int>(std::lround(p.y())),
                                            static_cast<int>(std::lround(p.x()))),
              255);
  }
}

TEST_F(RealHypercatTest, CommandWritesTheOverlay) {
  const std::string out = path("hypercat_02.png");
  const Result r =
      run({"inspect", "--image", image_, "--calib", calib_file_, "--out", out, "--max-width", "900",
           "--set", "pipeline.floor_boundary.reflections.enabled=true"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Summary s = parse_summary(r.out);
  EXPECT_GE(s.seen, 340);
  EXPECT_EQ(s.bins, 360);
  EXPECT_GT(s.median_m, 0.5);  // the white wall's foot is about 3 m away at the assumed 1 m height
  EXPECT_LT(s.median_m, 5.0);
  // The floor is polished: the mirror images of edges standing on the walls' feet are found.
  EXPECT_GT(s.reflections, 100);
  const cv::Mat drawing = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(drawing.empty());
  EXPECT_LE(drawing.cols, 900);
  EXPECT_GT(drawing.cols, 850);
}

TEST_F(RealHypercatTest, CalibrationOfAnotherImageSizeIsRefused) {
  const Result r = run({"inspect", "--image", image_, "--out", path("o.png")});  // default: 800x800
  expect_one_line_error(r, "the image is 1280x1024, the calibration's camera 800x800");
  EXPECT_FALSE(fs::exists(path("o.png")));
}

}  // namespace
}  // namespace omninav
