#include "mapping/navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "camera/calibration.h"
#include "common/units.h"

namespace omninav {
namespace {

// A robot that shows a flat grey image (no floor boundary, no features: every leg fails and no
// path is ever seen free; the navigator takes each such image 1 + kMaxRetakes times, as it does
// a black one), records what it was told, turns `turn_gain` of each commanded angle
// and bumps at advance number `bump_at` (1-based; 0: never), covering half of that step.
class FakeRobot : public Robot {
 public:
  explicit FakeRobot(const Calibration& calib, int bump_at = 0, double turn_gain = 1.0)
      : image_(calib.camera.height_px(), calib.camera.width_px(), CV_8UC1, cv::Scalar(128)),
        bump_at_(bump_at),
        turn_gain_(turn_gain) {}

  cv::Mat capture() override {
    ++captures;
    return image_.clone();
  }
  double odometry_distance_m() const override { return distance_; }
  double odometry_rotation_rad() const override { return rotation_; }
  bool advance(double distance_m) override {
    advances.push_back(distance_m);
    const bool bump = static_cast<int>(advances.size()) == bump_at_;
    distance_ += bump ? 0.5 * distance_m : distance_m;
    return !bump;
  }
  void rotate(double angle_rad) override {
    rotations.push_back(angle_rad);
    rotation_ += turn_gain_ * angle_rad;
  }

  int captures = 0;
  std::vector<double> advances, rotations;

 private:
  cv::Mat image_;
  int bump_at_;
  double turn_gain_;
  double distance_ = 0.0, rotation_ = 0.0;
};

NavigatorOptions without_path_check() {
  NavigatorOptions options;
  options.check_path_before_leg = false;
  return options;
}

// Nothing seen free: max_path_checks turns by the fixed step (no free heading to turn to), then
// no leg, and the fixed step again; the estimate turns with the odometry.
TEST(Navigator, PathNeverSeenFreeTurnsAndDoesNotDrive) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options;
  Navigator navigator(calib, RobotGeometry{}, options);
  FakeRobot robot(calib);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_TRUE(robot.advances.empty());
  EXPECT_FALSE(rec.path_clear);
  EXPECT_EQ(rec.path_checks, options.max_path_checks + 1);
  ASSERT_EQ(robot.rotations.size(), static_cast<size_t>(options.max_path_checks + 1));
  for (double r : robot.rotations) EXPECT_NEAR(r, options.turn_step_deg * kRadPerDeg, 1e-12);
  EXPECT_EQ(rec.decision_status, DecisionStatus::kNoEmptyArea);
  const double turned = (options.max_path_checks + 1) * options.turn_step_deg * kRadPerDeg;
  EXPECT_NEAR(navigator.pose_estimate().heading_rad, wrap_angle(turned), 1e-12);
  EXPECT_NEAR(navigator.pose_estimate().position_m.norm(), 0.0, 1e-12);
}

// A failed leg (flat images: no motion): images at equal spacing over the leg, the end pose from
// odometry straight ahead, nothing in the map, the fixed turn; the heading follows what the
// odometry says was turned (here 80 % of the command), not the command.
TEST(Navigator, FailedLegMovesByOdometryAndTurnsTheFixedStep) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options = without_path_check();
  Navigator navigator(calib, RobotGeometry{}, options);
  FakeRobot robot(calib, 0, 0.8);
  const StopRecord& rec = navigator.step(robot);
  ASSERT_EQ(robot.advances.size(), static_cast<size_t>(options.images_per_leg - 1));
  for (double d : robot.advances) {
    EXPECT_NEAR(d, options.leg_length_m / (options.images_per_leg - 1), 1e-12);
  }
  // Every flat image was retaken kMaxRetakes times, then the leg went on with it.
  constexpr int kTakes = 1 + Navigator::kMaxRetakes;
  EXPECT_EQ(robot.captures, kTakes * options.images_per_leg);
  ASSERT_EQ(rec.image_events.size(), static_cast<size_t>(robot.captures));
  for (size_t i = 0; i < rec.image_events.size(); ++i) {
    EXPECT_EQ(rec.image_events[i].capture, static_cast<int>(i) + 1);
    EXPECT_EQ(rec.image_events[i].problem, ImageProblem::kFlat);
    EXPECT_EQ(rec.image_events[i].retaken, (i + 1) % kTakes != 0);
  }
  EXPECT_EQ(rec.first_capture, 1);
  EXPECT_EQ(rec.last_capture, robot.captures);
  EXPECT_NE(rec.motion_status, MotionStatus::kOk);
  EXPECT_FALSE(rec.bumped);
  EXPECT_NEAR(rec.odometry_distance_m, options.leg_length_m, 1e-9);
  EXPECT_NEAR(rec.end_estimate.position_m.x(), options.leg_length_m, 1e-9);
  EXPECT_NEAR(rec.end_estimate.position_m.y(), 0.0, 1e-9);
  EXPECT_TRUE(navigator.map().edge_points.empty());
  ASSERT_EQ(robot.rotations.size(), 1u);
  EXPECT_NEAR(robot.rotations[0], options.turn_step_deg * kRadPerDeg, 1e-12);
  EXPECT_NEAR(rec.executed_turn_rad, 0.8 * options.turn_step_deg * kRadPerDeg, 1e-12);
  EXPECT_NEAR(navigator.pose_estimate().heading_rad, 0.8 * options.turn_step_deg * kRadPerDeg,
              1e-12);

  // The next leg starts where this one ended, along the new heading.
  const StopRecord& next = navigator.step(robot);
  const double heading = 0.8 * options.turn_step_deg * kRadPerDeg;
  EXPECT_NEAR(next.start_estimate.position_m.x(), options.leg_length_m, 1e-9);
  EXPECT_NEAR(next.end_estimate.position_m.x(),
              options.leg_length_m + options.leg_length_m * std::cos(heading), 1e-9);
  EXPECT_NEAR(next.end_estimate.position_m.y(), options.leg_length_m * std::sin(heading), 1e-9);
}

// A bump ends the leg: no further advance, one image after it, the distance the odometry
// measured (three and a half steps), not the leg's length.
TEST(Navigator, BumpEndsTheLegWhereOdometrySaysItStopped) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options = without_path_check();
  Navigator navigator(calib, RobotGeometry{}, options);
  FakeRobot robot(calib, 4);
  const StopRecord& rec = navigator.step(robot);
  const double spacing = options.leg_length_m / (options.images_per_leg - 1);
  EXPECT_TRUE(rec.bumped);
  EXPECT_EQ(robot.advances.size(), 4u);
  EXPECT_EQ(robot.captures, 5 * (1 + Navigator::kMaxRetakes));
  EXPECT_NEAR(rec.odometry_distance_m, 3.5 * spacing, 1e-12);
  EXPECT_NEAR(rec.end_estimate.position_m.x(), 3.5 * spacing, 1e-12);
}

// A robot whose images are fresh noise (no two alike; no motion to find in them), with scripted
// faults: captures in `missing` come back empty, captures in `repeated` repeat the last image,
// and the first odometry reading after advance `spike_at` (1-based) is 0.3 m too far.
class ScriptedRobot : public Robot {
 public:
  ScriptedRobot(const Calibration& calib, std::set<int> missing, std::set<int> repeated,
                int spike_at = 0)
      : size_(calib.camera.width_px(), calib.camera.height_px()),
        missing_(std::move(missing)),
        repeated_(std::move(repeated)),
        spike_at_(spike_at) {}

  cv::Mat capture() override {
    ++captures;
    if (missing_.count(captures)) return cv::Mat();
    if (!repeated_.count(captures) || last_.empty()) {
      last_.create(size_, CV_8UC1);
      cv::randu(last_, 120, 132);  // faint: usable, but little for the pipeline to chew on
    }
    return last_.clone();
  }
  double odometry_distance_m() const override {
    const double reading = distance_ + spike_m_;
    spike_m_ = 0.0;
    return reading;
  }
  double odometry_rotation_rad() const override { return 0.0; }
  bool advance(double distance_m) override {
    distance_ += distance_m;
    if (++advances == spike_at_) spike_m_ = 0.3;
    return true;
  }
  void rotate(double) override {}

  int captures = 0, advances = 0;

 private:
  cv::Size size_;
  std::set<int> missing_, repeated_;
  int spike_at_;
  cv::Mat last_;
  double distance_ = 0.0;
  mutable double spike_m_ = 0.0;
};

// A missing image and a repeated one are each retaken once (the robot stands where they were
// taken); the leg gets one good image per place.
TEST(Navigator, RetakesMissingAndRepeatedImages) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options = without_path_check();
  options.images_per_leg = 5;
  Navigator navigator(calib, RobotGeometry{}, options);
  ScriptedRobot robot(calib, {2}, {5});
  const StopRecord& rec = navigator.step(robot);
  EXPECT_EQ(robot.captures, options.images_per_leg + 2);
  ASSERT_EQ(rec.image_events.size(), 2u);
  EXPECT_EQ(rec.image_events[0].capture, 2);
  EXPECT_EQ(rec.image_events[0].problem, ImageProblem::kMissing);
  EXPECT_TRUE(rec.image_events[0].retaken);
  EXPECT_EQ(rec.image_events[1].capture, 5);
  EXPECT_EQ(rec.image_events[1].problem, ImageProblem::kRepeated);
  EXPECT_TRUE(rec.image_events[1].retaken);
  EXPECT_TRUE(rec.odometry_events.empty());
}

// An odometry reading three steps too far is not believed; read again, it is right, and the
// leg's distance is the true one.
TEST(Navigator, RereadsAnUnbelievableOdometryStep) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options = without_path_check();
  options.images_per_leg = 5;
  Navigator navigator(calib, RobotGeometry{}, options);
  ScriptedRobot robot(calib, {}, {}, 3);
  const StopRecord& rec = navigator.step(robot);
  const double spacing = options.leg_length_m / (options.images_per_leg - 1);
  ASSERT_EQ(rec.odometry_events.size(), 1u);
  const OdometryEvent& e = rec.odometry_events[0];
  EXPECT_EQ(e.capture, 4);  // the image after the third advance
  EXPECT_NEAR(e.step_m, spacing + 0.3, 1e-9);
  EXPECT_NEAR(e.commanded_m, spacing, 1e-12);
  EXPECT_TRUE(e.reread_ok);
  EXPECT_NEAR(rec.odometry_distance_m, options.leg_length_m, 1e-9);
}

}  // namespace
}  // namespace omninav
