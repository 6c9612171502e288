#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geometry/rigid3.h"
#include "navigation/heading_decision.h"

namespace omninav {

// Extension to the seeds, whose robot turns to the empty area closest to its heading wherever it
// has been: exploring, a decision that sends the robot back the way it just came gives way to
// an empty area that leads where it has not been. After a turn back at an L's corner (a pillar
// in the branch's mouth, a person in it) or round a table, the seeds' rule keeps the robot
// going back, down the whole stem; this rule takes the branch the next stop sees empty.
//
// The track is the polyline through the estimated stop positions (map frame). A heading leads
// back when the point `back_look_m` along it lies within `back_radius_m` of the track's last
// `recent_m` (the way just come: driving a corridor a second time, the way it came the first
// time is not "back"); with the defaults, directions within some 30 deg of straight back along
// a straight track. A heading leads somewhere new when the point `new_look_m` along it lies
// farther than `seen_radius_m` from the whole track: the robot saw some 2 m round every stop
// (the decision's range), so the other half of a corridor it drove is not new, an L's branch
// beside it is.
struct UnvisitedOptions {
  double back_look_m = 2.5;
  double back_radius_m = 1.25;
  double recent_m = 5.0;
  double new_look_m = 3.5;
  double seen_radius_m = 2.0;

  void check() const;  // throws InputError naming the option
};

// The track's last `length_m` (the whole track when shorter), the polyline's end cut off at it.
std::vector<Eigen::Vector2d> recent_track(const std::vector<Eigen::Vector2d>& track_m,
                                          double length_m);

// Whether heading `heading_rad` (map frame) from `from_m` leads back along the track's last
// recent_m.
bool leads_back(const std::vector<Eigen::Vector2d>& track_m, const Eigen::Vector2d& from_m,
                double heading_rad, const UnvisitedOptions& options);

// Whether heading `heading_rad` (map frame) from `from_m` leads farther than seen_radius_m from
// the whole track.
bool leads_somewhere_new(const std::vector<Eigen::Vector2d>& track_m, const Eigen::Vector2d& from_m,
                         double heading_rad, const UnvisitedOptions& options);

// The empty area (robot frame at `pose`, map frame) whose centre is closest to the robot's
// heading among those leading somewhere new (the seeds' rule among them); nullopt when none
// does.
std::optional<int> closest_new_area(const std::vector<EmptyArea>& areas,
                                    const std::vector<Eigen::Vector2d>& track_m, const Pose2& pose,
                                    const UnvisitedOptions& options);

}  // namespace omninav
