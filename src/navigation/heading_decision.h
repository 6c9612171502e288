#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/options.h"
#include "robot/robot_geometry.h"

namespace omninav {

enum class DecisionStrategy {
  kSectors,  // [Textureless-Nav] §V.A: sectors with at most a few points are empty; runs of them
             // are areas
  kLines,    // [IAS-12] §5: lines to every point; a wide enough angle between adjacent lines
};
std::string to_string(DecisionStrategy strategy);

struct DecisionOptions {
  DecisionStrategy strategy = DecisionStrategy::kSectors;
  double range_m = 2.0;           // points farther than this are ignored ([Textureless-Nav] §V.B)
  double sector_width_deg = 5.0;  // sectors strategy
  int empty_sector_max_points = 3;  // a sector with at most this many points is empty (Fig. 6)
  double clearance_margin_m =
      0.08;  // on each side of the robot (19 deg at 2 m: four 5-deg sectors)
  // Minimum width of an empty area; unset derives it: the angle the robot's width plus margins
  // subtends at the search range, 2 asin((radius + margin) / range).
  std::optional<double> min_width_deg;

  double min_width_rad(const RobotGeometry& robot) const;
  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, DecisionOptions& o);

struct Sector {
  double start_rad = 0.0;  // counter-clockwise from the robot's forward direction
  int count = 0;
};

struct EmptyArea {
  double start_rad = 0.0;  // the area runs counter-clockwise from start to end
  double end_rad = 0.0;
  double centre_rad = 0.0;
};

enum class DecisionStatus { kOk, kNoEmptyArea, kInsufficientData };
std::string to_string(DecisionStatus status);

struct HeadingDecision {
  DecisionStatus status = DecisionStatus::kInsufficientData;
  double heading_change_rad = 0.0;  // counter-clockwise, relative to the current heading
  DecisionStrategy strategy = DecisionStrategy::kSectors;
  double range_m = 0.0;
  std::vector<Sector> sectors;  // sectors strategy only
  std::vector<EmptyArea> empty_areas;
  int points_in_range = 0;
  double ms = 0.0;
};

// The papers' rule among `areas` that `keep` holds: the index of the one whose centre is closest
// to the current heading (0), the smallest |centre|; nullopt when `keep` holds none.
std::optional<int> closest_area(const std::vector<EmptyArea>& areas,
                                const std::function<bool(const EmptyArea&)>& keep);

// Chooses the new heading from plane points projected on the floor, in the robot frame (x
// forward, y left; heights already dropped): the centre of the empty area closest to the current
// heading ([Textureless-Nav] Fig. 7). kNoEmptyArea when there is none (the robot then turns in
// place and measures again). Expects a checked robot and options (RobotGeometry::check,
// DecisionOptions::check, where they entered: common/error.h expect_checked).
HeadingDecision decide_heading(const std::vector<Eigen::Vector2d>& points_robot,
                               const RobotGeometry& robot, const DecisionOptions& options);

}  // namespace omninav
