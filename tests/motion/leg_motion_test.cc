#include "motion/leg_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "common/error.h"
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
    const LegMotion motion =
        estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
    ASSERT_EQ(motion.status, MotionStatus::kOk);
    EXPECT_TRUE(motion.metric);
    const LegErrors e = errors_of(motion, leg);
    std::cout << "leg at y=" << spec.start.position_m.y() << ": tracks "
              << motion.tracking.tracks.size() << ", chosen " << motion.chosen_feature_count
              << ", ransac inliers " << motion.ransac_inliers << ", points " << motion.points.size()
              << ", rms " << motion.bundle.initial_rms_rad << " -> " << motion.bundle.final_rms_rad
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

namespace omninav {
namespace {

TEST(LegMotion, BlankOrMissingFramesGetAStatusNotAPose) {
  testing::RenderedLeg leg = render_leg(corridor_leg(0.1, 9.0, 92.0, 0.4));
  leg.images[4] = cv::Mat::zeros(leg.images[4].size(), CV_8UC1);  // a black frame
  leg.images[6] = cv::Mat();                                      // a missing frame
  const LegMotion motion =
      estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
  ASSERT_EQ(motion.status, MotionStatus::kOk);
  EXPECT_EQ(motion.frames[4].status, MotionStatus::kUnusableFrame);
  EXPECT_EQ(motion.frames[6].status, MotionStatus::kUnusableFrame);
  EXPECT_FALSE(motion.frames[4].cam0_from_camk.has_value());
  EXPECT_FALSE(motion.frames[6].cam0_from_camk.has_value());
  ASSERT_TRUE(motion.frames[9].cam0_from_camk.has_value());
  EXPECT_LT(testing::rotation_error_deg(*motion.frames[9].cam0_from_camk, leg.cam0_from_camk[9]),
            0.5);
  EXPECT_LT(testing::translation_direction_error_deg(*motion.frames[9].cam0_from_camk,
                                                     leg.cam0_from_camk[9]),
            2.0);

  leg.images[0] = cv::Mat::zeros(leg.images[0].size(), CV_8UC1);
  const LegMotion no_reference =
      estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
  EXPECT_EQ(no_reference.status, MotionStatus::kUnusableFrame);
  for (const FrameMotion& f : no_reference.frames) EXPECT_FALSE(f.cam0_from_camk.has_value());
}

TEST(LegMotion, NoTranslationGivesRotationOnly) {
  testing::LegSpec spec = corridor_leg(0.0, 6.0, 90.0, 2.0);
  spec.length_m = 0.005;  // the robot barely moves, but turns by 2 deg
  const testing::RenderedLeg leg = render_leg(spec);
  const LegMotion motion =
      estimate_leg_motion(leg.images, leg.calib.camera, 0.005, MotionOptions{});
  EXPECT_EQ(motion.status, MotionStatus::kInsufficientTranslation);
  for (size_t k = 1; k < motion.frames.size(); ++k) {
    EXPECT_EQ(motion.frames[k].status, MotionStatus::kInsufficientTranslation);
    ASSERT_TRUE(motion.frames[k].cam0_from_camk.has_value());
    EXPECT_EQ(motion.frames[k].cam0_from_camk->translation, Eigen::Vector3d::Zero());
    EXPECT_LT(testing::rotation_error_deg(*motion.frames[k].cam0_from_camk, leg.cam0_from_camk[k]),
              0.2);
  }
}

TEST(LegMotion, FeaturelessImagesGiveTooFewTracks) {
  const Calibration calib = load_calibration("default");
  std::vector<cv::Mat> images;
  for (int k = 0; k < 6; ++k) {
    cv::Mat image(calib.camera.height_px(), calib.camera.width_px(), CV_8UC1);
    for (int row = 0; row < image.rows; ++row) {
      for (int col = 0; col < image.cols; ++col)
        image.at<unsigned char>(row, col) = static_cast<unsigned char>((row + col) / 8);
    }
    images.push_back(image);  // a smooth ramp: texture-free but not blank
  }
  const LegMotion motion = estimate_leg_motion(images, calib.camera, 1.0, MotionOptions{});
  EXPECT_EQ(motion.status, MotionStatus::kTooFewTracks);
  for (size_t k = 1; k < motion.frames.size(); ++k)
    EXPECT_FALSE(motion.frames[k].cam0_from_camk.has_value());
}

TEST(LegMotion, WithoutOdometryTranslationIsAUnitDirection) {
  const testing::RenderedLeg leg = render_leg(corridor_leg(0.0, 11.0, 90.0, 0.3));
  const LegMotion motion =
      estimate_leg_motion(leg.images, leg.calib.camera, std::nullopt, MotionOptions{});
  ASSERT_EQ(motion.status, MotionStatus::kOk);
  EXPECT_FALSE(motion.metric);
  EXPECT_NEAR(motion.frames.back().cam0_from_camk->translation.norm(), 1.0, 1e-9);
  EXPECT_LT(testing::translation_direction_error_deg(*motion.frames.back().cam0_from_camk,
                                                     leg.cam0_from_camk.back()),
            2.0);
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {

// Seventeen legs spread along the corridor with random offsets, headings (+-12 deg) and drift:
// every leg must be estimated; the typical leg meets the issue's accuracy, and none is far off.
TEST(LegMotion, CorridorSweep) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(-0.4, 0.4), heading(-12.0, 12.0), drift(-1.0, 1.0);
  std::vector<double> rotations, directions;
  for (double y = 1.0; y < 17.5; y += 1.0) {
    testing::LegSpec spec = corridor_leg(offset(rng), y, 90.0 + heading(rng), drift(rng));
    spec.seed = static_cast<uint64_t>(y * 10);
    const testing::RenderedLeg leg = render_leg(spec);
    const LegMotion motion =
        estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
    ASSERT_EQ(motion.status, MotionStatus::kOk) << "leg at y = " << y;
    const LegErrors e = errors_of(motion, leg);
    rotations.push_back(e.max_rotation_deg);
    directions.push_back(e.max_direction_deg);
  }
  std::sort(rotations.begin(), rotations.end());
  std::sort(directions.begin(), directions.end());
  const size_t mid = rotations.size() / 2;
  std::cout << "sweep of " << rotations.size() << " legs: rotation median " << rotations[mid]
            << " max " << rotations.back() << " deg; direction median " << directions[mid]
            << " max " << directions.back() << " deg\n";
  EXPECT_LT(rotations[mid], 0.3);
  EXPECT_LT(directions[mid], 2.0);
  EXPECT_LT(rotations.back(), 1.0);
  EXPECT_LT(directions.back(), 3.0);
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {

// The corner world's first leg sees few corners: too few survive from frame 0 to the last frame
// for the anchor pair, and the poses are chained frame to frame before bundle adjustment.
TEST(LegMotion, CornerLegs) {
  for (double y : {1.5, 2.5, 3.8}) {
    testing::LegSpec spec = corridor_leg(0.0, y, 90.0, 0.3);
    spec.world = "corner";
    const testing::RenderedLeg leg = render_leg(spec);
    const LegMotion motion =
        estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
    ASSERT_EQ(motion.status, MotionStatus::kOk) << "y = " << y;
    const LegErrors e = errors_of(motion, leg);
    std::cout << "corner leg at y=" << y << ": anchor " << motion.anchor_frame << ", rot "
              << e.max_rotation_deg << " deg, dir " << e.max_direction_deg << " deg\n";
    // Fewer, more clustered corners than in the corridor: measured 0.09-0.6 deg.
    EXPECT_LT(e.max_rotation_deg, 1.0);
    EXPECT_LT(e.max_direction_deg, 2.0);
  }
}

}  // namespace
}  // namespace omninav

// The quality gate: legs built to fail must not come out ok, and good legs of
// several cameras must pass.
namespace omninav {
namespace {

// As process_leg sets them: the robot drives along its x axis.
MotionOptions gate_options(const Calibration& calib) {
  MotionOptions options;
  options.forward_direction = calib.mount.forward_in_cam();
  return options;
}

void print_quality(const std::string& what, const LegMotion& m) {
  const MotionQuality& q = m.quality;
  std::cout << what << ": " << to_string(m.status) << ", anchor " << m.anchor_frame
            << ", converged " << m.bundle.converged << " (" << m.bundle.iterations
            << " it), rms/noise " << q.rms_noise_ratio << ", growth " << q.rms_growth
            << ", last-frame inliers " << q.last_frame_inliers << ", spread " << q.ray_spread_deg
            << " deg, progress " << q.progress_error << ", lateral " << q.lateral_error
            << ", direction " << q.direction_deviation_deg << " deg\n";
}

// Not ok, and no pose a consumer could take for an estimate: none at all, or (no translation
// measurable) rotations with a zero translation.
void expect_refused(const LegMotion& m, const std::string& what) {
  print_quality(what, m);
  EXPECT_NE(m.status, MotionStatus::kOk) << what;
  for (size_t k = 1; k < m.frames.size(); ++k) {
    const FrameMotion& f = m.frames[k];
    EXPECT_NE(f.status, MotionStatus::kOk) << what << ", frame " << k;
    if (m.status == MotionStatus::kInsufficientTranslation && f.cam0_from_camk) {
      EXPECT_EQ(f.cam0_from_camk->translation, Eigen::Vector3d::Zero()) << what << ", frame " << k;
    } else {
      EXPECT_FALSE(f.cam0_from_camk.has_value()) << what << ", frame " << k;
    }
  }
}

// The leg the failure cases are made from; untouched it is ok.
testing::RenderedLeg base_leg() {
  return render_leg(corridor_leg(0.1, 7.0, 92.0, 0.4));
}

TEST(LegMotionGate, GoodLegsOfOtherCamerasPass) {
  // A hyperboloid camera seeing more ceiling and less floor than the default: elevation -61 to +30
  // deg instead of -70 to +15.
  const char* wide = R"(model: hyperboloid
image: {width: 800, height: 800}
mirror: {a: 0.030, b: 0.020}
focal_px: 300.0
principal_point: [399.5, 399.5]
valid_radius_px: [45.0, 390.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
)";
  const std::vector<std::pair<std::string, Calibration>> cameras = {
      {"mei_1280x960", load_calibration("mei_1280x960")},
      {"ocam_1024x768", load_calibration("ocam_1024x768")},
      {"mei_640x480", load_calibration("mei_640x480")},
      {"hyperboloid f300", parse_calibration(wide, "hyperboloid f300")}};
  testing::LegSpec corner = corridor_leg(0.0, 2.5, 90.0, 0.3);
  corner.world = "corner";
  const std::vector<testing::LegSpec> specs = {corridor_leg(0.14, 9.0, 94.0, 0.6),
                                               corridor_leg(-0.35, 6.0, 115.0, 0.0), corner};
  for (const auto& [name, calib] : cameras) {
    for (const testing::LegSpec& spec : specs) {
      const testing::RenderedLeg leg = render_leg(spec, calib);
      const LegMotion m =
          estimate_leg_motion(leg.images, calib.camera, leg.distance_m, gate_options(calib));
      const std::string what =
          name + ", " + spec.world + " leg at y = " + std::to_string(spec.start.position_m.y());
      print_quality(what, m);
      ASSERT_EQ(m.status, MotionStatus::kOk) << what;
      const Rigid3d& last = *m.frames.back().cam0_from_camk;
      EXPECT_LT(testing::rotation_error_deg(last, leg.cam0_from_camk.back()), 1.0) << what;
      EXPECT_LT(testing::translation_direction_error_deg(last, leg.cam0_from_camk.back()), 3.0)
          << what;
    }
  }
}

// Each check, tightened until the good leg fails it, gives its own status and takes the poses.
TEST(LegMotionGate, EachCheckHasItsStatus) {
  const testing::RenderedLeg leg = base_leg();
  const MotionOptions defaults = gate_options(leg.calib);
  const LegMotion good =
      estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, defaults);
  print_quality("untouched", good);
  ASSERT_EQ(good.status, MotionStatus::kOk);
  const MotionQuality& q = good.quality;
  const auto with = [&](auto change) {
    MotionOptions o = defaults;
    change(o);
    return estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, o);
  };
  const std::vector<std::pair<MotionStatus, LegMotion>> cases = {
      {MotionStatus::kNotConverged, with([](MotionOptions& o) { o.bundle.max_iterations = 2; })},
      {MotionStatus::kResidualTooLarge,
       with([&](MotionOptions& o) { o.max_rms_noise_ratio = 0.5 * q.rms_noise_ratio; })},
      {MotionStatus::kResidualTooLarge,
       with([&](MotionOptions& o) { o.max_rms_growth = 0.5 * q.rms_growth; })},
      {MotionStatus::kPoorCoverage,
       with([&](MotionOptions& o) { o.min_last_frame_inliers = q.last_frame_inliers + 1; })},
      {MotionStatus::kPoorCoverage,
       with([&](MotionOptions& o) { o.min_ray_spread_deg = 2.0 * q.ray_spread_deg; })},
      {MotionStatus::kInconsistentMotion,
       with([&](MotionOptions& o) { o.max_lateral_error = 0.5 * q.lateral_error; })},
      {MotionStatus::kScaleInconsistent,
       with([&](MotionOptions& o) { o.max_progress_error = 0.5 * q.progress_error; })},
  };
  for (const auto& [expected, m] : cases) {
    expect_refused(m, "expecting " + to_string(expected));
    EXPECT_EQ(m.status, expected);
  }
}

// Only a wedge of azimuths (width_deg, around 17 deg) keeps the scene; elsewhere flat grey and
// sensor noise.
std::vector<cv::Mat> keep_wedge(const testing::RenderedLeg& leg, double width_deg) {
  const Camera& camera = leg.calib.camera;
  cv::Mat keep(camera.height_px(), camera.width_px(), CV_8UC1, cv::Scalar(0));
  for (int row = 0; row < keep.rows; ++row) {
    for (int col = 0; col < keep.cols; ++col) {
      const auto ray = camera.unproject(Eigen::Vector2d(col, row));
      if (ray && std::abs(std::atan2(ray->y(), ray->x()) - 0.3) < 0.5 * width_deg * M_PI / 180.0) {
        keep.at<unsigned char>(row, col) = 255;
      }
    }
  }
  cv::RNG rng(3);
  std::vector<cv::Mat> images;
  for (const cv::Mat& image : leg.images) {
    cv::Mat noise(image.size(), CV_8UC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat blank = cv::Mat(image.size(), CV_8UC1, cv::Scalar(120)) + noise;
    image.copyTo(blank, keep);
    images.push_back(blank);
  }
  return images;
}

TEST(LegMotionGate, NearlyBlankLegIsRefusedOrRight) {
  const testing::RenderedLeg leg = base_leg();
  const MotionOptions options = gate_options(leg.calib);
  // A 20 deg wedge: too little to tell.
  expect_refused(
      estimate_leg_motion(keep_wedge(leg, 20.0), leg.calib.camera, leg.distance_m, options),
      "20 deg wedge");
  // A 40 deg wedge (the papers' 8-point alone refused it): with the planar solver and the floor
  // prior it may be estimated, then right.
  const LegMotion m =
      estimate_leg_motion(keep_wedge(leg, 40.0), leg.calib.camera, leg.distance_m, options);
  print_quality("40 deg wedge", m);
  if (m.status == MotionStatus::kOk) {
    const Rigid3d& last = *m.frames.back().cam0_from_camk;
    EXPECT_LT(testing::rotation_error_deg(last, leg.cam0_from_camk.back()), 1.0);
    EXPECT_LT(testing::translation_direction_error_deg(last, leg.cam0_from_camk.back()), 5.0);
  } else {
    expect_refused(m, "40 deg wedge");
  }
  MotionOptions seeds = options;
  seeds.solver = RelativePoseSolver::kEightPoint;
  seeds.floor_prior = false;
  expect_refused(
      estimate_leg_motion(keep_wedge(leg, 40.0), leg.calib.camera, leg.distance_m, seeds),
      "40 deg wedge, the seeds' path");
}

TEST(LegMotionGate, PureRotationIsNotOkAndMakesUpNoTranslation) {
  testing::LegSpec spec = corridor_leg(0.1, 7.0, 92.0, 10.0);
  spec.length_m = 0.0;  // turning on the spot by 10 deg
  const testing::RenderedLeg leg = render_leg(spec);
  const MotionOptions options = gate_options(leg.calib);
  // The wheels claim the whole leg (slipping), or there is no odometry.
  expect_refused(estimate_leg_motion(leg.images, leg.calib.camera, 1.25, options),
                 "rotation, odometry 1.25 m");
  expect_refused(estimate_leg_motion(leg.images, leg.calib.camera, std::nullopt, options),
                 "rotation, no odometry");
}

TEST(LegMotionGate, ShuffledFramesAreNotOk) {
  const testing::RenderedLeg leg = base_leg();
  const MotionOptions options = gate_options(leg.calib);
  ASSERT_EQ(estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, options).status,
            MotionStatus::kOk);
  // Fixed permutations (std::shuffle differs between standard libraries).
  for (const std::vector<int>& order :
       std::vector<std::vector<int>>{{0, 5, 2, 8, 1, 9, 3, 7, 4, 6},
                                     {3, 0, 7, 1, 9, 4, 2, 8, 5, 6},
                                     {0, 1, 2, 3, 7, 5, 6, 4, 8, 9},
                                     {9, 8, 7, 6, 5, 4, 3, 2, 1, 0}}) {
    std::vector<cv::Mat> images;
    std::string name = "order";
    for (int k : order) {
      images.push_back(leg.images[k]);
      name += ' ';
      name += std::to_string(k);
    }
    expect_refused(estimate_leg_motion(images, leg.calib.camera, leg.distance_m, options), name);
  }
}

TEST(LegMotionGate, HalfTheFramesFromAnotherPlaceAreNotOk) {
  const testing::RenderedLeg leg = base_leg();
  const MotionOptions options = gate_options(leg.calib);
  for (const testing::LegSpec& spec :
       {corridor_leg(-0.2, 2.0, 88.0, 0.4), corridor_leg(-0.2, 5.5, 88.0, 0.4),
        corridor_leg(-0.2, 12.0, 88.0, 0.4)}) {
    const testing::RenderedLeg other = render_leg(spec);
    std::vector<cv::Mat> images = leg.images;
    for (size_t k = images.size() / 2; k < images.size(); ++k) images[k] = other.images[k];
    expect_refused(estimate_leg_motion(images, leg.calib.camera, leg.distance_m, options),
                   "frames 5-9 from y = " + std::to_string(spec.start.position_m.y()));
  }
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {

// The floor models (MotionOptions::level_model). A robot on a flat floor keeps the level model.
// One that pitches and rolls on an uneven floor (0.5 deg of pitch and 0.25 of roll at the last
// frame, 0.56 deg in all) is adjusted free, and right, where the level model, forced, is off by
// half the tilt and several times the free model's error.
TEST(LegMotionFloorModel, LevelLegStaysLevelTiltingLegGoesFree) {
  testing::LegSpec spec = corridor_leg(0.1, 7.0, 92.0, 0.4);
  const testing::RenderedLeg level = render_leg(spec);
  const MotionOptions options;
  const LegMotion level_motion =
      estimate_leg_motion(level.images, level.calib.camera, level.distance_m, options);
  ASSERT_EQ(level_motion.status, MotionStatus::kOk);
  EXPECT_EQ(level_motion.floor_model, FloorModel::kLevel);
  EXPECT_LT(errors_of(level_motion, level).max_rotation_deg, 0.2);

  spec.tilt_wobble_deg = 0.5;
  const testing::RenderedLeg tilted = render_leg(spec);
  const LegMotion free_motion =
      estimate_leg_motion(tilted.images, tilted.calib.camera, tilted.distance_m, options);
  std::cout << "tilting leg: level rms " << free_motion.level_rms_rad << ", free rms "
            << free_motion.free_rms_rad << "\n";
  ASSERT_EQ(free_motion.status, MotionStatus::kOk);
  EXPECT_EQ(free_motion.floor_model, FloorModel::kFree);
  const double free_error = errors_of(free_motion, tilted).max_rotation_deg;
  EXPECT_LT(free_error, 0.3);

  MotionOptions forced = options;
  forced.level_max_rms_excess = 1e9;  // always the level model
  const LegMotion forced_motion =
      estimate_leg_motion(tilted.images, tilted.calib.camera, tilted.distance_m, forced);
  EXPECT_EQ(forced_motion.floor_model, FloorModel::kLevel);
  if (forced_motion.status == MotionStatus::kOk) {
    const Rigid3d& last = *forced_motion.frames.back().cam0_from_camk;
    const double forced_error = testing::rotation_error_deg(last, tilted.cam0_from_camk.back());
    std::cout << "tilting leg: rotation error free " << free_error << " deg, level forced "
              << forced_error << " deg\n";
    EXPECT_GT(forced_error, 0.25);
    EXPECT_GT(forced_error, 2.0 * free_error);
  }
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {

// A bump stops the robot just as it starts its last step: the last image is taken
// where the one before was. The odometry of each image says so and the motion follows it: every
// frame lies where the truth is, to 2 cm. Taken as equally spaced over the same distance, frame 8
// would be expected 11 % of the leg short of where it is, and the quality gate would refuse a
// good leg (kScaleInconsistent: progress off by more than 10 %), as the navigator's legs cut short
// by a bump once were.
TEST(LegMotion, OdometryPerImageScalesALegCutShortByABump) {
  testing::LegSpec spec = corridor_leg(0.0, 4.0, 90.0, 0.3);
  spec.last_step_fraction = 0.0;
  const testing::RenderedLeg leg = render_leg(spec);
  ASSERT_EQ(leg.odometry_m.size(), leg.images.size());
  const LegMotion motion =
      estimate_leg_motion(leg.images, leg.calib.camera, leg.odometry_m, MotionOptions{});
  ASSERT_EQ(motion.status, MotionStatus::kOk) << to_string(motion.status);
  ASSERT_TRUE(motion.metric);
  EXPECT_LT(motion.quality.progress_error, 0.03);
  double worst_m = 0.0;
  for (size_t k = 1; k < leg.images.size(); ++k) {
    ASSERT_TRUE(motion.frames[k].cam0_from_camk.has_value()) << k;
    const double truth = leg.cam0_from_camk[k].translation.norm();
    worst_m =
        std::max(worst_m, std::abs(motion.frames[k].cam0_from_camk->translation.norm() - truth));
  }
  EXPECT_LT(worst_m, 0.02);
  const LegMotion equal =
      estimate_leg_motion(leg.images, leg.calib.camera, leg.distance_m, MotionOptions{});
  EXPECT_EQ(equal.status, MotionStatus::kScaleInconsistent) << to_string(equal.status);
  // The odometry a caller gives is checked: one value per image, not decreasing.
  std::vector<double> short_list(leg.odometry_m.begin(), leg.odometry_m.end() - 1);
  EXPECT_THROW(estimate_leg_motion(leg.images, leg.calib.camera, short_list, MotionOptions{}),
               InputError);
  std::vector<double> backwards = leg.odometry_m;
  backwards[3] = backwards[5];
  EXPECT_THROW(estimate_leg_motion(leg.images, leg.calib.camera, backwards, MotionOptions{}),
               InputError);
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {

// The running motion (what the edges follow during the leg) is close to the truth on a corridor
// leg, and there is none for frame 0, without odometry, or without movement.
TEST(LegMotionStream, RunningPoseNearTheTruthWithOdometryOnly) {
  const testing::RenderedLeg leg = render_leg(corridor_leg(0.25, 8.0, 85.0, -0.8));
  LegMotionStream with(leg.calib.camera, MotionOptions{});
  LegMotionStream without(leg.calib.camera, MotionOptions{});
  LegMotionStream standing(leg.calib.camera, MotionOptions{});
  int posed = 0;
  for (size_t k = 0; k < leg.images.size(); ++k) {
    with.add(leg.images[k], leg.odometry_m[k]);
    without.add(leg.images[k]);
    standing.add(leg.images[k], 0.0);
    EXPECT_FALSE(without.running_pose()) << "frame " << k;
    EXPECT_FALSE(standing.running_pose()) << "frame " << k;
    if (k == 0) {
      EXPECT_FALSE(with.running_pose());
      continue;
    }
    if (!with.running_pose()) continue;
    ++posed;
    const Rigid3d& truth = leg.cam0_from_camk[k];
    EXPECT_LT(testing::rotation_error_deg(*with.running_pose(), truth), 0.3) << "frame " << k;
    EXPECT_LT((with.running_pose()->translation - truth.translation).norm(),
              0.05 * truth.translation.norm())
        << "frame " << k;
  }
  EXPECT_EQ(posed, static_cast<int>(leg.images.size()) - 1);
}

}  // namespace
}  // namespace omninav
