#include "geometry/planar_motion.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "common/error.h"
#include "common/units.h"
#include "geometry/essential.h"
#include "support/test_util.h"

namespace omninav {
namespace {

using testing::random_unit;

struct Problem {
  Rigid3d cam1_from_cam0;
  Bearings r0, r1;
};

// A robot step on a flat floor seen by a camera whose vertical is `up_cam`: rotation about up by
// up to +-20 deg, translation of 0.1-1 m perpendicular to up; points 1-6 m away all around.
// `outliers` of the second-view rays are replaced by random directions.
Problem make_planar(int n, uint32_t seed, double noise_rad, double outliers = 0.0,
                    const Eigen::Vector3d& up_cam = Eigen::Vector3d::UnitZ()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(1.0, 6.0),
      yaw(-20.0 * kRadPerDeg, 20.0 * kRadPerDeg), heading(-M_PI, M_PI), step(0.1, 1.0),
      unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_rad);
  const Eigen::Matrix3d cam_from_level = level_from_cam(up_cam).transpose();
  const double h = heading(rng);
  const Eigen::Vector3d t_level = step(rng) * Eigen::Vector3d(std::cos(h), std::sin(h), 0.0);
  const Eigen::Matrix3d R_level =
      Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Problem p;
  p.cam1_from_cam0 = {cam_from_level * R_level * cam_from_level.transpose(),
                      cam_from_level * t_level};
  const auto perturb = [&](const Eigen::Vector3d& r) {
    if (noise_rad == 0.0) return r;
    return Eigen::Vector3d(
        (r + noise(rng) * r.unitOrthogonal() + noise(rng) * r.cross(r.unitOrthogonal()))
            .normalized());
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x0 = depth(rng) * random_unit(rng);
    p.r0.push_back(perturb(x0.normalized()));
    p.r1.push_back(unit(rng) < outliers ? random_unit(rng)
                                        : perturb((p.cam1_from_cam0 * x0).normalized()));
  }
  return p;
}

double rotation_error_deg(const Rigid3d& a, const Rigid3d& b) {
  return Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle() / kRadPerDeg;
}

double direction_error_deg(const Rigid3d& a, const Rigid3d& b) {
  return angle_between(a.translation, b.translation) / kRadPerDeg;
}

TEST(PlanarMotion, MinimalSolverIsExactOnTwoNoiseFreePairs) {
  for (uint32_t seed = 1; seed <= 50; ++seed) {
    const Problem p = make_planar(2, seed, 0.0);
    std::vector<Eigen::Matrix3d> Es;
    const int count = essential_planar(p.r0, p.r1, {}, &Es);
    ASSERT_GE(count, 1) << "seed " << seed;
    ASSERT_LE(count, 2);
    double best = 1e9;
    for (const Eigen::Matrix3d& E : Es) {
      EXPECT_NEAR(E.squaredNorm(), 2.0, 1e-9);
      for (int i = 0; i < 2; ++i) EXPECT_LT(algebraic_residual(E, p.r0[i], p.r1[i]), 1e-10);
      Rigid3d motion;
      pose_from_planar_essential(E, p.r0, p.r1, {}, &motion);
      best = std::min(best, rotation_error_deg(motion, p.cam1_from_cam0) +
                                direction_error_deg(motion, p.cam1_from_cam0));
    }
    EXPECT_LT(best, 1e-6) << "seed " << seed;  // one of the solutions is the true motion
  }
}

TEST(PlanarMotion, LeastSquaresIsExactWithoutNoiseAndCloseWithIt) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    for (const double noise : {0.0, 1e-3}) {
      const Problem p = make_planar(40, seed, noise);
      std::vector<Eigen::Matrix3d> Es;
      ASSERT_EQ(essential_planar(p.r0, p.r1, {}, &Es), 1);
      Rigid3d motion;
      const int in_front = pose_from_planar_essential(Es[0], p.r0, p.r1, {}, &motion);
      // Noise can put a far point seen near the epipole behind a camera.
      EXPECT_GE(in_front, noise == 0.0 ? 40 : 36);
      const double tolerance = noise == 0.0 ? 1e-7 : 0.3;
      EXPECT_LT(rotation_error_deg(motion, p.cam1_from_cam0), tolerance) << seed;
      EXPECT_LT(direction_error_deg(motion, p.cam1_from_cam0), 10 * tolerance) << seed;
      EXPECT_NEAR(motion.translation.norm(), 1.0, 1e-12);
      EXPECT_NEAR(motion.translation.z(), 0.0, 1e-12);  // exactly planar
    }
  }
}

TEST(PlanarMotion, RansacRecoversTheMotionFromFifteenPairsWithOutliers) {
  RansacOptions options;
  options.threshold = 0.005;
  int good = 0;
  const int trials = 100;
  for (uint32_t seed = 1; seed <= trials; ++seed) {
    // 15 pairs, a third of them wrong, 1 mrad noise (about 0.8 px of an f = 800 px camera).
    const Problem p = make_planar(15, seed, 1e-3, 1.0 / 3.0);
    options.seed = seed;
    const auto rel = ransac_planar_relative_pose(p.r0, p.r1, Eigen::Vector3d::UnitZ(), options);
    if (rel && rotation_error_deg(rel->cam1_from_cam0, p.cam1_from_cam0) < 0.3) ++good;
  }
  EXPECT_GE(good, 90) << "of " << trials;
}

TEST(PlanarMotion, HonoursATiltedVertical) {
  // A camera whose vertical is not its z axis: the motion is planar about that axis.
  const Eigen::Vector3d up = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const Problem p = make_planar(60, 7, 5e-4, 0.2, up);
  RansacOptions options;
  const auto rel = ransac_planar_relative_pose(p.r0, p.r1, up, options);
  ASSERT_TRUE(rel);
  EXPECT_LT(rotation_error_deg(rel->cam1_from_cam0, p.cam1_from_cam0), 0.2);
  EXPECT_LT(direction_error_deg(rel->cam1_from_cam0, p.cam1_from_cam0), 1.0);
  EXPECT_NEAR(rel->cam1_from_cam0.translation.dot(up), 0.0, 1e-9);
  // E in the camera frame agrees with the motion: r1^T E r0 small on the inliers.
  for (size_t i = 0; i < p.r0.size(); ++i) {
    if (rel->report.inlier_mask[i]) {
      EXPECT_LT(angular_residual(rel->E, p.r0[i], p.r1[i]), 0.01);
    }
  }
  // Assuming the wrong vertical (z) the same pairs do not fit a planar motion as well.
  const auto wrong = ransac_planar_relative_pose(p.r0, p.r1, Eigen::Vector3d::UnitZ(), options);
  if (wrong) {
    EXPECT_LT(wrong->report.num_inliers, rel->report.num_inliers);
  }
}

TEST(PlanarMotion, RefusesMotionThatIsNotPlanar) {
  // A camera lifted and tilted (not a floor robot): no planar motion explains the pairs.
  std::mt19937 rng(3);
  Bearings r0, r1;
  const Rigid3d cam1_from_cam0{Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                               Eigen::Vector3d(0.0, 0.0, 1.0)};
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d x0 = 3.0 * random_unit(rng);
    r0.push_back(x0.normalized());
    r1.push_back((cam1_from_cam0 * x0).normalized());
  }
  RansacOptions options;
  options.threshold = 0.002;
  const auto rel = ransac_planar_relative_pose(r0, r1, Eigen::Vector3d::UnitZ(), options, 30);
  EXPECT_FALSE(rel.has_value());
  // The 8-point finds it.
  EXPECT_TRUE(ransac_relative_pose(r0, r1, options).has_value());
}

TEST(RelativePoseSolver, AutoKeepsPlanarUnlessTheMotionIsNot) {
  RelativePoseOptions options;
  options.solver = RelativePoseSolver::kAuto;
  // Planar motion, many pairs: the planar estimate stays (the 8-point gains nothing real).
  const Problem many = make_planar(100, 11, 5e-4, 0.1);
  const auto a = estimate_relative_pose(many.r0, many.r1, options);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->used, RelativePoseSolver::kPlanar);
  EXPECT_LT(rotation_error_deg(a->pose.cam1_from_cam0, many.cam1_from_cam0), 0.2);

  // A camera tilted 3 deg that nobody told about: the motion is not planar about z; the 8-point
  // refit explains more pairs and is used.
  const Eigen::Vector3d tilted_up =
      Eigen::AngleAxisd(3.0 * kRadPerDeg, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  const Problem tilted = make_planar(100, 12, 5e-4, 0.1, tilted_up);
  options.ransac.threshold = 0.003;
  const auto b = estimate_relative_pose(tilted.r0, tilted.r1, options);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->used, RelativePoseSolver::kEightPoint);
  EXPECT_LT(rotation_error_deg(b->pose.cam1_from_cam0, tilted.cam1_from_cam0), 0.2);

  // Fewer pairs than eight_point_min_inliers: planar, even when tilted.
  const Problem few = make_planar(20, 11, 5e-4, 0.1);
  const auto c = estimate_relative_pose(few.r0, few.r1, options);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->used, RelativePoseSolver::kPlanar);
  EXPECT_LT(rotation_error_deg(c->pose.cam1_from_cam0, few.cam1_from_cam0), 0.3);

  options.solver = RelativePoseSolver::kEightPoint;
  const auto d = estimate_relative_pose(many.r0, many.r1, options);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->used, RelativePoseSolver::kEightPoint);
  options.solver = RelativePoseSolver::kPlanar;
  const auto e = estimate_relative_pose(tilted.r0, tilted.r1, options);
  if (e) {
    EXPECT_EQ(e->used, RelativePoseSolver::kPlanar);
    EXPECT_LT(e->pose.report.num_inliers, b->pose.report.num_inliers);
  }
}

TEST(RelativePoseSolver, NamesRoundTripAndBadOptionsAreRefused) {
  for (const auto s :
       {RelativePoseSolver::kEightPoint, RelativePoseSolver::kPlanar, RelativePoseSolver::kAuto}) {
    EXPECT_EQ(parse_relative_pose_solver(to_string(s)), s);
  }
  EXPECT_FALSE(parse_relative_pose_solver("5point").has_value());
  RelativePoseOptions options;
  options.up_cam = Eigen::Vector3d::Zero();
  EXPECT_THROW(options.check(), InputError);  // an option: the user's to fix
  // Passed directly, a zero vertical is the caller's bug, not bad input.
  const Problem p = make_planar(20, 3, 0.0, 0.0);
  EXPECT_THROW(ransac_planar_relative_pose(p.r0, p.r1, Eigen::Vector3d::Zero(), RansacOptions{}),
               std::invalid_argument);
  options = {};
  options.eight_point_min_inliers = 7;
  EXPECT_THROW(options.check(), InputError);
  options = {};
  options.eight_point_min_gain = -0.1;
  EXPECT_THROW(options.check(), InputError);
}

}  // namespace
}  // namespace omninav
