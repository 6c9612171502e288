// After a leg that stopped early (NavigatorOptions::early_stop) with no empty area: away from
// what stopped it, the nearest heading, in steps of path_scan_step_deg either way, whose path the
// last image's floor boundary (seen bins) and the seen points leave free. The next stop's look
// before the leg checks that heading in full.
#include "common/units.h"
#include "navigator/navigator.h"
#include "navigator/path_check.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class EarlyStopRule : public HeadingRule {
 public:
  EarlyStopRule(const NavigatorOptions& options, const RobotGeometry& robot)
      : step_rad_(options.path_scan_step_deg * kRadPerDeg),
        length_m_(options.leg_length_m + robot.radius_m),
        half_width_m_(robot.radius_m + options.path_margin_m),
        max_points_(options.pipeline.decision.empty_sector_max_points) {}

  std::string_view name() const override { return "early_stop"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    const FloorBoundary& fb = view.last_floor;
    if (so_far || !view.stop.early_stop || fb.distance_m.empty()) return std::nullopt;
    const PathView path{fb, fb.seen_distance_m(kNoEvidence), view.seen_points, max_points_};
    const auto heading = nearest_free_heading(path, step_rad_, length_m_, half_width_m_);
    if (!heading) return std::nullopt;
    return choice(*heading);
  }

 private:
  double step_rad_, length_m_, half_width_m_;
  int max_points_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_early_stop_rule(const NavigatorOptions& options,
                                                  const RobotGeometry& robot) {
  return std::make_unique<EarlyStopRule>(options, robot);
}

}  // namespace omninav
