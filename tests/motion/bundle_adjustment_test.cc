#include "motion/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "common/error.h"
#include "geometry/bearing.h"

namespace omninav {
namespace {

// A leg of five cameras driving 1.2 m along x, 60 points on the walls of a corridor around it;
// frame k pitched by k * pitch_rad about y and raised by k * rise (a robot not on a floor).
BundleProblem make_leg(std::vector<Rigid3d>* truth_poses,
                       std::vector<Eigen::Vector3d>* truth_points, double pitch_rad = 0.0,
                       double rise = 0.0) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> along(-3.0, 6.0), height(-1.0, 1.5), noise(-1.0, 1.0);
  truth_poses->clear();
  truth_points->clear();
  for (int k = 0; k < 5; ++k) {
    const double yaw = 0.01 * k;
    truth_poses->push_back({(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch_rad * k, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix(),
                            Eigen::Vector3d(0.3 * k, 0.02 * k, rise * k)});
  }
  for (int i = 0; i < 60; ++i) {
    truth_points->push_back({along(rng), i % 2 ? 0.9 : -0.9, height(rng)});
  }
  BundleProblem problem;
  problem.cam0_from_camk = *truth_poses;
  problem.points = *truth_points;
  std::normal_distribution<double> pixel_noise(0.0, 0.0005);
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3d p = (*truth_poses)[k].inverse() * (*truth_points)[i];
      Eigen::Vector3d e1, e2;
      const Eigen::Vector3d r = p.normalized();
      tangent_basis(r, &e1, &e2);
      problem.observations.push_back(
          {k, i, (r + pixel_noise(rng) * e1 + pixel_noise(rng) * e2).normalized()});
    }
  }
  return problem;
}

TEST(BundleAdjustment, RecoversAKnownPerturbation) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BundleProblem problem = make_leg(&poses, &points);
  // Perturb every pose (except the gauge) and point.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 1; k < 5; ++k) {
    problem.cam0_from_camk[k].rotation =
        Eigen::AngleAxisd(0.02, Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()) *
        problem.cam0_from_camk[k].rotation;
    problem.cam0_from_camk[k].translation += 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  for (auto& p : problem.points) p += 0.1 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  BundleOptions options;
  problem.scale_distance = poses.back().translation.norm();
  const BundleReport report = bundle_adjust(&problem, options);
  EXPECT_TRUE(report.converged);
  EXPECT_GT(report.initial_rms_rad, 10 * report.final_rms_rad);
  EXPECT_LT(report.final_rms_rad, 0.001);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT(
        rotation_angle_between(problem.cam0_from_camk[k].rotation, poses[k].rotation) * 180 / M_PI,
        0.05)
        << k;
    EXPECT_LT((problem.cam0_from_camk[k].translation - poses[k].translation).norm(), 0.01) << k;
  }
  // The gauge: frame 0 untouched, last frame exactly at the given distance.
  EXPECT_EQ(problem.cam0_from_camk[0].translation, Eigen::Vector3d::Zero());
  EXPECT_NEAR(problem.cam0_from_camk[4].translation.norm(), problem.scale_distance, 1e-9);
}

TEST(BundleAdjustment, RobustLossToleratesABadObservation) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BundleProblem problem = make_leg(&poses, &points);
  for (int i = 0; i < 5; ++i) {  // five grossly wrong rays
    problem.observations[i * 37].bearing =
        (problem.observations[i * 37].bearing + Eigen::Vector3d(0.0, 0.2, 0.1)).normalized();
  }
  BundleOptions options;
  problem.scale_distance = poses.back().translation.norm();
  bundle_adjust(&problem, options);
  for (int k = 1; k < 5; ++k) {
    EXPECT_LT(
        rotation_angle_between(problem.cam0_from_camk[k].rotation, poses[k].rotation) * 180 / M_PI,
        0.1);
  }
  const std::vector<double> residuals = angular_residuals(problem);
  EXPECT_GT(residuals[37], 0.05);  // the bad ray stands out instead of being absorbed
}

double tilt_deg(const Rigid3d& cam0_from_camk) {
  return angle_between(cam0_from_camk.rotation * Eigen::Vector3d::UnitZ(),
                       Eigen::Vector3d::UnitZ()) *
         180.0 / M_PI;
}

// The gauge lives on the problem; one that names frame 0 or no frame, or a distance that is not
// positive, is the caller's bug, not bad input.
TEST(BundleAdjustment, ABadGaugeIsAProgrammingError) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  const BundleProblem good = make_leg(&poses, &points);
  for (const auto& [frame, distance] : {std::pair{0, 1.0}, {99, 1.0}, {-1, 0.0}, {-1, -2.0}}) {
    BundleProblem problem = good;
    problem.scale_frame = frame;
    problem.scale_distance = distance;
    EXPECT_THROW(bundle_adjust(&problem, BundleOptions{}), std::invalid_argument)
        << frame << " " << distance;
  }
}

TEST(BundleAdjustmentFloorPrior, LeavesALevelLegAlone) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BundleProblem problem = make_leg(&poses, &points);
  for (int k = 1; k < 5; ++k) problem.cam0_from_camk[k].translation.z() += 0.03;
  BundleOptions options;
  problem.scale_distance = poses.back().translation.norm();
  options.floor_prior = FloorPrior{};
  const BundleReport report = bundle_adjust(&problem, options);
  EXPECT_TRUE(report.converged);
  for (int k = 1; k < 5; ++k) {
    EXPECT_LT(tilt_deg(problem.cam0_from_camk[k]), 0.02) << k;
    EXPECT_LT((problem.cam0_from_camk[k].translation - poses[k].translation).norm(), 0.005) << k;
  }
}

TEST(BundleAdjustmentFloorPrior, HoldsFramesLevelAndAtHeightAgainstTheRays) {
  // The rays say the camera pitched 0.4 deg and rose 2 cm per frame: without the prior (the
  // default) the adjustment follows them; a tight prior pulls the frames back toward the floor
  // (300 consistent rays still outweigh it partly) at the cost of the rays' residuals.
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  const double pitch = 0.4 * M_PI / 180.0, rise = 0.02;
  BundleProblem start = make_leg(&poses, &points, pitch, rise);
  BundleOptions options;
  start.scale_distance = poses.back().translation.norm();

  BundleProblem free = start;
  bundle_adjust(&free, options);
  EXPECT_NEAR(tilt_deg(free.cam0_from_camk[4]), 1.6, 0.05);
  EXPECT_NEAR(free.cam0_from_camk[4].translation.z(), 4 * rise, 0.005);

  FloorPrior prior;
  prior.tilt_sigma_rad = 0.01 * M_PI / 180.0;
  prior.height_sigma = 0.001;
  prior.ray_sigma_rad = 0.0005;
  options.floor_prior = prior;
  BundleProblem held = start;
  bundle_adjust(&held, options);
  EXPECT_LT(tilt_deg(held.cam0_from_camk[4]), 0.5 * tilt_deg(free.cam0_from_camk[4]));
  EXPECT_LT(std::abs(held.cam0_from_camk[4].translation.z()),
            0.75 * free.cam0_from_camk[4].translation.z());
  const auto rms = [](const BundleProblem& p) {
    double sum = 0.0;
    for (double r : angular_residuals(p)) sum += r * r;
    return std::sqrt(sum / p.observations.size());
  };
  EXPECT_GT(rms(held), 2.0 * rms(free));

  prior.height_sigma = 0.0;
  options.floor_prior = prior;
  EXPECT_THROW(options.check(), InputError);
}

}  // namespace
}  // namespace omninav
