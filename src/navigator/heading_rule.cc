#include "navigator/heading_rule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/error.h"
#include "geometry/rigid3.h"

namespace omninav {

double StopView::wanted_rad() const {
  if (stop.plan_bearing_rad) return *stop.plan_bearing_rad;
  return stop.goal_bearing_rad.value_or(stop.way_on_bearing_rad.value_or(0.0));
}

TurnChoice HeadingRule::choice(double turn_rad) const {
  TurnChoice c;
  c.turn_rad = turn_rad;
  c.rule = std::string(name());
  return c;
}

TurnChoice fixed_turn_choice(double turn_rad) {
  TurnChoice fixed;
  fixed.turn_rad = turn_rad;
  fixed.rule = std::string(kFixedTurnRule);
  fixed.looks_again = true;
  return fixed;
}

bool heads_on(const StopView& stop, const std::optional<TurnChoice>& so_far) {
  return so_far && !so_far->looks_again &&
         std::abs(wrap_angle(so_far->turn_rad - stop.wanted_rad())) <= M_PI_2;
}

PathView seen_path_view(const StopView& stop, double unseen_floor_m, int max_points) {
  const FloorBoundary& fb = stop.last_floor;
  return {fb, fb.seen_distance_m(unseen_floor_m), stop.seen_points, max_points};
}

bool seen_free(const StopView& stop, const PathView& path, double heading_rad, double length_m,
               double half_width_m, double blind_rad) {
  const bool blind = stop.trusted_points && std::abs(heading_rad) < blind_rad &&
                     !in_empty_area(stop.stop.decision.empty_areas, heading_rad);
  return !blind && path_free(path, heading_rad, length_m, half_width_m);
}

void HeadingRuleRegistry::add(const std::string& name, HeadingRuleFactory make) {
  if (contains(name)) throw std::logic_error("heading rule '" + name + "' registered twice");
  entries_.emplace_back(name, std::move(make));
}

bool HeadingRuleRegistry::contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == name; });
}

std::vector<std::string> HeadingRuleRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.first);
  return names;
}

HeadingRules HeadingRuleRegistry::make(const std::vector<std::string>& names,
                                       const NavigatorOptions& options,
                                       const RobotGeometry& robot) const {
  HeadingRules rules;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (std::find(names.begin(), names.begin() + i, name) != names.begin() + i)
      throw_input_error("navigator options", 0, "heading_rules", "rule '" + name + "' twice");
    const auto it = std::find_if(entries_.begin(), entries_.end(),
                                 [&](const auto& e) { return e.first == name; });
    if (it == entries_.end()) {
      std::string known;
      for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.first;
      throw_input_error("navigator options", 0, "heading_rules",
                        "unknown rule '" + name + "' (known: " + known + ")");
    }
    rules.push_back(it->second(options, robot));
    if (rules.back()->name() != name)
      throw std::logic_error("heading rule '" + name + "' makes a rule named otherwise");
  }
  return rules;
}

TurnChoice run_heading_rules(const HeadingRules& rules, const StopView& stop,
                             double fixed_turn_rad) {
  std::optional<TurnChoice> choice;
  for (const auto& rule : rules) {
    if (choice && choice->settled) break;
    if (auto proposed = rule->propose(stop, choice)) choice = std::move(proposed);
  }
  return choice ? *choice : fixed_turn_choice(fixed_turn_rad);
}

}  // namespace omninav
