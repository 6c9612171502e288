#include "ros_bridge/messages.h"

#include <arpa/inet.h>
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace omninav::ros_bridge {

namespace {

// The message with its data in this machine's byte order: cv_bridge reads multi-byte pixels as
// they lie (a big-endian mono16 image came out garbled or as an OpenCV assertion).
sensor_msgs::Image native_byte_order(const sensor_msgs::Image& msg) {
  sensor_msgs::Image out = msg;
  const bool host_big = htons(1) == 1;
  if (static_cast<bool>(msg.is_bigendian) == host_big) return out;
  const int bytes = sensor_msgs::image_encodings::bitDepth(msg.encoding) / 8;
  if (bytes > 1) {
    for (size_t i = 0; i + bytes <= out.data.size(); i += bytes)
      std::reverse(out.data.begin() + i, out.data.begin() + i + bytes);
  }
  out.is_bigendian = host_big;
  return out;
}

}  // namespace

cv::Mat grey_image(const sensor_msgs::Image& msg, const std::string& topic) {
  cv::Mat grey;
  try {
    grey = cv_bridge::toCvCopy(native_byte_order(msg), sensor_msgs::image_encodings::MONO8)->image;
  } catch (const std::exception& e) {  // cv_bridge's and OpenCV's: the message's fault
    throw InputError(topic + ": cannot convert a '" + msg.encoding + "' image to grey (" +
                     e.what() + ")");
  }
  if (grey.type() != CV_8UC1) {
    throw InputError(topic + ": a '" + msg.encoding + "' image did not convert to 8-bit grey");
  }
  return grey;
}

cv::Mat grey_image(const sensor_msgs::CompressedImage& msg, const std::string& topic) {
  cv::Mat grey;
  if (!msg.data.empty()) grey = cv::imdecode(msg.data, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    throw InputError(topic + ": cannot decode a compressed image (format '" + msg.format + "')");
  }
  return grey;
}

sensor_msgs::Image image_message(const cv::Mat& grey, const ros::Time& stamp,
                                 const std::string& frame_id) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = frame_id;
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, sensor_msgs::image_encodings::MONO8, grey).toImageMsg(msg);
  return msg;
}

geometry_msgs::Quaternion yaw_quaternion(double yaw_rad) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw_rad);
  q.w = std::cos(0.5 * yaw_rad);
  return q;
}

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

Pose2 planar_pose(const nav_msgs::Odometry& msg) {
  Pose2 p;
  p.position_m = {msg.pose.pose.position.x, msg.pose.pose.position.y};
  p.heading_rad = yaw_of(msg.pose.pose.orientation);
  return p;
}

nav_msgs::Odometry odometry_message(const Pose2& odom_from_base, double forward_mps,
                                    double turn_rps, const ros::Time& stamp,
                                    const std::string& odom_frame, const std::string& base_frame) {
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = odom_frame;
  msg.child_frame_id = base_frame;
  msg.pose.pose.position.x = odom_from_base.position_m.x();
  msg.pose.pose.position.y = odom_from_base.position_m.y();
  msg.pose.pose.orientation = yaw_quaternion(odom_from_base.heading_rad);
  msg.twist.twist.linear.x = forward_mps;
  msg.twist.twist.angular.z = turn_rps;
  return msg;
}

geometry_msgs::TransformStamped transform_message(const Pose2& parent_from_child,
                                                  const ros::Time& stamp, const std::string& parent,
                                                  const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = parent_from_child.position_m.x();
  t.transform.translation.y = parent_from_child.position_m.y();
  t.transform.rotation = yaw_quaternion(parent_from_child.heading_rad);
  return t;
}

sensor_msgs::PointCloud2 point_cloud(const std::vector<Eigen::Vector3d>& points,
                                     const ros::Time& stamp, const std::string& frame_id) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = stamp;
  cloud.header.frame_id = frame_id;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (const Eigen::Vector3d& p : points) {
    *x = static_cast<float>(p.x());
    *y = static_cast<float>(p.y());
    *z = static_cast<float>(p.z());
    ++x, ++y, ++z;
  }
  return cloud;
}

nav_msgs::OccupancyGrid occupancy_grid_message(const OccupancyGrid& grid, const ros::Time& stamp,
                                               const std::string& frame_id) {
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(grid.cell_m());
  msg.info.width = static_cast<uint32_t>(grid.size().x());
  msg.info.height = static_cast<uint32_t>(grid.size().y());
  msg.info.origin.position.x = grid.min_cell().x() * grid.cell_m();
  msg.info.origin.position.y = grid.min_cell().y() * grid.cell_m();
  msg.info.origin.orientation = yaw_quaternion(0.0);
  msg.data.reserve(static_cast<size_t>(grid.size().x()) * grid.size().y());
  for (int y = 0; y < grid.size().y(); ++y) {
    for (int x = 0; x < grid.size().x(); ++x) {
      const CellState s = grid.state(grid.min_cell() + Eigen::Vector2i(x, y));
      msg.data.push_back(s == CellState::kFree ? 0 : s == CellState::kOccupied ? 100 : -1);
    }
  }
  return msg;
}

}  // namespace omninav::ros_bridge
