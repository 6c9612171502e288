#include "navigation/heading_decision.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/error.h"
#include "common/stopwatch.h"
#include "geometry/rigid3.h"

namespace omninav {

std::string to_string(DecisionStrategy strategy) {
  return strategy == DecisionStrategy::kSectors ? "sectors" : "lines";
}

std::string to_string(DecisionStatus status) {
  switch (status) {
    case DecisionStatus::kOk:
      return "ok";
    case DecisionStatus::kNoEmptyArea:
      return "no_empty_area";
    case DecisionStatus::kInsufficientData:
      return "insufficient_data";
  }
  return "unknown";
}

double DecisionOptions::min_width_rad(const RobotGeometry& robot) const {
  if (min_width_deg) return *min_width_deg * M_PI / 180.0;
  return 2.0 * std::asin(std::min(1.0, (robot.radius_m + clearance_margin_m) / range_m));
}

void declare_options(OptionTable& t, DecisionOptions& o) {
  t.add_named(
      "strategy", &o.strategy, {DecisionStrategy::kSectors, DecisionStrategy::kLines},
      [](DecisionStrategy s) { return to_string(s); },
      "empty areas from sectors with few points ([Textureless-Nav]) or from the angles between "
      "lines to "
      "the points ([IAS-12])");
  t.add("range_m", &o.range_m, "points farther than this are ignored ([Textureless-Nav] §V.B)",
        Bounds::above_to(0, 1000));
  t.add("sector_width_deg", &o.sector_width_deg, "sectors strategy: sector width (divides 360)",
        Bounds::in(0.1, 90));
  t.add("empty_sector_max_points", &o.empty_sector_max_points,
        "a sector with at most this many points is empty ([Textureless-Nav] Fig. 6)",
        Bounds::in(0, 100000));
  t.add("clearance_margin_m", &o.clearance_margin_m, "clearance on each side of the robot",
        Bounds::in(0.0, 2.0));
  t.add("min_width_deg", &o.min_width_deg,
        "minimum width of an empty area; none: the angle the robot's width plus margins subtends "
        "at the search range",
        Bounds::between(0, 360));
}

void DecisionOptions::check() const {
  check_declared(*this, "decision options");
  // What Bounds cannot say:
  if (std::abs(std::remainder(360.0, sector_width_deg)) > 1e-9) {
    throw_input_error("decision options", 0, "sector_width_deg", "must divide 360");
  }
}

std::optional<int> closest_area(const std::vector<EmptyArea>& areas,
                                const std::function<bool(const EmptyArea&)>& keep) {
  std::optional<int> best;
  for (size_t i = 0; i < areas.size(); ++i) {
    if (!keep(areas[i])) continue;
    if (!best || std::abs(areas[i].centre_rad) < std::abs(areas[*best].centre_rad))
      best = static_cast<int>(i);
  }
  return best;
}

namespace {

// The area closest to the current heading (0): the smallest |centre|; a heading inside an area
// that spans the full circle stays.
void choose(HeadingDecision* d) {
  if (d->empty_areas.empty()) {
    d->status = DecisionStatus::kNoEmptyArea;
    return;
  }
  const int best = *closest_area(d->empty_areas, [](const EmptyArea&) { return true; });
  d->status = DecisionStatus::kOk;
  d->heading_change_rad = d->empty_areas[best].centre_rad;
}

void decide_sectors(const std::vector<double>& angles, const DecisionOptions& o, double min_width,
                    HeadingDecision* d) {
  const int n = static_cast<int>(std::lround(360.0 / o.sector_width_deg));
  const double width = 2.0 * M_PI / n;
  d->sectors.resize(n);
  for (int i = 0; i < n; ++i) d->sectors[i].start_rad = -M_PI + i * width;
  for (double a : angles) {
    const int i = std::clamp(static_cast<int>(std::floor((a + M_PI) / width)), 0, n - 1);
    ++d->sectors[i].count;
  }
  std::vector<char> empty(n);
  int num_empty = 0;
  for (int i = 0; i < n; ++i)
    num_empty += empty[i] = d->sectors[i].count <= o.empty_sector_max_points;
  if (num_empty == n) {
    d->empty_areas.push_back({-M_PI, M_PI, 0.0});
    return;
  }
  // Runs of empty sectors around the circle, starting after an occupied one.
  int first_occupied = 0;
  while (empty[first_occupied]) ++first_occupied;
  for (int k = 1; k <= n; ++k) {
    const int i = (first_occupied + k) % n;
    if (!empty[i]) continue;
    int len = 0;
    while (empty[(i + len) % n]) ++len;
    const double start = d->sectors[i].start_rad;
    const double span = len * width;
    if (span >= min_width - 1e-9) {
      d->empty_areas.push_back({start, wrap_angle(start + span), wrap_angle(start + 0.5 * span)});
    }
    k += len;
  }
}

void decide_lines(std::vector<double> angles, double min_width, HeadingDecision* d) {
  if (angles.empty()) {
    d->empty_areas.push_back({-M_PI, M_PI, 0.0});
    return;
  }
  std::sort(angles.begin(), angles.end());
  for (size_t i = 0; i < angles.size(); ++i) {
    const double a = angles[i];
    const double b = i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * M_PI;
    if (b - a >= min_width) d->empty_areas.push_back({a, wrap_angle(b), wrap_angle(0.5 * (a + b))});
  }
}

// decide_heading expects a robot and options their check() passed. Of what those refuse, these
// would break the sector count (a width not in (0, 360] gives no sector or an unrepresentable
// number of them) or find room where there is none (a range or a robot that is not positive, a
// negative margin, a minimum width that is not positive). A negative empty_sector_max_points only
// leaves no empty area; a width that does not divide 360 gives sectors of the nearest that does.
void expect_checked_options(const RobotGeometry& robot, const DecisionOptions& o) {
  constexpr const char* kFunction = "decide_heading";
  expect_checked(robot.radius_m > 0.0, kFunction, "radius_m");
  expect_checked(o.range_m > 0.0, kFunction, "range_m");
  expect_checked(o.sector_width_deg > 0.0 && o.sector_width_deg <= 360.0, kFunction,
                 "sector_width_deg");
  expect_checked(o.clearance_margin_m >= 0.0, kFunction, "clearance_margin_m");
  expect_checked(!o.min_width_deg || *o.min_width_deg > 0.0, kFunction, "min_width_deg");
}

}  // namespace

HeadingDecision decide_heading(const std::vector<Eigen::Vector2d>& points_robot,
                               const RobotGeometry& robot, const DecisionOptions& options) {
  expect_checked_options(robot, options);
  const double min_width = options.min_width_rad(robot);
  const auto start = std::chrono::steady_clock::now();
  HeadingDecision d;
  d.strategy = options.strategy;
  d.range_m = options.range_m;
  std::vector<double> angles;
  for (const Eigen::Vector2d& p : points_robot) {
    if (p.norm() <= options.range_m) angles.push_back(std::atan2(p.y(), p.x()));
  }
  d.points_in_range = static_cast<int>(angles.size());
  if (options.strategy == DecisionStrategy::kSectors) {
    decide_sectors(angles, options, min_width, &d);
  } else {
    decide_lines(angles, min_width, &d);
  }
  choose(&d);
  d.ms = ms_since(start);
  return d;
}

}  // namespace omninav
