#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "geometry/bearing.h"
#include "geometry/rigid3.h"

namespace omninav {

// Epipolar convention throughout omninav: for corresponding bearings r0 (first camera) and r1
// (second camera) and the motion cam1_from_cam0 = (R, t),
//     r1^T E r0 = 0,   E = [t]_x R.
// (the papers' Eq. (3) writes r'^T E r with r' the later image; the same relation.)

// the papers' Eq. (4)-(5): the linear 8-point algorithm on ray vectors. Each pair gives one row
// u^T e = 0 of U; e is the right singular vector of U for the smallest singular value (the
// eigenvector of U^T U for its smallest eigenvalue), then projected to the closest essential
// matrix. Uses the pairs `subset` (all when empty); needs at least 8. Unit bearings are already
// well conditioned (coordinates in [-1, 1]), so no Hartley normalisation is needed.
// Returns the number of solutions written to *E: 1, or 0 when the pairs are too few or degenerate.
int essential_8pt(const Bearings& r0, const Bearings& r1, const std::vector<int>& subset,
                  Eigen::Matrix3d* E);

// The essential matrix nearest to M in the Frobenius norm: singular values (1, 1, 0), ||E||_F^2
// = 2.
Eigen::Matrix3d closest_essential(const Eigen::Matrix3d& M);

// The four motions (R, t), |t| = 1, with E ~ [t]_x R, as cam1_from_cam0 (the papers' Eq. (6), by
// SVD).
std::array<Rigid3d, 4> decompose_essential(const Eigen::Matrix3d& E);

// Depths (d0, d1) along both rays of the point seen as r0 in camera 0 and r1 in camera 1, by the
// midpoint method: d1 r1 ~ d0 R r0 + t. False when the rays are parallel.
bool triangulate_depths(const Rigid3d& cam1_from_cam0, const Eigen::Vector3d& r0,
                        const Eigen::Vector3d& r1, double* d0, double* d1);

// How many of the pairs `subset` (all when empty) triangulate in front of both cameras (positive
// depth along both rays) under the motion.
int count_in_front(const Rigid3d& cam1_from_cam0, const Bearings& r0, const Bearings& r1,
                   const std::vector<int>& subset);

// Resolves the four-fold ambiguity of E by cheirality: the decomposition that puts the most
// triangulated points in front of both cameras (positive depth along both rays). Uses `subset`
// (all when empty). Returns that count; *cam1_from_cam0 receives the motion (|t| = 1).
int pose_from_essential(const Eigen::Matrix3d& E, const Bearings& r0, const Bearings& r1,
                        const std::vector<int>& subset, Rigid3d* cam1_from_cam0);

// Residuals of a pair under E. Algebraic: |r1^T E r0| (the papers' Eq. (4)); not uniform over the
// sphere (it shrinks near the epipoles). Angular: the mean of the angles between r1 and the
// epipolar plane of r0 (normal E r0) and between r0 and the plane of r1 (normal E^T r1), radians.
double algebraic_residual(const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                          const Eigen::Vector3d& r1);
double angular_residual(const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                        const Eigen::Vector3d& r1);

// Rotation only (no translation): R minimising sum |r1 - R r0|^2 (Kabsch / Horn), for legs where
// the robot did not move far enough to see parallax.
Eigen::Matrix3d rotation_from_bearings(const Bearings& r0, const Bearings& r1,
                                       const std::vector<int>& subset);

}  // namespace omninav
