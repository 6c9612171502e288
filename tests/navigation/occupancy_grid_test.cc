#include "navigation/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace omninav {
namespace {

// A look from `at` all round at a circular wall `radius_m` away (1-deg rays).
GridEvidence ring_look(const Eigen::Vector2d& at, double radius_m, double cell_m) {
  GridEvidence e(cell_m);
  for (int deg = 0; deg < 360; ++deg) {
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector2d end = at + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    e.free_ray(at, end);
    e.occupied(end);
  }
  return e;
}

TEST(OccupancyGrid, ALookFreesTheFloorUpToTheWallAndMarksTheWall) {
  OccupancyGrid grid;
  grid.add(ring_look({1.0, -2.0}, 1.5, grid.cell_m()));
  EXPECT_EQ(grid.state(grid.cell_of({1.0, -2.0})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({1.0 + 1.2, -2.0})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({1.0, -2.0 + 1.5})), CellState::kOccupied);
  EXPECT_EQ(grid.state(grid.cell_of({1.0 - 1.5, -2.0})), CellState::kOccupied);
  EXPECT_EQ(grid.state(grid.cell_of({1.0, -2.0 - 1.8})), CellState::kUnknown);  // behind the wall
  EXPECT_EQ(grid.state(grid.cell_of({40.0, 40.0})), CellState::kUnknown);       // never stored
  // The free area is about the disk's (pi 1.5^2 = 7.07 m^2), the wall about its ring.
  EXPECT_NEAR(grid.area_m2(CellState::kFree), M_PI * 1.5 * 1.5, 0.6);
  EXPECT_NEAR(grid.area_m2(CellState::kOccupied), 2 * M_PI * 1.5 * grid.cell_m(), 0.3);
}

// Each cell counts once per look however many rays cross it: near the robot 360 rays pass the
// same cells, and one look must not make them certain.
TEST(OccupancyGrid, ACellCountsOncePerLook) {
  OccupancyGrid grid;
  grid.add(ring_look({0.0, 0.0}, 1.0, grid.cell_m()));
  EXPECT_NEAR(grid.log_odds(grid.cell_of({0.01, 0.01})), -grid.options().miss_log_odds, 1e-6);
  EXPECT_NEAR(grid.log_odds(grid.cell_of({0.0, 1.0})), grid.options().hit_log_odds, 1e-6);
}

// A person stood 1 m ahead, then walked away: the looks after it free the cell again, and where no
// look passes again the occupied cell fades to unknown with the half-life.
TEST(OccupancyGrid, WhatMovedAwayIsFreedOrFades) {
  OccupancyGridOptions o;
  o.occupied_half_life_stops = 10;
  OccupancyGrid grid(o);
  GridEvidence person(grid.cell_m());
  person.free_ray({0, 0}, {1, 0});
  person.occupied({1, 0});
  person.occupied({0, 5});  // seen once, never looked at again
  grid.add(person);
  ASSERT_EQ(grid.state(grid.cell_of({1, 0})), CellState::kOccupied);
  for (int stop = 0; stop < 3; ++stop) {
    GridEvidence gone(grid.cell_m());
    gone.free_ray({0, 0}, {2, 0});
    grid.add(gone);
    grid.fade();
  }
  EXPECT_EQ(grid.state(grid.cell_of({1, 0})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({0, 5})), CellState::kOccupied);
  for (int stop = 0; stop < 20; ++stop) grid.fade();
  EXPECT_EQ(grid.state(grid.cell_of({0, 5})), CellState::kUnknown);
}

// The grid grows to hold evidence on any side and keeps what it held.
TEST(OccupancyGrid, GrowsWithTheAreaSeenAndKeepsIt) {
  OccupancyGrid grid;
  EXPECT_TRUE(grid.empty());
  grid.add(ring_look({0, 0}, 1.0, grid.cell_m()));
  const Eigen::Vector2i first = grid.size();
  grid.add(ring_look({-30, 12}, 1.0, grid.cell_m()));
  EXPECT_GT(grid.size().x(), first.x() + 30 / grid.cell_m() - 1);
  EXPECT_EQ(grid.state(grid.cell_of({0, 1.0})), CellState::kOccupied);
  EXPECT_EQ(grid.state(grid.cell_of({-30, 13.0})), CellState::kOccupied);
  EXPECT_EQ(grid.state(grid.cell_of({-15, 6})), CellState::kUnknown);
}

// A look's ray ends at the first cell the look holds occupied: the floor boundary saw floor
// through a closed door as dark as the floor, the door's edges measured it standing there.
TEST(OccupancyGrid, ARayEndsAtWhatTheLookHoldsOccupied) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  e.free_ray({0, 0}, {3.0, 0.0});
  e.occupied({1.3, 0.0});
  grid.add(e);
  EXPECT_EQ(grid.state(grid.cell_of({1.0, 0.0})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({1.3, 0.0})), CellState::kOccupied);
  EXPECT_EQ(grid.state(grid.cell_of({2.0, 0.0})), CellState::kUnknown);
  EXPECT_EQ(grid.state(grid.cell_of({2.9, 0.0})), CellState::kUnknown);
}

TEST(OccupancyGrid, TheSweptPathIsFree) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  e.free_swept({0, 0}, {2, 0}, 0.2);
  grid.add(e);
  EXPECT_EQ(grid.state(grid.cell_of({1.0, 0.17})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({2.15, 0.0})), CellState::kFree);
  EXPECT_EQ(grid.state(grid.cell_of({1.0, 0.3})), CellState::kUnknown);
}

// map_server's PGM: P5, the header's size, row 0 the top (largest y), the trinary greys; the
// YAML's origin is the lower-left pixel's corner.
TEST(OccupancyGrid, WritesMapServerFiles) {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  e.free_ray({0.0, 0.0}, {0.5, 0.0});
  e.occupied({0.5, 0.0});
  grid.add(e);
  const std::string pgm = map_server_pgm(grid);
  std::istringstream in(pgm);
  std::string magic, comment;
  int w = 0, h = 0, max = 0;
  in >> magic;
  in.ignore();
  std::getline(in, comment);
  in >> w >> h >> max;
  in.ignore();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(w, grid.size().x());
  EXPECT_EQ(h, grid.size().y());
  EXPECT_EQ(max, 255);
  const size_t data = static_cast<size_t>(in.tellg());
  ASSERT_EQ(pgm.size(), data + static_cast<size_t>(w) * h);
  const auto grey = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2i r = grid.cell_of(p) - grid.min_cell();
    return static_cast<unsigned char>(pgm[data + static_cast<size_t>(h - 1 - r.y()) * w + r.x()]);
  };
  EXPECT_EQ(grey({0.5, 0.0}), 0);
  EXPECT_EQ(grey({0.2, 0.0}), 254);
  EXPECT_EQ(grey({0.2, 1.0}), 205);
  const std::string yaml = map_server_yaml(grid, "occupancy.pgm");
  const Eigen::Vector2d origin = grid.min_cell().cast<double>() * grid.cell_m();
  std::ostringstream expected_origin;
  expected_origin.precision(10);
  expected_origin << "origin: [" << origin.x() << ", " << origin.y() << ", 0.0]";
  EXPECT_NE(yaml.find(expected_origin.str()), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("image: occupancy.pgm\n"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.05\n"), std::string::npos);
  EXPECT_NE(yaml.find("mode: trinary\n"), std::string::npos);
}

TEST(OccupancyGrid, OptionsOutOfBoundsAreRefused) {
  OccupancyGridOptions o;
  o.cell_m = 0.0;
  EXPECT_THROW(OccupancyGrid{o}, InputError);
  o = {};
  o.miss_log_odds = -1.0;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav
