#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "sim/world.h"

namespace omninav::sim {

// Random corridor worlds for evaluation (`omninav worlds generate`;
// docs/reference/world-format.md). Every world starts like the built-in ones: the robot at the
// origin in the middle of the first leg, heading +y, 0.5-1.0 m in front of the closed start end
// wall. Lengths are centreline lengths from end wall to end wall: the first leg of an L or T runs
// from the start end wall to the centreline of the branch (crossing) corridor, a branch from the
// first leg's centreline to its end wall. Goals (radius `goal_radius_m`) sit on the centreline
// `goal_setback_min_m` to `goal_setback_max_m` before the far end wall(s): a robot that stops 1.25
// m apart and turns back when the end wall is within its 2 m search range passes through such a
// region wherever its stops fall. Walls are the ceiling's height; albedos: walls 0.65-0.85 (one
// shade per world,
// +-0.03 per wall), floor 0.30-0.40, ceiling 0.80-0.90. Lighting is the default one, exactly as
// the loader produces it, so a world round-trips through world_to_yaml / parse_world. All
// lengths are whole millimetres (derived points whole tenths of a millimetre).
enum class CorridorKind {
  kStraight,   // one corridor
  kLTurn,      // a first leg, then a 90-degree turn left or right into a branch
  kTJunction,  // the first leg ends in a crossing corridor going both left and right; a goal in
               // each branch, either counts
  kBuilding,   // a building's floor (WorldGeneratorOptions::building_length_m): one long corridor
               // in parallel runs joined at alternate ends, cross passages between neighbouring
               // runs, dead-end side corridors and rooms off it; the goal at the far end
};

std::string_view corridor_kind_name(CorridorKind kind);  // "straight", "L", "T", "building"

struct WorldGeneratorOptions {
  // Corridor width, drawn per leg (first leg; the L's branch; the T's crossing corridor).
  double min_width_m = 1.4;
  double max_width_m = 3.0;
  double min_straight_length_m = 10.0;
  double max_straight_length_m = 30.0;
  // L and T: each leg (the first leg and every branch) is drawn in [min, max]_leg_length_m,
  // redrawn until the sum over all legs lies in [min, max]_total_length_m.
  double min_leg_length_m = 5.0;
  double max_leg_length_m = 15.0;
  double min_total_length_m = 10.0;
  double max_total_length_m = 30.0;
  double min_ceiling_height_m = 2.4;
  double max_ceiling_height_m = 3.0;

  // Building floors (`worlds generate --building M`): every world a kBuilding one whose main
  // corridor (start to goal along its centreline) is about building_length_m long (0: the
  // corridor kinds above, drawn with equal probability). Its parallel runs are 25-45 m long
  // (whole metres), 1.8-2.6 m wide, 9-11 m apart centre to centre, each joined to the next by a
  // connector as wide as the narrower of the two; between neighbouring runs one cross passage
  // (1.6-2.2 m wide) in two of three gaps, and 1-3 rooms (3-5 m along the run, 3-4 m deep,
  // entered by a 1.0-1.2 m door opening in the corridor wall, walls 0.1 m thick); 1-2 dead-end side
  // corridors (3-6 m, 1.6-2.2 m wide) off the outer side of the first and the last run.
  // Dimensions are whole decimetres (the floor plan is laid out on a 0.1 m grid). Wall
  // decoration, boxes, clutter and people as for the corridors.
  double building_length_m = 0.0;

  // Wall decoration. Doors are drawn as worlds/corner.yaml draws them: a frame (albedo 0.30,
  // 1.02 m x 2.06 m), the leaf (0.45, 0.9 m x 2.0 m) and a handle (0.15); 0..max_doors_per_wall
  // per wall segment and at most one poster (albedo 0.3-0.6, 0.4-1.0 m wide, bottom 0.9-1.2 m,
  // 0.5-0.9 m tall), all at least 0.2 m from the wall's ends and 0.3 m from each other. A
  // baseboard (0.08 m, albedo 0.25) runs along a random stretch of a wall (doors paint over it).
  int max_doors_per_wall = 4;
  double poster_probability = 0.25;     // per wall segment
  double baseboard_probability = 0.35;  // per wall segment

  // Free-standing boxes (0.3-0.7 m on a side, 0.4-1.0 m tall, albedo 0.4-0.6, axis-aligned)
  // against or at most 0.3 m from a side wall. A box keeps at least min_box_passage_m from every
  // other wall (so from the opposite wall) and from other boxes, min_box_start_distance_m from the
  // start, min_box_goal_distance_m from goal centres and min_box_junction_distance_m from the
  // square where legs meet. A box that finds no such place after 100 draws is left out.
  double box_world_fraction = 1.0 / 3.0;  // share of worlds with 1..max_boxes boxes
  int max_boxes = 2;
  double min_box_passage_m = 1.1;
  double min_box_start_distance_m = 2.0;
  double min_box_goal_distance_m = 1.5;
  double min_box_junction_distance_m = 1.0;

  // Clutter (`worlds generate --clutter N`): about N obstacles per 10 m of corridor (round(N x
  // length / 10 m)), each a pillar (cylinder r 0.12-0.25 m to the ceiling), a bin (cylinder
  // r 0.15-0.25 m, 0.5-0.9 m tall), a table (0.8-1.6 x 0.6-0.9 m, 0.72-0.76 m, yaw within
  // +-20 deg) or a chair (a table 0.40-0.50 m square, 0.45 m, legs r 0.015 m), in equal shares,
  // anywhere across a leg, inside the walls, min_box_start_distance_m from the start and clear of
  // the goal disks by 0.3 m. An obstacle is kept only if shortest_free_path_m still finds a path
  // to a goal for a disk min_clutter_passage_m wide (otherwise redrawn, at most 50 draws each).
  // Drawn from a stream of their own, so the rest of the world is the one drawn without them.
  double clutter_per_10m = 0.0;
  // The narrowest passage the clutter and the people's ways leave on the way to a goal: the
  // robot's diameter and 0.15 m a side (a gap the robot fits through only to the centimetre is
  // no way for a robot that sees its surroundings to a few centimetres).
  double min_clutter_passage_m = 1.0;
  // People (`--people N`): N people walking across a random leg from wall to wall (0.1 m from
  // each), speed 0.5-1.4 m/s, radius 0.2-0.3 m, height 1.5-1.85 m, albedo 0.3-0.6, a random
  // start along their way; their way keeps its radius from every static obstacle and 1.5 m from
  // the start, and the ways of all people taken at once leave min_clutter_passage_m to a goal
  // (at most 50 draws each; a person with no such way is left out).
  int people = 0;
  // false (`--no-wall-features`): no doors, posters or baseboards, plain walls (drawn and then
  // dropped, so the rest of the world is unchanged).
  bool wall_features = true;

  double robot_radius_m = 0.25;
  double goal_radius_m = 1.0;
  double goal_setback_min_m = 1.3;
  double goal_setback_max_m = 1.7;
  // max_stops = ceil(max_stops_path_factor * shortest path / stop_advance_m) + max_stops_margin.
  double max_stops_path_factor = 2.0;
  double stop_advance_m = 1.25;
  int max_stops_margin = 10;
  double path_cell_m = 0.05;  // grid of shortest_free_path_m

  void check() const;  // InputError "world generator: <field>: <problem>" on impossible values
};

// One generated world and what it was drawn from.
struct GeneratedWorld {
  World world;  // named "gen_<index, 4 digits>_<S|L|T|B>", source "generated:seed=<s>:index=<i>"
  CorridorKind kind = CorridorKind::kStraight;
  bool turns_left = false;            // L only: the branch goes to -x
  std::vector<double> leg_lengths_m;  // first leg, then the branch (L) or left, right (T); the
                                      // building's runs and connectors in order
  std::vector<double> widths_m;       // first leg, then the branch / crossing corridor; the
                                      // building's runs
  int junctions = 0;                  // a building's: cross passages and side corridors
  int rooms = 0;
  double length_m = 0.0;         // sum of leg_lengths_m
  double shortest_path_m = 0.0;  // shortest_free_path_m from the start to a goal
};

// World `index` of the set drawn from `seed`: a pure function of (index, seed, options), the
// same with any standard library (own uniform draws on std::mt19937_64), so a set of N worlds is
// a prefix of a set of M > N worlds. Every world has a clear start and a reachable goal (checked:
// throws std::logic_error otherwise).
GeneratedWorld generate_world(int index, std::uint64_t seed,
                              const WorldGeneratorOptions& options = {});

// Worlds 0..count-1 of `seed`; the corridor kinds are drawn with equal probability (all buildings
// with building_length_m).
std::vector<World> generate_worlds(int count, std::uint64_t seed,
                                   const WorldGeneratorOptions& options = {});

}  // namespace omninav::sim
