#include "ros_nav/ros_robot.h"

#include <geometry_msgs/Twist.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/units.h"
#include "ros_bridge/messages.h"

namespace omninav::ros_nav {

void RosRobotOptions::check() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0 && std::isfinite(v))) {
      std::ostringstream got;
      got << v;
      throw InputError(std::string("parameter ") + name + ": must be > 0, got " + got.str());
    }
  };
  positive(linear_speed_mps, "linear_speed_mps");
  positive(angular_speed_dps, "angular_speed_dps");
  positive(linear_decel_mps2, "linear_decel_mps2");
  positive(angular_decel_dps2, "angular_decel_dps2");
  positive(control_hz, "control_hz");
  positive(image_timeout_s, "image_timeout_s");
  positive(odometry_timeout_s, "odometry_timeout_s");
  positive(no_progress_s, "no_progress_s");
  positive(no_progress_m, "no_progress_m");
  if (!(motion_timeout_factor >= 1.0 && std::isfinite(motion_timeout_factor))) {
    throw InputError("parameter motion_timeout_factor: must be >= 1");
  }
  if (image_topic.empty()) throw InputError("parameter image_topic: must not be empty");
  if (odom_topic.empty()) throw InputError("parameter odom_topic: must not be empty");
  if (cmd_vel_topic.empty()) throw InputError("parameter cmd_vel_topic: must not be empty");
}

RosRobot::RosRobot(ros::NodeHandle& nh, RosRobotOptions options,
                   const std::atomic<bool>& interrupted)
    : options_(std::move(options)), interrupted_(interrupted) {
  options_.check();
  cmd_vel_ = nh.advertise<geometry_msgs::Twist>(options_.cmd_vel_topic, 1);
  const std::string topic = options_.image_topic;
  if (options_.compressed) {
    image_sub_ = nh.subscribe<sensor_msgs::CompressedImage>(
        topic, 2, [this, topic](const sensor_msgs::CompressedImageConstPtr& msg) {
          on_image(ros_bridge::grey_image(*msg, topic), msg->header.stamp);
        });
  } else {
    image_sub_ = nh.subscribe<sensor_msgs::Image>(
        topic, 2, [this, topic](const sensor_msgs::ImageConstPtr& msg) {
          on_image(ros_bridge::grey_image(*msg, topic), msg->header.stamp);
        });
  }
  odom_sub_ = nh.subscribe<nav_msgs::Odometry>(
      options_.odom_topic, 10, [this](const nav_msgs::OdometryConstPtr& msg) {
        on_odometry(ros_bridge::planar_pose(*msg), msg->header.stamp);
      });
}

void RosRobot::on_image(const cv::Mat& grey, const ros::Time& stamp) {
  std::lock_guard lock(mutex_);
  image_ = grey;
  // A camera without stamps is stamped on arrival.
  image_stamp_ = stamp.isZero() ? ros::Time::now() : stamp;
  image_received_ = ros::Time::now();
  image_received_wall_ = ros::WallTime::now();
}

void RosRobot::on_odometry(const Pose2& pose, const ros::Time&) {
  std::lock_guard lock(mutex_);
  if (have_odometry_) {
    // The step in the previous pose's frame: forward distance and rotation, as wheels count.
    const Pose2 step = odom_pose_.inverse() * pose;
    distance_m_ += step.position_m.x();
    rotation_rad_ += wrap_angle(step.heading_rad);
  }
  odom_pose_ = pose;
  have_odometry_ = true;
  odom_received_ = ros::Time::now();
  odom_received_wall_ = ros::WallTime::now();
}

double RosRobot::odometry_distance_m() const {
  std::lock_guard lock(mutex_);
  return distance_m_;
}

double RosRobot::odometry_rotation_rad() const {
  std::lock_guard lock(mutex_);
  return rotation_rad_;
}

Pose2 RosRobot::odometry_pose() const {
  std::lock_guard lock(mutex_);
  return odom_pose_;
}

void RosRobot::pause() const {
  ros::WallDuration(1.0 / options_.control_hz).sleep();
}

void RosRobot::stop() {
  cmd_vel_.publish(geometry_msgs::Twist());
}

void RosRobot::check_health(const ros::Time& now) {
  const ros::WallTime wall = ros::WallTime::now();
  // A topic's silence counts on both clocks (the same on a real robot): in an accelerated
  // simulation a node starved of CPU sees simulation time jump while nothing could arrive.
  const auto silent_s = [&](const ros::Time& at, const ros::WallTime& at_wall) {
    return std::min((now - at).toSec(), (wall - at_wall).toSec());
  };
  std::string why;
  {
    std::lock_guard lock(mutex_);
    std::ostringstream out;
    out.precision(2);
    const double image_s = silent_s(image_received_, image_received_wall_);
    const double odom_s = silent_s(odom_received_, odom_received_wall_);
    if (interrupted_ || !ros::ok()) {
      out << "interrupted";
    } else if (!image_received_.isZero() && image_s > options_.image_timeout_s) {
      out << "no image on " << options_.image_topic << " for " << image_s << " s";
    } else if (have_odometry_ && odom_s > options_.odometry_timeout_s) {
      out << "no odometry on " << options_.odom_topic << " for " << odom_s << " s";
    }
    why = out.str();
  }
  if (!why.empty()) {
    stop();
    throw SafetyStop(why);
  }
}

void RosRobot::wait_for_topics() {
  if (started_) return;
  // Under simulation time the clock is zero until the first /clock message.
  while (!ros::Time::waitForValid(ros::WallDuration(0.1))) {
    if (interrupted_ || !ros::ok()) throw SafetyStop("interrupted");
  }
  const ros::Time start = ros::Time::now();
  for (;;) {
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard lock(mutex_);
      if (have_odometry_ && !image_.empty()) break;
    }
    if (interrupted_ || !ros::ok()) throw SafetyStop("interrupted");
    // The first messages may take a while (a camera driver starting): five timeouts.
    const double waited = (now - start).toSec();
    if (waited > 5.0 * std::max(options_.image_timeout_s, options_.odometry_timeout_s)) {
      stop();
      std::lock_guard lock(mutex_);
      throw SafetyStop(std::string("no ") +
                       (have_odometry_ ? "image on " + options_.image_topic
                                       : "odometry on " + options_.odom_topic) +
                       " since the start");
    }
    pause();
  }
  started_ = true;
  stopped_at_ = ros::Time::now();
}

cv::Mat RosRobot::capture() {
  wait_for_topics();
  for (;;) {
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard lock(mutex_);
      if (!image_.empty() && image_stamp_ >= stopped_at_) {
        capture_stamp_ = image_stamp_;
        return image_.clone();
      }
    }
    check_health(now);
    if ((now - stopped_at_).toSec() > options_.image_timeout_s) {
      stop();
      throw SafetyStop("no image on " + options_.image_topic + " taken after the robot stopped");
    }
    pause();
  }
}

bool RosRobot::move(double target, double cruise, double decel, double no_progress, bool linear) {
  wait_for_topics();
  const auto measure = [&] { return linear ? odometry_distance_m() : odometry_rotation_rad(); };
  const double start = measure();
  const double sign = target < 0.0 ? -1.0 : 1.0;
  const double length = std::abs(target);
  // Within this of the target the motion is done (a control period at cruise speed, halved).
  const double tolerance = 0.25 * cruise / options_.control_hz;
  const double timeout_s = options_.motion_timeout_factor * length / cruise + 1.0;
  const ros::Time begin = ros::Time::now();
  ros::Time progress_at = begin;
  double progress_mark = 0.0;
  bool reached = false;
  while (true) {
    const ros::Time now = ros::Time::now();
    check_health(now);
    const double done = sign * (measure() - start);
    const double remaining = length - done;
    if (remaining <= tolerance) {
      reached = true;
      break;
    }
    if (done - progress_mark >= no_progress) {
      progress_mark = done;
      progress_at = now;
    }
    if ((now - progress_at).toSec() > options_.no_progress_s) break;  // stopped against something
    if ((now - begin).toSec() > timeout_s) break;
    const double speed = std::clamp(std::sqrt(2.0 * decel * remaining), 0.1 * cruise, cruise);
    geometry_msgs::Twist twist;
    (linear ? twist.linear.x : twist.angular.z) = sign * speed;
    cmd_vel_.publish(twist);
    pause();
  }
  stop();
  // Let the base come to rest and the odometry catch up before images are taken.
  const ros::Time settled = ros::Time::now() + ros::Duration(2.0 / options_.control_hz);
  while (ros::Time::now() < settled) {
    if (interrupted_ || !ros::ok()) throw SafetyStop("interrupted");
    pause();
  }
  stopped_at_ = ros::Time::now();
  return reached;
}

bool RosRobot::advance(double distance_m) {
  return move(distance_m, options_.linear_speed_mps, options_.linear_decel_mps2,
              options_.no_progress_m, true);
}

void RosRobot::rotate(double angle_rad) {
  // A turn that cannot finish (held by something) ends where it is; the odometry says how far.
  move(angle_rad, options_.angular_speed_dps * kRadPerDeg, options_.angular_decel_dps2 * kRadPerDeg,
       options_.no_progress_m, false);
}

}  // namespace omninav::ros_nav
