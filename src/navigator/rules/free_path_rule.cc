// The free path: when the turn so far would turn the robot more than 90 deg away from where it
// wants to go (StopView::wanted_rad: the goal's bearing, or the way on exploring), or there is
// none but the fixed turn, the nearest heading to that direction, in steps of
// free_path_step_deg up to 90 deg either way, whose swept path the last image and the seen
// points show free. Free means seen to be floor: unseen bins of the floor boundary block. The
// papers' 2 m sectors need 2 m of free depth over 19 deg: between clutter a 1 m lane beside a
// pillar is free for the leg but no sector sees it, and the robot turned back and forth in front
// of it. An extension to the papers.
//
// Near the leg's direction of travel nothing has parallax (seen_free): after a trusted leg, a free
// path within free_path_blind_deg of that direction is taken only where the decision's empty
// areas hold it.
#include <cmath>

#include "common/units.h"
#include "navigator/navigator.h"
#include "navigator/path_check.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class FreePathRule : public HeadingRule {
 public:
  FreePathRule(const NavigatorOptions& options, const RobotGeometry& robot)
      : step_rad_(options.free_path_step_deg * kRadPerDeg),
        blind_rad_(options.free_path_blind_deg * kRadPerDeg),
        length_m_(options.leg_length_m + robot.radius_m),
        half_width_m_(robot.radius_m + options.path_margin_m),
        unseen_floor_m_(options.pipeline.unseen_floor_distance_m),
        max_points_(options.pipeline.decision.empty_sector_max_points) {}

  std::string_view name() const override { return "free_path"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    if (view.last_floor.distance_m.empty() || heads_on(view, so_far)) return settle(so_far);
    const auto heading = free_heading_near(view);
    if (!heading) return std::nullopt;
    TurnChoice c = choice(*heading);
    c.settled = true;
    return c;
  }

 private:
  static std::optional<TurnChoice> settle(std::optional<TurnChoice> so_far) {
    if (so_far) so_far->settled = true;
    return so_far;
  }

  // The heading change nearest the wanted direction (within 90 deg of it) whose swept path the
  // last image's floor boundary and the seen points show free; nullopt when none is.
  std::optional<double> free_heading_near(const StopView& view) const {
    // No bin where the floor's boundary went unseen is filled from its neighbours: this rule
    // overrides the decision (a wall's foot unseen over 25 deg next to a door was filled 0.4 m
    // too far, and the rule drove into the wall).
    const PathView path = seen_path_view(view, unseen_floor_m_, max_points_);
    const double wanted = view.wanted_rad();
    for (int k = 0; k * step_rad_ <= M_PI_2 + 1e-9; ++k) {
      for (double side : {1.0, -1.0}) {
        const double heading = wrap_angle(wanted + side * k * step_rad_);
        if (seen_free(view, path, heading, length_m_, half_width_m_, blind_rad_)) return heading;
      }
    }
    return std::nullopt;
  }

  double step_rad_, blind_rad_, length_m_, half_width_m_, unseen_floor_m_;
  int max_points_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_free_path_rule(const NavigatorOptions& options,
                                                 const RobotGeometry& robot) {
  return std::make_unique<FreePathRule>(options, robot);
}

}  // namespace omninav
