#include "robot/robot_geometry.h"

#include "common/error.h"

namespace omninav {

void RobotGeometry::check() const {
  if (!(radius_m >= kMinRobotRadiusM && radius_m <= kMaxRobotRadiusM)) {
    throw_input_error("robot", 0, "radius_m",
                      "must be from " + quantity(kMinRobotRadiusM, "m") + " to " +
                          quantity(kMaxRobotRadiusM, "m"));
  }
}

}  // namespace omninav
