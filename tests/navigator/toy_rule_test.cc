// Adding a heading rule from outside: one class, one registration, its name in the list; the
// navigator is not edited. The toy rule prefers the left: exploring, a turn that heads right of
// straight on gives way to the same turn to the left.
#include <gtest/gtest.h>

#include <cmath>

#include "camera/calibration.h"
#include "common/units.h"
#include "geometry/rigid3.h"
#include "navigator/navigator.h"

namespace omninav {
namespace {

class PreferLeftRule : public HeadingRule {
 public:
  std::string_view name() const override { return "prefer_left"; }
  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    if (!view.exploring() || !so_far) return std::nullopt;
    const double turn = wrap_angle(so_far->turn_rad);
    if (turn >= 0.0) return std::nullopt;
    TurnChoice c = choice(-turn);
    c.settled = true;
    return c;
  }
};

// Shows a flat grey image (no features, no floor boundary: every leg's motion fails) and
// records the turns commanded.
class GreyRobot : public Robot {
 public:
  explicit GreyRobot(const Calibration& calib)
      : image_(calib.camera.height_px(), calib.camera.width_px(), CV_8UC1, cv::Scalar(128)) {}
  cv::Mat capture() override { return image_.clone(); }
  double odometry_distance_m() const override { return distance_; }
  double odometry_rotation_rad() const override { return rotation_; }
  bool advance(double distance_m) override {
    distance_ += distance_m;
    return true;
  }
  void rotate(double angle_rad) override {
    rotations.push_back(angle_rad);
    rotation_ += angle_rad;
  }
  std::vector<double> rotations;

 private:
  cv::Mat image_;
  double distance_ = 0.0, rotation_ = 0.0;
};

TEST(ToyRule, ARuleAddedFromOutsideDecidesWithoutEditingTheNavigator) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  options.check_path_before_leg = false;
  options.turn_step_deg = -45.0 + 360.0;  // the fixed turn: 315 deg, i.e. 45 deg to the right
  options.heading_rules = {"fixed_turn", "prefer_left"};
  HeadingRuleRegistry registry = builtin_heading_rules();
  registry.add("prefer_left", [](const NavigatorOptions&, const RobotGeometry&) {
    return std::make_unique<PreferLeftRule>();
  });

  // Without it: the fixed turn, 45 deg short of a whole turn. With it: 45 deg to the left.
  NavigatorOptions without = options;
  without.heading_rules = {"fixed_turn"};
  GreyRobot plain_robot(calib);
  Navigator plain(calib, RobotGeometry{}, without, {}, registry);
  EXPECT_EQ(plain.step(plain_robot).decided_by, "fixed_turn");

  GreyRobot robot(calib);
  Navigator navigator(calib, RobotGeometry{}, options, {}, registry);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_EQ(rec.decided_by, "prefer_left");
  ASSERT_EQ(robot.rotations.size(), 1u);
  ASSERT_EQ(plain_robot.rotations.size(), 1u);
  EXPECT_NEAR(plain_robot.rotations[0], 315.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(robot.rotations[0], 45.0 * kRadPerDeg, 1e-12);
}

}  // namespace
}  // namespace omninav
