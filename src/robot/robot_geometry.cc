#include "robot/robot_geometry.h"

#include "common/error.h"

namespace omninav {

static_assert(kMinRobotRadiusM == 0.05 && kMaxRobotRadiusM == 5.0, "the message below says so");

void RobotGeometry::check() const {
  if (!(radius_m >= kMinRobotRadiusM && radius_m <= kMaxRobotRadiusM)) {
    throw_input_error("robot", 0, "radius_m", "must be in [0.05, 5] metres");
  }
}

}  // namespace omninav
