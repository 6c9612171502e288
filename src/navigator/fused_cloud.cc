#include "navigator/fused_cloud.h"

#include <algorithm>
#include <cmath>

namespace omninav {

FusedCloud::FusedCloud(double voxel_m) : voxel_m_(voxel_m) {}

int64_t FusedCloud::key(const Eigen::Vector3d& p) const {
  // 21 bits a coordinate: +-10 km at 1 cm voxels.
  constexpr int64_t kHalf = int64_t{1} << 20, kMask = (int64_t{1} << 21) - 1;
  const auto cell = [&](double x) {
    return (static_cast<int64_t>(std::floor(x / voxel_m_)) + kHalf) & kMask;
  };
  return (cell(p.x()) << 42) | (cell(p.y()) << 21) | cell(p.z());
}

void FusedCloud::add(const Eigen::Vector3d& p, int stop) {
  fuse(p, stop, 1);
}

void FusedCloud::fuse(const Eigen::Vector3d& mean, int stop, int count) {
  const auto [it, inserted] = index_.try_emplace(key(mean), static_cast<int>(points_.size()));
  if (inserted) {
    points_.push_back(mean);
    stops_.push_back(stop);
    counts_.push_back(count);
    return;
  }
  const int i = it->second;
  counts_[i] += count;
  points_[i] += (mean - points_[i]) * (static_cast<double>(count) / counts_[i]);  // weighted mean
  stops_[i] = std::max(stops_[i], stop);
}

FusedCloud FusedCloud::transformed(const Rigid3d& b_from_a) const {
  FusedCloud out(voxel_m_);
  // Two voxels' means that meet in one of frame b's are fused, by weight.
  for (size_t i = 0; i < points_.size(); ++i)
    out.fuse(b_from_a * points_[i], stops_[i], counts_[i]);
  return out;
}

}  // namespace omninav
