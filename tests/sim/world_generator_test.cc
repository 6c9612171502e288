#include "sim/world_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "sim/free_path.h"
#include "sim/world_io.h"

namespace omninav::sim {
namespace {

constexpr double kTol = 1e-9;

World parsed(const World& w) {
  return parse_world(world_to_yaml(w), w.name + ".yaml");
}

double along(const Wall& wall, const Eigen::Vector2d& p) {
  return (p - wall.from).dot((wall.to - wall.from).normalized());
}

bool on_wall(const Panel& p, const Wall& w) {
  return distance_to_segment(p.from, w.from, w.to) < 1e-6 &&
         distance_to_segment(p.to, w.from, w.to) < 1e-6;
}

double box_distance(const Box& b, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  // Axis-aligned box and an axis-aligned segment (or a point): distance between the rectangles.
  const Eigen::Vector2d lo = b.center - 0.5 * b.size_m, hi = b.center + 0.5 * b.size_m;
  const Eigen::Vector2d slo = from.cwiseMin(to), shi = from.cwiseMax(to);
  const double dx = std::max({0.0, lo.x() - shi.x(), slo.x() - hi.x()});
  const double dy = std::max({0.0, lo.y() - shi.y(), slo.y() - hi.y()});
  return std::hypot(dx, dy);
}

TEST(WorldGenerator, DeterministicForASeedAndDifferentAcrossSeeds) {
  const std::vector<World> a = generate_worlds(6, 42);
  const std::vector<World> b = generate_worlds(6, 42);
  const std::vector<World> c = generate_worlds(6, 43);
  ASSERT_EQ(a.size(), 6u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(world_to_yaml(a[i]), world_to_yaml(b[i])) << i;
    EXPECT_NE(world_to_yaml(a[i]), world_to_yaml(c[i])) << i;
    for (size_t j = 0; j < i; ++j) EXPECT_NE(world_to_yaml(a[i]), world_to_yaml(a[j]));
  }
  // World i does not depend on how many are drawn.
  EXPECT_EQ(world_to_yaml(generate_world(4, 42).world), world_to_yaml(a[4]));
  EXPECT_EQ(a[4].name.substr(0, 9), "gen_0004_");
  EXPECT_TRUE(generate_worlds(0, 42).empty());
}

// 30 worlds of one seed, every property the generator promises.
class GeneratedSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_ = new std::vector<GeneratedWorld>;
    for (int i = 0; i < 30; ++i) set_->push_back(generate_world(i, 7));
  }
  static void TearDownTestSuite() { delete set_; }
  static std::vector<GeneratedWorld>* set_;
};
std::vector<GeneratedWorld>* GeneratedSet::set_ = nullptr;

TEST_F(GeneratedSet, KindsShareAndNames) {
  std::map<CorridorKind, int> count;
  int left_turns = 0;
  for (const GeneratedWorld& g : *set_) {
    ++count[g.kind];
    left_turns += g.kind == CorridorKind::kLTurn && g.turns_left;
    const char letter = g.kind == CorridorKind::kStraight ? 'S'
                        : g.kind == CorridorKind::kLTurn  ? 'L'
                                                          : 'T';
    EXPECT_EQ(g.world.name.back(), letter) << g.world.name;
    EXPECT_EQ(g.world.name.size(), 10u) << g.world.name;
  }
  for (CorridorKind k : {CorridorKind::kStraight, CorridorKind::kLTurn, CorridorKind::kTJunction}) {
    EXPECT_GE(count[k], 5) << corridor_kind_name(k);  // 10 expected of each
  }
  EXPECT_GT(left_turns, 0);
  EXPECT_LT(left_turns, count[CorridorKind::kLTurn]);
}

TEST_F(GeneratedSet, DimensionsWithinRangesAndMatchTheWalls) {
  for (const GeneratedWorld& g : *set_) {
    SCOPED_TRACE(g.world.name);
    const World& w = g.world;
    for (double width : g.widths_m) {
      EXPECT_GE(width, 1.4 - kTol);
      EXPECT_LE(width, 3.0 + kTol);
    }
    double total = 0.0;
    for (double l : g.leg_lengths_m) total += l;
    EXPECT_NEAR(total, g.length_m, kTol);
    EXPECT_GE(g.length_m, 10.0 - kTol);
    EXPECT_LE(g.length_m, 30.0 + kTol);
    if (g.kind != CorridorKind::kStraight) {
      for (double l : g.leg_lengths_m) {
        EXPECT_GE(l, 5.0 - kTol);
        EXPECT_LE(l, 15.0 + kTol);
      }
    }
    EXPECT_GE(w.ceiling_height_m, 2.4 - kTol);
    EXPECT_LE(w.ceiling_height_m, 3.0 + kTol);
    EXPECT_GE(w.floor_albedo, 0.3 - kTol);
    EXPECT_LE(w.floor_albedo, 0.4 + kTol);
    for (const Wall& wall : w.walls) {
      EXPECT_GE(wall.albedo, 0.65 - kTol);
      EXPECT_LE(wall.albedo, 0.85 + kTol);
      EXPECT_DOUBLE_EQ(wall.height_m, w.ceiling_height_m);
    }
    // The floor plan's extent follows from the drawn lengths and widths.
    const auto [lo, hi] = floor_plan_bounds(w);
    const Eigen::Vector2d extent = hi - lo;
    const auto& L = g.leg_lengths_m;
    const auto& W = g.widths_m;
    switch (g.kind) {
      case CorridorKind::kStraight:
        ASSERT_EQ(L.size(), 1u);
        EXPECT_NEAR(extent.x(), W[0], 1e-6);
        EXPECT_NEAR(extent.y(), L[0], 1e-6);
        EXPECT_EQ(w.walls.size(), 4u);
        break;
      case CorridorKind::kLTurn:
        ASSERT_EQ(L.size(), 2u);
        EXPECT_NEAR(extent.x(), W[0] / 2 + L[1], 1e-6);
        EXPECT_NEAR(extent.y(), L[0] + W[1] / 2, 1e-6);
        EXPECT_EQ(w.walls.size(), 6u);
        EXPECT_EQ(w.goals[0].position.x() < 0.0, g.turns_left);
        break;
      case CorridorKind::kTJunction:
        ASSERT_EQ(L.size(), 3u);
        EXPECT_NEAR(extent.x(), L[1] + L[2], 1e-6);
        EXPECT_NEAR(extent.y(), L[0] + W[1] / 2, 1e-6);
        EXPECT_EQ(w.walls.size(), 8u);
        break;
      case CorridorKind::kBuilding:
        ADD_FAILURE() << "not drawn without building_length_m";
        break;
    }
  }
}

TEST_F(GeneratedSet, StartGoalsAndRoundTrip) {
  for (const GeneratedWorld& g : *set_) {
    SCOPED_TRACE(g.world.name);
    const World& w = g.world;
    EXPECT_EQ(w.start.position_m, Eigen::Vector2d::Zero());
    EXPECT_NEAR(w.start.heading_rad, M_PI / 2, 1e-12);
    const auto [lo, hi] = floor_plan_bounds(w);
    EXPECT_GE(-lo.y(), 0.5 - kTol);  // start end wall behind the start
    EXPECT_LE(-lo.y(), 1.0 + kTol);
    EXPECT_GT(clearance_m(w, w.start.position_m), w.robot_radius_m);
    EXPECT_DOUBLE_EQ(w.robot_radius_m, 0.25);
    ASSERT_EQ(w.goals.size(), g.kind == CorridorKind::kTJunction ? 2u : 1u);
    for (const Goal& goal : w.goals) {
      EXPECT_DOUBLE_EQ(goal.radius_m, 1.0);
      // 1.3-1.7 m before the end wall it faces, on the centreline.
      const double back = g.kind == CorridorKind::kStraight ? hi.y() - goal.position.y()
                          : goal.position.x() > 0.0         ? hi.x() - goal.position.x()
                                                            : goal.position.x() - lo.x();
      EXPECT_GE(back, 1.3 - 1e-6);
      EXPECT_LE(back, 1.7 + 1e-6);
      EXPECT_GT(clearance_m(w, goal.position), 0.69);
    }
    EXPECT_TRUE(w.default_lighting);
    EXPECT_TRUE(w.lights.size() == default_lights(w).size());

    // Round trip: the file reads back to the same world (and so writes the same text).
    const std::string yaml = world_to_yaml(w);
    const World back = parsed(w);
    EXPECT_EQ(world_to_yaml(back), yaml);
    ASSERT_EQ(back.walls.size(), w.walls.size());
    for (size_t i = 0; i < w.walls.size(); ++i) {
      EXPECT_EQ(back.walls[i].from, w.walls[i].from);
      EXPECT_EQ(back.walls[i].to, w.walls[i].to);
    }
    ASSERT_EQ(back.panels.size(), w.panels.size());
    for (size_t i = 0; i < w.panels.size(); ++i) EXPECT_EQ(back.panels[i].to, w.panels[i].to);
    ASSERT_EQ(back.boxes.size(), w.boxes.size());
    for (size_t i = 0; i < w.boxes.size(); ++i) EXPECT_EQ(back.boxes[i].center, w.boxes[i].center);
    ASSERT_EQ(back.lights.size(), w.lights.size());
    for (size_t i = 0; i < w.lights.size(); ++i) {
      EXPECT_EQ(back.lights[i].position, w.lights[i].position);
    }
    EXPECT_TRUE(back.default_lighting);
    EXPECT_EQ(back.goals[0].position, w.goals[0].position);
    EXPECT_EQ(back.start.heading_rad, w.start.heading_rad);
    EXPECT_EQ(back.max_stops, w.max_stops);
  }
}

TEST_F(GeneratedSet, GoalsReachableWithPlausiblePathLengths) {
  for (const GeneratedWorld& g : *set_) {
    SCOPED_TRACE(g.world.name);
    const World& w = g.world;
    const auto path = shortest_free_path_m(w, w.start.position_m, w.robot_radius_m);
    ASSERT_TRUE(path.has_value());
    EXPECT_DOUBLE_EQ(*path, g.shortest_path_m);
    double straight = INFINITY;  // straight-line distance to the nearest goal disk
    for (const Goal& goal : w.goals) {
      straight = std::min(straight, goal.position.norm() - goal.radius_m);
    }
    EXPECT_GE(*path, straight - kTol);
    EXPECT_EQ(w.max_stops, static_cast<int>(std::ceil(2.0 * *path / 1.25)) + 10);
    if (!w.boxes.empty()) continue;
    if (g.kind == CorridorKind::kStraight) {
      EXPECT_LE(*path, 1.005 * straight);  // the centreline itself is free
    } else {
      // Through the inner corner(s): a path around the corner at the robot radius is a little
      // longer than this polyline, and not by 10 %.
      double via_corner = INFINITY;
      for (const Goal& goal : w.goals) {
        const double s = goal.position.x() > 0.0 ? 1.0 : -1.0;
        const Eigen::Vector2d corner(s * g.widths_m[0] / 2, goal.position.y() - g.widths_m[1] / 2);
        via_corner =
            std::min(via_corner, corner.norm() + (goal.position - corner).norm() - goal.radius_m);
      }
      EXPECT_GE(*path, 0.97 * via_corner);
      EXPECT_LE(*path, 1.1 * via_corner);
    }
  }
}

TEST_F(GeneratedSet, DoorsPostersAndBaseboards) {
  int doors = 0, posters = 0, baseboards = 0;
  for (const GeneratedWorld& g : *set_) {
    SCOPED_TRACE(g.world.name);
    const World& w = g.world;
    std::vector<std::vector<std::pair<double, double>>> items(w.walls.size());  // along-wall spans
    for (size_t k = 0; k < w.panels.size(); ++k) {
      const Panel& p = w.panels[k];
      size_t wi = 0;
      while (wi < w.walls.size() && !on_wall(p, w.walls[wi])) ++wi;
      ASSERT_LT(wi, w.walls.size());
      const Wall& wall = w.walls[wi];
      const double a = std::min(along(wall, p.from), along(wall, p.to));
      const double b = std::max(along(wall, p.from), along(wall, p.to));
      if (p.bottom_m == 0.0 && p.top_m == 2.06) {  // a door frame, then its leaf and handle
        ++doors;
        EXPECT_NEAR(b - a, 1.02, 1e-6);
        EXPECT_EQ(p.bottom_m, 0.0);
        ASSERT_LT(k + 2, w.panels.size());
        const Panel& leaf = w.panels[k + 1];
        const Panel& handle = w.panels[k + 2];
        EXPECT_EQ(leaf.albedo, 0.45);
        EXPECT_EQ(leaf.top_m, 2.0);
        EXPECT_NEAR((leaf.from - p.from).norm(), 0.06, 1e-6);
        EXPECT_NEAR((leaf.to - leaf.from).norm(), 0.9, 1e-6);
        EXPECT_EQ(handle.albedo, 0.15);
        EXPECT_EQ(handle.bottom_m, 0.98);
        EXPECT_EQ(handle.top_m, 1.03);
        EXPECT_NEAR((handle.from - p.from).norm(), 0.78, 1e-6);
        EXPECT_NEAR((handle.to - handle.from).norm(), 0.12, 1e-6);
        items[wi].push_back({a, b});
        k += 2;
      } else if (p.top_m == 0.08) {
        ++baseboards;
        EXPECT_EQ(p.albedo, 0.25);
        EXPECT_EQ(p.bottom_m, 0.0);
      } else {
        ++posters;
        EXPECT_GE(p.albedo, 0.3 - kTol);
        EXPECT_LE(p.albedo, 0.6 + kTol);
        EXPECT_GE(p.bottom_m, 0.9 - kTol);
        EXPECT_LE(p.bottom_m, 1.2 + kTol);
        EXPECT_GE(p.top_m - p.bottom_m, 0.5 - 1e-6);
        EXPECT_LE(p.top_m - p.bottom_m, 0.9 + 1e-6);
        items[wi].push_back({a, b});
      }
    }
    for (size_t wi = 0; wi < w.walls.size(); ++wi) {
      auto& spans = items[wi];
      std::sort(spans.begin(), spans.end());
      const double length = (w.walls[wi].to - w.walls[wi].from).norm();
      int wall_doors = 0;
      for (size_t i = 0; i < spans.size(); ++i) {
        wall_doors += std::abs(spans[i].second - spans[i].first - 1.02) < 1e-6;
        EXPECT_GE(spans[i].first, 0.2 - 1e-3);  // clear of the wall's ends (corners)
        EXPECT_LE(spans[i].second, length - 0.2 + 1e-3);
        if (i > 0) {
          EXPECT_GE(spans[i].first - spans[i - 1].second, 0.3 - 1e-3);  // no overlap
        }
      }
      EXPECT_LE(wall_doors, 4);
    }
  }
  EXPECT_GT(doors, 60);  // about 2 per wall segment that fits one
  EXPECT_GT(posters, 5);
  EXPECT_GT(baseboards, 20);
}

TEST_F(GeneratedSet, BoxesLeaveAPassage) {
  int worlds_with_boxes = 0;
  for (const GeneratedWorld& g : *set_) {
    SCOPED_TRACE(g.world.name);
    const World& w = g.world;
    worlds_with_boxes += !w.boxes.empty();
    EXPECT_LE(w.boxes.size(), 2u);
    for (size_t i = 0; i < w.boxes.size(); ++i) {
      const Box& b = w.boxes[i];
      EXPECT_EQ(b.yaw_rad, 0.0);
      EXPECT_GE(b.size_m.minCoeff(), 0.3 - kTol);
      EXPECT_LE(b.size_m.maxCoeff(), 0.7 + kTol);
      EXPECT_GE(b.height_m, 0.4 - kTol);
      EXPECT_LE(b.height_m, 1.0 + kTol);
      EXPECT_GE(b.albedo, 0.4 - kTol);
      EXPECT_LE(b.albedo, 0.6 + kTol);
      // Against or near exactly one wall; every other wall (the opposite one too) and box at
      // least 1.1 m away; clear of the start, the goals and the corners of the walls.
      int near = 0;
      for (const Wall& wall : w.walls) {
        const double d = box_distance(b, wall.from, wall.to);
        if (d <= 0.3 + 1e-6) {
          ++near;
        } else {
          EXPECT_GE(d, 1.1 - 1e-6);
        }
        EXPECT_GE(box_distance(b, wall.from, wall.from), 1.0 - 1e-6);
        EXPECT_GE(box_distance(b, wall.to, wall.to), 1.0 - 1e-6);
      }
      EXPECT_EQ(near, 1);
      for (size_t j = 0; j < i; ++j) {
        const Box& o = w.boxes[j];
        EXPECT_GE(box_distance(b, o.center - 0.5 * o.size_m, o.center + 0.5 * o.size_m),
                  1.1 - 1e-6);
      }
      EXPECT_GE(box_distance(b, w.start.position_m, w.start.position_m), 2.0 - 1e-6);
      for (const Goal& goal : w.goals) {
        EXPECT_GE(box_distance(b, goal.position, goal.position), 1.5 - 1e-6);
      }
    }
  }
  EXPECT_GE(worlds_with_boxes, 4);  // about 1 in 3
  EXPECT_LE(worlds_with_boxes, 18);
}

TEST(WorldGenerator, OptionsAreChecked) {
  WorldGeneratorOptions o;
  o.min_width_m = 0.4;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.max_total_length_m = 12.0;  // three legs of >= 5 m cannot fit
  EXPECT_THROW(generate_world(0, 1, o), InputError);
  EXPECT_THROW(generate_worlds(-1, 1), InputError);
}

// A building floor: a main corridor of about the wanted length, with junctions and rooms, closed
// walls on a decimetre grid, the goal reachable at the far end.
TEST(WorldGenerator, BuildingFloors) {
  WorldGeneratorOptions o;
  o.building_length_m = 300.0;
  for (int index = 0; index < 2; ++index) {
    const GeneratedWorld g = generate_world(index, 7, o);
    const World& w = g.world;
    SCOPED_TRACE(w.name);
    EXPECT_EQ(g.kind, CorridorKind::kBuilding);
    EXPECT_EQ(w.name.back(), 'B');
    EXPECT_NEAR(g.length_m, 300.0, 30.0);
    EXPECT_GE(g.junctions, 1);
    EXPECT_GE(g.rooms, 1);
    EXPECT_GE(g.leg_lengths_m.size(), 11u);  // six runs or more and their connectors
    // Closed: every wall end meets another wall's end; walls axis-aligned, whole decimetres.
    std::map<std::pair<long, long>, int> ends;
    const auto key = [](const Eigen::Vector2d& p) {
      return std::make_pair(std::lround(p.x() * 10.0), std::lround(p.y() * 10.0));
    };
    for (const Wall& wall : w.walls) {
      EXPECT_TRUE(wall.from.x() == wall.to.x() || wall.from.y() == wall.to.y());
      for (const Eigen::Vector2d& p : {wall.from, wall.to}) {
        EXPECT_NEAR(p.x() * 10.0, std::round(p.x() * 10.0), 1e-6);
        EXPECT_NEAR(p.y() * 10.0, std::round(p.y() * 10.0), 1e-6);
        ++ends[key(p)];
      }
    }
    for (const auto& [at, count] : ends) EXPECT_GE(count, 2) << at.first << "," << at.second;
    ASSERT_EQ(w.goals.size(), 1u);
    EXPECT_GT(w.goals[0].position.x(), 40.0);  // beyond the first runs
    EXPECT_GT(g.shortest_path_m, 100.0);
    const World back = parsed(w);
    EXPECT_EQ(world_to_yaml(back), world_to_yaml(w));
  }
  // The same index and seed, the same floor; another seed, another.
  EXPECT_EQ(world_to_yaml(generate_world(0, 7, o).world),
            world_to_yaml(generate_world(0, 7, o).world));
  EXPECT_NE(world_to_yaml(generate_world(0, 7, o).world),
            world_to_yaml(generate_world(0, 8, o).world));
  o.building_length_m = 10.0;
  EXPECT_THROW(o.check(), InputError);
}

// Free-space shortest paths.

World open_world() {
  World w;
  w.walls = {{{-5.0, -1.0}, {-5.0, 1.0}, 2.5, 0.7}};  // far away; only sets the floor plan
  w.goals = {{{8.0, 3.0}, 0.5}};
  return w;
}

TEST(ShortestFreePath, OpenStraightLineIsExactToAFewMillimetres) {
  const World w = open_world();
  const double exact = std::sqrt(64.0 + 9.0) - 0.5;
  const auto path = shortest_free_path_m(w, {0.0, 0.0}, 0.25);
  ASSERT_TRUE(path.has_value());
  EXPECT_GE(*path, exact - kTol);
  EXPECT_LE(*path, 1.01 * exact);
  EXPECT_NEAR(*path, exact, 0.01);
  // Along the corridor of a built-in world: 19.5 m to the goal centre, minus its radius.
  const World corridor = load_world("corridor_20m");
  const auto c = shortest_free_path_m(corridor, corridor.start.position_m, 0.25);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(*c, 18.75, 0.01);
}

TEST(ShortestFreePath, AroundAnLCornerMatchesTheAnalyticPath) {
  // First leg x in [-1, 1] from y = -1, branch y in [5, 7] to x = 8 (2 m wide); the robot centre
  // must wrap the inner corner C = (1, 5) at r = 0.25: tangent, arc, tangent, then stop at the
  // goal disk (fully inside the free space, so the cut is exactly its radius).
  World w;
  w.walls = {{{-1, -1}, {-1, 7}, 2.5, 0.7}, {{-1, 7}, {8, 7}, 2.5, 0.7},
             {{1, -1}, {1, 5}, 2.5, 0.7},   {{1, 5}, {8, 5}, 2.5, 0.7},
             {{-1, -1}, {1, -1}, 2.5, 0.7}, {{8, 5}, {8, 7}, 2.5, 0.7}};
  w.goals = {{{6.0, 6.0}, 0.75}};
  const Eigen::Vector2d s(0, 0), c(1, 5), g(6, 6);
  const double r = 0.25;
  const double d1 = (s - c).norm(), d2 = (g - c).norm();
  // The arc goes round the free side of C: 360 degrees minus the angle S-C-G.
  const double free_angle = 2 * M_PI - std::acos((s - c).dot(g - c) / (d1 * d2));
  const double arc = free_angle - std::acos(r / d1) - std::acos(r / d2);
  ASSERT_GT(arc, 0.0);
  const double exact = std::sqrt(d1 * d1 - r * r) + std::sqrt(d2 * d2 - r * r) + r * arc - 0.75;
  const auto path = shortest_free_path_m(w, s, r);
  ASSERT_TRUE(path.has_value());
  EXPECT_GE(*path, exact - kTol);  // a valid path is never shorter than the shortest
  EXPECT_LE(*path, 1.005 * exact);
}

TEST(ShortestFreePath, BlockedAndNarrowPassages) {
  World w = load_world("corridor_20m");
  const Eigen::Vector2d start = w.start.position_m;
  World blocked = w;
  blocked.walls.push_back({{-0.9, 10.0}, {0.9, 10.0}, 2.6, 0.7});
  EXPECT_FALSE(shortest_free_path_m(blocked, start, 0.25).has_value());
  // A door-like gap: 0.45 m is too narrow for a 0.5 m robot, 0.65 m is not.
  World narrow = w;
  narrow.walls.push_back({{-0.9, 10.0}, {0.45, 10.0}, 2.6, 0.7});
  EXPECT_FALSE(shortest_free_path_m(narrow, start, 0.25).has_value());
  World gap = w;
  gap.walls.push_back({{-0.9, 10.0}, {0.25, 10.0}, 2.6, 0.7});
  const auto through = shortest_free_path_m(gap, start, 0.25);
  ASSERT_TRUE(through.has_value());
  EXPECT_GT(*through, 18.75);  // a small detour through the gap centred at x = 0.575
  EXPECT_LT(*through, 18.75 + 0.2);
  // A box on the centreline forces a detour of a few centimetres, not a dead end.
  World box = w;
  box.boxes.push_back({{0.0, 10.0}, {0.6, 0.4}, 0.8, 0.0, 0.5});
  const auto around = shortest_free_path_m(box, start, 0.25);
  ASSERT_TRUE(around.has_value());
  EXPECT_GT(*around, 18.75 + 0.02);
  EXPECT_LT(*around, 18.75 + 0.5);
}

TEST(ShortestFreePath, DegenerateStartsAndBadParameters) {
  World w = load_world("corridor_20m");
  EXPECT_FALSE(shortest_free_path_m(w, {0.8, 5.0}, 0.25).has_value());  // disk hits the wall
  EXPECT_FALSE(shortest_free_path_m(w, {5.0, 5.0}, 0.25).has_value());  // outside: no way in
  EXPECT_DOUBLE_EQ(*shortest_free_path_m(w, {0.0, 19.0}, 0.25), 0.0);   // inside the goal
  World no_goals = w;
  no_goals.goals.clear();
  EXPECT_FALSE(shortest_free_path_m(no_goals, w.start.position_m, 0.25).has_value());
  EXPECT_THROW(shortest_free_path_m(w, w.start.position_m, 0.25, 0.0), InputError);
  EXPECT_THROW(shortest_free_path_m(w, w.start.position_m, -1.0), InputError);
  EXPECT_THROW(shortest_free_path_m(w, w.start.position_m, 0.25, 1e-4),
               InputError);  // too many cells
}

TEST(ShortestFreePath, SegmentClearance) {
  const std::vector<Segment2> wall{{{1.0, -1.0}, {1.0, 1.0}}};
  EXPECT_TRUE(segment_is_clear({0.0, -1.0}, {0.0, 1.0}, wall, 0.99));
  EXPECT_FALSE(segment_is_clear({0.0, -1.0}, {0.0, 1.0}, wall, 1.01));
  EXPECT_FALSE(segment_is_clear({0.0, 0.0}, {2.0, 0.0}, wall, 0.01));  // crosses
  EXPECT_TRUE(segment_is_clear({0.0, 2.0}, {2.0, 2.0}, wall, 0.99));   // passes the end point
  EXPECT_FALSE(segment_is_clear({0.0, 2.0}, {2.0, 2.0}, wall, 1.01));
}

// --clutter, --people and --no-wall-features: the rest of the world as drawn without them, a
// free path to a goal kept, and files that read back to the same world.
TEST(WorldGenerator, ClutterPeopleAndPlainWalls) {
  WorldGeneratorOptions cluttered;
  cluttered.clutter_per_10m = 3.0;
  cluttered.people = 2;
  WorldGeneratorOptions plain_walls;
  plain_walls.wall_features = false;
  int cylinders = 0, tables = 0, people = 0;
  for (int i = 0; i < 9; ++i) {
    SCOPED_TRACE(i);
    const GeneratedWorld base = generate_world(i, 5);
    const GeneratedWorld g = generate_world(i, 5, cluttered);
    const World& w = g.world;
    // The same corridor, doors and boxes.
    ASSERT_EQ(w.walls.size(), base.world.walls.size());
    for (size_t k = 0; k < w.walls.size(); ++k) EXPECT_EQ(w.walls[k].to, base.world.walls[k].to);
    EXPECT_EQ(w.panels.size(), base.world.panels.size());
    EXPECT_EQ(w.boxes.size(), base.world.boxes.size());
    // About 3 obstacles per 10 m (a few may find no place that keeps a path).
    const size_t objects = w.cylinders.size() + w.tables.size();
    EXPECT_LE(objects, static_cast<size_t>(std::lround(3.0 * g.length_m / 10.0)));
    EXPECT_GE(objects, static_cast<size_t>(std::lround(3.0 * g.length_m / 10.0)) / 2);
    cylinders += static_cast<int>(w.cylinders.size());
    tables += static_cast<int>(w.tables.size());
    people += static_cast<int>(w.people.size());
    // A free path to a goal, the start clear, the people's ways clear of the start; the path
    // through passages min_clutter_passage_m wide, not only the robot's width.
    const auto path = shortest_free_path_m(w, w.start.position_m, w.robot_radius_m);
    ASSERT_TRUE(path.has_value());
    EXPECT_TRUE(shortest_free_path_m(w, w.start.position_m, 0.5 * cluttered.min_clutter_passage_m)
                    .has_value());
    EXPECT_NEAR(*path, g.shortest_path_m, 1e-9);
    EXPECT_GE(g.shortest_path_m, base.shortest_path_m - 1e-9);
    EXPECT_GT(clearance_m(w, w.start.position_m), w.robot_radius_m);
    for (const Person& p : w.people) {
      EXPECT_GE(distance_to_segment(w.start.position_m, p.path[0], p.path[1]), 1.5);
      EXPECT_GT(clearance_m(w, p.path[0]), p.radius_m);
      EXPECT_GT(clearance_m(w, p.path[1]), p.radius_m);
    }
    // Every person's whole way taken at once still leaves a path to a goal (a lane beside them)
    // through passages min_clutter_passage_m wide.
    World ways_taken = w;
    ways_taken.people.clear();
    for (const Person& p : w.people) {
      for (double t = 0.0; t <= 1.0; t += 0.02)
        ways_taken.cylinders.push_back(
            {p.path[0] + t * (p.path[1] - p.path[0]), p.radius_m, 1.0, 0.5});
    }
    EXPECT_TRUE(
        shortest_free_path_m(ways_taken, w.start.position_m, 0.5 * cluttered.min_clutter_passage_m)
            .has_value());
    // The file reads back to the same world.
    const World back = parsed(w);
    EXPECT_EQ(world_to_yaml(back), world_to_yaml(w));
    EXPECT_EQ(back.cylinders.size(), w.cylinders.size());
    EXPECT_EQ(back.tables.size(), w.tables.size());
    EXPECT_EQ(back.people.size(), w.people.size());
    // Deterministic.
    EXPECT_EQ(world_to_yaml(generate_world(i, 5, cluttered).world), world_to_yaml(w));

    const GeneratedWorld plain = generate_world(i, 5, plain_walls);
    EXPECT_TRUE(plain.world.panels.empty());
    EXPECT_EQ(plain.world.walls.size(), base.world.walls.size());
    EXPECT_EQ(plain.world.boxes.size(), base.world.boxes.size());
    EXPECT_NEAR(plain.shortest_path_m, base.shortest_path_m, 1e-9);
  }
  EXPECT_GT(cylinders, 0);
  EXPECT_GT(tables, 0);
  // Most corridors have room for two people to cross them beside 3 obstacles per 10 m and the
  // 1 m passages (a person with no such way is left out: 15 of 18 here).
  EXPECT_GE(people, 2 * 9 * 3 / 4);
  EXPECT_LE(people, 2 * 9);
  WorldGeneratorOptions bad;
  bad.clutter_per_10m = -1.0;
  EXPECT_THROW(generate_world(0, 5, bad), InputError);
  bad = {};
  bad.people = 1000;
  EXPECT_THROW(generate_world(0, 5, bad), InputError);
  bad = {};
  bad.min_clutter_passage_m = 0.4;  // narrower than the robot
  EXPECT_THROW(generate_world(0, 5, bad), InputError);
}

}  // namespace
}  // namespace omninav::sim
