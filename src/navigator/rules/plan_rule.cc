// The plan: with a goal and a plan on the occupancy grid (StopRecord::plan_bearing_rad), its first
// straight stretch when the last image and the seen points show that stretch free (seen_free);
// the next leg is the stretch (shorter than leg_length_m where the plan turns: a door, a
// junction). Else the rules after it choose, heading along the plan (StopView::wanted_rad). An
// extension to the papers, whose robot turns to the empty area nearest its heading.
#include <algorithm>

#include "common/units.h"
#include "navigator/navigator.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class PlanRule : public HeadingRule {
 public:
  PlanRule(const NavigatorOptions& options, const RobotGeometry& robot)
      : blind_rad_(options.free_path_blind_deg * kRadPerDeg),
        leg_m_(options.leg_length_m),
        min_leg_m_(options.local_path_options.min_leg_m),
        radius_m_(robot.radius_m),
        half_width_m_(robot.radius_m + options.path_margin_m),
        unseen_floor_m_(options.pipeline.unseen_floor_distance_m),
        max_points_(options.pipeline.decision.empty_sector_max_points) {}

  std::string_view name() const override { return "plan"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    const StopRecord& stop = view.stop;
    if (so_far || !stop.plan_bearing_rad || view.last_floor.distance_m.empty()) return std::nullopt;
    const double leg = std::min(leg_m_, stop.plan_stretch_m);
    if (leg < min_leg_m_) return std::nullopt;
    const PathView path = seen_path_view(view, unseen_floor_m_, max_points_);
    if (!seen_free(view, path, *stop.plan_bearing_rad, leg + radius_m_, half_width_m_, blind_rad_))
      return std::nullopt;
    TurnChoice c = choice(*stop.plan_bearing_rad);
    if (leg < leg_m_) c.next_leg_m = leg;
    c.settled = true;
    return c;
  }

 private:
  double blind_rad_, leg_m_, min_leg_m_, radius_m_, half_width_m_, unseen_floor_m_;
  int max_points_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_plan_rule(const NavigatorOptions& options,
                                            const RobotGeometry& robot) {
  return std::make_unique<PlanRule>(options, robot);
}

}  // namespace omninav
