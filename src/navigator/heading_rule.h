#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "edges/floor_boundary.h"
#include "navigation/heading_decision.h"
#include "navigator/path_check.h"
#include "navigator/stop_record.h"

namespace omninav {

struct NavigatorOptions;

// What a heading rule sees when the turn after a leg is chosen: what the stop saw and what the
// navigator knows of earlier stops. Robot frame at the leg's estimated end, before the turn.
struct StopView {
  // This stop so far: its leg, its decision (and where that came from), the goal's or the way
  // on's bearing, the early stop.
  const StopRecord& stop;
  const std::vector<StopRecord>& earlier;  // the stops before it, oldest first
  const FloorBoundary& last_floor;         // the leg's last image's (empty: no image)
  // The points the last trusted leg's decision saw (NavigatorOptions::path_check_sees_points),
  // turned to where the robot stands now, and the moving obstacles remembered.
  const std::vector<Eigen::Vector2d>& seen_points;
  // The same, with the trusted leg's edges standing in the way instead of all its points (not
  // the plane samples, whose false planes across a way the decision's sector tolerance absorbs
  // and a path's cells would not).
  const std::vector<Eigen::Vector2d>& seen_edges;
  bool trusted_points = false;  // seen_points holds a trusted leg's points, not only movers

  bool exploring() const { return !stop.goal_bearing_rad; }
  // Where the robot wants to go, robot frame: the first stretch of the plan to the goal
  // (StopRecord::plan_bearing_rad), else the goal's bearing, else the way on's, else straight on.
  double wanted_rad() const;
};

// A turn a rule chose, and how the rules after it treat it.
struct TurnChoice {
  double turn_rad = 0.0;  // counter-clockwise, robot frame
  std::string rule;       // the rule that chose it: StopRecord::decided_by
  // The next leg's length when it is not NavigatorOptions::leg_length_m (a local path's first
  // stretch).
  std::optional<double> next_leg_m;
  bool settled = false;        // the rules after it do not look at it
  bool from_decision = false;  // the decision's own empty area (the papers' rule)
  bool looks_again = false;    // a turn to look again, toward nothing seen free
};

// One rule for the turn after a leg (in the spirit of Nav2's planner and behaviour plugins,
// without their ROS coupling): a name (what StopRecord::decided_by says), its own options and
// state, taken from the navigator's options when it is made, and a proposal from what the stop
// saw. The navigator runs an ordered list of rules (NavigatorOptions::heading_rules); each sees
// the choice of the rules before it and may leave it (nullopt), replace it, or settle it.
//
// Adding a rule: one file under navigator/rules/ defining the class and its factory, the factory's
// declaration and its one-line registration in navigator/rules/rules.{h,cc}, its unit tests, and
// its name in the method lists (navigator/method.cc) that should run it.
class HeadingRule {
 public:
  virtual ~HeadingRule() = default;
  virtual std::string_view name() const = 0;
  // The rule's turn given the choice of the rules before it (nullopt: none chose yet); nullopt
  // leaves that choice as it is.
  virtual std::optional<TurnChoice> propose(const StopView& stop,
                                            const std::optional<TurnChoice>& so_far) = 0;

 protected:
  TurnChoice choice(double turn_rad) const;  // a choice by this rule
};

using HeadingRules = std::vector<std::unique_ptr<HeadingRule>>;
using HeadingRuleFactory =
    std::function<std::unique_ptr<HeadingRule>(const NavigatorOptions&, const RobotGeometry&)>;

// The rules a navigator can run, by name.
class HeadingRuleRegistry {
 public:
  // Throws std::logic_error when the name is taken.
  void add(const std::string& name, HeadingRuleFactory make);
  bool contains(std::string_view name) const;
  std::vector<std::string> names() const;
  // The rules named, in order, each made from the (checked) options; InputError naming the
  // option heading_rules for a name not registered or given twice.
  HeadingRules make(const std::vector<std::string>& names, const NavigatorOptions& options,
                    const RobotGeometry& robot) const;

 private:
  std::vector<std::pair<std::string, HeadingRuleFactory>> entries_;
};

// The fixed turn by `turn_rad` to look again (kFixedTurnRule): the fixed_turn rule's choice, and
// the list's when no rule chose.
TurnChoice fixed_turn_choice(double turn_rad);

// Whether the choice so far heads where the robot wants to go (StopView::wanted_rad): a turn
// toward something seen free, within 90 deg of that direction.
bool heads_on(const StopView& stop, const std::optional<TurnChoice>& so_far);

// The free path's check (the free_path and plan rules): the last image's floor boundary with its
// unseen bins at `unseen_floor_m` (none filled from its neighbours: these rules override the
// decision), and the seen points, of which a path tolerates `max_points`.
PathView seen_path_view(const StopView& stop, double unseen_floor_m, int max_points);
// Whether the swept path along `heading_rad` is free in `path`; after a trusted leg, a heading
// within `blind_rad` of the direction of travel only inside one of the decision's empty areas:
// nothing there has parallax, so the points cannot show a table top and the floor boundary
// places it too far.
bool seen_free(const StopView& stop, const PathView& path, double heading_rad, double length_m,
               double half_width_m, double blind_rad);

// Runs `rules` in order until one settles its choice; the fixed turn (`fixed_turn_rad`,
// kFixedTurnRule, looks again) when none chose.
TurnChoice run_heading_rules(const HeadingRules& rules, const StopView& stop,
                             double fixed_turn_rad);

}  // namespace omninav
