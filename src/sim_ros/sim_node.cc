#include "sim_ros/sim_node.h"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_write.h"
#include "common/error.h"
#include "common/json_text.h"
#include "common/units.h"
#include "navigator/stop_record_json.h"
#include "report/run_outputs.h"
#include "ros_bridge/messages.h"
#include "sim/world_io.h"

namespace omninav::sim_ros {
namespace {

// Simulation time starts at 1 s: a zero ros::Time means "unset" to ROS.
constexpr double kStartS = 1.0;

template <typename T>
void param(const ros::NodeHandle& nh, const std::string& name, T* value) {
  nh.param(name, *value, *value);
}

void positive(double v, const char* name) {
  if (!(v > 0.0 && std::isfinite(v))) {
    std::ostringstream got;
    got << v;
    throw InputError(std::string("parameter ") + name + ": must be > 0, got " + got.str());
  }
}

}  // namespace

void SimNodeOptions::check() const {
  positive(physics_hz, "physics_hz");
  positive(image_hz, "image_hz");
  positive(speedup, "speedup");
  positive(cmd_timeout_s, "cmd_timeout_s");
  positive(time_limit_s, "time_limit_s");
  if (image_hz > physics_hz) throw InputError("parameter image_hz: must be <= physics_hz");
  if (max_stops < 0) throw InputError("parameter max_stops: must be >= 0");
}

SimNodeOptions read_sim_node_options(const ros::NodeHandle& nh) {
  SimNodeOptions o;
  param(nh, "world", &o.world);
  param(nh, "calib", &o.calib);
  int seed = 0;
  param(nh, "seed", &seed);
  if (seed < 0) throw InputError("parameter seed: must be >= 0");
  o.seed = static_cast<uint64_t>(seed);
  param(nh, "physics_hz", &o.physics_hz);
  param(nh, "image_hz", &o.image_hz);
  param(nh, "speedup", &o.speedup);
  param(nh, "cmd_timeout_s", &o.cmd_timeout_s);
  param(nh, "max_stops", &o.max_stops);
  param(nh, "time_limit_s", &o.time_limit_s);
  param(nh, "out", &o.out);
  param(nh, "navigator_ns", &o.navigator_ns);
  param(nh, "image_topic", &o.image_topic);
  param(nh, "odom_topic", &o.odom_topic);
  param(nh, "cmd_vel_topic", &o.cmd_vel_topic);
  param(nh, "camera_off_after_s", &o.camera_off_after_s);
  o.check();
  return o;
}

SimNode::SimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, SimNodeOptions options)
    : options_(std::move(options)),
      world_(sim::load_world(options_.world)),
      calib_(load_calibration(options_.calib)),
      renderer_(world_, calib_),
      robot_(world_, sim::MotionNoiseOptions{}, options_.seed),
      image_seed_(options_.seed * 100003) {
  clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  image_ = nh.advertise<sensor_msgs::Image>(options_.image_topic, 2);
  odom_ = nh.advertise<nav_msgs::Odometry>(options_.odom_topic, 10);
  true_pose_ = private_nh.advertise<geometry_msgs::PoseStamped>("true_pose", 10);
  cmd_sub_ = nh.subscribe<geometry_msgs::Twist>(options_.cmd_vel_topic, 10,
                                                [this](const geometry_msgs::TwistConstPtr& msg) {
                                                  std::lock_guard lock(mutex_);
                                                  cmd_v_ = msg->linear.x;
                                                  cmd_w_ = msg->angular.z;
                                                  cmd_at_ = t_;
                                                  if (cmd_v_ != 0.0 || cmd_w_ != 0.0) {
                                                    last_motion_command_s_ = t_ - kStartS;
                                                  }
                                                });
  stop_sub_ = nh.subscribe<std_msgs::String>(
      options_.navigator_ns + "/stop", 100,
      [this](const std_msgs::StringConstPtr& msg) { on_stop(msg->data); });
  status_sub_ = nh.subscribe<std_msgs::String>(
      options_.navigator_ns + "/status", 10, [this](const std_msgs::StringConstPtr& msg) {
        std::lock_guard lock(mutex_);
        const std::string& s = msg->data;
        navigator_status_ = s;
        if (!end_ && (s.rfind("done", 0) == 0 || s.rfind("stopped", 0) == 0)) {
          end_ = "navigator " + s;
        }
      });
  // The navigator's options, as it reads them (for run.json's "options").
  ros::NodeHandle nav(options_.navigator_ns);
  NavigatorOptions& n = run_options_.navigator;
  nav.param("leg_length_m", n.leg_length_m, n.leg_length_m);
  nav.param("images_per_leg", n.images_per_leg, n.images_per_leg);
  nav.param("turn_step_deg", n.turn_step_deg, n.turn_step_deg);
  nav.param("range_m", n.pipeline.decision.range_m, n.pipeline.decision.range_m);
  std::string strategy;
  nav.param<std::string>("strategy", strategy, "sectors");
  n.pipeline.decision.strategy =
      strategy == "lines" ? DecisionStrategy::kLines : DecisionStrategy::kSectors;
  if (options_.max_stops > 0) run_options_.max_stops = options_.max_stops;
  run_options_.seed = options_.seed;
  result_.world = world_.name;
  result_.seed = options_.seed;
  result_.min_clearance_m = sim::clearance_m(world_, world_.start.position_m);
  for (const sim::Goal& g : world_.goals) {
    goal_reached_ = goal_reached_ || (world_.start.position_m - g.position).norm() <= g.radius_m;
  }
  // The robot's description, as a real robot's launch would give it.
  private_nh.setParam("robot_radius_m", world_.robot_radius_m);
  t_ = kStartS;
  history_.push_back({t_, robot_.true_pose(), 0.0});
}

void SimNode::tick(double dt) {
  std::lock_guard lock(mutex_);
  const bool fresh = t_ - cmd_at_ <= options_.cmd_timeout_s;
  const double v = fresh ? cmd_v_ : 0.0, w = fresh ? cmd_w_ : 0.0;
  const bool moving = v != 0.0 || w != 0.0;
  if (moving && !moving_) errors_ = robot_.draw_motion_errors();  // a new motion
  moving_ = moving;
  const Eigen::Vector2d before = robot_.true_pose().position_m;
  robot_.set_time_s(t_ - kStartS);  // people walk on the node's clock
  if (v != 0.0) robot_.advance_with(v * dt, errors_);
  if (w != 0.0) robot_.rotate_with(w * dt, errors_);
  t_ += dt;
  const Eigen::Vector2d after = robot_.true_pose().position_m;
  for (const sim::Goal& g : world_.goals) {
    goal_reached_ = goal_reached_ || distance_to_segment(g.position, before, after) <= g.radius_m;
  }
  result_.min_clearance_m = std::min(result_.min_clearance_m, sim::clearance_m(world_, after));
  // The odometry frame integrates the wheels' readings.
  const sim::Odometry& odo = robot_.odometry();
  const double dd = odo.distance_m - last_odometry_.distance_m;
  const double dr = odo.rotation_rad - last_odometry_.rotation_rad;
  last_odometry_ = odo;
  odom_pose_.position_m += dd * odom_pose_.forward();
  odom_pose_.heading_rad = wrap_angle(odom_pose_.heading_rad + dr);
  history_.push_back({t_, robot_.true_pose(), robot_.true_rotation_rad()});
  if (robot_.collided() && !end_) end_ = "collision";
  if (t_ - kStartS > options_.time_limit_s && !end_) end_ = "time limit";
}

void SimNode::publish(const ros::Time& stamp, bool image) {
  Pose2 truth, odom;
  double v, w;
  {
    std::lock_guard lock(mutex_);
    truth = robot_.true_pose();
    odom = odom_pose_;
    const bool fresh = t_ - cmd_at_ <= options_.cmd_timeout_s;
    v = fresh ? cmd_v_ : 0.0;
    w = fresh ? cmd_w_ : 0.0;
  }
  odom_.publish(ros_bridge::odometry_message(odom, v, w, stamp, "odom", "base_link"));
  tf_.sendTransform(ros_bridge::transform_message(odom, stamp, "odom", "base_link"));
  geometry_msgs::PoseStamped p;
  p.header.stamp = stamp;
  p.header.frame_id = "world";
  p.pose.position.x = truth.position_m.x();
  p.pose.position.y = truth.position_m.y();
  p.pose.orientation = ros_bridge::yaw_quaternion(truth.heading_rad);
  true_pose_.publish(p);
  bool camera_on = true;
  {
    std::lock_guard lock(mutex_);
    // The camera fails at the first moment after camera_off_after_s when the robot is moving.
    const double t = stamp.toSec() - kStartS;
    if (options_.camera_off_after_s > 0.0 && !camera_off_at_ && moving_ &&
        t >= options_.camera_off_after_s) {
      camera_off_at_ = t;
    }
    camera_on = !camera_off_at_;
  }
  if (image && camera_on) {
    image_.publish(
        ros_bridge::image_message(frame(truth, stamp.toSec() - kStartS), stamp, "camera"));
  }
}

cv::Mat SimNode::frame(const Pose2& truth, double time_s) {
  // A robot standing still sees the same radiance: only the sensor's noise is new (Renderer::
  // expose), which makes waiting cheap. Not with exposure jitter, which changes the radiance, nor
  // with people walking.
  const bool still = !still_radiance_.empty() && truth.position_m == still_pose_.position_m &&
                     truth.heading_rad == still_pose_.heading_rad;
  if (renderer_.options().exposure_jitter > 0.0 || !world_.people.empty()) {
    return renderer_.render(truth, image_seed_++, time_s);
  }
  if (!still) {
    still_radiance_ = renderer_.render_radiance(truth, time_s);
    still_pose_ = truth;
  }
  return renderer_.expose(still_radiance_.clone(), image_seed_++);
}

SimNode::TruthSample SimNode::truth_at(double t) const {
  const auto it = std::upper_bound(history_.begin(), history_.end(), t,
                                   [](double x, const TruthSample& s) { return x < s.t; });
  return it == history_.begin() ? history_.front() : *(it - 1);
}

void SimNode::on_stop(const std::string& text) {
  std::lock_guard lock(mutex_);
  try {
    const nlohmann::json doc = nlohmann::json::parse(text);
    report::StepObservation step;
    step.stop = stop_record_from_json(doc.at("stop"));
    const TruthSample before = truth_at(doc.at("begin_s").get<double>());
    const TruthSample after = truth_at(doc.at("end_s").get<double>());
    step.true_before = before.pose;
    step.true_after = after.pose;
    step.true_turned_rad = after.rotation_rad - before.rotation_rad;
    step.estimate_before = pose_from_json(doc.at("estimate_before"));
    step.estimate_after = pose_from_json(doc.at("estimate_after"));
    step.odometry_turned_rad = (doc.at("odometry_rotation_after_deg").get<double>() -
                                doc.at("odometry_rotation_before_deg").get<double>()) *
                               kRadPerDeg;
    report::add_judged_stop(report::judge_stop(step, world_, world_.start), &result_);
    report::judge_final_pose(world_.start * step.estimate_after, after.pose, &result_);
    const int max_stops = run_options_.max_stops.value_or(world_.max_stops);
    if (!end_ && goal_reached_) end_ = "goal reached";
    if (!end_ && static_cast<int>(result_.stops.size()) >= max_stops) end_ = "stops used up";
  } catch (const std::exception& e) {
    if (!end_) end_ = std::string("unreadable stop message: ") + e.what();
  }
}

void SimNode::finish(const std::string& why) {
  result_.collision = robot_.collided();
  result_.collision_with_person = robot_.collided_with_person();
  result_.success = goal_reached_ && !result_.collision;
  std::cerr << "omninav_sim_ros: run over (" << why << "): "
            << (result_.success     ? "success"
                : result_.collision ? "collision"
                                    : "goal not reached")
            << ", " << result_.stops.size() << " stops, path " << result_.path_length_m
            << " m, min clearance " << result_.min_clearance_m << " m, "
            << result_.wrong_trusted_legs << " trusted legs wrong\n";
  if (!options_.out.empty()) {
    std::filesystem::create_directories(options_.out);
    // run.json as `omninav run` writes it, and what the ROS run adds (times in simulation time).
    nlohmann::json doc = nlohmann::json::parse(report::run_json(result_, run_options_));
    doc["ros"] = {{"end", why},
                  {"navigator_status", navigator_status_},
                  {"simulation_time_s", t_ - kStartS},
                  {"last_motion_command_s", last_motion_command_s_},
                  {"camera_off_at_s",
                   camera_off_at_ ? nlohmann::json(*camera_off_at_) : nlohmann::json(nullptr)}};
    write_text_atomically(std::filesystem::path(options_.out) / "run.json", json_text(doc));
  }
}

int SimNode::run(const std::atomic<bool>& interrupted) {
  const double dt = 1.0 / options_.physics_hz;
  const int ticks_per_image =
      std::max(1, static_cast<int>(std::lround(options_.physics_hz / options_.image_hz)));
  const ros::WallTime wall_start = ros::WallTime::now();
  for (long n = 0; ros::ok() && !interrupted; ++n) {
    const ros::Time stamp(t_);
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_.publish(c);
    publish(stamp, n % ticks_per_image == 0);
    {
      std::lock_guard lock(mutex_);
      if (end_) break;
    }
    tick(dt);
    // Simulation time runs `speedup` times the wall clock, or slower when rendering cannot keep up.
    const ros::WallTime due = wall_start + ros::WallDuration((n + 1) * dt / options_.speedup);
    const ros::WallTime now = ros::WallTime::now();
    if (due > now) (due - now).sleep();
  }
  const std::string why = end_.value_or("interrupted");
  result_.wall_time_s = (ros::WallTime::now() - wall_start).toSec();
  finish(why);
  return result_.success ? 0 : 1;
}

}  // namespace omninav::sim_ros
