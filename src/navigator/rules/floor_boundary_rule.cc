// The papers' rule on a leg whose motion was not estimated: the empty area closest to the
// robot's heading among the last image's floor boundary alone, which needs no motion
// (NavigatorOptions::decide_without_motion made that decision). An extension to the papers,
// whose robot turns the fixed step blind then.
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class FloorBoundaryRule : public HeadingRule {
 public:
  std::string_view name() const override { return "floor_boundary"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    const StopRecord& stop = view.stop;
    if (so_far || stop.decision_status != DecisionStatus::kOk || !stop.decision_on_floor_boundary)
      return std::nullopt;
    TurnChoice c = choice(stop.decision.heading_change_rad);
    c.from_decision = true;
    return c;
  }
};

}  // namespace

std::unique_ptr<HeadingRule> make_floor_boundary_rule(const NavigatorOptions&,
                                                      const RobotGeometry&) {
  return std::make_unique<FloorBoundaryRule>();
}

}  // namespace omninav
