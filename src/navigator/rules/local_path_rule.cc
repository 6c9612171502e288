// The local path: when the turn so far does not head where the robot wants to go and no straight
// path does either (the free path's rule before it found none), a path over the floor the last
// image shows (navigation/local_path.h) to the wanted direction; the turn is toward its first
// straight stretch and the next leg is that stretch (shorter than leg_length_m when the way on
// is a step aside: an S between clutter). An extension to the papers.
#include "navigator/navigator.h"
#include "navigator/path_check.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

class LocalPathRule : public HeadingRule {
 public:
  LocalPathRule(const NavigatorOptions& options, const RobotGeometry& robot)
      : options_(options.local_path_options),
        half_width_m_(robot.radius_m + options.path_margin_m),
        leg_m_(options.leg_length_m),
        unseen_floor_m_(options.pipeline.unseen_floor_distance_m) {}

  std::string_view name() const override { return "local_path"; }

  std::optional<TurnChoice> propose(const StopView& view,
                                    const std::optional<TurnChoice>& so_far) override {
    if (view.last_floor.distance_m.empty() || heads_on(view, so_far)) return std::nullopt;
    const auto path = local_path_over(view.last_floor, unseen_floor_m_, view.seen_edges,
                                      view.wanted_rad(), half_width_m_, leg_m_, options_);
    if (!path) return std::nullopt;
    TurnChoice c = choice(path->heading_rad);
    c.next_leg_m = path->leg_m;
    c.settled = true;
    return c;
  }

 private:
  LocalPathOptions options_;
  double half_width_m_, leg_m_, unseen_floor_m_;
};

}  // namespace

std::unique_ptr<HeadingRule> make_local_path_rule(const NavigatorOptions& options,
                                                  const RobotGeometry& robot) {
  return std::make_unique<LocalPathRule>(options, robot);
}

}  // namespace omninav
