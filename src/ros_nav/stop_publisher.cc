#include "ros_nav/stop_publisher.h"

#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>

#include "common/json_text.h"
#include "common/units.h"
#include "navigator/stop_record_json.h"
#include "ros_bridge/messages.h"

namespace omninav::ros_nav {
namespace {

using visualization_msgs::Marker;

// The map's points the stop saw (its voxels, each the mean of every stop's points in it).
std::vector<Eigen::Vector3d> stop_points(const FusedCloud& cloud, int stop) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.stops()[i] == stop) out.push_back(cloud.points()[i]);
  }
  return out;
}

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x(), q.y = p.y(), q.z = p.z();
  return q;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r, c.g = g, c.b = b, c.a = a;
  return c;
}

Marker marker(const std::string& frame, const ros::Time& stamp, const std::string& ns, int type) {
  Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  return m;
}

// The chosen heading: an arrow from the end of the leg, as long as the decision's range.
Marker heading_marker(const StepReport& r, const std::string& frame) {
  Marker m = marker(frame, r.end, "heading", Marker::ARROW);
  const Pose2& at = r.stop.end_estimate;
  const double heading = at.heading_rad + r.stop.executed_turn_rad;
  const double length = r.stop.decision.range_m > 0.0 ? r.stop.decision.range_m : 1.0;
  const Eigen::Vector2d tip =
      at.position_m + length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  m.points = {point({at.position_m.x(), at.position_m.y(), 0.05}), point({tip.x(), tip.y(), 0.05})};
  m.scale.x = 0.04, m.scale.y = 0.08, m.scale.z = 0.1;
  m.color = r.stop.decision_status == DecisionStatus::kOk ? colour(0.1f, 0.8f, 0.2f, 1.0f)
                                                          : colour(0.9f, 0.2f, 0.1f, 1.0f);
  return m;
}

// The empty areas as fans on the floor, out to the decision's range.
Marker empty_area_marker(const StepReport& r, const std::string& frame) {
  Marker m = marker(frame, r.end, "empty_areas", Marker::TRIANGLE_LIST);
  m.color = colour(0.2f, 0.7f, 1.0f, 0.35f);
  const Pose2& at = r.stop.end_estimate;
  const double range = r.stop.decision.range_m;
  constexpr double kStepRad = 5.0 * kRadPerDeg;  // fan resolution
  for (const EmptyArea& a : r.stop.decision.empty_areas) {
    double end = a.end_rad;
    while (end < a.start_rad) end += 2.0 * M_PI;
    for (double t = a.start_rad; t < end; t += kStepRad) {
      const double t2 = std::min(t + kStepRad, end);
      const Eigen::Vector2d p1 = at * Eigen::Vector2d(range * std::cos(t), range * std::sin(t));
      const Eigen::Vector2d p2 = at * Eigen::Vector2d(range * std::cos(t2), range * std::sin(t2));
      m.points.push_back(point({at.position_m.x(), at.position_m.y(), 0.01}));
      m.points.push_back(point({p1.x(), p1.y(), 0.01}));
      m.points.push_back(point({p2.x(), p2.y(), 0.01}));
    }
  }
  if (m.points.empty()) m.action = Marker::DELETE;
  return m;
}

Marker triangles_marker(const StepReport& r, const EnvironmentMap& map, const std::string& frame) {
  Marker m = marker(frame, r.end, "triangles", Marker::TRIANGLE_LIST);
  m.id = r.stop.index;  // kept: every stop's triangles stay in the view
  m.color = colour(1.0f, 0.6f, 0.1f, 0.5f);
  for (size_t i = 0; i < map.triangles.size(); ++i) {
    if (map.triangle_stop[i] != r.stop.index) continue;
    for (const Eigen::Vector3d& p : map.triangles[i]) m.points.push_back(point(p));
  }
  if (m.points.empty()) m.action = Marker::DELETE;
  return m;
}

Marker floor_boundary_marker(const StepReport& r, const EnvironmentMap& map,
                             const std::string& frame) {
  Marker m = marker(frame, r.end, "floor_boundary", Marker::POINTS);
  m.scale.x = m.scale.y = 0.03;
  m.color = colour(0.9f, 0.9f, 0.2f, 1.0f);
  for (size_t i = 0; i < map.floor_boundary.size(); ++i) {
    if (map.floor_boundary_stop[i] != r.stop.index) continue;
    const Eigen::Vector2d& p = map.floor_boundary[i];
    m.points.push_back(point({p.x(), p.y(), 0.0}));
  }
  if (m.points.empty()) m.action = Marker::DELETE;
  return m;
}

}  // namespace

std::string step_report_json(const StepReport& r) {
  nlohmann::json doc;
  doc["stop"] = stop_record_json(r.stop);
  doc["estimate_before"] = pose_json(r.estimate_before);
  doc["estimate_after"] = pose_json(r.estimate_after);
  doc["odometry_rotation_before_deg"] = r.odometry_rotation_before_rad * kDegPerRad;
  doc["odometry_rotation_after_deg"] = r.odometry_rotation_after_rad * kDegPerRad;
  doc["begin_s"] = r.begin.toSec();
  doc["end_s"] = r.end.toSec();
  return doc.dump();
}

StopPublisher::StopPublisher(ros::NodeHandle& nh, FrameNames frames) : frames_(std::move(frames)) {
  stop_ = nh.advertise<std_msgs::String>("stop", 100);
  status_ = nh.advertise<std_msgs::String>("status", 10, /*latch=*/true);
  edges_ = nh.advertise<sensor_msgs::PointCloud2>("edge_points", 10, true);
  planes_ = nh.advertise<sensor_msgs::PointCloud2>("plane_points", 10, true);
  markers_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 10, true);
  map_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, /*latch=*/true);
}

void StopPublisher::publish_stop(const StepReport& r, const EnvironmentMap& map,
                                 const Pose2& odom_pose) {
  std_msgs::String json;
  json.data = step_report_json(r);
  stop_.publish(json);
  edges_.publish(ros_bridge::point_cloud(stop_points(map.edges, r.stop.index), r.end, frames_.map));
  planes_.publish(
      ros_bridge::point_cloud(stop_points(map.planes, r.stop.index), r.end, frames_.map));
  visualization_msgs::MarkerArray markers;
  markers.markers = {heading_marker(r, frames_.map), empty_area_marker(r, frames_.map),
                     triangles_marker(r, map, frames_.map),
                     floor_boundary_marker(r, map, frames_.map)};
  markers_.publish(markers);
  map_.publish(ros_bridge::occupancy_grid_message(map.occupancy, r.end, frames_.map));
  map_from_odom_ = r.estimate_after * odom_pose.inverse();
  publish_tf(r.end);
}

void StopPublisher::publish_status(const std::string& status) {
  std_msgs::String msg;
  msg.data = status;
  status_.publish(msg);
}

void StopPublisher::publish_tf(const ros::Time& stamp) {
  tf_.sendTransform(
      ros_bridge::transform_message(map_from_odom_, stamp, frames_.map, frames_.odom));
}

}  // namespace omninav::ros_nav
