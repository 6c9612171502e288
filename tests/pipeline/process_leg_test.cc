#include "pipeline/process_leg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "geometry/rigid3.h"

namespace omninav {
namespace {

// A unit-scale leg of five images whose scale frame is frame 3: its translation is a unit vector.
LegMotion unit_scale_leg() {
  LegMotion m;
  m.status = MotionStatus::kOk;
  m.metric = false;
  m.scale_frame = 3;
  for (int k = 0; k < 5; ++k) {
    FrameMotion f;
    f.status = MotionStatus::kOk;
    if (k != 2) {  // frame 2 has no estimate
      f.cam0_from_camk = Rigid3d{rotation_z(0.01 * k), Eigen::Vector3d(k / 3.0, 0.01 * k, 0.0)};
    }
    m.frames.push_back(f);
  }
  m.points.push_back({Eigen::Vector3d(1.0, 2.0, -0.5), 0, 3});
  return m;
}

TEST(AssumeLegLength, UnitScaleLegIsScaledToTheAssumedLength) {
  LegMotion m = unit_scale_leg();
  const LegMotion before = m;
  assume_leg_length(1.25, 5, &m);
  // Frame 3 of 5 lies 3/4 of the 1.25 m leg from frame 0.
  const double metres_per_unit = 1.25 * 3.0 / 4.0;
  EXPECT_NEAR(m.frames[3].cam0_from_camk->translation.norm(),
              metres_per_unit * before.frames[3].cam0_from_camk->translation.norm(), 1e-12);
  for (size_t k = 0; k < m.frames.size(); ++k) {
    ASSERT_EQ(m.frames[k].cam0_from_camk.has_value(), before.frames[k].cam0_from_camk.has_value());
    if (!m.frames[k].cam0_from_camk) continue;
    EXPECT_TRUE(m.frames[k].cam0_from_camk->translation.isApprox(
        metres_per_unit * before.frames[k].cam0_from_camk->translation));
    EXPECT_EQ(m.frames[k].cam0_from_camk->rotation, before.frames[k].cam0_from_camk->rotation);
  }
  EXPECT_TRUE(m.points[0].position_cam0.isApprox(metres_per_unit * before.points[0].position_cam0));
  EXPECT_FALSE(m.metric);  // the scale is assumed, not measured
}

TEST(AssumeLegLength, MetricOrFailedLegsAreLeftAlone) {
  const LegMotion before = unit_scale_leg();
  LegMotion metric = before;
  metric.metric = true;
  assume_leg_length(1.25, 5, &metric);
  EXPECT_EQ(metric.frames[3].cam0_from_camk->translation,
            before.frames[3].cam0_from_camk->translation);
  EXPECT_EQ(metric.points[0].position_cam0, before.points[0].position_cam0);

  LegMotion failed = before;
  failed.status = MotionStatus::kResidualTooLarge;
  assume_leg_length(1.25, 5, &failed);
  EXPECT_EQ(failed.frames[3].cam0_from_camk->translation,
            before.frames[3].cam0_from_camk->translation);
}

// Options are checked where they enter (PipelineOptions::check: InputError naming the field);
// process_leg takes them as checked and refuses, as the caller's bug, the values that would let a
// wrong decision pass as ok (its stages' too), before any work.
TEST(ProcessLeg, UncheckedOptionsAreTheCallersBug) {
  const Calibration calib;  // an empty leg never looks at the camera
  EXPECT_NO_THROW(process_leg(Leg{}, calib, RobotGeometry{}, PipelineOptions{}));
  const auto expect_callers_bug = [&](const std::string& message, auto change) {
    PipelineOptions o;
    change(o);
    EXPECT_THROW(o.check(), InputError) << message;
    try {
      process_leg(Leg{}, calib, RobotGeometry{}, o);
      ADD_FAILURE() << message << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_callers_bug("process_leg: unchecked options: assumed_leg_length_m",
                     [](PipelineOptions& o) { o.assumed_leg_length_m = -1.25; });
  expect_callers_bug("process_leg: unchecked options: max_obstacle_height_m",
                     [](PipelineOptions& o) { o.max_obstacle_height_m = 0.0; });
  expect_callers_bug("process_leg: unchecked options: floor_check.tolerance",
                     [](PipelineOptions& o) { o.floor_check.tolerance = 1.5; });
  expect_callers_bug("estimate_leg_motion: unchecked options: max_rms_growth",
                     [](PipelineOptions& o) { o.motion.max_rms_growth = NAN; });
}

// LegStream::finish processes the leg whose images were added, and no other (the caller's bug).
TEST(LegStream, FinishWantsTheImagesAdded) {
  const Calibration calib;
  const RobotGeometry robot;
  const PipelineOptions options;
  LegStream stream(calib, robot, options);
  Leg leg;
  leg.images.push_back(cv::Mat());  // one image the stream never saw
  EXPECT_THROW(stream.finish(leg), std::invalid_argument);
  LegStream empty(calib, robot, options);
  EXPECT_EQ(empty.finish(Leg{}).motion.status, MotionStatus::kTooFewTracks);
}

}  // namespace
}  // namespace omninav
