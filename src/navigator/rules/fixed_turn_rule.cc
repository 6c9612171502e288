// The papers' turn when there is no empty area ([Textureless-Nav] §II): turn by a fixed step and
// measure again.
#include "common/units.h"
#include "navigator/navigator.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class FixedTurnRule : public HeadingRule {
 public:
  explicit FixedTurnRule(double turn_rad) : turn_rad_(turn_rad) {}

  std::string_view name() const override { return kFixedTurnRule; }

  std::optional<TurnChoice> propose(const StopView&,
                                    const std::optional<TurnChoice>& so_far) override {
    if (so_far) return std::nullopt;
    return fixed_turn_choice(turn_rad_);
  }

 private:
  double turn_rad_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_fixed_turn_rule(const NavigatorOptions& options,
                                                  const RobotGeometry&) {
  return std::make_unique<FixedTurnRule>(options.turn_step_deg * kRadPerDeg);
}

}  // namespace omninav
