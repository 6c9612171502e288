#include "geometry/bearing.h"

#include <cmath>

namespace omninav {

void tangent_basis(const Eigen::Vector3d& r, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  // Cross with the axis least aligned with r, so the basis is well conditioned everywhere.
  const Eigen::Vector3d axis = std::abs(r.x()) < 0.6   ? Eigen::Vector3d::UnitX()
                               : std::abs(r.y()) < 0.6 ? Eigen::Vector3d::UnitY()
                                                       : Eigen::Vector3d::UnitZ();
  *e1 = r.cross(axis).normalized();
  *e2 = r.cross(*e1);
}

}  // namespace omninav
