#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "geometry/rigid3.h"

namespace omninav {

// Points fused into a voxel grid: one point per occupied cube of `voxel_m` metres (the mean of
// the points that fell in it), tagged with the last stop that saw it. The map's size is bounded by
// the space it covers, not by how often the robot sees it: a wall seen from sixteen stops is
// stored once.
class FusedCloud {
 public:
  FusedCloud() = default;
  explicit FusedCloud(double voxel_m);  // voxel_m > 0 (checked by the options that own it)

  void add(const Eigen::Vector3d& p, int stop);

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<int>& stops() const { return stops_; }    // the last stop that saw each
  const std::vector<int>& counts() const { return counts_; }  // the points fused into each
  size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  double voxel_m() const { return voxel_m_; }

  // The same points moved by `b_from_a` (this cloud in frame a), fused on in frame b's grid.
  FusedCloud transformed(const Rigid3d& b_from_a) const;

 private:
  int64_t key(const Eigen::Vector3d& p) const;
  // Adds `count` points of mean `mean` seen last at `stop` to the voxel of `mean`.
  void fuse(const Eigen::Vector3d& mean, int stop, int count);

  double voxel_m_ = 0.05;
  std::vector<Eigen::Vector3d> points_;
  std::vector<int> stops_;
  std::vector<int> counts_;
  std::unordered_map<int64_t, int> index_;  // voxel key -> point
};

}  // namespace omninav
