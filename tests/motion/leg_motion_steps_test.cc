#include "motion/leg_motion_steps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "camera/calibration.h"
#include "common/error.h"

namespace omninav::motion_steps {
namespace {

TEST(LegPositions, FromOdometryOrEqualSpacing) {
  const LegPositions unit = leg_positions({}, 5);
  EXPECT_FALSE(unit.metric);
  EXPECT_EQ(unit.along, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_DOUBLE_EQ(unit.distance_to(2), 1.0);  // unit scale whatever the frame

  // A bump cut the last step short: the fractions follow the odometry, not the image count.
  const LegPositions p = leg_positions({0.0, 0.5, 1.0, 1.2}, 4);
  EXPECT_TRUE(p.metric);
  EXPECT_DOUBLE_EQ(p.length_m, 1.2);
  EXPECT_NEAR(p.along[1], 0.5 / 1.2, 1e-12);
  EXPECT_NEAR(p.distance_to(2), 1.0, 1e-12);
  EXPECT_TRUE(p.placed(1));
  EXPECT_FALSE(leg_positions({0.0, 0.0, 1.0}, 3).placed(1));  // the robot had not moved yet
}

TEST(LegPositions, RefusesImpossibleOdometry) {
  for (const std::vector<double>& bad :
       std::vector<std::vector<double>>{{0.0, 1.0}, {0.0, 0.6, 0.5}, {0.0, NAN, 1.0}, {0, 0, 0}}) {
    EXPECT_THROW(leg_positions(bad, 3), InputError) << bad.size();
  }
}

// Synthetic tracks: `count` features seen from frame 0 to frame `until`.
void add_tracks(std::vector<Track>* tracks, int count, int until) {
  for (int i = 0; i < count; ++i) {
    Track t;
    t.strength_rank = static_cast<int>(tracks->size());
    for (int k = 0; k <= until; ++k) {
      t.frames.push_back(k);
      t.pixels.emplace_back(0.0, 0.0);
      t.bearings.push_back(Eigen::Vector3d::UnitX());
    }
    tracks->push_back(t);
  }
}

TEST(ChooseAnchor, TheLastFrameWhenEnoughFeaturesSurvive) {
  MotionOptions options;
  std::vector<Track> tracks;
  add_tracks(&tracks, options.min_tracks, 9);
  add_tracks(&tracks, 5, 4);
  const Anchor a = choose_anchor(tracks, std::vector<char>(10, 1), 9, options);
  EXPECT_EQ(a.frame, 9);
  EXPECT_EQ(static_cast<int>(a.spanning.size()), options.min_tracks);
}

// Textureless stretch: features die after frame 6; the anchor is the farthest frame in the
// second half that keeps min_tracks of them, strongest first, and never an unusable one.
TEST(ChooseAnchor, TheFarthestFrameThatKeepsEnoughFeatures) {
  MotionOptions options;
  std::vector<Track> tracks;
  add_tracks(&tracks, 3, 9);
  add_tracks(&tracks, options.min_tracks, 6);
  std::reverse(tracks.begin(), tracks.end());  // strength ranks out of order
  std::vector<char> usable(10, 1);
  Anchor a = choose_anchor(tracks, usable, 9, options);
  EXPECT_EQ(a.frame, 6);
  ASSERT_EQ(static_cast<int>(a.spanning.size()), options.min_tracks + 3);
  for (size_t i = 1; i < a.spanning.size(); ++i) {
    EXPECT_LT(tracks[a.spanning[i - 1]].strength_rank, tracks[a.spanning[i]].strength_rank);
  }
  usable[6] = 0;
  EXPECT_EQ(choose_anchor(tracks, usable, 9, options).frame, 5);
}

TEST(ChooseAnchor, NoneInTheSecondHalfLeavesNoSpanningTracks) {
  MotionOptions options;
  std::vector<Track> tracks;
  add_tracks(&tracks, options.min_tracks, 3);  // only the first third of the leg
  const Anchor a = choose_anchor(tracks, std::vector<char>(10, 1), 9, options);
  EXPECT_EQ(a.frame, 9);
  EXPECT_TRUE(a.spanning.empty());
}

// The gate's checks in their order: each failing quality gives its own status, the earlier
// check winning when several fail.
TEST(JudgeLeg, EachCheckItsStatusInOrder) {
  const MotionOptions o;
  MotionQuality good;
  good.rms_noise_ratio = 1.0;
  good.rms_growth = 0.5;
  good.last_frame_inliers = o.min_last_frame_inliers + 5;
  good.ray_spread_deg = o.min_ray_spread_deg + 5;
  BundleReport converged;
  converged.converged = true;
  EXPECT_EQ(judge_leg(good, converged, true, o), MotionStatus::kOk);
  EXPECT_EQ(judge_leg(good, BundleReport{}, true, o), MotionStatus::kNotConverged);
  EXPECT_EQ(judge_leg(good, BundleReport{}, false, o), MotionStatus::kOk);  // not adjusted

  const auto with = [&](auto change) {
    MotionQuality q = good;
    change(q);
    return judge_leg(q, converged, true, o);
  };
  EXPECT_EQ(with([&](MotionQuality& q) { q.rms_noise_ratio = o.max_rms_noise_ratio * 1.1; }),
            MotionStatus::kResidualTooLarge);
  EXPECT_EQ(with([&](MotionQuality& q) { q.rms_growth = o.max_rms_growth * 1.1; }),
            MotionStatus::kResidualTooLarge);
  EXPECT_EQ(with([&](MotionQuality& q) { q.last_frame_inliers = o.min_last_frame_inliers - 1; }),
            MotionStatus::kPoorCoverage);
  EXPECT_EQ(with([&](MotionQuality& q) { q.ray_spread_deg = o.min_ray_spread_deg * 0.5; }),
            MotionStatus::kPoorCoverage);
  EXPECT_EQ(with([&](MotionQuality& q) {
              q.direction_deviation_deg = o.max_direction_deviation_deg + 1;
            }),
            MotionStatus::kInconsistentMotion);
  EXPECT_EQ(with([&](MotionQuality& q) { q.lateral_error = o.max_lateral_error * 1.1; }),
            MotionStatus::kInconsistentMotion);
  EXPECT_EQ(with([&](MotionQuality& q) { q.progress_error = o.max_progress_error * 1.1; }),
            MotionStatus::kScaleInconsistent);
  EXPECT_EQ(with([&](MotionQuality& q) {
              q.progress_error = o.max_progress_error * 1.1;
              q.rms_noise_ratio = o.max_rms_noise_ratio * 1.1;
            }),
            MotionStatus::kResidualTooLarge);
}

TEST(UsableFrames, MissingFlatAndRepeatedFramesAreMarked) {
  const Calibration calib = load_calibration("default");
  const cv::Size size(calib.camera.width_px(), calib.camera.height_px());
  std::vector<cv::Mat> images;
  for (int k = 0; k < 5; ++k) {
    cv::Mat image(size, CV_8UC1);
    cv::randu(image, 30, 220);
    images.push_back(image);
  }
  images[1] = cv::Mat();
  images[2] = cv::Mat::zeros(size, CV_8UC1);
  images[4] = images[3].clone();
  LegMotion out;
  out.frames.resize(5);
  const std::vector<char> usable = usable_frames(images, calib.camera, MotionOptions{}, &out);
  EXPECT_EQ(usable, (std::vector<char>{1, 0, 0, 1, 0}));
  EXPECT_EQ(out.frames[1].status, MotionStatus::kUnusableFrame);
  EXPECT_EQ(out.frames[4].status, MotionStatus::kUnusableFrame);
}

}  // namespace
}  // namespace omninav::motion_steps
