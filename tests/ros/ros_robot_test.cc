// RosRobot (the navigator's Robot over ROS 1) against a fake differential-drive base in the same
// process, through a real rosmaster started on a free loopback port.
#include "ros_nav/ros_robot.h"

#include <fcntl.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "ros_bridge/messages.h"

namespace omninav::ros_nav {
namespace {

int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

// A private rosmaster for the whole test program; ros::init once.
class RosMaster : public ::testing::Environment {
 public:
  void SetUp() override {
    const std::string port = std::to_string(free_port());
    setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + port).c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    // Logs in a folder of the test's own, not in ~/.ros.
    char home[] = "/tmp/omninav-ros-robot-test.XXXXXX";
    ASSERT_NE(mkdtemp(home), nullptr);
    home_ = home;
    setenv("ROS_HOME", home, 1);
    pid_ = fork();
    if (pid_ == 0) {
      // The master dies with the test, whatever ends it, and keeps no pipe of ctest's open.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      execlp("rosmaster", "rosmaster", "--core", "-p", port.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int argc = 0;
    // No rosout: its logging thread can publish while ros::shutdown tears the topics down.
    ros::init(argc, nullptr, "ros_robot_test",
              ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
    for (int i = 0; i < 100 && !ros::master::check(); ++i) usleep(100000);
    ASSERT_TRUE(ros::master::check()) << "rosmaster did not start";
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
  }
  void TearDown() override {
    spinner_->stop();
    ros::shutdown();
    kill(pid_, SIGINT);
    waitpid(pid_, nullptr, 0);
    std::error_code ec;
    std::filesystem::remove_all(home_, ec);
  }

 private:
  pid_t pid_ = -1;
  std::string home_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};
const auto* const kMaster = ::testing::AddGlobalTestEnvironment(new RosMaster);

// A base driving along x and turning in place, integrating cmd_vel at 100 Hz; a wall at
// `wall_x_m` holds it (the wheels turn no more: the odometry stops too). Camera at 20 Hz.
class FakeBase {
 public:
  explicit FakeBase(const std::string& ns) : nh_(ns) {
    odom_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    image_ = nh_.advertise<sensor_msgs::Image>("camera/image", 2);
    cmd_ = nh_.subscribe<geometry_msgs::Twist>("cmd_vel", 10,
                                               [this](const geometry_msgs::TwistConstPtr& m) {
                                                 std::lock_guard lock(mutex_);
                                                 v_ = m->linear.x, w_ = m->angular.z;
                                               });
    timer_ = nh_.createWallTimer(ros::WallDuration(0.01),
                                 [this](const ros::WallTimerEvent&) { step(0.01); });
  }
  std::atomic<double> wall_x_m{1e9};
  std::atomic<bool> camera_on{true};
  double commanded_speed() {
    std::lock_guard lock(mutex_);
    return std::abs(v_) + std::abs(w_);
  }
  Pose2 pose() {
    std::lock_guard lock(mutex_);
    return pose_;
  }

 private:
  void step(double dt) {
    Pose2 p;
    {
      std::lock_guard lock(mutex_);
      pose_.position_m += v_ * dt * pose_.forward();
      pose_.position_m.x() = std::min(pose_.position_m.x(), wall_x_m.load());
      pose_.heading_rad = wrap_angle(pose_.heading_rad + w_ * dt);
      p = pose_;
    }
    const ros::Time now = ros::Time::now();
    odom_.publish(ros_bridge::odometry_message(p, 0, 0, now, "odom", "base_link"));
    if (camera_on && ++ticks_ % 5 == 0) {
      cv::Mat grey(32, 32, CV_8UC1);
      cv::randu(grey, 0, 255);
      image_.publish(ros_bridge::image_message(grey, now, "camera"));
    }
  }
  ros::NodeHandle nh_;
  ros::Publisher odom_, image_;
  ros::Subscriber cmd_;
  ros::WallTimer timer_;
  std::mutex mutex_;
  double v_ = 0.0, w_ = 0.0;
  Pose2 pose_;
  int ticks_ = 0;
};

// Each test its own namespace: no messages from another test's base.
std::string fresh_ns() {
  static int n = 0;
  return "/test" + std::to_string(n++);
}

RosRobotOptions options_in(const std::string& ns) {
  RosRobotOptions o;
  o.image_topic = ns + "/camera/image";
  o.odom_topic = ns + "/odom";
  o.cmd_vel_topic = ns + "/cmd_vel";
  return o;
}

// A fake base in a namespace of its own and the robot over it, its first image received.
class RosRobotTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_FALSE(robot.capture().empty()); }
  const std::string ns = fresh_ns();
  FakeBase base{ns};
  std::atomic<bool> interrupted{false};
  ros::NodeHandle nh;
  RosRobot robot{nh, options_in(ns), interrupted};
};

TEST_F(RosRobotTest, AdvancesAndTurnsByOdometry) {
  EXPECT_TRUE(robot.advance(0.3));
  EXPECT_NEAR(robot.odometry_distance_m(), 0.3, 0.01);
  EXPECT_NEAR(base.pose().position_m.x(), 0.3, 0.01);
  robot.rotate(M_PI / 2);
  EXPECT_NEAR(robot.odometry_rotation_rad(), M_PI / 2, 2.0 * M_PI / 180);
  EXPECT_TRUE(robot.advance(0.2));  // now along +y
  EXPECT_NEAR(robot.odometry_distance_m(), 0.5, 0.015);
  EXPECT_NEAR(base.pose().position_m.y(), 0.2, 0.015);
  EXPECT_EQ(base.commanded_speed(), 0.0);  // stopped after each motion
}

TEST_F(RosRobotTest, AnAdvanceHeldByAnObstacleIsABump) {
  base.wall_x_m = 0.15;
  EXPECT_FALSE(robot.advance(0.5));
  EXPECT_NEAR(robot.odometry_distance_m(), 0.15, 0.01);
  EXPECT_EQ(base.commanded_speed(), 0.0);
}

TEST_F(RosRobotTest, ImagesAreTakenAfterTheRobotStopped) {
  const cv::Mat before = robot.capture();
  const ros::Time started = ros::Time::now();
  ASSERT_TRUE(robot.advance(0.1));
  const cv::Mat after = robot.capture();
  // A new exposure (the fake camera's noise differs per frame), stamped after the motion ended.
  EXPECT_GT(cv::norm(before, after, cv::NORM_INF), 0.0);
  EXPECT_GT(robot.stopped_at(), started + ros::Duration(0.2));  // 0.1 m at 0.4 m/s at best
  EXPECT_GE(robot.capture_stamp(), robot.stopped_at());
}

TEST_F(RosRobotTest, ACameraThatGoesQuietStopsTheRobotAndSaysWhy) {
  base.camera_on = false;
  const ros::WallTime t0 = ros::WallTime::now();
  try {
    robot.advance(5.0);  // 12 s at cruise speed: the camera's silence must end it first
    FAIL() << "drove on without images";
  } catch (const SafetyStop& e) {
    EXPECT_NE(std::string(e.what()).find("no image on " + ns + "/camera/image"), std::string::npos)
        << e.what();
  }
  EXPECT_LT((ros::WallTime::now() - t0).toSec(), 1.0);
  ros::WallDuration(0.05).sleep();
  EXPECT_EQ(base.commanded_speed(), 0.0);
}

TEST_F(RosRobotTest, AnInterruptStopsAMotion) {
  std::thread ctrl_c([&] {
    ros::WallDuration(0.3).sleep();
    interrupted = true;
  });
  EXPECT_THROW(robot.advance(5.0), SafetyStop);
  ctrl_c.join();
  ros::WallDuration(0.05).sleep();
  EXPECT_EQ(base.commanded_speed(), 0.0);
  EXPECT_LT(robot.odometry_distance_m(), 0.3);
}

TEST(RosRobotAlone, NoTopicsAtAllIsASafetyStop) {
  std::atomic<bool> interrupted{false};
  ros::NodeHandle nh;
  RosRobotOptions o = options_in("/nobody");
  o.image_timeout_s = o.odometry_timeout_s = 0.1;  // gives up after five timeouts
  RosRobot robot(nh, o, interrupted);
  try {
    robot.capture();
    FAIL() << "returned an image without a camera";
  } catch (const SafetyStop& e) {
    EXPECT_NE(std::string(e.what()).find("since the start"), std::string::npos) << e.what();
  }
}

TEST(RosRobotAlone, BadParametersAreNamed) {
  RosRobotOptions o;
  o.linear_speed_mps = -1.0;
  try {
    o.check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("linear_speed_mps"), std::string::npos);
  }
}

}  // namespace
}  // namespace omninav::ros_nav
