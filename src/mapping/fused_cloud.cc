#include "mapping/fused_cloud.h"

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
  const auto [it, inserted] = index_.try_emplace(key(p), static_cast<int>(points_.size()));
  if (inserted) {
    points_.push_back(p);
    stops_.push_back(stop);
    counts_.push_back(1);
    return;
  }
  const int i = it->second;
  ++counts_[i];
  points_[i] += (p - points_[i]) / counts_[i];  // running mean
  stops_[i] = stop;
}

FusedCloud FusedCloud::transformed(const Rigid3d& b_from_a) const {
  FusedCloud out(voxel_m_);
  for (size_t i = 0; i < points_.size(); ++i) {
    const Eigen::Vector3d p = b_from_a * points_[i];
    const auto [it, inserted] = out.index_.try_emplace(out.key(p), static_cast<int>(out.size()));
    if (!inserted) {  // two voxels' means met in one of frame b's: fuse them, weighted
      const int j = it->second;
      const int n = out.counts_[j] + counts_[i];
      out.points_[j] += (p - out.points_[j]) * (static_cast<double>(counts_[i]) / n);
      out.counts_[j] = n;
      out.stops_[j] = std::max(out.stops_[j], stops_[i]);
      continue;
    }
    out.points_.push_back(p);
    out.stops_.push_back(stops_[i]);
    out.counts_.push_back(counts_[i]);
  }
  return out;
}

}  // namespace omninav
