#pragma once

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <string>

#include "navigator/navigator.h"

namespace omninav::ros_nav {

struct FrameNames {
  std::string map = "map", odom = "odom", base = "base_link";
};

// What one Navigator::step did, as the navigator saw it, for the stop topic: the record and the
// estimates and odometry around the step (the judge of a simulated run reads them).
struct StepReport {
  StopRecord stop;
  Pose2 estimate_before, estimate_after;  // map frame
  double odometry_rotation_before_rad = 0.0, odometry_rotation_after_rad = 0.0;
  ros::Time begin, end;
};

// The stop topic's JSON: {"stop": stop_record_json, "estimate_before", "estimate_after",
// "odometry_rotation_before_deg", "odometry_rotation_after_deg", "begin_s", "end_s"}.
std::string step_report_json(const StepReport& report);

// Publishes, per stop, in the map frame: the stop's edge points and plane points
// (sensor_msgs/PointCloud2 on ~edge_points, ~plane_points), its kept triangles, the chosen heading,
// the empty areas and the floor boundary (visualization_msgs/MarkerArray on ~markers), the
// occupancy grid (nav_msgs/OccupancyGrid on ~map, latched), the step report (std_msgs/String JSON
// on ~stop); the node's status (std_msgs/String on ~status, latched);
// and tf map -> odom from the estimated pose and the odometry pose at the stop.
class StopPublisher {
 public:
  StopPublisher(ros::NodeHandle& private_nh, FrameNames frames);

  void publish_stop(const StepReport& report, const EnvironmentMap& map, const Pose2& odom_pose);
  void publish_status(const std::string& status);
  // Re-sends the latest map -> odom (a timer calls it: tf listeners want it fresh).
  void publish_tf(const ros::Time& stamp);

 private:
  FrameNames frames_;
  ros::Publisher stop_, status_, edges_, planes_, markers_, map_;
  tf2_ros::TransformBroadcaster tf_;
  Pose2 map_from_odom_;
};

}  // namespace omninav::ros_nav
