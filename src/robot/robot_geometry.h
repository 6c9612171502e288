#pragma once

namespace omninav {

// What perception and navigation need of the robot's body: it is a disk of this radius (the
// decision's width, the swept path, the swept body). Given once, where the robot is known (the
// Navigator's owner, `omninav process`, the world file), not as an option of each stage.
// A robot's disk: from a small camera carrier to a large platform (metres).
inline constexpr double kMinRobotRadiusM = 0.05;
inline constexpr double kMaxRobotRadiusM = 5.0;
// A goal's radius at least this: a smaller one no estimate of where the robot stands can be told
// to be in (metres).
inline constexpr double kMinGoalRadiusM = 0.05;

struct RobotGeometry {
  double radius_m = 0.25;
  void check() const;  // throws InputError naming the field
};

}  // namespace omninav
