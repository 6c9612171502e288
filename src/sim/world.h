#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav::sim {

// A textureless indoor world (format: docs/reference/world-format.md). World frame: x right, y
// forward, z up, metres, floor at z = 0. Angles are radians here; the file uses degrees.
struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double height_m = 0.0;
  double albedo = 0.75;
};

struct Box {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();  // extent along the box's own x and y
  double height_m = 0.0;
  double yaw_rad = 0.0;
  double albedo = 0.5;

  std::vector<Eigen::Vector2d> corners() const;  // counter-clockwise
};

// A vertical cylinder standing on the floor: a pillar, a bin, a standing person.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.2;
  double height_m = 0.0;
  double albedo = 0.5;
};

// A table (a chair is a small one): a top slab of `size_m` (along its own x and y, turned by
// yaw) whose upper face is at `height_m`, on four round legs standing inset by their radius from
// the top's corners. The robot fits under nothing: its footprint is an obstacle.
struct Table {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();
  double height_m = 0.0;
  double yaw_rad = 0.0;
  double top_thickness_m = 0.03;
  double leg_radius_m = 0.025;
  double albedo = 0.55;

  Box footprint() const;  // the top's outline, as a box of the table's height
  std::vector<Cylinder> legs() const;
};

// A person: a cylinder walking the polyline `path` back and forth at constant speed, starting
// `start_offset_m` along it at time 0 (a pure function of the simulation time).
struct Person {
  std::vector<Eigen::Vector2d> path;
  double speed_mps = 0.0;
  double radius_m = 0.25;
  double height_m = 1.7;
  double albedo = 0.4;
  double start_offset_m = 0.0;

  double path_length_m() const;
  Eigen::Vector2d position_at(double time_s) const;
  Cylinder at(double time_s) const { return {position_at(time_s), radius_m, height_m, albedo}; }
};

// A flat rectangle drawn on a wall face (door, poster, baseboard): changes the albedo there.
struct Panel {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double bottom_m = 0.0;
  double top_m = 0.0;
  double albedo = 0.45;
};

// A ceiling lamp: a horizontal square panel of side `size_m` centred at `position` (0: a point
// light). Its area softens the shadows it casts, as real lamps do.
struct Light {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double intensity = 1.0;
  double size_m = 0.6;
};

struct Goal {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double radius_m = 0.75;
};

// What the simulator handles in bounded time and memory (docs/reference/world-format.md, "Limits"):
// a world file beyond them is refused, naming the field and the limit.
inline constexpr double kMaxWorldSpanM = 1000.0;    // the world's extent, along each axis
inline constexpr double kMaxCoordinateM = 10000.0;  // |x|, |y| (the renderer works in floats)
inline constexpr double kMaxCeilingM = 100.0;
inline constexpr double kMinCeilingM = 0.5;  // a camera fits under it (the renderer checks its own)
inline constexpr double kMaxLightIntensity = 100.0;  // the default lamp's is 1
inline constexpr double kMaxLampSizeM = 10.0;
inline constexpr double kMaxAngleDeg = 360.0;
inline constexpr size_t kMaxWalls = 2000;
inline constexpr size_t kMaxBoxes = 500;
inline constexpr size_t kMaxCylinders = 500;
inline constexpr size_t kMaxTables = 500;
inline constexpr size_t kMaxPeople = 100;
inline constexpr size_t kMaxPathPoints = 100;  // per person
inline constexpr double kMaxObjectRadiusM = 10.0;
inline constexpr double kMinObjectRadiusM = 0.005;  // a table's leg is 15 mm or more
inline constexpr double kMaxPersonSpeedMps = 10.0;
inline constexpr double kMaxRobotSpeedMps = 10.0;
inline constexpr double kMaxTurnRateDps = 3600.0;
inline constexpr double kMaxStopTimeS = 3600.0;
inline constexpr size_t kMaxPanels = 10000;
inline constexpr size_t kMaxLights = 2000;  // the default lighting too (its spacing grows)
inline constexpr size_t kMaxGoals = 100;
inline constexpr int kMaxStops = 10000;
inline constexpr size_t kMaxPoses = 100000;  // render --poses
// The light maps' bake (sim/renderer.h, estimated_bake_tests): at about 5e9 tests a second on two
// cores, a few minutes at most; the largest generated building (worlds generate --building 2000)
// needs about 3e12.
inline constexpr double kMaxBakeTests = 5e12;

struct World {
  std::string name;
  std::string source;  // file path or "builtin:<name>"
  double floor_albedo = 0.35;
  double ceiling_height_m = 2.6;
  double ceiling_albedo = 0.85;
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Table> tables;
  std::vector<Person> people;
  std::vector<Panel> panels;
  std::vector<Light> lights;  // the file's lights, or the default ceiling lighting
  bool default_lighting = false;
  Pose2 start;
  std::vector<Goal> goals;
  double robot_radius_m = 0.25;
  // Simulation time (the `robot:` block): driving takes distance / speed, turning angle / rate,
  // each stop's measuring stop_time_s. People walk in this time.
  double robot_speed_mps = 0.4;
  double robot_turn_rate_rad_s = 60.0 * kRadPerDeg;
  double stop_time_s = 1.0;
  int max_stops = 40;
};

// A wall-like obstacle edge on the floor plan (wall or box side, a table's footprint, a
// cylinder's circumscribed 16-gon), for collision and clearance.
struct Segment2 {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

std::vector<Segment2> obstacle_segments(const World& world);

// Distance from p to the nearest static obstacle (walls, boxes, cylinders, tables' footprints);
// +inf if there is none. Points inside a box, cylinder or table count as distance 0 (overlapping).
// People are not in it: they move (the overload with a time counts them too).
double clearance_m(const World& world, const Eigen::Vector2d& p);
// The same with the people where they are at `time_s`.
double clearance_m(const World& world, const Eigen::Vector2d& p, double time_s);
// Distance from p to the nearest person's disk at `time_s` (0 inside one); +inf without people.
double people_clearance_m(const World& world, const Eigen::Vector2d& p, double time_s);

// Axis-aligned bounds of walls and boxes on the floor plan: (min, max).
std::pair<Eigen::Vector2d, Eigen::Vector2d> floor_plan_bounds(const World& world);

// The lighting used when a world lists none: lamps 0.1 m below the ceiling on a grid of about
// 2.5 m over the floor plan's bounds, keeping those inside the building (walls in all four
// axis directions) and at least 0.3 m from any wall.
std::vector<Light> default_lights(const World& world);

}  // namespace omninav::sim
