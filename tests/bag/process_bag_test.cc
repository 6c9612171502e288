// `omninav process --bag`, driven through the CLI's code in-process, on bags written here with the
// rosbag API (no ROS master): a rendered leg of the simulator inside a recorded drive (standing,
// driving, standing, turning in place), whose result must match processing the same images from
// a folder; and the bad inputs, each a one-line error with exit status 2 and no output.
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "app/cli.h"
#include "support/rendered_leg.h"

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

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

constexpr double kStart = 1700000000.0;  // the drive's first stamp (a bag's stamps are epoch times)
constexpr double kSpeed = 0.25;          // m/s
constexpr const char* kRaw = "/camera/image_raw";
constexpr const char* kCompressed = "/camera/image_raw/compressed";

// The drive: standing 1 s, 1.25 m straight ahead in 5 s, standing 1 s, a 90 deg turn in place in
// 3 s, standing 0.5 s, 1.25 m ahead in 5 s again, standing 1 s. Odometry at 50 Hz; each leg's
// 10 images at equal spacing while driving (the first on driving off, the last on arriving), and
// copies taken standing before and after the legs and during the turn, which must not join them.
// Both legs show the same rendered images: they must both give the folder's result.
struct Drive {
  std::vector<double> odometry_s;
  std::vector<double> image_s;
  std::vector<int> image_of;  // which rendered image each capture shows
};

Drive the_drive() {
  Drive d;
  for (int k = 0; k <= 825; ++k) d.odometry_s.push_back(0.02 * k);
  const auto capture = [&](double t, int image) {
    d.image_s.push_back(t);
    d.image_of.push_back(image);
  };
  capture(0.5, 0);
  for (int k = 0; k < 10; ++k) capture(1.0 + 5.0 * k / 9, k);
  for (double t : {6.5, 8.0, 9.0}) capture(t, 9);
  for (int k = 0; k < 10; ++k) capture(10.5 + 5.0 * k / 9, k);
  capture(16.0, 9);
  return d;
}

nav_msgs::Odometry odometry_at(double t) {
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(kStart + t);
  msg.header.frame_id = "odom";
  msg.child_frame_id = "base_link";
  const double yaw = M_PI / 2 * std::clamp((t - 7.0) / 3.0, 0.0, 1.0);
  msg.pose.pose.position.x = 2.0 + kSpeed * std::clamp(t - 1.0, 0.0, 5.0);
  msg.pose.pose.position.y = -1.0 + kSpeed * std::clamp(t - 10.5, 0.0, 5.0);
  msg.pose.pose.orientation.z = std::sin(yaw / 2);
  msg.pose.pose.orientation.w = std::cos(yaw / 2);
  return msg;
}

sensor_msgs::Image raw_image(const cv::Mat& grey, double t, const std::string& encoding) {
  cv::Mat image = grey;
  if (encoding == "bgr8") cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  std_msgs::Header header;
  header.stamp = ros::Time(t);
  header.frame_id = "camera";
  return *cv_bridge::CvImage(header, encoding, image).toImageMsg();
}

sensor_msgs::CompressedImage png_image(const cv::Mat& grey, double t) {
  sensor_msgs::CompressedImage msg;
  msg.header.stamp = ros::Time(t);
  msg.format = "png";
  cv::imencode(".png", grey, msg.data);
  return msg;
}

// The drive on two image topics (raw bgr8, PNG) with odometry, `images` its leg, in dir/drive.bag;
// the leg alone (mono8) without odometry in dir/bare.bag.
void write_bags(const fs::path& dir, const std::vector<cv::Mat>& images) {
  const Drive d = the_drive();
  rosbag::Bag bag((dir / "drive.bag").string(), rosbag::bagmode::Write);
  for (double t : d.odometry_s) bag.write("/odom", ros::Time(kStart + t), odometry_at(t));
  for (size_t i = 0; i < d.image_s.size(); ++i) {
    const double t = kStart + d.image_s[i];
    const cv::Mat& grey = images[d.image_of[i]];
    // Recorded a little after capture: the stamp is the header's.
    bag.write(kRaw, ros::Time(t + 0.03), raw_image(grey, t, "bgr8"));
    bag.write(kCompressed, ros::Time(t + 0.05), png_image(grey, t));
  }
  bag.close();
  rosbag::Bag bare((dir / "bare.bag").string(), rosbag::bagmode::Write);
  for (size_t k = 0; k < images.size(); ++k) {
    const double t = kStart + 0.2 * k;
    bare.write(kRaw, ros::Time(t), raw_image(images[k], t, "mono8"));
  }
}

// A fresh directory per test process (ctest runs each test in its own, in parallel).
fs::path make_test_dir(const std::string& suite) {
  ros::Time::init();
  const fs::path dir =
      fs::temp_directory_path() / ("omninav_" + suite + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void expect_one_line_error(const Result& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("omninav: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << "'" << needle << "' in: " << r.err;
}

// A rendered leg of the simulator (corridor, 10 images over 1.25 m) in the drive, and in a folder.
class ProcessBagTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_test_dir("process_bag_test"));
    fs::create_directories(*dir_ / "leg");
    const testing::RenderedLeg leg = testing::render_leg(testing::corridor_leg(0.1, 6.0, 90.0));
    for (size_t k = 0; k < leg.images.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", k);
      cv::imwrite((*dir_ / "leg" / name).string(), leg.images[k]);
    }
    write_bags(*dir_, leg.images);
    folder_ = new Result(run({"process", "--images", (*dir_ / "leg").string(), "--distance", "1.25",
                              "--out", (*dir_ / "folder").string()}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete folder_;
  }
  static fs::path bag_path() { return *dir_ / "drive.bag"; }

  // The leg processed from the bag must be the leg processed from the folder: the same images,
  // the same odometry, so the same motion (every pose within 1e-9) and the same decision.
  static void expect_same_as_folder(const fs::path& leg_dir) {
    ASSERT_EQ(folder_->status, 0) << folder_->err;
    const nlohmann::json a = read_json(*dir_ / "folder" / "motion.json");
    const nlohmann::json b = read_json(leg_dir / "motion.json");
    EXPECT_EQ(b["status"], a["status"]);
    EXPECT_EQ(b["scale"], "metric");
    ASSERT_EQ(b["frames"].size(), a["frames"].size());
    for (size_t k = 0; k < a["frames"].size(); ++k) {
      const nlohmann::json& fa = a["frames"][k];
      const nlohmann::json& fb = b["frames"][k];
      EXPECT_EQ(fb["status"], fa["status"]) << "frame " << k;
      ASSERT_FALSE(fa["t"].is_null());
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(fb["t"][i], fa["t"][i], 1e-9) << "frame " << k;
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(fb["R"][i], fa["R"][i], 1e-9) << "frame " << k;
    }
    const nlohmann::json da = read_json(*dir_ / "folder" / "decision.json");
    const nlohmann::json db = read_json(leg_dir / "decision.json");
    EXPECT_EQ(db["status"], da["status"]);
    EXPECT_NEAR(db["heading_change_deg"], da["heading_change_deg"], 1e-9);
    EXPECT_TRUE(fs::exists(leg_dir / "edges.ply"));
    EXPECT_TRUE(fs::exists(leg_dir / "planes.ply"));
  }

  static fs::path* dir_;
  static Result* folder_;
};
fs::path* ProcessBagTest::dir_ = nullptr;
Result* ProcessBagTest::folder_ = nullptr;

TEST_F(ProcessBagTest, DriveGivesTheLegsAsTheFolderDoes) {
  for (const std::string topic : {kRaw, kCompressed}) {
    SCOPED_TRACE(topic);
    const fs::path out = *dir_ / ("out" + std::to_string(topic.size()));
    // A previous run's leg beyond this run's is removed.
    fs::create_directories(out / "leg_004");
    std::ofstream(out / "leg_004" / "motion.json") << "{}";
    const Result r = run(
        {"process", "--bag", bag_path().string(), "--image-topic", topic, "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("process: leg 2/2: 10 images, 1.25 m, motion ok"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out / "leg_004"));

    const nlohmann::json summary = read_json(out / "summary.json");
    EXPECT_EQ(summary["image_topic"], topic);
    EXPECT_EQ(summary["odometry_topic"], "/odom");
    EXPECT_EQ(summary["images"], 25);
    EXPECT_EQ(summary["split"]["by"], "odometry");
    ASSERT_EQ(summary["legs"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const nlohmann::json& leg = summary["legs"][i];
      const std::string dir = i == 0 ? "leg_000" : "leg_001";
      const double first_s = kStart + (i == 0 ? 1.0 : 10.5);
      EXPECT_EQ(leg["index"], i);
      EXPECT_EQ(leg["dir"], dir);
      EXPECT_EQ(leg["images"], 10);
      EXPECT_NEAR(leg["first_stamp_s"].get<double>(), first_s, 1e-6);
      EXPECT_NEAR(leg["last_stamp_s"].get<double>(), first_s + 5.0, 1e-6);
      EXPECT_NEAR(leg["odometry_m"].get<double>(), 1.25, 1e-9);
      EXPECT_EQ(leg["motion_status"], "ok");
      const nlohmann::json motion = read_json(out / dir / "motion.json");
      EXPECT_EQ(motion["first_stamp_s"], leg["first_stamp_s"]);
      EXPECT_EQ(motion["last_stamp_s"], leg["last_stamp_s"]);
      EXPECT_EQ(motion["frames"][0]["image"],
                i == 0 ? "1700000001.000000000" : "1700000010.500000000");
      EXPECT_EQ(leg["decision_status"], read_json(out / dir / "decision.json")["status"]);
      expect_same_as_folder(out / dir);
    }
  }
}

TEST_F(ProcessBagTest, WithoutOdometryLegsAreCutByFrameCount) {
  const fs::path out = *dir_ / "bare_out";
  const Result r = run({"process", "--bag", (*dir_ / "bare.bag").string(), "--frames-per-leg", "10",
                        "--distance", "1.25", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary["odometry_topic"].is_null());
  EXPECT_EQ(summary["split"]["by"], "frames");
  ASSERT_EQ(summary["legs"].size(), 1u);
  EXPECT_NEAR(summary["legs"][0]["odometry_m"].get<double>(), 1.25, 1e-12);
  expect_same_as_folder(out / "leg_000");
}

// Bad input, on a drive whose images are plain patterns of the calibration's size: nothing gets as
// far as the pipeline.
class BadBagTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_test_dir("bad_bag_test"));
    images_ = new std::vector<cv::Mat>;
    for (int k = 0; k < 10; ++k) {
      cv::Mat image(800, 800, CV_8U);
      for (int r = 0; r < image.rows; ++r)
        for (int c = 0; c < image.cols; ++c) image.at<uchar>(r, c) = (r + c + 9 * k) % 256;
      images_->push_back(image);
    }
    write_bags(*dir_, *images_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete images_;
  }
  static fs::path bag_path() { return *dir_ / "drive.bag"; }

  static fs::path* dir_;
  static std::vector<cv::Mat>* images_;
};
fs::path* BadBagTest::dir_ = nullptr;
std::vector<cv::Mat>* BadBagTest::images_ = nullptr;

TEST_F(BadBagTest, BadInputIsOneLineNamingItAndWritesNothing) {
  const std::string bag = bag_path().string();
  const fs::path out = *dir_ / "bad_out";
  const std::string o = out.string();
  expect_one_line_error(run({"process", "--bag", (*dir_ / "nowhere.bag").string(), "--out", o}),
                        {"nowhere.bag", "--bag", "not a file"});
  // Not a bag, and a bag cut short.
  std::ofstream(*dir_ / "text.bag") << "not a bag\n";
  expect_one_line_error(run({"process", "--bag", (*dir_ / "text.bag").string(), "--out", o}),
                        {"text.bag", "not a readable ROS 1 bag"});
  fs::copy_file(bag, *dir_ / "cut.bag");
  fs::resize_file(*dir_ / "cut.bag", fs::file_size(bag) / 2);
  expect_one_line_error(run({"process", "--bag", (*dir_ / "cut.bag").string(), "--out", o}),
                        {"cut.bag"});
  // Two image topics and none chosen; topics not in the bag or of the wrong type.
  expect_one_line_error(run({"process", "--bag", bag, "--out", o}),
                        {"drive.bag", "--image-topic", kRaw, kCompressed, "choose one"});
  expect_one_line_error(run({"process", "--bag", bag, "--image-topic", "/nope", "--out", o}),
                        {"drive.bag", "--image-topic", "no topic '/nope'", kRaw});
  expect_one_line_error(run({"process", "--bag", bag, "--image-topic", "/odom", "--out", o}),
                        {"--image-topic", "nav_msgs/Odometry"});
  expect_one_line_error(
      run({"process", "--bag", bag, "--image-topic", kRaw, "--odom-topic", "/nope", "--out", o}),
      {"drive.bag", "--odom-topic", "no topic '/nope'", "/odom"});
  // Images of another size than the calibration's.
  expect_one_line_error(run({"process", "--bag", bag, "--image-topic", kCompressed, "--calib",
                             "mei_640x480", "--out", o}),
                        {"drive.bag", kCompressed, "800x800", "640x480"});
  expect_one_line_error(
      run({"process", "--bag", bag, "--image-topic", kRaw, "--calib", "mei_640x480", "--out", o}),
      {"drive.bag", kRaw, "800x800", "640x480"});
  // No odometry and no frame count; a frame count or a distance where odometry cuts the legs.
  const std::string bare = (*dir_ / "bare.bag").string();
  expect_one_line_error(run({"process", "--bag", bare, "--out", o}),
                        {"bare.bag", "--frames-per-leg", "no nav_msgs/Odometry"});
  expect_one_line_error(
      run({"process", "--bag", bag, "--image-topic", kRaw, "--distance", "1", "--out", o}),
      {"--distance"});
  expect_one_line_error(run({"process", "--bag", bare, "--frames-per-leg", "1", "--out", o}),
                        {"--frames-per-leg"});
  expect_one_line_error(
      run({"process", "--bag", bag, "--image-topic", kRaw, "--leg-length", "-1", "--out", o}),
      {"--leg-length"});
  // No legs: the robot only turns.
  {
    rosbag::Bag turning((*dir_ / "turning.bag").string(), rosbag::bagmode::Write);
    const Drive d = the_drive();
    for (double t : d.odometry_s) {
      if (t >= 7.0 && t <= 10.0) turning.write("/odom", ros::Time(kStart + t), odometry_at(t));
    }
    for (double t : {7.5, 8.5, 9.5}) {
      turning.write(kRaw, ros::Time(kStart + t), raw_image((*images_)[0], kStart + t, "mono8"));
    }
  }
  expect_one_line_error(run({"process", "--bag", (*dir_ / "turning.bag").string(), "--out", o}),
                        {"turning.bag", "no legs found"});
  // Odometry whose orientation was never set: no heading.
  {
    rosbag::Bag unset((*dir_ / "unset.bag").string(), rosbag::bagmode::Write);
    nav_msgs::Odometry msg = odometry_at(2.0);
    msg.pose.pose.orientation.w = 0.0;
    unset.write("/odom", ros::Time(kStart + 2.0), msg);
    unset.write(kRaw, ros::Time(kStart + 2.0), raw_image((*images_)[0], kStart + 2.0, "mono8"));
  }
  expect_one_line_error(run({"process", "--bag", (*dir_ / "unset.bag").string(), "--out", o}),
                        {"unset.bag", "/odom", "stamp 1700000002.000000000", "orientation"});
  // Odometry 5e299 m from its origin (the reliability case D16: a 2.5e300 m leg was processed).
  {
    rosbag::Bag far((*dir_ / "far.bag").string(), rosbag::bagmode::Write);
    nav_msgs::Odometry msg = odometry_at(2.0);
    msg.pose.pose.position.y = 5e299;
    far.write("/odom", ros::Time(kStart + 2.0), msg);
    far.write(kRaw, ros::Time(kStart + 2.0), raw_image((*images_)[0], kStart + 2.0, "mono8"));
  }
  expect_one_line_error(run({"process", "--bag", (*dir_ / "far.bag").string(), "--out", o}),
                        {"far.bag", "/odom", "5e+299", "beyond 1e+06 m of the origin"});
  EXPECT_FALSE(fs::exists(out));
}

// The drive on the compressed topic with image `broken` replaced by `image`.
fs::path drive_with(const fs::path& file, size_t broken, const cv::Mat& image,
                    const std::vector<cv::Mat>& images, size_t keep_bytes = 0) {
  rosbag::Bag writer(file.string(), rosbag::bagmode::Write);
  const Drive d = the_drive();
  for (double t : d.odometry_s) writer.write("/odom", ros::Time(kStart + t), odometry_at(t));
  for (size_t i = 0; i < d.image_s.size(); ++i) {
    const double t = kStart + d.image_s[i];
    sensor_msgs::CompressedImage msg = png_image(i == broken ? image : images[d.image_of[i]], t);
    if (i == broken && keep_bytes > 0) msg.data.resize(keep_bytes);
    writer.write(kCompressed, ros::Time(t), msg);
  }
  return file;
}

// A damaged compressed image is found before any work.
// A bag whose connection headers have lost their '=' signs: rosbag's own "Received an invalid
// TCPROS header" (console_bridge, on the process's stderr) no longer precedes omninav's line.
TEST_F(BadBagTest, DamagedConnectionHeaderIsOneLineAndRosbagStaysQuiet) {
  std::ifstream in(bag_path(), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int broken = 0;
  for (const std::string key : {"md5sum=", "type=", "message_definition=", "callerid="}) {
    for (size_t at = bytes.find(key); at != std::string::npos; at = bytes.find(key, at + 1)) {
      bytes[at + key.size() - 1] = 'X';
      ++broken;
    }
  }
  ASSERT_GT(broken, 4);
  const fs::path bad = *dir_ / "headers.bag";
  std::ofstream(bad, std::ios::binary) << bytes;
  ::testing::internal::CaptureStderr();
  const Result r = run({"process", "--bag", bad.string(), "--image-topic", kRaw, "--out",
                        (*dir_ / "headers_out").string()});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  expect_one_line_error(r, {"headers.bag", "not a readable ROS 1 bag"});
}

// A record whose sizes point past its chunk (found by the fuzz target `fuzz_bag`): rosbag read past
// its buffer in Bag::instantiateBuffer and the process died of SIGSEGV. Now the messages are read
// in a child process first, and its death is the bag's one-line error.
TEST_F(BadBagTest, RecordPastItsChunkIsAnErrorNotACrash) {
  const std::string hostile = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/hostile/";
  const fs::path out = *dir_ / "past_out";
  ::testing::internal::CaptureStderr();
  const Result r = run({"process", "--bag", hostile + "odometry_record_past_its_chunk.bag",
                        "--calib", hostile + "tiny.yaml", "--out", out.string()});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  expect_one_line_error(
      r, {"odometry_record_past_its_chunk.bag", "damaged ROS 1 bag", "crashed the bag reader"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BadBagTest, DamagedCompressedImageIsFoundFirst) {
  const fs::path bag = drive_with(*dir_ / "truncated.bag", 6, (*images_)[5], (*images_), 1000);
  expect_one_line_error(
      run({"process", "--bag", bag.string(), "--out", (*dir_ / "t_out").string()}),
      {"truncated.bag", kCompressed, "image 6", "stamp 1700000003.", "truncated PNG"});
  EXPECT_FALSE(fs::exists(*dir_ / "t_out"));
}

// A run that fails half-way (a compressed image in the leg turns out to have another size when
// decoded) leaves an earlier run's output as it was, and no directory it made.
TEST_F(BadBagTest, FailedRunLeavesEarlierOutputAndNoDirectories) {
  const fs::path bag =
      drive_with(*dir_ / "odd_image.bag", 6, cv::Mat(480, 640, CV_8U, cv::Scalar(90)), (*images_));
  const fs::path kept = *dir_ / "kept";
  fs::create_directories(kept);
  std::ofstream(kept / "summary.json") << "earlier";
  const fs::path fresh = *dir_ / "fresh" / "out";
  for (const fs::path& out : {kept, fresh}) {
    const Result r = run({"process", "--bag", bag.string(), "--out", out.string()});
    EXPECT_EQ(r.status, 2);
    // Progress lines, then the error on the last line.
    const size_t last = r.err.rfind('\n', r.err.size() - 2) + 1;
    const std::string error = r.err.substr(last);
    EXPECT_EQ(error.rfind("omninav: error: ", 0), 0u) << r.err;
    for (const std::string needle : {"odd_image.bag", kCompressed, "image 6", "640x480"})
      EXPECT_NE(error.find(needle), std::string::npos) << needle << " in " << r.err;
  }
  std::ifstream in(kept / "summary.json");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "earlier");
  EXPECT_EQ(std::distance(fs::directory_iterator(kept), fs::directory_iterator()), 1);
  EXPECT_FALSE(fs::exists(*dir_ / "fresh"));
}

}  // namespace
}  // namespace omninav
