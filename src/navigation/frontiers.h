#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/options.h"
#include "navigation/grid_planner.h"
#include "navigation/occupancy_grid.h"

namespace omninav {

// Exploration over frontiers (extension to the papers, whose robot wanders by its heading rule; in
// the spirit of Yamauchi's frontier-based exploration and ROS explore_lite): a frontier is a
// connected run of free cells of the occupancy grid bordering cells no look ever reached
// (OccupancyGrid::observed), that the robot's disk can reach over free cells. The robot heads for
// the frontier that is cheapest by its path's cost less its information gain (its length), and
// exploration is done when no frontier is left to head for.
struct FrontierOptions {
  // A frontier shorter than this is a gap between rays, not a way into the unseen.
  double min_length_m = 0.3;
  // A metre of frontier is worth this many metres of path (the gain's weight), up to
  // max_gain_m of it: nearer frontiers win unless a farther one opens much more.
  double gain_weight = 0.5;
  double max_gain_m = 5.0;
  // The frontier headed for at the last stop (one whose target lies within keep_radius_m of the
  // last target: a frontier recedes as the robot comes nearer) is kept unless another is
  // keep_bonus_m cheaper, so that the robot does not swing between two.
  double keep_bonus_m = 1.0;
  double keep_radius_m = 1.5;
  // A frontier headed for this many stops while its target stays within give_up_radius_m and
  // its path gets no `progress_m` shorter is given up (a way the robot cannot take: a closed door
  // whose leaf the floor boundary saw as floor); frontiers within give_up_radius_m of a given-up
  // one are not headed for again.
  int patience_stops = 4;
  double progress_m = 0.3;
  double give_up_radius_m = 0.75;
  // Reaching a frontier (the search and the plan to it) inflates the occupied cells by this
  // share of the robot's radius: a doorway twice the radius wide keeps its way open with a stray
  // occupied cell in it (one misplaced foot closed the ring world's 1 m door to a 0.25 m robot).
  // The look before the leg and the path checks keep the whole body clear whatever the plan.
  double radius_share = 0.8;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, FrontierOptions& o);

struct Frontier {
  Eigen::Vector2d target = Eigen::Vector2d::Zero();    // its cell the robot reaches cheapest
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // the mean of its cells
  double length_m = 0.0;                               // its cells times the cell size
  double path_cost_m = 0.0;                            // to `target`, in the planner's metres
  double score = 0.0;                                  // path cost less gain: the lowest wins
};

struct FrontierSearch {
  std::vector<Frontier> frontiers;  // reachable, at least min_length_m, not given up; best first
  int given_up_skipped = 0;         // frontiers near a given-up one, not headed for
  double reachable_free_m2 = 0.0;   // free floor the robot's disk can reach
};

// The frontiers of `grid` the robot at `start` can reach over free cells (the planner's costs:
// cells within `robot_radius_m` of an occupied one blocked), scored; `kept` is the target headed
// for at the last stop (FrontierOptions::keep_bonus_m), `given_up` the targets given up.
FrontierSearch find_frontiers(const OccupancyGrid& grid, const Eigen::Vector2d& start,
                              double robot_radius_m, const GridPlannerOptions& planner,
                              const FrontierOptions& options,
                              const std::optional<Eigen::Vector2d>& kept,
                              const std::vector<Eigen::Vector2d>& given_up,
                              PlannerWorkspace* workspace = nullptr);

// Whether a frontier is being given up (FrontierOptions::patience_stops): the navigator's record
// of the frontiers headed for, stop by stop. Each place headed for keeps its count of stops
// without progress while the robot heads elsewhere, so that swinging between a frontier it cannot
// reach and another does not reset it.
class FrontierProgress {
 public:
  explicit FrontierProgress(const FrontierOptions& options) : options_(options) {}
  // The frontier headed for this stop (its target and path cost); true when it is given up now.
  bool head_for(const Frontier& frontier);
  // The target headed for at the last stop (nullopt before the first, after a give-up).
  const std::optional<Eigen::Vector2d>& target() const { return target_; }
  const std::vector<Eigen::Vector2d>& given_up() const { return given_up_; }
  // The frontier could not be planned to: given up at once.
  void give_up(const Eigen::Vector2d& target);

 private:
  struct Attempt {
    Eigen::Vector2d anchor;  // the target when progress was last made toward it
    double best_cost_m = 0.0;
    int stalled_stops = 0;
  };
  FrontierOptions options_;
  std::optional<Eigen::Vector2d> target_;
  std::vector<Attempt> attempts_;
  std::vector<Eigen::Vector2d> given_up_;
};

}  // namespace omninav
