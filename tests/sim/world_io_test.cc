#include "sim/world_io.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "support/test_util.h"

namespace omninav::sim {
namespace {

const char* kWorld = R"(name: test_world
floor:   {albedo: 0.3}
ceiling: {height: 2.5, albedo: 0.8}
walls:
  - {from: [-1.0, 0.0], to: [-1.0, 10.0], albedo: 0.7}
  - {from: [ 1.0, 0.0], to: [ 1.0, 10.0], height: 2.0}
boxes:
  - {center: [0.3, 5.0], size: [0.4, 0.6], height: 0.8, yaw_deg: 30.0, albedo: 0.5}
panels:
  - {from: [-1.0, 2.0], to: [-1.0, 2.9], bottom: 0.0, top: 2.0, albedo: 0.45}
lights:
  - {position: [0.0, 5.0, 2.4], intensity: 2.0}
start: {position: [0.0, 1.0], heading_deg: 90.0}
goals:
  - {position: [0.0, 9.0], radius: 0.5}
robot: {radius: 0.3}
max_stops: 12
)";

using testing::replace_once;

std::string error_of(const std::string& text) {
  return testing::input_error_of([&] { parse_world(text, "w.yaml"); });
}

TEST(WorldIo, ParsesEveryField) {
  const World w = parse_world(kWorld, "w.yaml");
  EXPECT_EQ(w.name, "test_world");
  EXPECT_DOUBLE_EQ(w.floor_albedo, 0.3);
  EXPECT_DOUBLE_EQ(w.ceiling_height_m, 2.5);
  ASSERT_EQ(w.walls.size(), 2u);
  EXPECT_DOUBLE_EQ(w.walls[0].height_m, 2.5);  // defaults to the ceiling
  EXPECT_DOUBLE_EQ(w.walls[1].height_m, 2.0);
  EXPECT_DOUBLE_EQ(w.walls[1].albedo, 0.75);  // default albedo
  ASSERT_EQ(w.boxes.size(), 1u);
  EXPECT_NEAR(w.boxes[0].yaw_rad, M_PI / 6, 1e-12);
  ASSERT_EQ(w.panels.size(), 1u);
  ASSERT_EQ(w.lights.size(), 1u);
  EXPECT_FALSE(w.default_lighting);
  EXPECT_NEAR(w.start.heading_rad, M_PI / 2, 1e-12);
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_DOUBLE_EQ(w.goals[0].radius_m, 0.5);
  EXPECT_DOUBLE_EQ(w.robot_radius_m, 0.3);
  EXPECT_EQ(w.max_stops, 12);
}

TEST(WorldIo, BuiltinWorldsLoadWithDefaultLighting) {
  for (const std::string& name : builtin_world_names()) {
    const World w = load_world(name);
    EXPECT_EQ(w.name, name);
    EXPECT_EQ(w.source, "builtin:" + name);
    EXPECT_TRUE(w.default_lighting);
    EXPECT_GE(w.lights.size(), 3u);
    EXPECT_FALSE(w.goals.empty());
    EXPECT_GT(clearance_m(w, w.start.position_m), w.robot_radius_m);
  }
  const World corridor = load_world("corridor_20m");
  const auto [lo, hi] = floor_plan_bounds(corridor);
  EXPECT_NEAR(hi.x() - lo.x(), 1.8, 1e-12);
  EXPECT_NEAR(hi.y() - lo.y(), 22.0, 1e-12);
}

TEST(WorldIo, YamlRoundTrip) {
  const World w = parse_world(kWorld, "w.yaml");
  const World back = parse_world(world_to_yaml(w), "back.yaml");
  ASSERT_EQ(back.walls.size(), w.walls.size());
  EXPECT_TRUE(back.walls[1].to.isApprox(w.walls[1].to));
  EXPECT_NEAR(back.boxes[0].yaw_rad, w.boxes[0].yaw_rad, 1e-9);
  EXPECT_DOUBLE_EQ(back.panels[0].top_m, w.panels[0].top_m);
  EXPECT_DOUBLE_EQ(back.lights[0].intensity, 2.0);
  EXPECT_EQ(back.max_stops, 12);
}

TEST(WorldIo, ErrorsNameFileLineAndField) {
  EXPECT_NE(error_of(replace_once(kWorld, "albedo: 0.7}", "albedo: 0.7, colour: red}"))
                .find("w.yaml:5: walls[0].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "max_stops: 12", "max_stop: 12"))
                .find("w.yaml:17: max_stop: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "albedo: 0.7}", "albedo: 1.7}"))
                .find("w.yaml:5: walls[0].albedo: must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "height: 2.0}", "height: 3.0}"))
                .find("w.yaml:6: walls[1].height: exceeds the ceiling"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "from: [-1.0, 2.0], to: [-1.0, 2.9]",
                                  "from: [-0.5, 2.0], to: [-0.5, 2.9]"))
                .find("w.yaml:10: panels[0]: does not lie on any wall"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "position: [0.0, 1.0]", "position: [0.9, 1.0]"))
                .find("w.yaml:13: start.position: the robot disk"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "heading_deg: 90.0", "heading: 90.0"))
                .find("w.yaml:13: start.heading: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "{from: [ 1.0, 0.0], to: [ 1.0, 10.0], height: 2.0}",
                                  "{from: [ 1.0, 0.0], to: [ 1.0, 0.0]}"))
                .find("w.yaml:6: walls[1]: from and to must differ"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "size: [0.4, 0.6]", "size: [0.4, -0.6]"))
                .find("w.yaml:8: boxes[0].size: both sizes must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "walls:\n", "walls: [\n")).find("w.yaml:"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "name: test_world\n", ""))
                .find("w.yaml:1: name: missing required key"),
            std::string::npos);
}

// A world beyond what the simulator handles in bounded time and memory is refused, naming the
// field and the limit (these crashed with SIGSEGV or hung before the limits).
TEST(WorldIo, RefusesWorldsBeyondTheSimulatorsBounds) {
  const auto expect = [](const std::string& text, const std::string& needle) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  };
  // Far coordinates (beyond what the renderer's floats resolve) and a world too wide.
  for (const char* v : {"1e308", "-1e308", "2e9", "1e12", "5000"}) {
    SCOPED_TRACE(v);
    const std::string far = std::string(v);
    const std::string problem =
        far == "5000" ? ": the world would span x [" : ": coordinates must be within +-10000 m";
    expect(replace_once(kWorld, "start: {position: [0.0, 1.0]",
                        "start: {position: [" + far + ", 1.0]"),
           "w.yaml:13: start.position" + problem);
    expect(replace_once(kWorld, "{position: [0.0, 9.0], radius: 0.5}",
                        "{position: [" + far + ", 9.0], radius: 0.5}"),
           "goals[0].position" + problem);
    expect(replace_once(kWorld, "center: [0.3, 5.0]", "center: [" + far + ", 5.0]"),
           "boxes[0].center" + problem);
    expect(replace_once(kWorld, "to: [-1.0, 10.0]", "to: [" + far + ", 10.0]"),
           "walls[0].to" + problem);
    expect(replace_once(kWorld, "[0.0, 5.0, 2.4]", "[" + far + ", 5.0, 2.4]"),
           "lights[0].position" + problem);
  }
  expect(replace_once(kWorld, "size: [0.4, 0.6]", "size: [1e308, 0.6]"),
         "boxes[0].size: at most 1000 m");
  expect(replace_once(kWorld, "size: [0.4, 0.6]", "size: [900, 900]"),
         "boxes[0].size: the world would span");
  expect(replace_once(kWorld, "yaw_deg: 30.0", "yaw_deg: 1e308"),
         "boxes[0].yaw_deg: magnitude at most 360 degrees");
  expect(replace_once(kWorld, "heading_deg: 90.0", "heading_deg: -1e308"),
         "start.heading_deg: magnitude at most 360 degrees");
  expect(replace_once(kWorld, "height: 2.5,", "height: 1e300,"), "ceiling.height: at most 100 m");
  expect(replace_once(kWorld, "robot: {radius: 0.3}", "robot: {radius: 1e9}"),
         "robot.radius: at most 5 m");
  expect(replace_once(kWorld, "max_stops: 12", "max_stops: 1000000"),
         "max_stops: must be >= 1 and at most 10000");
  std::string many_lights = "lights:\n";
  for (int i = 0; i <= static_cast<int>(kMaxLights); ++i)
    many_lights += "  - {position: [0, 5, 2]}\n";
  expect(replace_once(kWorld, "lights:\n  - {position: [0.0, 5.0, 2.4], intensity: 2.0}\n",
                      many_lights),
         "lights: at most 2000 elements (got 2001)");
  std::string many_walls = "walls:\n";
  for (int i = 0; i <= static_cast<int>(kMaxWalls); ++i) {
    many_walls +=
        "  - {from: [2, " + std::to_string(i) + "], to: [2, " + std::to_string(i + 1) + ".5]}\n";
  }
  expect(replace_once(kWorld, "walls:\n", many_walls), "walls: at most 2000 elements (got 2003)");
}

// A square hall 1000 m on a side is within bounds and loads (the renderer draws a 200 m one:
// renderer_test).
TEST(WorldIo, AcceptsAKilometreHall) {
  const World w = parse_world(omninav::testing::square_hall_yaml(500), "hall.yaml");
  EXPECT_EQ(w.walls.size(), 4u);
  // The default lighting thins out to stay within the lamp limit, but still covers the hall.
  EXPECT_LE(w.lights.size(), kMaxLights);
  EXPECT_GT(w.lights.size(), kMaxLights / 2);
}

TEST(WorldIo, PosesCsvAndTheirBounds) {
  const std::vector<Pose2> poses =
      parse_poses_csv("x,y,heading_deg\n# a comment\n\n0, 1.5, 90\n0.1 1.6 -45\n", "p.csv");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_DOUBLE_EQ(poses[1].position_m.y(), 1.6);
  EXPECT_NEAR(poses[1].heading_rad, -M_PI / 4, 1e-15);
  const auto error = [](const std::string& text) {
    return testing::input_error_of([&] { parse_poses_csv(text, "p.csv"); });
  };
  EXPECT_EQ(error("0,1,90\n1e308,0,0\n"), "p.csv:2: x and y must be within +-10000 m");
  EXPECT_EQ(error("0,1,1e308\n"), "p.csv:1: heading magnitude at most 360 degrees");
  EXPECT_EQ(error("0,1\n"), "p.csv:1: expected 'x,y,heading_deg', got '0,1'");
  EXPECT_EQ(error("# nothing\n"), "p.csv: no poses in file");
  EXPECT_EQ(error(std::string("0,1,\0\n", 7)), "p.csv:1: contains a NUL byte: not a text file");
  EXPECT_EQ(testing::input_error_of([] { parse_pose("1,2", "", 0, "--pose"); }),
            "--pose: expected 'x,y,heading_deg', got '1,2'");
}

TEST(WorldIo, UnknownNameOrMissingFile) {
  try {
    load_world("no_such_world");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("no_such_world: no such world file, and not a built-in world"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace omninav::sim
