// Seed bags of the fuzz driver's `bag` target (fuzz_inputs.cc, built as fuzz_bags), written with
// the rosbag API: compiled as C++17, as every target including ROS 1 messages.
#include "bag_seeds.h"

#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

namespace omninav::fuzz {
namespace {

constexpr double kStart = 1700000000.0;

nav_msgs::Odometry odometry_at(double t) {
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(kStart + t);
  msg.header.frame_id = "odom";
  msg.child_frame_id = "base_link";
  msg.pose.pose.position.x = 0.25 * t;
  msg.pose.pose.orientation.z = std::sin(0.05 * t);
  msg.pose.pose.orientation.w = std::cos(0.05 * t);
  return msg;
}

// A small grey image that changes with k (the fuzz camera's size).
cv::Mat grey_image(int size, int k) {
  cv::Mat grey(size, size, CV_8UC1);
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c)
      grey.at<uchar>(r, c) = static_cast<uchar>((r * 7 + c * 3 + k) % 256);
  }
  return grey;
}

sensor_msgs::Image raw(const cv::Mat& grey, double t, const std::string& encoding) {
  sensor_msgs::Image msg;
  msg.header.stamp = ros::Time(kStart + t);
  msg.header.frame_id = "camera";
  msg.height = static_cast<uint32_t>(grey.rows);
  msg.width = static_cast<uint32_t>(grey.cols);
  msg.encoding = encoding;
  const int channels = encoding == "bgr8" ? 3 : 1;
  const int depth = encoding == "mono16" ? 2 : 1;
  msg.step = static_cast<uint32_t>(grey.cols * channels * depth);
  msg.data.resize(static_cast<size_t>(msg.step) * grey.rows);
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      for (int ch = 0; ch < channels * depth; ++ch)
        msg.data[static_cast<size_t>(r) * msg.step + c * channels * depth + ch] =
            grey.at<uchar>(r, c);
    }
  }
  return msg;
}

sensor_msgs::CompressedImage compressed(const cv::Mat& grey, double t, const std::string& format) {
  sensor_msgs::CompressedImage msg;
  msg.header.stamp = ros::Time(kStart + t);
  msg.format = format;
  cv::imencode(format == "jpeg" ? ".jpg" : ".png", grey, msg.data);
  return msg;
}

std::string bytes_of(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::vector<std::string> bag_seeds(int image_size) {
  ros::Time::init();
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("omninav_fuzz_bag_seed_" + std::to_string(::getpid()) + ".bag");
  std::vector<std::string> seeds;
  // Raw images in three encodings, PNG and JPEG ones; with odometry, and one without.
  for (const std::string kind : {"mono8", "bgr8", "mono16", "png", "jpeg"}) {
    {
      rosbag::Bag bag(file.string(), rosbag::bagmode::Write);
      {
        for (int k = 0; k <= 40; ++k)
          bag.write("/odom", ros::Time(kStart + 0.1 * k), odometry_at(0.1 * k));
      }
      for (int k = 0; k < 6; ++k) {
        const double t = 0.5 + 0.5 * k;
        const cv::Mat grey = grey_image(image_size, k);
        if (kind == "png" || kind == "jpeg") {
          bag.write("/camera/image_raw/compressed", ros::Time(kStart + t),
                    compressed(grey, t, kind));
        } else {
          bag.write("/camera/image_raw", ros::Time(kStart + t), raw(grey, t, kind));
        }
      }
    }
    seeds.push_back(bytes_of(file));
  }
  std::filesystem::remove(file);
  return seeds;
}

}  // namespace omninav::fuzz
