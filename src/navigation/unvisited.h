#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"
#include "navigation/heading_decision.h"

namespace omninav {

// Extension to the papers, whose robot turns to the empty area closest to its heading wherever it
// has been: exploring, a decision whose area leads only where the robot has been gives way to
// an empty area that leads somewhere new. After a turn back at an L's corner (a pillar in the
// branch's mouth, a person in it) or round a table, the papers' rule keeps the robot going back,
// down the whole stem; this rule takes the branch the next stop sees empty.
//
// The track is the polyline through the estimated stop positions (map frame). A heading leads
// somewhere new when the point `look_m` along it, or where the floor seen along it ends when
// nearer (a wall 2.1 m behind the start: beyond it nothing is reachable), lies farther than
// `seen_radius_m` from the track: the robot saw some 2 m round every stop (the default decision
// range; the radius is its own option, not tied to DecisionOptions::range_m), so the other half of
// a corridor it drove is not new, an L's branch beside it is, and straight on along a first pass
// always is. Nor is a heading whose way to that point passes within `turned_back_radius_m` of a
// place ahead where the robot turned back (something there turned it: a table top the floor
// boundary places too far, a person; beyond it the robot has not been, and turning back to it
// from a leg away, then back again, it went to and fro). As in the papers' rule, an area's
// candidate heading is its centre: an area spanning both the way back and a branch (in the open:
// one area all round, centred straight ahead) offers one heading only.
struct UnvisitedOptions {
  double look_m = 3.5;
  double seen_radius_m = 2.0;
  double turned_back_radius_m = 0.5;
  double turned_back_deg = 135.0;  // a turn at least this large, at a stop or a look, turns back

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, UnvisitedOptions& o);

// Where the robot has been (map frame): the polyline through its estimated stop positions, and
// the places where it turned back.
struct Visited {
  std::vector<Eigen::Vector2d> track_m;
  std::vector<Eigen::Vector2d> turned_back_m;
};

// The free floor along a bearing (robot frame), metres: where the seen floor ends.
using FloorReach = std::function<double(double bearing_rad)>;

// Whether heading `heading_rad` (map frame) from `from_m`, with the floor free for `reach_m`
// along it, leads somewhere new (an empty track: everywhere is new).
bool leads_somewhere_new(const Visited& visited, const Eigen::Vector2d& from_m, double heading_rad,
                         double reach_m, const UnvisitedOptions& options);

// The empty area (robot frame at `pose`, map frame) whose centre is closest to the robot's
// heading among those leading somewhere new (the papers' rule among them), the floor's reach
// along each centre given by `reach`; nullopt when none does.
std::optional<int> closest_new_area(const std::vector<EmptyArea>& areas, const Visited& visited,
                                    const Pose2& pose, const FloorReach& reach,
                                    const UnvisitedOptions& options);

}  // namespace omninav
