#include "robot/robot.h"

namespace omninav {

Robot::~Robot() = default;

}  // namespace omninav
