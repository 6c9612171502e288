#include "navigator/navigator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <variant>
#include <vector>

#include "camera/calibration.h"
#include "common/error.h"
#include "common/units.h"
#include "navigator/stop_record_json.h"

namespace omninav {
namespace {

// The default options, named (a NavigatorOptions{} temporary trips GCC 12's
// -Wmaybe-uninitialized).
const NavigatorOptions& default_options() {
  static const NavigatorOptions options;
  return options;
}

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

// The options without the heading rule `name`.
void drop_rule(NavigatorOptions* options, const std::string& name) {
  auto& rules = options->heading_rules;
  rules.erase(std::remove(rules.begin(), rules.end(), name), rules.end());
}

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
  EXPECT_EQ(rec.decided_by, "path_check");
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
  EXPECT_TRUE(navigator.map().edges.empty());
  ASSERT_EQ(robot.rotations.size(), 1u);
  EXPECT_NEAR(robot.rotations[0], options.turn_step_deg * kRadPerDeg, 1e-12);
  // The flat last image shows no floor either: no empty area, the fixed turn.
  EXPECT_EQ(rec.decided_by, "fixed_turn");
  EXPECT_FALSE(rec.early_stop);
  EXPECT_EQ(rec.leg_images, options.images_per_leg);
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

// An image of a textureless room seen from the robot: floor (grey) out to `extent_m(azimuth)`
// around the robot (robot frame), dark beyond it and above the horizon; `shade` offsets the
// floor's grey so that consecutive images are never the very same pixels.
cv::Mat floor_image(const Calibration& calib, const std::function<double(double)>& extent_m,
                    int shade) {
  const Camera& cam = calib.camera;
  cv::Mat image(cam.height_px(), cam.width_px(), CV_8UC1, cv::Scalar(0));
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  const Eigen::Vector3d origin = robot_from_cam.translation;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const auto ray = cam.unproject(Eigen::Vector2d(u, v));
      if (!ray) continue;
      const Eigen::Vector3d d = robot_from_cam.rotation * *ray;
      uint8_t value = 40;
      if (d.z() < -1e-3) {
        const Eigen::Vector3d p = origin + (-origin.z() / d.z()) * d;
        const double az = std::atan2(p.y(), p.x());
        if (p.head<2>().norm() < extent_m(az)) value = static_cast<uint8_t>(120 + shade % 2);
      }
      image.at<uint8_t>(v, u) = value;
    }
  }
  return image;
}

// A room whose floor, as the robot sees it, changes in stages: each image shows the floor of
// `floor[stage(robot)]`, the robot's counts and moves so far (captures already counting this
// image) deciding the stage (robot frame throughout: the images do not depend on where the robot
// is). No features move: the motion cannot be estimated; odometry is exact.
class StagedRoomRobot : public Robot {
 public:
  using Stage = std::function<int(const StagedRoomRobot&)>;
  StagedRoomRobot(const Calibration& calib, const std::vector<std::function<double(double)>>& floor,
                  Stage stage)
      : stage_(std::move(stage)) {
    for (const auto& f : floor)
      images_.push_back({floor_image(calib, f, 0), floor_image(calib, f, 1)});
  }
  cv::Mat capture() override {
    ++captures;
    return images_.at(stage_(*this))[captures % 2].clone();
  }
  double odometry_distance_m() const override { return distance_; }
  double odometry_rotation_rad() const override { return rotation_; }
  bool advance(double distance_m) override {
    advances.push_back(distance_m);
    distance_ += distance_m;
    return true;
  }
  void rotate(double angle_rad) override {
    rotations.push_back(angle_rad);
    rotation_ += angle_rad;
  }

  int captures = 0;
  std::vector<double> advances, rotations;

 private:
  std::vector<std::array<cv::Mat, 2>> images_;
  Stage stage_;
  double distance_ = 0.0, rotation_ = 0.0;
};

// A robot in a room drawn by floor_image: the floor seen out to `open(azimuth)` until advance
// `change_at` (1-based; 0: never) or, with `change_on_turn`, the first turn, then to
// `changed(azimuth)`.
class RoomRobot : public StagedRoomRobot {
 public:
  RoomRobot(const Calibration& calib, const std::function<double(double)>& open,
            const std::function<double(double)>& changed = {}, int change_at = 0,
            bool change_on_turn = false)
      : StagedRoomRobot(calib, changed ? std::vector{open, changed} : std::vector{open},
                        [has_changed = static_cast<bool>(changed), change_at,
                         change_on_turn](const StagedRoomRobot& r) {
                          const bool now =
                              (change_at > 0 && static_cast<int>(r.advances.size()) >= change_at) ||
                              (change_on_turn && !r.rotations.empty());
                          return has_changed && now ? 1 : 0;
                        }) {}
};

// Walls 1.8 m around (inside the 2 m range, beyond the leg), but an opening from 40 to 80 deg where
// the floor goes on past the range.
double opening_at_60_deg(double az) {
  return az > 40 * kRadPerDeg && az < 80 * kRadPerDeg ? 4.0 : 1.8;
}
double open_floor(double) {
  return 4.0;
}
// Open floor, and something 0.6 m ahead across +-25 deg.
double obstacle_ahead(double az) {
  return std::abs(az) < 25 * kRadPerDeg ? 0.6 : 4.0;
}

// Vision starves (the leg's images agree: no motion to estimate), but the last image shows the
// floor: the decision is taken from its floor boundary alone, with the pose from odometry, and
// the robot turns into the opening rather than the fixed step.
TEST(Navigator, StarvedLegStillDecidesFromTheFloorBoundary) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options = without_path_check();
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, opening_at_60_deg);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_NE(rec.motion_status, MotionStatus::kOk);
  EXPECT_FALSE(rec.early_stop);
  EXPECT_EQ(robot.advances.size(), static_cast<size_t>(options.images_per_leg - 1));
  EXPECT_NEAR(rec.end_estimate.position_m.x(), options.leg_length_m, 1e-9);
  ASSERT_EQ(rec.decision_status, DecisionStatus::kOk);
  EXPECT_EQ(rec.decided_by, "floor_boundary");
  EXPECT_NEAR(rec.executed_turn_rad * kDegPerRad, 60.0, 8.0);

  // Turned off, the same leg turns the fixed step blind; with the free-path rule still on, that
  // rule looks instead: the walls 1.8 m away leave the 1.5 m path straight on free.
  NavigatorOptions blind = without_path_check();
  blind.decide_without_motion = false;
  drop_rule(&blind, "free_path");
  drop_rule(&blind, "local_path");  // tried when no free path is found
  Navigator blind_navigator(calib, RobotGeometry{}, blind);
  RoomRobot blind_robot(calib, opening_at_60_deg);
  const StopRecord& blind_rec = blind_navigator.step(blind_robot);
  EXPECT_EQ(blind_rec.decided_by, "fixed_turn");
  EXPECT_NEAR(blind_rec.executed_turn_rad, blind.turn_step_deg * kRadPerDeg, 1e-12);
  blind.heading_rules = default_options().heading_rules;
  Navigator path_navigator(calib, RobotGeometry{}, blind);
  RoomRobot path_robot(calib, opening_at_60_deg);
  const StopRecord& path_rec = path_navigator.step(path_robot);
  EXPECT_EQ(path_rec.decided_by, "free_path");
  EXPECT_NEAR(path_rec.executed_turn_rad, 0.0, 1e-12);
}

// Walls 1.7 m away all round but behind: no sector ahead is empty out to 2 m, so the decision's
// only empty area is behind the robot, yet the leg's swept path (1.5 m) straight on is free. The
// free-path rule keeps the robot going instead of turning back; off, it turns back.
double closed_but_behind(double az) {
  return std::abs(az) > 150 * kRadPerDeg ? 4.0 : 1.7;
}
TEST(Navigator, FreePathAheadInsteadOfTurningBack) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, closed_but_behind);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_TRUE(rec.path_clear);
  ASSERT_EQ(rec.decision_status, DecisionStatus::kOk);
  EXPECT_GT(std::abs(rec.decision.heading_change_rad), 150 * kRadPerDeg);
  EXPECT_EQ(rec.decided_by, "free_path");
  EXPECT_NEAR(rec.executed_turn_rad, 0.0, 1e-12);

  drop_rule(&options, "free_path");
  drop_rule(&options, "local_path");  // tried when no free path is found
  Navigator off(calib, RobotGeometry{}, options);
  RoomRobot off_robot(calib, closed_but_behind);
  const StopRecord& off_rec = off.step(off_robot);
  EXPECT_EQ(off_rec.decided_by, "floor_boundary");
  EXPECT_GT(std::abs(off_rec.executed_turn_rad), 150 * kRadPerDeg);
}

// Something enters the path ahead after the third advance: the leg ends at that image (no
// further advance), is processed as a four-image leg, and the robot turns away from it.
TEST(Navigator, EarlyStopWhenSomethingEntersThePathAhead) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options;  // the look before the leg too: the open floor passes it
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, open_floor, obstacle_ahead, 3);
  const StopRecord& rec = navigator.step(robot);
  const double spacing = options.leg_length_m / (options.images_per_leg - 1);
  EXPECT_TRUE(rec.path_clear);
  EXPECT_EQ(rec.path_checks, 1);
  EXPECT_TRUE(rec.early_stop);
  EXPECT_FALSE(rec.bumped);
  EXPECT_EQ(robot.advances.size(), 3u);
  EXPECT_EQ(rec.leg_images, 4);
  EXPECT_EQ(rec.early_stop_capture, rec.last_capture);
  EXPECT_NEAR(rec.odometry_distance_m, 3 * spacing, 1e-12);
  EXPECT_NEAR(rec.end_estimate.position_m.x(), 3 * spacing, 1e-12);
  ASSERT_EQ(rec.decision_status, DecisionStatus::kOk);
  // The decision's one empty area runs from the obstacle's one side round the back to its other
  // side: its centre is behind. The free-path rule turns just clear of the obstacle instead.
  EXPECT_GT(std::abs(rec.decision.heading_change_rad), 150 * kRadPerDeg);
  EXPECT_EQ(rec.decided_by, "free_path");
  EXPECT_GT(std::abs(rec.executed_turn_rad), 25 * kRadPerDeg);
  EXPECT_LT(std::abs(rec.executed_turn_rad), 90 * kRadPerDeg);

  // Without a decision (decide_without_motion off), the early stop's own rule: the nearest
  // heading whose path the obstacle leaves free.
  NavigatorOptions no_decision;
  no_decision.decide_without_motion = false;
  Navigator n2(calib, RobotGeometry{}, no_decision);
  RoomRobot r2(calib, open_floor, obstacle_ahead, 3);
  const StopRecord& rec2 = n2.step(r2);
  EXPECT_TRUE(rec2.early_stop);
  EXPECT_EQ(rec2.decided_by, "early_stop");
  EXPECT_GE(std::abs(rec2.executed_turn_rad), 30 * kRadPerDeg - 1e-9);
  EXPECT_LE(std::abs(rec2.executed_turn_rad), 60 * kRadPerDeg + 1e-9);

  // Early stop off: the whole leg is driven.
  NavigatorOptions off;
  off.early_stop = false;
  Navigator n3(calib, RobotGeometry{}, off);
  RoomRobot r3(calib, open_floor, obstacle_ahead, 3);
  const StopRecord& rec3 = n3.step(r3);
  EXPECT_FALSE(rec3.early_stop);
  EXPECT_EQ(r3.advances.size(), static_cast<size_t>(off.images_per_leg - 1));
}

// Open floor and no obstacle: no early stop, the whole leg.
TEST(Navigator, NoEarlyStopOnOpenFloor) {
  const Calibration calib = load_calibration("default");
  Navigator navigator(calib, RobotGeometry{}, default_options());
  RoomRobot robot(calib, open_floor);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_FALSE(rec.early_stop);
  EXPECT_EQ(rec.early_stop_capture, 0);
  EXPECT_EQ(robot.advances.size(), static_cast<size_t>(default_options().images_per_leg - 1));
}

// A goal in the map frame: after a leg along +x (odometry: 1.25 m) on open floor (everything
// empty) the robot turns straight at the goal's bearing from its estimated pose (the goal rule,
// without the grid's plan).
TEST(Navigator, GoalTurnsStraightAtTheGoalOnOpenFloor) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  options.planner.enabled = false;
  const NavigationTask task{NavigationTask::Goal{Eigen::Vector2d(0.0, 3.0), 0.75}};
  Navigator navigator(calib, RobotGeometry{}, options, task);
  RoomRobot robot(calib, open_floor);
  const StopRecord& rec = navigator.step(robot);
  ASSERT_TRUE(rec.goal_bearing_rad);
  const double bearing = std::atan2(3.0, -options.leg_length_m);
  EXPECT_NEAR(*rec.goal_bearing_rad, bearing, 1e-9);
  EXPECT_NEAR(rec.goal_distance_m, std::hypot(3.0, options.leg_length_m), 1e-9);
  ASSERT_EQ(rec.decision_status, DecisionStatus::kOk);
  EXPECT_EQ(rec.decided_by, "goal");
  EXPECT_NEAR(rec.executed_turn_rad, bearing, 1e-9);
  EXPECT_FALSE(rec.plan_bearing_rad);

  // With the plan on the occupancy grid: the floor seen free all round, the plan is the straight
  // line, and the plan rule drives its first stretch, a whole leg.
  Navigator planned(calib, RobotGeometry{}, NavigatorOptions{}, task);
  RoomRobot planned_robot(calib, open_floor);
  const StopRecord& p = planned.step(planned_robot);
  ASSERT_TRUE(p.plan_bearing_rad);
  EXPECT_EQ(p.decided_by, "plan");
  // Straight into the goal's circle (the plan ends where it enters it): the goal lies within its
  // radius of the line along the plan's bearing.
  const Eigen::Vector2d along(std::cos(*p.plan_bearing_rad), std::sin(*p.plan_bearing_rad));
  const Eigen::Vector2d to_goal = Eigen::Vector2d(-options.leg_length_m, 3.0);  // robot frame
  EXPECT_LT(std::abs(along.x() * to_goal.y() - along.y() * to_goal.x()), 0.75);
  EXPECT_NEAR(*p.plan_bearing_rad, bearing, 15 * kRadPerDeg);
  EXPECT_NEAR(p.executed_turn_rad, *p.plan_bearing_rad, 1e-9);
  EXPECT_NEAR(p.plan_stretch_m, NavigatorOptions{}.leg_length_m, 1e-9);
  EXPECT_NEAR(p.plan_length_m, std::hypot(3.0, options.leg_length_m) - 0.65, 0.3);
  EXPECT_GT(planned.map().occupancy.area_m2(CellState::kFree), 5.0);
}

// A goal 0.7 m ahead (radius 0.75): the leg ends at the first image whose estimated position is
// 0.1 m inside the radius: one step of 0.05 m (and a millimetre), not the 1.25 m leg.
TEST(Navigator, GoalLegEndsWhereTheEstimateArrives) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  const NavigationTask task{NavigationTask::Goal{Eigen::Vector2d(0.7, 0.0), 0.75}};
  Navigator navigator(calib, RobotGeometry{}, options, task);
  RoomRobot robot(calib, open_floor);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_TRUE(rec.arrived);
  EXPECT_FALSE(rec.early_stop);
  ASSERT_EQ(robot.advances.size(), 1u);
  EXPECT_NEAR(robot.advances[0], 0.051, 1e-9);
  EXPECT_EQ(rec.leg_images, 2);
}

// A patrol: the goal 0.7 m ahead is reached in the first leg (its estimate arrives), and the
// next waypoint becomes the goal: the turn after that leg and the second leg head for it.
TEST(Navigator, APatrolTakesTheNextWaypointOnArrival) {
  const Calibration calib = load_calibration("default");
  NavigationTask task{NavigationTask::Goal{Eigen::Vector2d(0.7, 0.0), 0.75}};
  task.waypoints = {NavigationTask::Goal{Eigen::Vector2d(0.0, 3.0), 0.75}};
  Navigator navigator(calib, RobotGeometry{}, NavigatorOptions{}, task);
  RoomRobot robot(calib, open_floor);
  const StopRecord first = navigator.step(robot);
  EXPECT_TRUE(first.arrived);
  EXPECT_EQ(first.goal_index, 1);
  EXPECT_EQ(navigator.goal_index(), 1);
  EXPECT_NEAR(first.goal_distance_m,
              (Eigen::Vector2d(0.0, 3.0) - first.end_estimate.position_m).norm(), 1e-9);
  const StopRecord& second = navigator.step(robot);
  EXPECT_EQ(second.goal_index, 1);
  EXPECT_LT(second.goal_distance_m, first.goal_distance_m - 1.0);  // a leg toward it
  // A waypoint without a goal first is refused.
  NavigationTask bad;
  bad.waypoints = {NavigationTask::Goal{}};
  EXPECT_THROW(bad.check(), InputError);
}

// A goal no empty area faces (behind the walls): the decision's own rule, into the opening.
TEST(Navigator, GoalNoAreaFacingItExplores) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options = without_path_check();
  const NavigationTask task{NavigationTask::Goal{Eigen::Vector2d(1.25, -5.0), 0.75}};  // at -90 deg
  options.goal_heading.max_offset_deg = 60.0;
  options.planner.enabled = false;  // the local rules alone
  drop_rule(&options, "free_path");
  drop_rule(&options, "local_path");  // tried when no free path is found
  Navigator navigator(calib, RobotGeometry{}, options, task);
  RoomRobot robot(calib, opening_at_60_deg);
  const StopRecord& rec = navigator.step(robot);
  ASSERT_EQ(rec.decision_status, DecisionStatus::kOk);
  EXPECT_EQ(rec.decided_by, "floor_boundary");
  EXPECT_NEAR(rec.executed_turn_rad, rec.decision.heading_change_rad, 1e-12);

  // With the free-path rule, a turn 150 deg from the goal's bearing is not taken while the walls
  // (1.8 m away) leave the 1.5 m path toward the goal free: it turns straight at it.
  options.heading_rules = default_options().heading_rules;
  Navigator toward(calib, RobotGeometry{}, options, task);
  RoomRobot toward_robot(calib, opening_at_60_deg);
  const StopRecord& toward_rec = toward.step(toward_robot);
  EXPECT_EQ(toward_rec.decided_by, "free_path");
  EXPECT_NEAR(toward_rec.executed_turn_rad, *toward_rec.goal_bearing_rad, 1e-9);
}

// The plan on the occupancy grid: the goal lies behind the walls the leg's last image shows (at
// -90 deg); the grid holds them, so the plan leaves by the opening at 60 deg, and the plan rule
// turns into it rather than toward the goal's bearing.
TEST(Navigator, ThePlanLeavesByTheOpeningForAGoalBehindAWall) {
  const Calibration calib = load_calibration("default");
  const NavigationTask task{NavigationTask::Goal{Eigen::Vector2d(1.25, -5.0), 0.75}};
  Navigator navigator(calib, RobotGeometry{}, NavigatorOptions{}, task);
  RoomRobot robot(calib, opening_at_60_deg);
  const StopRecord& rec = navigator.step(robot);
  ASSERT_TRUE(rec.plan_bearing_rad);
  EXPECT_EQ(rec.decided_by, "plan");
  EXPECT_GT(rec.executed_turn_rad, 40 * kRadPerDeg);  // into the opening
  EXPECT_LT(rec.executed_turn_rad, 80 * kRadPerDeg);
  EXPECT_GT(rec.plan_length_m, (Eigen::Vector2d(1.25, -5.0) - rec.end_estimate.position_m).norm());
  const OccupancyGrid& grid = navigator.map().occupancy;
  EXPECT_GT(grid.area_m2(CellState::kOccupied), 0.5);  // the walls
}

// decided_by, early_stop and goal survive stop_record_json and its inverse (the ROS node's path).
// The distance along the ray at `az` (robot frame) to the nearest of `segments`, at most 4 m.
double ray_to_segments(double az, const std::vector<std::array<Eigen::Vector2d, 2>>& segments) {
  const Eigen::Vector2d d(std::cos(az), std::sin(az));
  double best = 4.0;
  for (const auto& [a, b] : segments) {
    const Eigen::Vector2d e = b - a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const double t = (a.x() * e.y() - a.y() * e.x()) / den;  // along the ray
    const double u = (a.x() * d.y() - a.y() * d.x()) / den;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

// A corridor 1.8 m wide, closed 0.5 m behind, with a bar across its right part 0.6 m ahead
// (to 0.1 m left of the robot's line): no sector is empty out to 2 m, no straight swept path
// leads on within 90 deg of straight on, but a step to the left and on does.
double step_aside(double az) {
  return ray_to_segments(az, {{{{-0.5, 0.9}, {10.0, 0.9}}},
                              {{{-0.5, -0.9}, {10.0, -0.9}}},
                              {{{-0.5, -0.9}, {-0.5, 0.9}}},
                              {{{0.6, -0.9}, {0.6, 0.1}}}});
}

// The local path: the turn toward the step aside, and the next leg its first stretch, shorter
// than a whole leg; without it the fixed turn.
TEST(Navigator, LocalPathStepsAsideWhereNoStraightPathLeadsOn) {
  const Calibration calib = load_calibration("default");
  // The room turns with the robot (RoomRobot): its next leg would stop early at the bar.
  NavigatorOptions options = without_path_check();
  options.early_stop = false;
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, step_aside);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_EQ(rec.decision_status, DecisionStatus::kNoEmptyArea);
  EXPECT_EQ(rec.decided_by, "local_path");
  EXPECT_GT(rec.executed_turn_rad, 20 * kRadPerDeg);
  EXPECT_LT(rec.executed_turn_rad, 80 * kRadPerDeg);
  EXPECT_NEAR(rec.leg_length_m, options.leg_length_m, 1e-12);
  const StopRecord rec2 = navigator.step(robot);
  EXPECT_GE(rec2.leg_length_m, LocalPathOptions{}.min_leg_m);
  EXPECT_LT(rec2.leg_length_m, options.leg_length_m - 0.2);
  EXPECT_NEAR(rec2.odometry_distance_m, rec2.leg_length_m, 1e-9);

  NavigatorOptions off = without_path_check();
  drop_rule(&off, "local_path");
  Navigator off_navigator(calib, RobotGeometry{}, off);
  RoomRobot off_robot(calib, step_aside);
  const StopRecord& off_rec = off_navigator.step(off_robot);
  EXPECT_EQ(off_rec.decided_by, "fixed_turn");
}

// The look before the leg: the heading chosen (straight on, the first stop) is blocked by the
// bar; the look steps aside by the local path (a turn 20-80 deg left, the leg its shorter first
// stretch) rather than turning to the nearest heading whose whole leg is free. The room opens
// after the turn, so the stretch is seen free and driven. Off, the leg keeps its length.
TEST(Navigator, LookBeforeTheLegStepsAsideByTheLocalPath) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options;
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, step_aside, open_floor, 0, true);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_TRUE(rec.look_stepped_aside);
  EXPECT_TRUE(rec.path_clear);
  ASSERT_FALSE(robot.rotations.empty());
  EXPECT_GT(robot.rotations[0], 20 * kRadPerDeg);
  EXPECT_LT(robot.rotations[0], 80 * kRadPerDeg);
  EXPECT_GE(rec.leg_length_m, LocalPathOptions{}.min_leg_m);
  EXPECT_LT(rec.leg_length_m, options.leg_length_m - 0.2);
  EXPECT_NEAR(rec.odometry_distance_m, rec.leg_length_m, 1e-9);

  NavigatorOptions off;
  off.look_steps_aside = false;
  Navigator off_navigator(calib, RobotGeometry{}, off);
  RoomRobot off_robot(calib, step_aside, open_floor, 0, true);
  const StopRecord& off_rec = off_navigator.step(off_robot);
  EXPECT_FALSE(off_rec.look_stepped_aside);
  EXPECT_NEAR(off_rec.leg_length_m, off.leg_length_m, 1e-12);
}

// Something 0.6 m away all round but behind (120 deg either way of straight on).
double open_behind_only(double az) {
  return std::abs(az) > 120 * kRadPerDeg ? 4.0 : 0.6;
}

// The look finds only the way back free and the robot drives it; then the room opens (the
// person who stood there walked on). Exploring, the next turn is back to the way on, the start
// heading (the free-path rule turning toward it); without keep_way_on, straight on after the
// look's turn, on away from where it was going.
TEST(Navigator, ExploringTurnsBackToTheWayOn) {
  const Calibration calib = load_calibration("default");
  const NavigatorOptions options;
  Navigator navigator(calib, RobotGeometry{}, options);
  RoomRobot robot(calib, open_behind_only, open_floor, 0, true);
  const StopRecord& rec = navigator.step(robot);
  ASSERT_TRUE(rec.path_clear);
  ASSERT_GT(std::abs(rec.pre_turn_rad), 120 * kRadPerDeg);
  ASSERT_TRUE(rec.way_on_bearing_rad.has_value());
  EXPECT_NEAR(*rec.way_on_bearing_rad, wrap_angle(-rec.pre_turn_rad), 1e-9);
  EXPECT_EQ(rec.decided_by, "free_path");
  EXPECT_NEAR(wrap_angle(rec.pre_turn_rad + rec.executed_turn_rad), 0.0, 5 * kRadPerDeg);

  NavigatorOptions off;
  off.keep_way_on = false;
  Navigator off_navigator(calib, RobotGeometry{}, off);
  RoomRobot off_robot(calib, open_behind_only, open_floor, 0, true);
  const StopRecord& off_rec = off_navigator.step(off_robot);
  EXPECT_FALSE(off_rec.way_on_bearing_rad.has_value());
  EXPECT_GT(std::abs(wrap_angle(off_rec.pre_turn_rad + off_rec.executed_turn_rad)),
            120 * kRadPerDeg);
}

// Floor open straight ahead (+-30 deg) and to the left (70 to 110 deg), a wall 1 m off elsewhere.
double ahead_and_left(double az) {
  const bool ahead = std::abs(az) < 30 * kRadPerDeg;
  const bool left = std::abs(az - 90 * kRadPerDeg) < 20 * kRadPerDeg;
  return ahead || left ? 4.0 : 1.0;
}

// Two legs up a stem into a dead end (only the way back open): no area leads anywhere new, so
// the robot turns back as the papers do. One leg back down, the floor is open ahead (down the stem
// it came up) and to the left (a branch it has not been in): the papers' rule would go on down
// the stem; avoid_visited takes the branch.
TEST(Navigator, ExploringTakesTheBranchNotTheWayBack) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  // Longer legs than the default make a short stem: one leg back down, the look down the stem
  // lands 1.75 m from the start (with 1.25 m legs it would land 2.25 m off a two-leg stem: new).
  options.leg_length_m = 1.75;
  // The stages change the floor between a leg's last image and the look after the turn, at the
  // same place: that is what a person walking looks like (remember_moving_images). And the dead
  // end's turn back is the decision's, not a local path's stretch of another length.
  options.remember_moving_images = 0;
  drop_rule(&options, "local_path");
  options.look_steps_aside = false;
  const int advances_per_leg = options.images_per_leg - 1;
  const auto run = [&](const NavigatorOptions& o) {
    Navigator navigator(calib, RobotGeometry{}, o);
    // The stem until the second leg's end, the dead end until the turn back, then the branch.
    StagedRoomRobot robot(
        calib, {open_floor, open_behind_only, ahead_and_left}, [&](const StagedRoomRobot& r) {
          const bool back = std::any_of(r.rotations.begin(), r.rotations.end(),
                                        [](double t) { return std::abs(t) > 2.0; });
          const int advances = static_cast<int>(r.advances.size());
          return back ? 2 : advances >= 2 * advances_per_leg ? 1 : 0;
        });
    std::vector<StopRecord> stops;
    for (int i = 0; i < 3; ++i) stops.push_back(navigator.step(robot));
    return stops;
  };
  const std::vector<StopRecord> stops = run(options);
  ASSERT_EQ(stops[1].decided_by, "floor_boundary");  // the dead end: back, as the papers
  EXPECT_GT(std::abs(stops[1].executed_turn_rad), 150 * kRadPerDeg);
  EXPECT_NEAR(stops[2].end_estimate.position_m.x(), 1.75, 0.05);
  EXPECT_EQ(stops[2].decided_by, "unvisited");
  EXPECT_NEAR(stops[2].executed_turn_rad, M_PI_2, 10 * kRadPerDeg);

  drop_rule(&options, "unvisited");
  const std::vector<StopRecord> seeds_rule = run(options);
  EXPECT_EQ(seeds_rule[2].decided_by, "floor_boundary");
  EXPECT_NEAR(seeds_rule[2].executed_turn_rad, 0.0, 10 * kRadPerDeg);
}

// A corridor along the robot's heading, walls 1.2 m either side.
double corridor(double az) {
  const double s = std::abs(std::sin(az));
  return s < 0.3 ? 4.0 : std::min(4.0, 1.2 / s);
}
// ... and a person's foot (a disk of radius 0.12 m) at (0.8, 0.12): in the left of the path.
double corridor_person(double az) {
  const Eigen::Vector2d c(0.8, 0.12), d(std::cos(az), std::sin(az));
  const double along = c.dot(d), off2 = c.squaredNorm() - along * along, r = 0.12;
  const double person = along > 0.0 && off2 < r * r ? along - std::sqrt(r * r - off2) : 4.0;
  return std::min(corridor(az), person);
}

// A person steps into the path during the first leg (its fourth image only) and back out: the
// leg stops early and turns a little right past where the person stood. The look after the turn
// sees the corridor empty, but what stopped the leg is remembered: the look turns farther from it
// before driving. With remember_moving_images 0, the robot drives past the person's place at the
// first look.
TEST(Navigator, WhatStoppedALegIsRememberedForTheNextLook) {
  const Calibration calib = load_calibration("default");
  NavigatorOptions options;
  // These images turn with the robot, walls included, which the comparison of the leg's last
  // image with the look after the turn would take for movers: it looks at nothing here.
  options.moving.max_range_m = 0.1;
  const auto run = [&](const NavigatorOptions& o) {
    Navigator navigator(calib, RobotGeometry{}, o);
    StagedRoomRobot robot(calib, {corridor, corridor_person},
                          [](const StagedRoomRobot& r) { return r.captures == 4 ? 1 : 0; });
    std::vector<StopRecord> stops;
    for (int i = 0; i < 2; ++i) stops.push_back(navigator.step(robot));
    return stops;
  };
  const std::vector<StopRecord> stops = run(options);
  ASSERT_TRUE(stops[0].early_stop);
  EXPECT_EQ(stops[0].early_stop_capture, 4);
  EXPECT_GT(stops[0].early_stop_points, 0);
  EXPECT_EQ(stops[1].moving_movers, 0);
  EXPECT_GT(stops[1].path_checks, 1);
  EXPECT_LT(stops[1].pre_turn_rad, 0.0);  // away from the person, at +y
  // The second leg passes the person's place (the map frame: the leg stopped after three of its
  // nine steps) with room for both; at the first look's heading it would have touched it.
  const Eigen::Vector2d person = Eigen::Vector2d(1.25 / 3.0, 0.0) + Eigen::Vector2d(0.8, 0.12);
  const auto clearance = [&](const StopRecord& leg) {
    return distance_to_segment(person, leg.start_estimate.position_m, leg.end_estimate.position_m) -
           0.12 - RobotGeometry{}.radius_m;
  };
  EXPECT_GT(clearance(stops[1]), 0.0);

  NavigatorOptions off = options;
  off.remember_moving_images = 0;
  const std::vector<StopRecord> off_stops = run(off);
  ASSERT_TRUE(off_stops[0].early_stop);
  EXPECT_EQ(off_stops[0].early_stop_points, 0);
  EXPECT_EQ(off_stops[1].path_checks, 1);
  EXPECT_LT(clearance(off_stops[1]), 0.0);
}

// Open floor and a person (a disk of radius 0.25 m) 1 m ahead, at `y` across.
double person_at(double az, double y) {
  const Eigen::Vector2d c(1.0, y), d(std::cos(az), std::sin(az));
  const double along = c.dot(d), off2 = c.squaredNorm() - along * along, r = 0.25;
  return along > 0.0 && off2 < r * r ? along - std::sqrt(r * r - off2) : 4.0;
}
double person_left(double az) {
  return person_at(az, 0.6);
}
double person_right(double az) {
  return person_at(az, -0.6);
}

// A person walks across 1 m ahead, at 0.6 m left until the robot's first turn, at 0.6 m right
// after it: neither place is in the straight path (0.3 m a side), the way between them is. The
// leg's last image and the look after the turn (the same place) show the person at both places:
// the mover and its way are remembered, and the look turns away from the way though the image
// alone shows the path free; with remember_moving_images 0 the robot drives into it.
TEST(Navigator, APersonsWayIsNotDrivenInto) {
  const Calibration calib = load_calibration("default");
  Navigator navigator(calib, RobotGeometry{}, default_options());
  RoomRobot robot(calib, person_left, person_right, 0, true);
  const StopRecord& rec = navigator.step(robot);
  EXPECT_TRUE(rec.path_clear);
  EXPECT_EQ(rec.path_checks, 1);
  EXPECT_EQ(rec.moving_movers, 0);
  EXPECT_NEAR(rec.executed_turn_rad, 0.0, 1e-9);
  const StopRecord rec2 = navigator.step(robot);
  EXPECT_GE(rec2.moving_movers, 1);
  EXPECT_GT(rec2.path_checks, 1);
  EXPECT_GT(std::abs(rec2.pre_turn_rad), 10 * kRadPerDeg);

  NavigatorOptions off;
  off.remember_moving_images = 0;
  Navigator off_navigator(calib, RobotGeometry{}, off);
  RoomRobot off_robot(calib, person_left, person_right, 0, true);
  off_navigator.step(off_robot);
  const StopRecord off_rec2 = off_navigator.step(off_robot);
  EXPECT_EQ(off_rec2.moving_movers, 0);
  EXPECT_EQ(off_rec2.path_checks, 1);
  EXPECT_NEAR(off_rec2.pre_turn_rad, 0.0, 1e-12);
}

TEST(StopRecordJson, DecidedByEarlyStopAndGoalRoundTrip) {
  StopRecord r;
  r.decided_by = "early_stop";
  r.early_stop = true;
  r.early_stop_capture = 7;
  r.early_stop_points = 5;
  r.leg_images = 4;
  r.goal_bearing_rad = 0.5;
  r.goal_distance_m = 3.25;
  r.arrived = true;
  const nlohmann::json doc = stop_record_json(r);
  EXPECT_EQ(doc["decided_by"], "early_stop");
  EXPECT_EQ(doc["early_stop"]["image"], 7);
  const StopRecord back = stop_record_from_json(doc);
  EXPECT_EQ(back.decided_by, "early_stop");
  EXPECT_TRUE(back.early_stop);
  EXPECT_EQ(back.early_stop_capture, 7);
  EXPECT_EQ(back.early_stop_points, 5);
  EXPECT_EQ(back.leg_images, 4);
  ASSERT_TRUE(back.goal_bearing_rad);
  EXPECT_NEAR(*back.goal_bearing_rad, 0.5, 1e-12);
  EXPECT_NEAR(back.goal_distance_m, 3.25, 1e-12);
  EXPECT_TRUE(back.arrived);
  const NavigatorOptions defaults;
  for (const std::string& rule : defaults.heading_rules) {
    r.decided_by = rule;
    EXPECT_EQ(stop_record_from_json(stop_record_json(r)).decided_by, rule);
  }
  r.decided_by = kDecidedByPathCheck;
  EXPECT_EQ(stop_record_from_json(stop_record_json(r)).decided_by, kDecidedByPathCheck);
  // Not a rule's name: refused, naming the field.
  nlohmann::json bad = stop_record_json(r);
  for (const nlohmann::json& name :
       {nlohmann::json(""), nlohmann::json("Planes"), nlohmann::json("a b"), nlohmann::json(3)}) {
    bad["decided_by"] = name;
    try {
      stop_record_from_json(bad);
      ADD_FAILURE() << name << " was read as a rule's name";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("decided_by"), std::string::npos) << e.what();
    }
  }
  r.goal_bearing_rad.reset();
  EXPECT_TRUE(stop_record_json(r)["goal"].is_null());
  EXPECT_FALSE(stop_record_from_json(stop_record_json(r)).goal_bearing_rad);
}

// Every number an option takes has a physical range, both ends: an in-bound absurd value (a
// 1e200 m assumed leg, a step of 1e-300 deg that a scan over headings never ends) is refused
// where it is set, naming the option, not met in the loop (issue 35).
TEST(NavigatorOptions, EveryNumberHasBothBounds) {
  NavigatorOptions options;
  const OptionTable table = option_table(&options);
  int numbers = 0;
  for (const OptionEntry& e : table.entries()) {
    const bool number = std::holds_alternative<double*>(e.ref) ||
                        std::holds_alternative<int*>(e.ref) ||
                        std::holds_alternative<std::optional<double>*>(e.ref) ||
                        std::holds_alternative<std::vector<double>*>(e.ref);
    if (!number) continue;
    ++numbers;
    EXPECT_TRUE(e.bounds.min && std::isfinite(*e.bounds.min)) << e.name << ": no lower bound";
    EXPECT_TRUE(e.bounds.max && std::isfinite(*e.bounds.max)) << e.name << ": no upper bound";
  }
  EXPECT_GT(numbers, 100);
  // A step that scans headings is at least a tenth of a degree.
  options.path_scan_step_deg = 1e-300;
  EXPECT_THROW(options.check(), InputError);
}

}  // namespace
}  // namespace omninav
