#include "motion/leg_motion.h"

#include <gtest/gtest.h>

#include <iostream>

#include "support/rendered_leg.h"

namespace omninav {
namespace {

using testing::corridor_leg;
using testing::render_leg;

struct LegErrors {
  double max_rotation_deg = 0;
  double max_direction_deg = 0;  // frames at least 0.4 m from frame 0
  double last_length_ratio = 0;
};

LegErrors errors_of(const LegMotion& motion, const testing::RenderedLeg& leg) {
  LegErrors e;
  for (size_t k = 1; k < motion.frames.size(); ++k) {
    EXPECT_EQ(motion.frames[k].status, MotionStatus::kOk) << "frame " << k;
    if (!motion.frames[k].cam0_from_camk) continue;
    const Rigid3d& est = *motion.frames[k].cam0_from_camk;
    const Rigid3d& truth = leg.cam0_from_camk[k];
    e.max_rotation_deg = std::max(e.max_rotation_deg, testing::rotation_error_deg(est, truth));
    if (truth.translation.norm() >= 0.4) {
      e.max_direction_deg =
          std::max(e.max_direction_deg, testing::translation_direction_error_deg(est, truth));
    }
  }
  if (motion.frames.back().cam0_from_camk) {
    e.last_length_ratio = motion.frames.back().cam0_from_camk->translation.norm() /
                          leg.cam0_from_camk.back().translation.norm();
  }
  return e;
}

TEST(LegMotion, CorridorLegsWithinTolerance) {
  for (const auto& spec : {corridor_leg(0.0, 2.0, 90.0, 0.5), corridor_leg(0.25, 8.0, 85.0, -0.8),
                           corridor_leg(-0.2, 13.0, 97.0, 0.3)}) {
    const testing::RenderedLeg leg = render_leg(spec);
    const LegMotion motion = estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
    ASSERT_EQ(motion.status, MotionStatus::kOk);
    EXPECT_TRUE(motion.metric);
    const LegErrors e = errors_of(motion, leg);
    std::cout << "leg at y=" << spec.start.position_m.y() << ": tracks " << motion.tracking.tracks.size()
              << ", chosen " << motion.chosen_feature_count << ", ransac inliers "
              << motion.ransac_inliers << ", points " << motion.points.size() << ", rms "
              << motion.bundle.initial_rms_rad << " -> " << motion.bundle.final_rms_rad
              << ", rot " << e.max_rotation_deg << " deg, dir " << e.max_direction_deg
              << " deg, length ratio " << e.last_length_ratio << ", ms " << motion.tracking_ms
              << "/" << motion.ransac_ms << "/" << motion.bundle_adjustment_ms << "\n";
    EXPECT_LT(e.max_rotation_deg, 0.3);
    EXPECT_LT(e.max_direction_deg, 2.0);
    EXPECT_NEAR(e.last_length_ratio, 1.0, 0.03);
  }
}

}  // namespace
}  // namespace omninav
