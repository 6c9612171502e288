#pragma once

namespace omninav {

// What perception and navigation need of the robot's body: it is a disk of this radius (the
// decision's width, the swept path, the swept body). Given once, where the robot is known (the
// Navigator's owner, `omninav process`, the world file), not as an option of each stage.
struct RobotGeometry {
  double radius_m = 0.25;
  void check() const;  // throws InputError naming the field
};

}  // namespace omninav
