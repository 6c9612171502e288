// The papers' rule on a trusted leg: the empty area closest to the robot's heading among the
// leg's plane points (and its last image's floor boundary) projected on the floor
// (decide_heading, process_leg's decision).
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class PlanesRule : public HeadingRule {
 public:
  std::string_view name() const override { return "planes"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    const StopRecord& stop = view.stop;
    if (so_far || stop.decision_status != DecisionStatus::kOk || stop.decision_on_floor_boundary)
      return std::nullopt;
    TurnChoice c = choice(stop.decision.heading_change_rad);
    c.from_decision = true;
    return c;
  }
};

}  // namespace

std::unique_ptr<HeadingRule> make_planes_rule(const NavigatorOptions&, const RobotGeometry&) {
  return std::make_unique<PlanesRule>();
}

}  // namespace omninav
