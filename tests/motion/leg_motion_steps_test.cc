#include "motion/leg_motion_steps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>

#include "camera/calibration.h"
#include "common/error.h"
#include "geometry/bearing.h"
#include "support/test_util.h"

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

TEST(LegMotionStream, MissingFlatAndRepeatedFramesAreMarked) {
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
  // Each frame is judged as it arrives (LegMotionStream::add), against the one before it.
  LegMotionStream stream(calib.camera, MotionOptions{});
  for (const cv::Mat& image : images) stream.add(image);
  const LegMotion out = stream.finish(equally_spaced_odometry(1.0, 5));
  ASSERT_EQ(out.frames.size(), 5u);
  for (int k : {1, 2, 4}) EXPECT_EQ(out.frames[k].status, MotionStatus::kUnusableFrame) << k;
  for (int k : {0, 3}) EXPECT_NE(out.frames[k].status, MotionStatus::kUnusableFrame) << k;
}

// ---- a synthetic leg: rays of known points from known poses, no images ----

constexpr double kDeg = M_PI / 180.0;

// Cameras along +x, frame k at k * step_m and yawed by k * yaw_rad about the vertical (z, the
// camera is mounted z-up): cam0_from_camk. A robot that drives straight on a floor.
std::vector<Rigid3d> poses_along_x(int frames, double step_m, double yaw_rad) {
  std::vector<Rigid3d> poses;
  for (int k = 0; k < frames; ++k) {
    poses.push_back({rotation_z(k * yaw_rad), Eigen::Vector3d(k * step_m, 0.0, 0.0)});
  }
  return poses;
}

// Points on the walls of a corridor around the leg (frame 0, metres): 1 to 1.5 m to either side,
// from 2 m behind frame 0 to 5 m ahead, below and above the camera.
std::vector<Eigen::Vector3d> corridor_points(int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> along(-2.0, 5.0), side(1.0, 1.5), height(-1.0, 1.2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    points.emplace_back(along(rng), (i % 2 ? 1.0 : -1.0) * side(rng), height(rng));
  }
  return points;
}

// The ray of point x0 (frame 0) in camera `cam0_from_camk`, turned by about noise_rad at random.
Eigen::Vector3d ray_of(const Eigen::Vector3d& x0, const Rigid3d& cam0_from_camk,
                       std::mt19937* rng = nullptr, double noise_rad = 0.0) {
  const Eigen::Vector3d r = (cam0_from_camk.inverse() * x0).normalized();
  if (!rng || noise_rad == 0.0) return r;
  std::normal_distribution<double> n(0.0, noise_rad);
  Eigen::Vector3d e1, e2;
  tangent_basis(r, &e1, &e2);
  return (r + n(*rng) * e1 + n(*rng) * e2).normalized();
}

// A track of point x0 seen in `frames` (strength rank: its place in `tracks`).
void add_track(std::vector<Track>* tracks, const Eigen::Vector3d& x0,
               const std::vector<Rigid3d>& cam0_from_camk, const std::vector<int>& frames,
               std::mt19937* rng = nullptr, double noise_rad = 0.0) {
  Track t;
  t.strength_rank = static_cast<int>(tracks->size());
  for (int k : frames) {
    t.frames.push_back(k);
    t.pixels.emplace_back(0.0, 0.0);
    t.bearings.push_back(ray_of(x0, cam0_from_camk[k], rng, noise_rad));
  }
  tracks->push_back(t);
}

std::vector<int> frames_upto(int last) {
  std::vector<int> frames;
  for (int k = 0; k <= last; ++k) frames.push_back(k);
  return frames;
}

std::vector<int> first_ids(int count) {
  std::vector<int> ids;
  for (int i = 0; i < count; ++i) ids.push_back(i);
  return ids;
}

double rotation_error_deg(const Rigid3d& a, const Rigid3d& b) {
  return rotation_angle_between(a.rotation, b.rotation) / kDeg;
}

// The curve is sampled every `step` features of the anchor's strongest first; 60 true features
// and then 40 mismatches (random rays in the anchor frame): no outliers while only true ones are
// used, one more per mismatch after them, and the chosen count stops before the mismatches.
TEST(FeatureCount, SamplesTheOutlierCurveAndStopsBeforeTheMismatches) {
  std::mt19937 rng(11);
  const std::vector<Rigid3d> poses = poses_along_x(5, 0.3, 0.5 * kDeg);
  std::vector<Track> tracks;
  for (const Eigen::Vector3d& x : corridor_points(60, rng)) add_track(&tracks, x, poses, {0, 4});
  for (const Eigen::Vector3d& x : corridor_points(40, rng)) {
    add_track(&tracks, x, poses, {0, 4});
    tracks.back().bearings[1] = omninav::testing::random_unit(rng);
  }
  const Anchor anchor{4, first_ids(100)};
  const MotionOptions options;
  LegMotion out;
  const int chosen = feature_count(tracks, anchor, options, &out);

  ASSERT_EQ(out.feature_counts.size(), 10u);
  for (size_t i = 0; i < out.feature_counts.size(); ++i) {
    const int count = out.feature_counts[i];
    EXPECT_EQ(count, 10 * static_cast<int>(i + 1));
    // A random ray may happen to lie near its epipolar plane: a few mismatches pass as inliers.
    const int mismatches = std::max(0, count - 60);
    EXPECT_LE(out.outlier_counts[i], mismatches) << count;
    EXPECT_GE(out.outlier_counts[i], mismatches - 3) << count;
  }
  EXPECT_GE(chosen, options.min_tracks);
  EXPECT_LE(chosen, 60);
}

TEST(FeatureCount, AllSpanningFeaturesWhenNotAutomaticOrTooFew) {
  std::mt19937 rng(12);
  const std::vector<Rigid3d> poses = poses_along_x(5, 0.3, 0.0);
  std::vector<Track> tracks;
  for (const Eigen::Vector3d& x : corridor_points(100, rng)) add_track(&tracks, x, poses, {0, 4});
  MotionOptions manual;
  manual.feature_count.automatic = false;
  LegMotion out;
  EXPECT_EQ(feature_count(tracks, {4, first_ids(100)}, manual, &out), 100);
  EXPECT_TRUE(out.feature_counts.empty());
  // Fewer than window_a + step: too short a curve for one slope.
  const MotionOptions options;
  const int few = options.feature_count.window_a + options.feature_count.step - 1;
  EXPECT_EQ(feature_count(tracks, {4, first_ids(few)}, options, &out), few);
  EXPECT_TRUE(out.feature_counts.empty());
}

// Each frame's initial pose is its own two-view motion with frame 0 where it has one: the true
// direction even when the anchor's pose is off (here by 5 cm sideways); a frame without one (an
// unusable frame) is placed along the anchor's translation at its fraction of the leg.
TEST(InitialPoses, EachFrameFromItsOwnTwoViewMotionOrAlongTheAnchor) {
  std::mt19937 rng(13);
  const std::vector<Rigid3d> truth = poses_along_x(5, 0.3, 0.5 * kDeg);
  std::vector<Track> tracks;
  for (const Eigen::Vector3d& x : corridor_points(40, rng)) {
    add_track(&tracks, x, truth, frames_upto(4));
  }
  std::vector<char> usable(5, 1);
  usable[2] = 0;
  Rigid3d cam0_from_anchor = truth[4];
  cam0_from_anchor.translation.y() += 0.05;
  const double scale = truth[4].translation.norm();
  const std::vector<double> along = {0.0, 0.25, 0.5, 0.75, 1.0};
  const std::vector<Rigid3d> init =
      initial_poses(tracks, std::vector<char>(tracks.size(), 0), usable, 4, 4, cam0_from_anchor,
                    scale, along, MotionOptions{});

  ASSERT_EQ(init.size(), 5u);
  EXPECT_EQ(init[0].translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(init[4].translation, cam0_from_anchor.translation);  // the anchor's own, as given
  for (int k : {1, 3}) {
    EXPECT_LT(angle_between(init[k].translation, truth[k].translation) / kDeg, 0.1) << k;
    EXPECT_NEAR(init[k].translation.norm(), truth[k].translation.norm(), 1e-6) << k;
    EXPECT_LT(rotation_error_deg(init[k], truth[k]), 0.01) << k;
  }
  EXPECT_LT((init[2].translation - 0.5 * cam0_from_anchor.translation).norm(), 1e-12);
  EXPECT_GT(angle_between(init[2].translation, truth[2].translation) / kDeg, 2.0);
  EXPECT_LT(rotation_error_deg(init[2], truth[2]), 1e-9);  // halfway to the anchor's yaw
}

// Rotation only: each usable frame's rotation from the rays of the inlier tracks it sees (an
// outlier track not among them would spoil it), no translation; a frame seeing fewer than
// kMinRotationRays of them, and an unusable frame, get nothing.
TEST(RotationOnlyFrames, RotationsFromTheInlierRaysAndNoTranslation) {
  std::mt19937 rng(14);
  const std::vector<Rigid3d> truth = poses_along_x(5, 0.0, 1.0 * kDeg);
  std::vector<Track> tracks;
  const std::vector<Eigen::Vector3d> points = corridor_points(23, rng);
  for (int i = 0; i < 20; ++i) add_track(&tracks, points[i], truth, frames_upto(3));
  for (int i = 20; i < 22; ++i) add_track(&tracks, points[i], truth, frames_upto(4));
  add_track(&tracks, points[22], truth, frames_upto(4));
  for (Eigen::Vector3d& r : tracks.back().bearings) r = omninav::testing::random_unit(rng);
  std::vector<char> usable(5, 1);
  usable[2] = 0;
  LegMotion out;
  out.frames.resize(5);
  rotation_only_frames(tracks, first_ids(22), usable, &out);

  EXPECT_EQ(out.status, MotionStatus::kInsufficientTranslation);
  for (int k : {1, 3}) {
    const FrameMotion& f = out.frames[k];
    ASSERT_TRUE(f.cam0_from_camk) << k;
    EXPECT_EQ(f.status, MotionStatus::kInsufficientTranslation);
    EXPECT_EQ(f.inliers, 22);
    EXPECT_LT(rotation_error_deg(*f.cam0_from_camk, truth[k]), 1e-4) << k;
    EXPECT_EQ(f.cam0_from_camk->translation, Eigen::Vector3d::Zero());
  }
  ASSERT_LT(2, kMinRotationRays);  // frame 4 sees only tracks 20 and 21 of the inliers
  for (int k : {2, 4}) {
    EXPECT_FALSE(out.frames[k].cam0_from_camk) << k;
    EXPECT_EQ(out.frames[k].status, MotionStatus::kNoEstimate) << k;
  }
}

// The anchor pair's median parallax decides: a robot that turned on the spot (1 mm of travel
// over the leg) is rotation-only, its rotations in `out` and no start; the same turn while
// driving 1.2 m gives a start whose anchor pose points the true way.
TEST(AnchoredStart, APureRotationIsRotationOnlyATranslatedLegIsNot) {
  const auto start_of = [](double step_m, LegMotion* out, std::vector<Rigid3d>* truth) {
    std::mt19937 rng(15);
    *truth = poses_along_x(5, step_m, 1.0 * kDeg);
    std::vector<Track> tracks;
    for (const Eigen::Vector3d& x : corridor_points(60, rng)) {
      add_track(&tracks, x, *truth, frames_upto(4));
    }
    out->frames.resize(5);
    return anchored_start(tracks, std::vector<char>(5, 1), 4, {4, first_ids(60)},
                          leg_positions({}, 5), MotionOptions{}, out);
  };
  std::vector<Rigid3d> truth;
  LegMotion turned;
  EXPECT_FALSE(start_of(0.00025, &turned, &truth));
  EXPECT_EQ(turned.status, MotionStatus::kInsufficientTranslation);
  for (int k = 1; k < 5; ++k) {
    ASSERT_TRUE(turned.frames[k].cam0_from_camk) << k;
    EXPECT_EQ(turned.frames[k].status, MotionStatus::kInsufficientTranslation);
    EXPECT_LT(rotation_error_deg(*turned.frames[k].cam0_from_camk, truth[k]), 0.05) << k;
  }

  LegMotion driven;
  const std::optional<LegStart> start = start_of(0.3, &driven, &truth);
  ASSERT_TRUE(start);
  EXPECT_NE(driven.status, MotionStatus::kInsufficientTranslation);
  EXPECT_FALSE(driven.frames[1].cam0_from_camk);  // poses come later, from the adjustment
  EXPECT_EQ(start->scale_frame, 4);
  EXPECT_DOUBLE_EQ(start->scale, 1.0);  // no odometry: unit scale
  ASSERT_EQ(start->init.size(), 5u);
  EXPECT_NEAR(start->init[4].translation.norm(), 1.0, 1e-9);
  for (int k = 1; k < 5; ++k) {
    EXPECT_LT(angle_between(start->init[k].translation, truth[k].translation) / kDeg, 0.1) << k;
    EXPECT_LT(rotation_error_deg(start->init[k], truth[k]), 0.01) << k;
  }
  // No mismatches: only the features weaker than the chosen count are left out.
  EXPECT_EQ(std::count(start->rejected.begin(), start->rejected.end(), 1),
            60 - driven.chosen_feature_count);
}

// Which tracks become points: seen in two or more frames, not skipped, ending by `last`,
// triangulating in front of both cameras with some parallax, and consistent with every ray.
TEST(BuildProblem, KeepsTracksThatTriangulateAndAllTheirObservations) {
  std::mt19937 rng(16);
  const std::vector<Rigid3d> poses = poses_along_x(6, 0.3, 0.5 * kDeg);
  const int last = 4;
  std::vector<Track> tracks;
  const std::vector<Eigen::Vector3d> points = corridor_points(36, rng);
  for (int i = 0; i < 30; ++i) add_track(&tracks, points[i], poses, frames_upto(last));
  add_track(&tracks, points[30], poses, {0, 2, 4});                  // 30: gaps are fine
  add_track(&tracks, points[31], poses, frames_upto(last));          // 31: skipped
  add_track(&tracks, points[32], poses, {3});                        // 32: one frame
  add_track(&tracks, points[33], poses, {2, 3, 4, 5});               // 33: beyond `last`
  add_track(&tracks, {150.0, 80.0, 0.5}, poses, frames_upto(last));  // 34: no parallax
  add_track(&tracks, points[34], poses, frames_upto(last));          // 35: behind a camera
  tracks.back().bearings.back() = -tracks.back().bearings.back();
  add_track(&tracks, points[35], poses, frames_upto(last));  // 36: a ray far off in frame 2
  tracks.back().bearings[2] =
      (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) * tracks.back().bearings[2]).eval();
  std::vector<char> skip(tracks.size(), 0);
  skip[31] = 1;

  const LegProblem built = build_problem(tracks, skip, poses, last, 1.2, last, MotionOptions{});
  std::vector<int> expected = first_ids(31);
  EXPECT_EQ(built.point_track, expected);
  ASSERT_EQ(built.problem.points.size(), 31u);
  EXPECT_EQ(built.problem.observations.size(), 30u * 5 + 3);
  for (size_t p = 0; p < built.problem.points.size(); ++p) {
    EXPECT_LT((built.problem.points[p] - points[built.point_track[p]]).norm(), 1e-6) << p;
  }
  EXPECT_EQ(built.problem.observations.back().frame, 4);
  EXPECT_EQ(built.problem.observations.back().point, 30);
  EXPECT_EQ(built.problem.scale_frame, last);
  EXPECT_DOUBLE_EQ(built.problem.scale_distance, 1.2);
  EXPECT_EQ(built.problem.cam0_from_camk.size(), poses.size());
}

// From a start a centimetre and a tenth of a degree off, the adjustment finds the true poses;
// a track whose ray jumped by 0.02 rad in one frame enters the first problem (within the
// initial tolerance) and is dropped from the final one; the true, level leg keeps the level
// floor model.
TEST(AdjustLeg, ConvergesFromAPerturbedStartAndDropsAnOutlierTrack) {
  static const Calibration calib = load_calibration("default");
  std::mt19937 rng(17);
  constexpr double kNoiseRad = 3e-4;  // about a tenth of the default camera's tracking noise
  const std::vector<Rigid3d> truth = poses_along_x(5, 0.3, 0.5 * kDeg);
  std::vector<Track> tracks;
  for (const Eigen::Vector3d& x : corridor_points(60, rng)) {
    add_track(&tracks, x, truth, frames_upto(4), &rng, kNoiseRad);
  }
  const int outlier = static_cast<int>(tracks.size());
  add_track(&tracks, {2.0, 1.2, 0.4}, truth, frames_upto(4));
  tracks.back().bearings[2] =
      (Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()) * tracks.back().bearings[2]).eval();

  std::vector<Rigid3d> init = truth;
  for (int k = 1; k < 5; ++k) {
    const double sign = k % 2 ? 1.0 : -1.0;
    init[k].rotation = Eigen::AngleAxisd(0.1 * kDeg, Eigen::Vector3d(1.0, sign, 2.0).normalized()) *
                       init[k].rotation;
    init[k].translation += 0.01 * Eigen::Vector3d(sign * 0.6, 0.7, -0.4);
  }
  const double scale = truth[4].translation.norm();
  const std::vector<char> rejected(tracks.size(), 0);
  const MotionOptions options;
  const LegProblem first = build_problem(tracks, rejected, init, 4, scale, 4, options);
  ASSERT_EQ(first.point_track.size(), tracks.size());  // the outlier too

  LegMotion out;
  const AdjustedLeg adjusted =
      adjust_leg(tracks, rejected, init, 4, scale, 4, calib.camera, options, &out);
  EXPECT_TRUE(adjusted.adjusted);
  EXPECT_TRUE(adjusted.report.converged);
  EXPECT_EQ(std::count(adjusted.point_track.begin(), adjusted.point_track.end(), outlier), 0);
  EXPECT_EQ(adjusted.point_track.size(), tracks.size() - 1);
  for (int k = 1; k < 5; ++k) {
    const Rigid3d& pose = adjusted.problem.cam0_from_camk[k];
    EXPECT_LT((pose.translation - truth[k].translation).norm(), 2e-3) << k;
    EXPECT_LT(rotation_error_deg(pose, truth[k]), 0.02) << k;
  }
  EXPECT_NEAR(adjusted.problem.cam0_from_camk[4].translation.norm(), scale, 1e-9);  // the gauge
  EXPECT_LT(out.bundle.final_rms_rad, 2 * kNoiseRad);
  EXPECT_EQ(out.scale_frame, 4);
  EXPECT_EQ(out.floor_model, FloorModel::kLevel);
}

// Options are checked where they enter (MotionOptions::check: InputError naming the field);
// estimate_leg_motion takes them as checked and refuses, as the caller's bug, the values that
// would hang it or let a wrong leg pass the quality gate, before any work.
TEST(EstimateLegMotion, UncheckedOptionsAreTheCallersBug) {
  const auto estimate = [](const MotionOptions& o) {
    return estimate_leg_motion(std::vector<cv::Mat>{}, Camera{}, std::vector<double>{}, o);
  };
  EXPECT_NO_THROW(estimate(MotionOptions{}));
  const auto expect_callers_bug = [&](const std::string& field, auto change) {
    MotionOptions o;
    change(o);
    EXPECT_THROW(o.check(), InputError) << field;
    try {
      estimate(o);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "estimate_leg_motion: unchecked options: " + field);
    }
  };
  expect_callers_bug("feature_count.step", [](MotionOptions& o) { o.feature_count.step = 0; });
  expect_callers_bug("track_precision_px", [](MotionOptions& o) { o.track_precision_px = -0.3; });
  expect_callers_bug("forward_direction",
                     [](MotionOptions& o) { o.forward_direction = Eigen::Vector3d::Zero(); });
  expect_callers_bug("max_rms_noise_ratio", [](MotionOptions& o) { o.max_rms_noise_ratio = NAN; });
  expect_callers_bug("max_progress_error", [](MotionOptions& o) { o.max_progress_error = NAN; });
}

}  // namespace
}  // namespace omninav::motion_steps
