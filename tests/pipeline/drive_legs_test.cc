#include "pipeline/drive_legs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/units.h"

namespace omninav {
namespace {

// A synthetic drive: odometry at 50 Hz while the robot drives straight, stops and turns in
// place; images at 10 Hz over the whole drive. The truth kept beside it: when the robot was
// moving straight, and how far it had driven.
class SyntheticDrive {
 public:
  void advance(double distance_m, double speed_m_s = 0.25) {
    const double t0 = t_, x0 = x_, y0 = y_;
    const double duration = distance_m / speed_m_s;
    moving_.push_back({t0, t0 + duration});
    for_each_reading(duration, [&](double s) {
      x_ = x0 + s * speed_m_s * std::cos(yaw_);
      y_ = y0 + s * speed_m_s * std::sin(yaw_);
    });
  }
  void stop(double seconds) {
    for_each_reading(seconds, [](double) {});
  }
  void turn(double angle_deg, double rate_deg_s = 30.0) {
    const double yaw0 = yaw_;
    const double duration = std::abs(angle_deg) / rate_deg_s;
    for_each_reading(duration,
                     [&](double s) { yaw_ = yaw0 + angle_deg * kRadPerDeg * s / duration; });
  }
  // Images every 0.1 s from the start to the end of the drive.
  std::vector<double> image_stamps() const {
    std::vector<double> stamps;
    for (int k = 0; kStart + 0.1 * k <= t_ + 1e-9; ++k) stamps.push_back(kStart + 0.1 * k);
    return stamps;
  }
  const std::vector<OdometrySample>& odometry() const { return odometry_; }

  struct Moving {
    double begin_s, end_s;
  };
  const std::vector<Moving>& moving() const { return moving_; }
  // The true distance driven at `t` within a straight stretch that starts at `stretch`.
  double driven_since(const Moving& stretch, double t, double speed_m_s = 0.25) const {
    return (t - stretch.begin_s) * speed_m_s;
  }

  static constexpr double kStart = 100.0;  // seconds (a bag's stamps are far from zero)

 private:
  // Readings every 20 ms over `duration` seconds from now, the last at its end; `at(s)` sets the
  // pose s seconds in.
  template <typename At>
  void for_each_reading(double duration, At at) {
    const double t0 = t_;
    const int n = static_cast<int>(std::ceil(duration / 0.02 - 1e-9));
    for (int k = 1; k <= n; ++k) {
      const double s = std::min(0.02 * k, duration);
      at(s);
      t_ = t0 + s;
      odometry_.push_back({t_, x_, y_, yaw_});
    }
  }

  double t_ = kStart, x_ = 1.0, y_ = 2.0, yaw_ = 0.3;
  std::vector<OdometrySample> odometry_ = {{kStart, 1.0, 2.0, 0.3}};
  std::vector<Moving> moving_;
};

void expect_increasing_from_zero(const DriveLeg& leg) {
  ASSERT_EQ(leg.images.size(), leg.odometry_m.size());
  EXPECT_EQ(leg.odometry_m.front(), 0.0);
  for (size_t k = 1; k < leg.odometry_m.size(); ++k) {
    EXPECT_GE(leg.odometry_m[k] - leg.odometry_m[k - 1], 1e-3) << "image " << k;
    EXPECT_GT(leg.images[k], leg.images[k - 1]);
  }
}

TEST(SplitDrive, StraightLegsSeparatedByStopsAndTurns) {
  SyntheticDrive drive;
  drive.stop(1.0);
  drive.advance(1.25);
  drive.stop(2.0);
  drive.turn(90.0);
  drive.stop(1.0);
  drive.advance(1.25);
  drive.stop(0.5);
  drive.turn(-45.0);
  drive.advance(1.25);
  drive.stop(1.0);
  const std::vector<double> stamps = drive.image_stamps();
  const std::vector<DriveLeg> legs = split_drive(stamps, drive.odometry(), DriveSplitOptions{});
  ASSERT_EQ(legs.size(), 3u);
  for (size_t i = 0; i < legs.size(); ++i) {
    const DriveLeg& leg = legs[i];
    const SyntheticDrive::Moving& truth = drive.moving()[i];
    expect_increasing_from_zero(leg);
    // Every image of the leg was taken while the robot drove this stretch (or stood at its ends,
    // one image each), and none taken while it drove is missing (images every 0.1 s; 1.25 m at
    // 0.25 m/s: 5 s).
    for (size_t k = 0; k < leg.images.size(); ++k) {
      const double t = stamps[leg.images[k]];
      EXPECT_GE(t, truth.begin_s - (k == 0 ? 0.1 : 1e-9));
      EXPECT_LE(t, truth.end_s + (k + 1 == leg.images.size() ? 0.1 : 1e-9));
    }
    EXPECT_GE(leg.images.size(), 50u);
    // The distance since the leg's first image, interpolated at each image's stamp.
    const auto driven = [&](double t) {
      return drive.driven_since(truth, std::clamp(t, truth.begin_s, truth.end_s));
    };
    const double first = stamps[leg.images.front()];
    for (size_t k = 0; k < leg.images.size(); ++k)
      EXPECT_NEAR(leg.odometry_m[k], driven(stamps[leg.images[k]]) - driven(first), 1e-9);
  }
  // Legs 1 and 2 begin and end at a stop: their images taken standing there make them whole.
  // Leg 3 begins where a turn ends: its first image is the first taken after the turn, within
  // one image spacing (2.5 cm) of the start.
  EXPECT_NEAR(legs[0].odometry_m.back(), 1.25, 1e-6);
  EXPECT_NEAR(legs[1].odometry_m.back(), 1.25, 1e-6);
  EXPECT_NEAR(legs[2].odometry_m.back(), 1.25, 0.026);
}

// A leg driven in steps, stopping at each image (as the navigator's advance-capture loop would
// on a real robot), is one leg; the images taken while standing add nothing and are left out.
TEST(SplitDrive, StopAndGoIsOneLegWithoutStandingImages) {
  SyntheticDrive drive;
  drive.stop(1.0);
  for (int k = 0; k < 9; ++k) {
    drive.advance(1.25 / 9);
    drive.stop(1.0);
  }
  drive.turn(60.0);
  const std::vector<DriveLeg> legs =
      split_drive(drive.image_stamps(), drive.odometry(), DriveSplitOptions{});
  ASSERT_EQ(legs.size(), 1u);
  expect_increasing_from_zero(legs[0]);
  EXPECT_NEAR(legs[0].odometry_m.back(), 1.25, 1e-6);  // the last image is at the last stop
}

TEST(SplitDrive, LegCutShortIsStillALeg) {
  SyntheticDrive drive;
  drive.advance(1.25);
  drive.stop(1.0);
  drive.turn(45.0);
  drive.advance(0.6);  // a bump stopped it
  drive.stop(1.0);
  drive.turn(-120.0);
  drive.advance(1.25);
  const std::vector<DriveLeg> legs =
      split_drive(drive.image_stamps(), drive.odometry(), DriveSplitOptions{});
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_NEAR(legs[0].odometry_m.back(), 1.25, 0.026);
  EXPECT_NEAR(legs[1].odometry_m.back(), 0.6, 0.026);
  EXPECT_NEAR(legs[2].odometry_m.back(), 1.25, 0.026);
}

// A long straight stretch is cut into legs of about the leg length at the images nearest the
// cuts, each such image shared by the two legs.
TEST(SplitDrive, LongStretchIsCutIntoEqualLegs) {
  SyntheticDrive drive;
  drive.advance(2.5);
  drive.stop(1.0);
  drive.advance(1.25);  // after a stop without a turn: the same stretch
  DriveSplitOptions options;
  std::vector<DriveLeg> legs = split_drive(drive.image_stamps(), drive.odometry(), options);
  ASSERT_EQ(legs.size(), 3u);
  for (size_t i = 0; i < legs.size(); ++i) {
    expect_increasing_from_zero(legs[i]);
    EXPECT_NEAR(legs[i].odometry_m.back(), 1.25, 0.026);
    if (i > 0) {
      EXPECT_EQ(legs[i].images.front(), legs[i - 1].images.back());
    }
  }
  // With a longer leg length the same drive is two legs of 1.87 m.
  options.leg_length_m = 2.0;
  legs = split_drive(drive.image_stamps(), drive.odometry(), options);
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_NEAR(legs[0].odometry_m.back(), 1.875, 0.026);
}

TEST(SplitDrive, NudgesAndBackingUpAreNoLegs) {
  SyntheticDrive drive;
  drive.advance(1.25);
  drive.turn(90.0);
  drive.advance(0.1);  // a nudge between two turns: too short for a leg
  drive.turn(90.0);
  drive.turn(180.0);
  drive.advance(1.0);
  drive.turn(180.0);
  // Backing up: odometry moving against its heading.
  std::vector<OdometrySample> odometry = drive.odometry();
  const OdometrySample last = odometry.back();
  for (int k = 1; k <= 200; ++k) {
    OdometrySample s = last;
    s.stamp_s += 0.02 * k;
    s.x_m -= 0.005 * k * std::cos(last.yaw_rad);
    s.y_m -= 0.005 * k * std::sin(last.yaw_rad);
    odometry.push_back(s);
  }
  std::vector<double> stamps = drive.image_stamps();
  for (double t = stamps.back() + 0.1; t < last.stamp_s + 4.0; t += 0.1) stamps.push_back(t);
  const std::vector<DriveLeg> legs = split_drive(stamps, odometry, DriveSplitOptions{});
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_NEAR(legs[0].odometry_m.back(), 1.25, 0.026);
  EXPECT_NEAR(legs[1].odometry_m.back(), 1.0, 0.026);
}

// Heading wobble within the tolerance (a real robot's controller) keeps a leg whole; a bend
// beyond it ends the leg, and the bend's pieces are too short for legs.
TEST(SplitDrive, HeadingWobbleKeepsALegAndABendEndsIt) {
  std::vector<OdometrySample> odometry;
  std::vector<double> stamps;
  double x = 0.0, y = 0.0;
  for (int k = 0; k <= 550; ++k) {  // 11 s at 0.25 m/s: 5 s wobbling, a 45 deg bend, 5 s more
    const double t = 0.02 * k;
    const double bend_deg = 45.0 * std::clamp(t - 5.0, 0.0, 1.0);
    const double yaw = (4.0 * std::sin(3.0 * t) + bend_deg) * kRadPerDeg;
    if (k > 0) {
      x += 0.005 * std::cos(yaw);
      y += 0.005 * std::sin(yaw);
    }
    odometry.push_back({t, x, y, yaw});
    if (k % 5 == 0) stamps.push_back(t);
  }
  const std::vector<DriveLeg> legs = split_drive(stamps, odometry, DriveSplitOptions{});
  ASSERT_EQ(legs.size(), 2u);
  // Each leg is about its straight part (1.25 m) and a few degrees of the bend.
  for (const DriveLeg& leg : legs) {
    EXPECT_GT(leg.odometry_m.back(), 1.15);
    EXPECT_LT(leg.odometry_m.back(), 1.35);
  }
}

TEST(SplitDrive, ImagesAndOdometryInAnyOrder) {
  SyntheticDrive drive;
  drive.advance(1.25);
  drive.turn(90.0);
  drive.advance(1.25);
  std::vector<double> stamps = drive.image_stamps();
  std::vector<OdometrySample> odometry = drive.odometry();
  const std::vector<DriveLeg> sorted = split_drive(stamps, odometry, DriveSplitOptions{});
  std::reverse(stamps.begin(), stamps.end());
  std::reverse(odometry.begin(), odometry.end());
  odometry.push_back(odometry[10]);  // a reading recorded twice
  const std::vector<DriveLeg> shuffled = split_drive(stamps, odometry, DriveSplitOptions{});
  ASSERT_EQ(shuffled.size(), sorted.size());
  const int n = static_cast<int>(stamps.size());
  for (size_t i = 0; i < sorted.size(); ++i) {
    ASSERT_EQ(shuffled[i].images.size(), sorted[i].images.size());
    for (size_t k = 0; k < sorted[i].images.size(); ++k) {
      EXPECT_EQ(shuffled[i].images[k], n - 1 - sorted[i].images[k]);  // indices of the reversal
      EXPECT_NEAR(shuffled[i].odometry_m[k], sorted[i].odometry_m[k], 1e-12);
    }
  }
}

TEST(SplitDrive, WithoutOdometryOrImagesThereAreNoLegs) {
  SyntheticDrive drive;
  drive.advance(1.25);
  EXPECT_TRUE(split_drive(drive.image_stamps(), {}, DriveSplitOptions{}).empty());
  EXPECT_TRUE(split_drive({}, drive.odometry(), DriveSplitOptions{}).empty());
  // Images only before and after the drive.
  EXPECT_TRUE(split_drive({0.0, 1.0, 1e6}, drive.odometry(), DriveSplitOptions{}).empty());
}

TEST(OdometryPath, DistanceIsThePathLengthLinearInTime) {
  const OdometryPath path = odometry_path(
      {{2.0, 3.0, 4.0, 0.0}, {1.0, 0.0, 0.0, 0.0}, {3.0, 3.0, 4.0, 1.0}, {1.0, 9.0, 9.0, 0.0}});
  ASSERT_EQ(path.samples.size(), 3u);  // sorted; the second reading stamped 1.0 dropped
  EXPECT_EQ(path.distance_m, (std::vector<double>{0.0, 5.0, 5.0}));
  EXPECT_DOUBLE_EQ(distance_at(path, 1.5), 2.5);
  EXPECT_DOUBLE_EQ(distance_at(path, 1.9), 4.5);
  EXPECT_DOUBLE_EQ(distance_at(path, 2.5), 5.0);
  EXPECT_DOUBLE_EQ(distance_at(path, 0.0), 0.0);  // held beyond the ends
  EXPECT_DOUBLE_EQ(distance_at(path, 9.0), 5.0);
}

TEST(SplitByFrames, ConsecutiveRunsEquallySpaced) {
  std::vector<DriveLeg> legs = split_by_frames(25, 10, 1.25);
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_EQ(legs[1].images.front(), 10);
  EXPECT_EQ(legs[1].images.back(), 19);
  EXPECT_DOUBLE_EQ(legs[0].odometry_m.back(), 1.25);
  ASSERT_EQ(legs[2].images.size(), 5u);  // the last run is shorter, at the same spacing
  EXPECT_DOUBLE_EQ(legs[2].odometry_m.back(), 1.25 * 4 / 9);
  // A last run of one image is no leg; without a distance the odometry is unknown.
  legs = split_by_frames(21, 10, std::nullopt);
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_TRUE(legs[1].odometry_m.empty());
  EXPECT_TRUE(split_by_frames(1, 10, 1.0).empty());
  EXPECT_THROW(split_by_frames(10, 1, 1.0), InputError);
}

TEST(EveryNthImage, KeepsTheFirstEveryNthAndTheLast) {
  DriveLeg leg;
  for (int k = 0; k < 11; ++k) {
    leg.images.push_back(100 + k);
    leg.odometry_m.push_back(0.1 * k);
  }
  const DriveLeg thin = every_nth_image(leg, 3);
  EXPECT_EQ(thin.images, (std::vector<int>{100, 103, 106, 109, 110}));
  EXPECT_DOUBLE_EQ(thin.odometry_m.back(), 1.0);
  EXPECT_EQ(every_nth_image(leg, 1).images, leg.images);
  EXPECT_THROW(every_nth_image(leg, 0), InputError);
}

TEST(DriveSplitOptions, NonsenseIsAnInputErrorNamingTheField) {
  DriveSplitOptions options;
  options.leg_length_m = 0.0;
  try {
    options.check();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "leg_length_m");
  }
  options = DriveSplitOptions{};
  options.max_heading_change_deg = std::nan("");
  EXPECT_THROW(options.check(), InputError);
  // Legs of a nanometre cut a stretch into billions (1.2e-9 m spent 15 s a stretch).
  for (const double bad : {1e-9, 0.009, 1001.0, std::numeric_limits<double>::infinity()}) {
    options = DriveSplitOptions{};
    options.leg_length_m = bad;
    EXPECT_THROW(options.check(), InputError) << bad;
  }
  for (const double good : {kMinLegLengthM, 1.25, kMaxLegLengthM}) {
    options = DriveSplitOptions{};
    options.leg_length_m = good;
    EXPECT_NO_THROW(options.check()) << good;
  }
}

}  // namespace
}  // namespace omninav
