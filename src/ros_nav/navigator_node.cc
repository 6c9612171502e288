#include "ros_nav/navigator_node.h"

#include <optional>
#include <sstream>
#include <vector>

#include "camera/calibration.h"
#include "common/error.h"
#include "common/options.h"
#include "common/units.h"
#include "navigator/method.h"

namespace omninav::ros_nav {
namespace {

template <typename T>
void param(const ros::NodeHandle& nh, const std::string& name, T* value) {
  nh.param(name, *value, *value);
}

// A parameter's value as the option's text (common/options.h: value_text's forms).
std::optional<std::string> param_text(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream out;
      out.precision(17);
      out << static_cast<double>(v);
      return out.str();
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::string text;
      for (int i = 0; i < v.size(); ++i) {
        const auto item = param_text(v[i]);
        if (!item) return std::nullopt;
        if (i) text += ",";
        text += *item;
      }
      return text;
    }
    default:
      return std::nullopt;
  }
}

// Parameter `~key`, when set, as a setting of option `name`; InputError "expected <what>" when
// its value is none of the forms an option takes.
void add_param_setting(const ros::NodeHandle& nh, const std::string& key, const std::string& name,
                       const std::string& what, std::vector<Setting>* settings) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v)) return;
  const auto text = param_text(v);
  if (!text) throw InputError("parameter ~" + key + ": expected " + what);
  settings->push_back({name, *text, "parameter ~" + key});
}

// Every declared navigator option (common/options.h) set as a parameter, `~name` with each '.'
// a '/' (`~pipeline/decision/range_m`, or a nested map in a launch file's rosparam).
void add_option_params(const ros::NodeHandle& nh, const OptionTable& table,
                       std::vector<Setting>* settings) {
  for (const OptionEntry& e : table.entries()) {
    std::string key = e.name;
    for (char& c : key) c = c == '.' ? '/' : c;
    add_param_setting(nh, key, e.name, "a " + e.type(), settings);
  }
}

std::string stop_status(const StopRecord& r) {
  std::ostringstream out;
  out.precision(3);
  out << "stop " << r.index + 1 << ": motion " << to_string(r.motion_status);
  if (r.motion_status != MotionStatus::kOk) out << " (leg not trusted: pose from odometry)";
  if (r.bumped) out << ", bumped";
  out << ", decision " << to_string(r.decision_status) << ", turned "
      << r.executed_turn_rad * kDegPerRad << " deg";
  return out.str();
}

}  // namespace

NodeOptions read_node_options(const ros::NodeHandle& nh) {
  NodeOptions o;
  param(nh, "calib", &o.calib);
  param(nh, "max_stops", &o.max_stops);
  NavigatorOptions& n = o.navigator;
  std::string method = to_string(Method::kFull);
  param(nh, "method", &method);
  const auto parsed = parse_method(method);
  if (!parsed) throw InputError("parameter method: expected full or seeds, got '" + method + "'");
  apply_method(*parsed, &n);
  // The short names of earlier versions, before the options' own names (which win).
  std::vector<Setting> settings;
  add_param_setting(nh, "strategy", "pipeline.decision.strategy", "a value", &settings);
  add_param_setting(nh, "range_m", "pipeline.decision.range_m", "a value", &settings);
  const OptionTable table = option_table(&n);
  add_option_params(nh, table, &settings);
  apply_settings(table, settings);
  param(nh, "robot_radius_m", &o.robot.radius_m);
  RosRobotOptions& r = o.ros_robot;
  param(nh, "image_topic", &r.image_topic);
  param(nh, "compressed", &r.compressed);
  param(nh, "odom_topic", &r.odom_topic);
  param(nh, "cmd_vel_topic", &r.cmd_vel_topic);
  param(nh, "linear_speed_mps", &r.linear_speed_mps);
  param(nh, "angular_speed_dps", &r.angular_speed_dps);
  param(nh, "image_timeout_s", &r.image_timeout_s);
  param(nh, "odometry_timeout_s", &r.odometry_timeout_s);
  param(nh, "no_progress_s", &r.no_progress_s);
  param(nh, "explore", &o.explore);
  if (o.explore && !n.planner.enabled)
    throw InputError(
        "parameter explore: needs the grid planner (not with method seeds or "
        "planner.enabled false)");
  param(nh, "map_frame", &o.frames.map);
  param(nh, "odom_frame", &o.frames.odom);
  param(nh, "base_frame", &o.frames.base);
  if (o.max_stops < 0) throw InputError("parameter max_stops: must be >= 0 (0: until stopped)");
  n.check();
  o.robot.check();
  r.check();
  return o;
}

int run_navigator_node(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const NodeOptions& options,
                       const std::atomic<bool>& interrupted) {
  const Calibration calib = load_calibration(options.calib);
  NavigationTask task;
  task.explore = options.explore;
  Navigator navigator(calib, options.robot, options.navigator, task);
  RosRobot robot(nh, options.ros_robot, interrupted);
  StopPublisher publisher(private_nh, options.frames);
  ros::Timer tf_timer = nh.createTimer(
      ros::Duration(0.1), [&](const ros::TimerEvent& e) { publisher.publish_tf(e.current_real); });
  publisher.publish_status("starting: waiting for " + options.ros_robot.image_topic + " and " +
                           options.ros_robot.odom_topic);
  int status = 0;
  try {
    for (int i = 0; options.max_stops == 0 || i < options.max_stops; ++i) {
      if (interrupted) throw SafetyStop("interrupted");
      StepReport report;
      report.begin = ros::Time::now();
      report.estimate_before = navigator.pose_estimate();
      report.odometry_rotation_before_rad = robot.odometry_rotation_rad();
      report.stop = navigator.step(robot);
      report.end = ros::Time::now();
      report.estimate_after = navigator.pose_estimate();
      report.odometry_rotation_after_rad = robot.odometry_rotation_rad();
      publisher.publish_stop(report, navigator.map(), robot.odometry_pose());
      publisher.publish_status(stop_status(report.stop));
      ROS_INFO_STREAM("omninav: " << stop_status(report.stop));
      if (navigator.explored()) break;
    }
    publisher.publish_status("done: " + std::to_string(navigator.stops().size()) + " stops" +
                             (navigator.explored() ? ", explored (no frontier left)" : ""));
  } catch (const SafetyStop& e) {
    robot.stop();
    const std::string why = e.what();
    publisher.publish_status("stopped: " + why);
    ROS_ERROR_STREAM("omninav: robot stopped: " << why);
    status = why == "interrupted" ? 0 : 1;
  }
  robot.stop();
  // The last status and the zero velocity must reach their subscribers before the node ends.
  ros::WallDuration(0.3).sleep();
  return status;
}

}  // namespace omninav::ros_nav
