#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geometry/bearing.h"
#include "geometry/ransac.h"
#include "geometry/rigid3.h"

namespace omninav {

// Planar relative pose. A camera mounted upright on a robot driving on a flat floor moves, between
// two images, by a rotation theta about the vertical axis and a translation perpendicular to it:
// two degrees of freedom up to scale (the translation's heading phi and theta) instead of five.
// In a level frame (z = up) the essential matrix E = [t]_x R of r1^T E r0 = 0 then has four
// non-zero entries,
//     E = [[0, 0, e1], [0, 0, e2], [e3, e4, 0]],
//     (e1, e2) = (ty, -tx),   (e3, e4) = (tx sin theta - ty cos theta, tx cos theta + ty sin
//     theta),
// linear in the bearings, with the one constraint e1^2 + e2^2 = e3^2 + e4^2. Two pairs fix it
// (up to two solutions): at 50 % outliers RANSAC needs about 24 samples for 99.9 % confidence,
// where the 8-point needs about 1 770.

// The rotation taking camera vectors to a level frame whose z axis is `up_cam` (unit or not).
Eigen::Matrix3d level_from_cam(const Eigen::Vector3d& up_cam);

// Essential matrices of planar motions (level frame: bearings with z = up) through the pairs
// `subset` (all when empty). Two pairs: the minimal solver, 0-2 solutions. More: the least-squares
// fit (the four entries from the smallest singular vector, then the constraint enforced), one
// solution. Each has ||E||_F^2 = 2, like closest_essential. Returns the number written.
int essential_planar(const Bearings& r0, const Bearings& r1, const std::vector<int>& subset,
                     std::vector<Eigen::Matrix3d>* Es);

// The motion (level frame) of a planar essential matrix: R about z, |t| = 1 in the xy plane, the
// sign of t chosen by cheirality over `subset` (all when empty). Returns the number of pairs
// triangulated in front of both cameras.
int pose_from_planar_essential(const Eigen::Matrix3d& E, const Bearings& r0, const Bearings& r1,
                               const std::vector<int>& subset, Rigid3d* cam1_from_cam0);

// RANSAC over the planar minimal solver, residuals and refits as ransac_relative_pose. Bearings
// are in the camera frame; `up_cam` is the vertical in it. The result (E, motion) is in the
// camera frame and exactly planar. nullopt when fewer than `min_inliers` (at least 3) pairs agree.
std::optional<RelativePose> ransac_planar_relative_pose(const Bearings& r0, const Bearings& r1,
                                                        const Eigen::Vector3d& up_cam,
                                                        const RansacOptions& options,
                                                        int min_inliers = 8);

// How a relative pose is estimated (MotionOptions::solver, `--motion`):
//   kEightPoint: the papers' 8-point RANSAC (six degrees of freedom).
//   kPlanar: the planar 2-point RANSAC; the motion is exactly planar.
//   kAuto: the planar RANSAC (few samples, robust with few features) and, with at least
//     `eight_point_min_inliers` pairs, the 8-point RANSAC too; the 8-point estimate is used when
//     it explains clearly more pairs (`eight_point_min_gain`: the motion was not planar about
//     up_cam, e.g. a tilted mount), the planar one otherwise (with more freedom the 8-point
//     always fits noise a little better, and on planar motion the planar estimate is the more
//     accurate).
enum class RelativePoseSolver { kEightPoint, kPlanar, kAuto };
std::string to_string(RelativePoseSolver solver);
// "8point", "planar" or "auto"; nullopt for anything else.
std::optional<RelativePoseSolver> parse_relative_pose_solver(const std::string& name);

struct RelativePoseOptions {
  RelativePoseSolver solver = RelativePoseSolver::kAuto;
  RansacOptions ransac;
  Eigen::Vector3d up_cam = Eigen::Vector3d::UnitZ();  // the vertical in the camera frame
  int eight_point_min_inliers = 30;                   // kAuto: fewer pairs: planar only
  double eight_point_min_gain = 0.1;  // kAuto: the 8-point's inliers over the planar's, minus 1

  void check() const;
};

struct SolvedRelativePose {
  RelativePose pose;
  RelativePoseSolver used = RelativePoseSolver::kEightPoint;  // kAuto resolves to one of the two
};

// The relative pose of two views by the chosen solver; nullopt when no model gathers 8 inliers.
std::optional<SolvedRelativePose> estimate_relative_pose(const Bearings& r0, const Bearings& r1,
                                                         const RelativePoseOptions& options);

}  // namespace omninav
