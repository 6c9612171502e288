// The goal: with a goal, among the decision's empty areas the one facing the goal's bearing, or
// the plan's on the occupancy grid when there is one (choose_goal_heading); exploring to
// completion, the one facing the plan to the frontier headed for. An extension to the papers,
// whose robot turns to the empty area nearest its heading.
#include "navigator/goal_heading.h"
#include "navigator/navigator.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class GoalRule : public HeadingRule {
 public:
  GoalRule(const NavigatorOptions& options, const RobotGeometry& robot)
      : min_width_rad_(options.pipeline.decision.min_width_rad(robot)),
        options_(options.goal_heading) {}

  std::string_view name() const override { return "goal"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    const StopRecord& stop = view.stop;
    if (so_far || !(stop.goal_bearing_rad || stop.plan_bearing_rad) ||
        stop.decision_status != DecisionStatus::kOk)
      return std::nullopt;
    // Along the plan on the grid when there is one (StopView::wanted_rad).
    const auto heading =
        choose_goal_heading(stop.decision.empty_areas, view.wanted_rad(), min_width_rad_, options_);
    if (!heading) return std::nullopt;
    return choice(heading->heading_change_rad);
  }

 private:
  double min_width_rad_;
  GoalHeadingOptions options_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_goal_rule(const NavigatorOptions& options,
                                            const RobotGeometry& robot) {
  return std::make_unique<GoalRule>(options, robot);
}

}  // namespace omninav
