#include "sim/faults.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

#include "common/error.h"

namespace omninav::sim {
namespace {

// A robot whose images are fresh noise (never two alike) and whose odometry is exact.
class NoiseRobot : public Robot {
 public:
  cv::Mat capture() override {
    cv::Mat image(60, 80, CV_8UC1);
    cv::randu(image, 20, 230);
    ++captures;
    return image;
  }
  double odometry_distance_m() const override { return distance_m; }
  double odometry_rotation_rad() const override { return rotation_rad; }
  bool advance(double d) override {
    distance_m += d;
    return true;
  }
  void rotate(double a) override { rotation_rad += a; }

  int captures = 0;
  double distance_m = 0.0, rotation_rad = 0.0;
};

FaultSpec only(FaultKind kind, double p = 1.0) {
  FaultSpec spec;
  spec[kind] = p;
  return spec;
}

TEST(FaultSpec, ParsesNamesAndProbabilities) {
  const FaultSpec spec = parse_fault_spec("drop=0.05,odom_spike=1,bump=0", "--faults");
  EXPECT_DOUBLE_EQ(spec[FaultKind::kDrop], 0.05);
  EXPECT_DOUBLE_EQ(spec[FaultKind::kOdomSpike], 1.0);
  EXPECT_DOUBLE_EQ(spec[FaultKind::kBump], 0.0);
  EXPECT_TRUE(spec.any());
  EXPECT_EQ(spec.text(), "drop=0.05,odom_spike=1");
  EXPECT_FALSE(parse_fault_spec("", "--faults").any());
  EXPECT_FALSE(parse_fault_spec("none", "--faults").any());
}

TEST(FaultSpec, RefusesUnknownNamesAndBadProbabilities) {
  for (const char* bad : {"smoke=0.1", "drop", "drop=1.5", "drop=-0.1", "drop=nan", "drop=0.1,",
                          "drop=0.1,,black=0.2", "=0.3"}) {
    try {
      parse_fault_spec(bad, "--faults");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--faults: ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
}

TEST(FaultyRobot, NoFaultsPassesEverythingThrough) {
  NoiseRobot inner;
  FaultyRobot robot(inner, FaultSpec{}, 1);
  for (int i = 0; i < 20; ++i) {
    EXPECT_FALSE(robot.capture().empty());
    EXPECT_TRUE(robot.advance(0.1));
  }
  robot.rotate(0.5);
  EXPECT_TRUE(robot.log().empty());
  EXPECT_NEAR(robot.odometry_distance_m(), 2.0, 1e-12);
  EXPECT_NEAR(robot.odometry_rotation_rad(), 0.5, 1e-12);
}

TEST(FaultyRobot, ImageFaults) {
  NoiseRobot inner;
  {
    FaultyRobot robot(inner, only(FaultKind::kDrop), 1);
    EXPECT_TRUE(robot.capture().empty());
    ASSERT_EQ(robot.log().size(), 1u);
    EXPECT_EQ(robot.log()[0].kind, FaultKind::kDrop);
    EXPECT_EQ(robot.log()[0].capture, 1);
  }
  {
    FaultyRobot robot(inner, only(FaultKind::kBlack), 1);
    EXPECT_EQ(cv::countNonZero(robot.capture()), 0);
  }
  {
    // The first image has nothing to repeat; every later one repeats it.
    FaultyRobot robot(inner, only(FaultKind::kFreeze), 1);
    const cv::Mat first = robot.capture();
    const cv::Mat second = robot.capture();
    EXPECT_EQ(cv::countNonZero(first != second), 0);
    ASSERT_EQ(robot.log().size(), 1u);
    EXPECT_EQ(robot.log()[0].capture, 2);
  }
  {
    FaultyRobot robot(inner, only(FaultKind::kExposure), 3);
    for (int i = 0; i < 4; ++i) {
      const cv::Mat image = robot.capture();
      const double gain = robot.log().back().value;
      EXPECT_TRUE(std::abs(gain - 1.4) < 1e-12 || std::abs(gain - 0.6) < 1e-12) << gain;
      // randu(20, 230) has mean 125; the gain scales it (saturation aside).
      EXPECT_NEAR(cv::mean(image)[0], std::min(125.0 * gain, 255.0), 12.0);
    }
  }
}

TEST(FaultyRobot, SlipDrivesHalfAndOdometryReportsAll) {
  NoiseRobot inner;
  FaultyRobot robot(inner, only(FaultKind::kSlip), 1);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(robot.advance(0.25));
  EXPECT_NEAR(inner.distance_m, 0.5, 1e-12);
  EXPECT_NEAR(robot.odometry_distance_m(), 1.0, 1e-12);
  robot.rotate(1.0);
  robot.advance(0.25);  // a new leg: slips again (p = 1), logged once per leg
  ASSERT_EQ(robot.log().size(), 2u);
  EXPECT_EQ(robot.log()[0].leg, 1);
  EXPECT_EQ(robot.log()[1].leg, 2);
}

TEST(FaultyRobot, OdometrySpikeIsOneReading) {
  NoiseRobot inner;
  FaultyRobot robot(inner, only(FaultKind::kOdomSpike), 1);
  robot.advance(0.1);
  EXPECT_NEAR(robot.odometry_distance_m(), 0.1 + kOdomSpikeM, 1e-12);
  EXPECT_NEAR(robot.odometry_distance_m(), 0.1, 1e-12);  // read again: true
}

TEST(FaultyRobot, BumpStopsTheStepPartWay) {
  NoiseRobot inner;
  FaultyRobot robot(inner, only(FaultKind::kBump), 1);
  EXPECT_FALSE(robot.advance(1.0));
  ASSERT_EQ(robot.log().size(), 1u);
  const double fraction = robot.log()[0].value;
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  EXPECT_NEAR(inner.distance_m, fraction, 1e-12);
  EXPECT_NEAR(robot.odometry_distance_m(), fraction, 1e-12);
}

TEST(FaultyRobot, DeterministicForASeedAndAboutTheRateAsked) {
  const auto run = [](uint64_t seed) {
    NoiseRobot inner;
    FaultyRobot robot(inner, parse_fault_spec("drop=0.2,black=0.1", "--faults"), seed);
    std::vector<int> drops;
    for (int i = 0; i < 2000; ++i) robot.capture();
    for (const InjectedFault& f : robot.log()) drops.push_back(f.capture * 10 + int(f.kind));
    return drops;
  };
  const std::vector<int> a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  int dropped = 0;
  for (int v : a) dropped += v % 10 == int(FaultKind::kDrop);
  EXPECT_NEAR(dropped / 2000.0, 0.2, 0.03);
}

}  // namespace
}  // namespace omninav::sim
