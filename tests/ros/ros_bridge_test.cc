#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "ros_bridge/messages.h"

namespace omninav::ros_bridge {
namespace {

cv::Mat gradient() {
  cv::Mat grey(6, 8, CV_8UC1);
  for (int r = 0; r < grey.rows; ++r)
    for (int c = 0; c < grey.cols; ++c) grey.at<unsigned char>(r, c) = 20 * r + 10 * c;
  return grey;
}

sensor_msgs::Image raw(const cv::Mat& m, const std::string& encoding) {
  sensor_msgs::Image msg;
  msg.height = m.rows, msg.width = m.cols, msg.encoding = encoding;
  msg.step = static_cast<uint32_t>(m.cols * m.elemSize());
  msg.data.assign(m.datastart, m.dataend);
  return msg;
}

TEST(RosBridge, GreyFromMonoAndColourEncodings) {
  const cv::Mat grey = gradient();
  EXPECT_EQ(cv::norm(grey_image(raw(grey, "mono8"), "cam"), grey, cv::NORM_INF), 0.0);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_LE(cv::norm(grey_image(raw(bgr, "bgr8"), "cam"), grey, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::norm(grey_image(raw(bgr, "rgb8"), "cam"), grey, cv::NORM_INF), 1.0);
  cv::Mat wide;
  grey.convertTo(wide, CV_16UC1, 257.0);  // full 16-bit range
  EXPECT_LE(cv::norm(grey_image(raw(wide, "mono16"), "cam"), grey, cv::NORM_INF), 1.0);
}

// A big-endian 16-bit image (the reliability case D04: an OpenCV assertion, exit 3) converts as
// its little-endian twin does.
TEST(RosBridge, BigEndianMono16ConvertsLikeLittleEndian) {
  const cv::Mat grey = gradient();
  cv::Mat wide;
  grey.convertTo(wide, CV_16UC1, 257.0);
  sensor_msgs::Image big = raw(wide, "mono16");
  for (size_t i = 0; i + 1 < big.data.size(); i += 2) std::swap(big.data[i], big.data[i + 1]);
  big.is_bigendian = 1;
  EXPECT_LE(cv::norm(grey_image(big, "cam"), grey, cv::NORM_INF), 1.0);
  EXPECT_EQ(cv::norm(grey_image(big, "cam"), grey_image(raw(wide, "mono16"), "cam"), cv::NORM_INF),
            0.0);
}

TEST(RosBridge, GreyFromCompressedPngAndJpeg) {
  const cv::Mat grey = gradient();
  sensor_msgs::CompressedImage msg;
  msg.format = "png";
  cv::imencode(".png", grey, msg.data);
  EXPECT_EQ(cv::norm(grey_image(msg, "cam/compressed"), grey, cv::NORM_INF), 0.0);
  msg.format = "jpeg";
  cv::imencode(".jpg", grey, msg.data, {cv::IMWRITE_JPEG_QUALITY, 100});
  EXPECT_LE(cv::norm(grey_image(msg, "cam/compressed"), grey, cv::NORM_INF), 3.0);
}

TEST(RosBridge, AnUnconvertibleImageNamesTheTopic) {
  sensor_msgs::Image msg = raw(gradient(), "mono8");
  msg.encoding = "32FC3";
  try {
    grey_image(msg, "/robot/camera");
    FAIL() << "converted a 32FC3 image of the wrong size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/robot/camera"), std::string::npos) << e.what();
  }
  sensor_msgs::CompressedImage bad;
  bad.format = "png";
  bad.data = {1, 2, 3};
  EXPECT_THROW(grey_image(bad, "/robot/camera/compressed"), InputError);
}

TEST(RosBridge, MonoImageMessageRoundTrip) {
  const cv::Mat grey = gradient();
  const sensor_msgs::Image msg = image_message(grey, ros::Time(12.5), "camera");
  EXPECT_EQ(msg.encoding, "mono8");
  EXPECT_EQ(msg.header.frame_id, "camera");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 12.5);
  EXPECT_EQ(cv::norm(grey_image(msg, "cam"), grey, cv::NORM_INF), 0.0);
}

TEST(RosBridge, OdometryAndTransformsCarryThePlanarPose) {
  for (double yaw : {0.0, 1.0, -2.5, 3.1}) {
    EXPECT_NEAR(yaw_of(yaw_quaternion(yaw)), yaw, 1e-12);
  }
  Pose2 p;
  p.position_m = {1.25, -0.5};
  p.heading_rad = 2.0;
  const nav_msgs::Odometry odom = odometry_message(p, 0.3, -0.1, ros::Time(3.0), "odom", "base");
  const Pose2 q = planar_pose(odom);
  EXPECT_NEAR((q.position_m - p.position_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(q.heading_rad, 2.0, 1e-12);
  EXPECT_EQ(odom.child_frame_id, "base");
  EXPECT_DOUBLE_EQ(odom.twist.twist.linear.x, 0.3);
  const auto t = transform_message(p, ros::Time(3.0), "map", "odom");
  EXPECT_EQ(t.header.frame_id, "map");
  EXPECT_EQ(t.child_frame_id, "odom");
  EXPECT_NEAR(yaw_of(t.transform.rotation), 2.0, 1e-12);
}

TEST(RosBridge, PointCloudHoldsThePoints) {
  const std::vector<Eigen::Vector3d> points = {{1, 2, 3}, {-0.5, 0.25, 0.0}, {4, 5, 6}};
  const sensor_msgs::PointCloud2 cloud = point_cloud(points, ros::Time(1.0), "map");
  EXPECT_EQ(cloud.width * cloud.height, 3u);
  EXPECT_EQ(cloud.header.frame_id, "map");
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (const Eigen::Vector3d& p : points) {
    EXPECT_FLOAT_EQ(*x, p.x());
    EXPECT_FLOAT_EQ(*y, p.y());
    EXPECT_FLOAT_EQ(*z, p.z());
    ++x, ++y, ++z;
  }
}

// The occupancy grid as RViz reads it: row-major from the origin cell, free 0, occupied 100,
// unknown -1, the origin the grid's lowest cell corner.
TEST(RosBridge, OccupancyGridMessageHoldsTheGrid) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  e.free_ray({0.0, 0.0}, {1.0, 0.0});
  e.occupied({1.0, 0.0});
  grid.add(e);
  const nav_msgs::OccupancyGrid msg = occupancy_grid_message(grid, ros::Time(5.0), "map");
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.05f);
  ASSERT_EQ(msg.info.width, static_cast<uint32_t>(grid.size().x()));
  ASSERT_EQ(msg.info.height, static_cast<uint32_t>(grid.size().y()));
  ASSERT_EQ(msg.data.size(), static_cast<size_t>(msg.info.width) * msg.info.height);
  const auto at = [&](double x, double y) {
    const int col = static_cast<int>(std::floor((x - msg.info.origin.position.x) / 0.05));
    const int row = static_cast<int>(std::floor((y - msg.info.origin.position.y) / 0.05));
    return msg.data[static_cast<size_t>(row) * msg.info.width + col];
  };
  EXPECT_EQ(at(1.01, 0.01), 100);
  EXPECT_EQ(at(0.51, 0.01), 0);
  EXPECT_EQ(at(0.51, 1.01), -1);
}

}  // namespace
}  // namespace omninav::ros_bridge
