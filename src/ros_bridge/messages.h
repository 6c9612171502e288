#pragma once

#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "geometry/rigid3.h"
#include "navigation/occupancy_grid.h"

// Conversions between ROS 1 messages and omninav's types, shared by the navigator node and the
// simulator node. ROS frames are z up, x forward, as omninav's robot frame and map frame are.
namespace omninav::ros_bridge {

// The camera image as 8-bit grey (cv_bridge: mono8, mono16, bgr8, rgb8, bgra8, ...; compressed
// PNG/JPEG). Throws InputError naming the topic when the encoding cannot be converted.
cv::Mat grey_image(const sensor_msgs::Image& msg, const std::string& topic);
cv::Mat grey_image(const sensor_msgs::CompressedImage& msg, const std::string& topic);
// An 8-bit grey image as a mono8 message.
sensor_msgs::Image image_message(const cv::Mat& grey, const ros::Time& stamp,
                                 const std::string& frame_id);

geometry_msgs::Quaternion yaw_quaternion(double yaw_rad);
double yaw_of(const geometry_msgs::Quaternion& q);

// The planar pose of an odometry message: parent frame (odom) from child frame (base_link).
Pose2 planar_pose(const nav_msgs::Odometry& msg);
nav_msgs::Odometry odometry_message(const Pose2& odom_from_base, double forward_mps,
                                    double turn_rps, const ros::Time& stamp,
                                    const std::string& odom_frame, const std::string& base_frame);
geometry_msgs::TransformStamped transform_message(const Pose2& parent_from_child,
                                                  const ros::Time& stamp, const std::string& parent,
                                                  const std::string& child);

// Points as an unorganised PointCloud2 of float32 x, y, z (RViz, rosbag, pcl).
sensor_msgs::PointCloud2 point_cloud(const std::vector<Eigen::Vector3d>& points,
                                     const ros::Time& stamp, const std::string& frame_id);

// The occupancy grid as nav_msgs/OccupancyGrid (map_server's and RViz's map): row-major from
// the grid's lowest cell (the origin pose, yaw 0), free 0, occupied 100, unknown -1.
nav_msgs::OccupancyGrid occupancy_grid_message(const OccupancyGrid& grid, const ros::Time& stamp,
                                               const std::string& frame_id);

}  // namespace omninav::ros_bridge
