// Somewhere new before where the robot has been (navigation/unvisited.h): exploring, when the
// decision's own area leads only where the robot has been (the track through the estimated stop
// positions, the places it turned back), the empty area closest to the heading that leads
// somewhere new, and the rules after it are not tried. An extension to the papers, whose rule
// kept the robot going back down a whole stem after a turn back at an L's corner.
#include <cmath>

#include "common/units.h"
#include "navigator/navigator.h"
#include "navigator/path_check.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class UnvisitedRule : public HeadingRule {
 public:
  explicit UnvisitedRule(const UnvisitedOptions& options) : options_(options) {}

  std::string_view name() const override { return "unvisited"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    if (!view.exploring() || !so_far || !so_far->from_decision) return std::nullopt;
    const Visited visited = where_visited(view);
    const FloorBoundary& fb = view.last_floor;
    // Unseen runs take the nearer of their ends (a wall whose foot did not show goes on); no
    // image, no limit.
    const std::vector<double> floor_m = fb.filled_distance_m(kNoEvidence);
    const FloorReach reach = [&](double bearing_rad) {
      return floor_m.empty() ? kNoEvidence : floor_m[fb.bin_of(wrap_angle(bearing_rad))];
    };
    const Pose2& pose = view.stop.end_estimate;
    const double turn = so_far->turn_rad;
    if (leads_somewhere_new(visited, pose.position_m, pose.heading_rad + turn, reach(turn),
                            options_))
      return std::nullopt;
    const std::vector<EmptyArea>& areas = view.stop.decision.empty_areas;
    const auto area = closest_new_area(areas, visited, pose, reach, options_);
    if (!area) return std::nullopt;
    TurnChoice c = choice(areas[*area].centre_rad);
    c.settled = true;
    return c;
  }

 private:
  // Where the robot has been: the estimated stop positions up to this stop's end, and where it
  // turned back (a look's turns before a leg, at the leg's start; the turn after it, at its end).
  Visited where_visited(const StopView& view) const {
    const double back = options_.turned_back_deg * kRadPerDeg;
    Visited v;
    v.track_m = {
        (view.earlier.empty() ? view.stop : view.earlier.front()).start_estimate.position_m};
    const auto add = [&](const StopRecord& s, bool turned) {
      if (std::abs(s.pre_turn_rad) >= back) v.turned_back_m.push_back(s.start_estimate.position_m);
      v.track_m.push_back(s.end_estimate.position_m);
      if (turned && std::abs(s.executed_turn_rad) >= back)
        v.turned_back_m.push_back(s.end_estimate.position_m);
    };
    for (const StopRecord& s : view.earlier) add(s, true);
    add(view.stop, false);  // its turn is being chosen
    return v;
  }

  UnvisitedOptions options_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_unvisited_rule(const NavigatorOptions& options,
                                                 const RobotGeometry&) {
  return std::make_unique<UnvisitedRule>(options.unvisited);
}

}  // namespace omninav
