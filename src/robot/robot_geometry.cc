#include "robot/robot_geometry.h"

#include "common/error.h"

namespace omninav {

void RobotGeometry::check() const {
  if (!(radius_m > 0.0 && radius_m <= 5.0)) {
    throw_input_error("robot", 0, "radius_m", "must be in (0, 5] metres");
  }
}

}  // namespace omninav
