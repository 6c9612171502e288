#include "navigator/fused_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace omninav {
namespace {

TEST(FusedCloud, PointsInOneVoxelBecomeTheirMean) {
  FusedCloud cloud(0.1);
  cloud.add({0.01, 0.02, 0.03}, 0);
  cloud.add({0.03, 0.06, 0.05}, 4);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_NEAR((cloud.points()[0] - Eigen::Vector3d(0.02, 0.04, 0.04)).norm(), 0.0, 1e-12);
  EXPECT_EQ(cloud.counts()[0], 2);
  EXPECT_EQ(cloud.stops()[0], 4);  // the last stop that saw it
}

TEST(FusedCloud, PointsInOtherVoxelsStayApart) {
  FusedCloud cloud(0.1);
  cloud.add({0.05, 0.0, 0.0}, 0);
  cloud.add({0.15, 0.0, 0.0}, 0);
  cloud.add({-0.05, 0.0, 0.0}, 1);  // the voxel below zero, not the one at zero
  cloud.add({0.05, 0.0, 100.0}, 1);
  EXPECT_EQ(cloud.size(), 4u);
}

// A wall seen again and again: the map keeps one point per voxel of it, however many stops saw it.
TEST(FusedCloud, SizeIsBoundedByTheSpaceNotTheStops) {
  FusedCloud cloud(0.05);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> along(0.0, 2.0), up(0.0, 1.0);
  size_t after_first = 0;
  for (int stop = 0; stop < 20; ++stop) {
    for (int i = 0; i < 5000; ++i) cloud.add({along(rng), 1.0, up(rng)}, stop);
    if (stop == 0) after_first = cloud.size();
  }
  // 2 m x 1 m of wall at 5 cm: 40 x 20 voxels in its plane (one or two deep at y = 1).
  EXPECT_LE(cloud.size(), 2u * 40 * 20);
  EXPECT_GT(cloud.size(), after_first);  // the first stop's 5000 points left voxels empty
  EXPECT_GE(cloud.size(), 40u * 20);
  int total = 0;
  for (int c : cloud.counts()) total += c;
  EXPECT_EQ(total, 20 * 5000);
}

Rigid3d shifted_x(double x) {
  return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 1.0, 0.0)};
}

TEST(FusedCloud, TransformedMovesEveryPointAndKeepsItsWeight) {
  FusedCloud cloud(0.1);
  cloud.add({0.07, 0.0, 0.0}, 0);
  cloud.add({0.09, 0.0, 0.0}, 0);  // fused with the first: 0.08, weight 2
  cloud.add({0.12, 0.0, 0.0}, 2);  // the next voxel, weight 1
  const FusedCloud moved = cloud.transformed(shifted_x(0.01));  // 0.09 and 0.13: still apart
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_NEAR((moved.points()[0] - Eigen::Vector3d(0.09, 1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(moved.counts()[0], 2);
  EXPECT_EQ(moved.stops()[1], 2);
  // 0.13 and 0.17 share a voxel of the new frame: fused by weight, with the later stop.
  const FusedCloud merged = cloud.transformed(shifted_x(0.05));
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_NEAR(merged.points()[0].x(), (2 * 0.13 + 0.17) / 3.0, 1e-12);
  EXPECT_EQ(merged.counts()[0], 3);
  EXPECT_EQ(merged.stops()[0], 2);
}

}  // namespace
}  // namespace omninav
