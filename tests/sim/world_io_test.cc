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

// A world's name is one line of printable text (reliability case D11: a newline broke eval.csv).
TEST(WorldIo, NameIsOneLineOfPrintableText) {
  EXPECT_NE(
      error_of(replace_once(kWorld, "name: test_world", "name: \"two\\nlines\"")).find("name"),
      std::string::npos);
  EXPECT_NE(error_of(replace_once(kWorld, "name: test_world", "name: \"\"")).find("name"),
            std::string::npos);
  EXPECT_NO_THROW(parse_world(
      replace_once(kWorld, "name: test_world", "name: ../odd, but one line"), "w.yaml"));
  // Unicode's own line breaks (the audit of session 22: NEL and U+2028 were taken, and reached
  // eval.md); other non-ASCII letters stay.
  for (const char* line_break : {"\u0085", "\u2028", "\u2029"}) {
    SCOPED_TRACE(line_break);
    const std::string name = std::string("name: \"a") + line_break + "b\"";
    EXPECT_NE(error_of(replace_once(kWorld, "name: test_world", name)).find("name"),
              std::string::npos);
  }
  EXPECT_NO_THROW(
      parse_world(replace_once(kWorld, "name: test_world", "name: Zaragoza_pasillo_é"), "w.yaml"));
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
  expect(replace_once(kWorld, "height: 2.5,", "height: 1e300,"),
         "ceiling.height: must be between 0.5 and 100 m");
  // Values without sense (the reliability cases D23): a ceiling no camera fits under, a panel
  // through the ceiling, a lamp 1e308 times the default.
  expect(replace_once(kWorld, "height: 2.5,", "height: 0.01,"),
         "ceiling.height: must be between 0.5 and 100 m");
  expect(replace_once(kWorld, "bottom: 0.0, top: 2.0", "bottom: 0.0, top: 1e30"),
         "panels[0].top: exceeds the ceiling height");
  expect(replace_once(kWorld, "intensity: 2.0", "intensity: 1e308"),
         "lights[0].intensity: at most 100 (the default lamp's is 1)");
  expect(replace_once(kWorld, "robot: {radius: 0.3}", "robot: {radius: 1e9}"),
         "robot.radius: at most 5 m");
  expect(replace_once(kWorld, "{position: [0.0, 9.0], radius: 0.5}",
                      "{position: [0.0, 9.0], radius: 1e-300}"),
         "goals[0].radius: at least 0.05 m");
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

// Every count within its limit, the whole can still be beyond what the renderer bakes in bounded
// time (reliability case D20: 2000 lamps 0.6 m apart among 2000 walls and 500 tables, whose light
// maps were still baking after 150 s): refused naming the lamps, while the same walls lit by a
// lamp every 3 m load.
TEST(WorldIo, RefusesAWorldWhoseLightMapsAreOutOfReach) {
  std::string walls = "walls:\n";
  for (int i = 0; i < static_cast<int>(kMaxWalls) - 6; ++i) {  // kWorld's two and a room's four
    const double x = -15.0 + 0.015 * i;
    walls +=
        "  - {from: [" + std::to_string(x) + ", -15], to: [" + std::to_string(x) + ", -14.99]}\n";
  }
  std::string tables = "tables:\n";
  for (int i = 0; i < static_cast<int>(kMaxTables); ++i) {
    tables += "  - {center: [" + std::to_string(-12.0 + 1.0 * (i % 25)) + ", " +
              std::to_string(-14.0 + 0.5 * (i / 25)) + "], size: [0.5, 0.4], height: 0.7}\n";
  }
  const auto lights_every = [](double step_m) {
    std::string lights = "lights:\n";
    for (double y = -14.5; y < 14.5; y += step_m) {
      for (double x = -14.5; x < 14.5; x += step_m)
        lights += "  - {position: [" + std::to_string(x) + ", " + std::to_string(y) + ", 2.4]}\n";
    }
    return lights;
  };
  const std::string room =
      "walls:\n  - {from: [-16, -16], to: [16, -16]}\n  - {from: [16, -16], to: [16, 16]}\n"
      "  - {from: [16, 16], to: [-16, 16]}\n  - {from: [-16, 16], to: [-16, -16]}\n";
  const auto world = [&](double step_m) {
    std::string w =
        replace_once(kWorld, "walls:\n",
                     walls.substr(0, walls.size()) + room.substr(std::string("walls:\n").size()));
    w = replace_once(w, "lights:\n  - {position: [0.0, 5.0, 2.4], intensity: 2.0}\n",
                     lights_every(step_m) + tables);
    return w;
  };
  const std::string msg = error_of(world(0.7));
  EXPECT_NE(msg.find("lights: beyond what the renderer bakes in bounded time"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("at most 5e+12"), std::string::npos) << msg;
  EXPECT_NO_THROW(parse_world(world(3.0), "w.yaml"));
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

const char* kObjects = R"(cylinders:
  - {center: [0.5, 3.0], radius: 0.2, height: 1.2, albedo: 0.5}
tables:
  - {center: [-0.3, 7.0], size: [1.2, 0.7], height: 0.74, yaw_deg: 10.0, top_thickness: 0.03, leg_radius: 0.025, albedo: 0.55}
people:
  - {path: [[-0.5, 4.0], [0.6, 6.0]], speed: 0.8, radius: 0.25, height: 1.7, albedo: 0.4, start_offset_m: 0.5}
robot: {radius: 0.3, speed_mps: 0.5, turn_rate_dps: 45.0, stop_time_s: 2.0}
)";

std::string with_objects() {
  return replace_once(kWorld, "robot: {radius: 0.3}\n", kObjects);
}

TEST(WorldIo, ParsesObjectsPeopleAndTiming) {
  const World w = parse_world(with_objects(), "w.yaml");
  ASSERT_EQ(w.cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(w.cylinders[0].radius_m, 0.2);
  EXPECT_DOUBLE_EQ(w.cylinders[0].height_m, 1.2);
  ASSERT_EQ(w.tables.size(), 1u);
  EXPECT_NEAR(w.tables[0].yaw_rad, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.tables[0].top_thickness_m, 0.03);
  EXPECT_DOUBLE_EQ(w.tables[0].leg_radius_m, 0.025);
  ASSERT_EQ(w.people.size(), 1u);
  ASSERT_EQ(w.people[0].path.size(), 2u);
  EXPECT_DOUBLE_EQ(w.people[0].speed_mps, 0.8);
  EXPECT_DOUBLE_EQ(w.people[0].start_offset_m, 0.5);
  EXPECT_DOUBLE_EQ(w.robot_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(w.robot_speed_mps, 0.5);
  EXPECT_NEAR(w.robot_turn_rate_rad_s, M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(w.stop_time_s, 2.0);

  // Defaults: the file's optional fields left out.
  const World d = parse_world(
      replace_once(replace_once(with_objects(),
                                ", yaw_deg: 10.0, top_thickness: 0.03, "
                                "leg_radius: 0.025, albedo: 0.55}",
                                "}"),
                   "robot: {radius: 0.3, speed_mps: 0.5, turn_rate_dps: 45.0, stop_time_s: 2.0}",
                   "robot: {radius: 0.3}"),
      "w.yaml");
  EXPECT_DOUBLE_EQ(d.tables[0].yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(d.tables[0].albedo, 0.55);
  EXPECT_DOUBLE_EQ(d.robot_speed_mps, 0.4);
  EXPECT_NEAR(d.robot_turn_rate_rad_s, M_PI / 3, 1e-12);
  EXPECT_DOUBLE_EQ(d.stop_time_s, 1.0);

  const World back = parse_world(world_to_yaml(w), "back.yaml");
  EXPECT_EQ(world_to_yaml(back), world_to_yaml(w));
  EXPECT_TRUE(back.people[0].path[1].isApprox(w.people[0].path[1]));
  EXPECT_NEAR(back.robot_turn_rate_rad_s, w.robot_turn_rate_rad_s, 1e-12);
  // A world without objects or timing writes no new fields (files written before read the same).
  const std::string plain = world_to_yaml(parse_world(kWorld, "w.yaml"));
  EXPECT_EQ(plain.find("cylinders"), std::string::npos);
  EXPECT_NE(plain.find("robot: {radius: 0.3}\n"), std::string::npos);
}

TEST(WorldIo, ObjectErrorsNameTheField) {
  const auto expect = [](const std::string& from, const std::string& to,
                         const std::string& needle) {
    const std::string msg = error_of(replace_once(with_objects(), from, to));
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;  // one line
  };
  expect("albedo: 0.5}\ntables", "albedo: 0.5, colour: red}\ntables",
         "w.yaml:17: cylinders[0].colour: unknown key");
  expect("radius: 0.2, ", "", "cylinders[0].radius: missing required key");
  expect("radius: 0.2,", "radius: -0.2,", "cylinders[0].radius: must be > 0");
  expect("radius: 0.2,", "radius: 20,", "cylinders[0].radius: at most 10 m");
  // Radii without sense (a fresh audit's 1e-300): at least 5 mm, a table leg's is 15 mm or more.
  expect("radius: 0.2,", "radius: 1e-300,", "cylinders[0].radius: at least 0.005 m");
  expect("leg_radius: 0.025", "leg_radius: 0.001", "tables[0].leg_radius: at least 0.005 m");
  expect("radius: 0.25, height: 1.7", "radius: 1e-9, height: 1.7",
         "people[0].radius: at least 0.005 m");
  expect("robot: {radius: 0.3,", "robot: {radius: 1e-300,", "robot.radius: at least 0.05 m");
  expect("height: 1.2,", "height: 3.0,", "cylinders[0].height: exceeds the ceiling height");
  expect("center: [0.5, 3.0]", "center: [1e9, 3.0]",
         "cylinders[0].center: coordinates must be within +-10000 m");
  expect("size: [1.2, 0.7]", "size: [1.2, 0]", "w.yaml:19: tables[0].size: both sizes must be > 0");
  expect("top_thickness: 0.03", "top_thickness: 0.9",
         "tables[0].top_thickness: the top (thickness 0.9 m) must be thinner than the table");
  expect("leg_radius: 0.025", "leg_radius: 0.5",
         "tables[0].leg_radius: the legs (radius 0.5 m) must fit under the top");
  expect("yaw_deg: 10.0", "yaw_deg: 1e9", "tables[0].yaw_deg: magnitude at most 360 degrees");
  expect("leg_radius: 0.025", "legs: 4", "tables[0].legs: unknown key");
  expect("path: [[-0.5, 4.0], [0.6, 6.0]]", "path: [[-0.5, 4.0]]",
         "w.yaml:21: people[0].path: a path needs at least 2 points (got 1)");
  expect("path: [[-0.5, 4.0], [0.6, 6.0]]", "path: [[-0.5, 4.0], [-0.5, 4.0]]",
         "people[0].path[1]: must differ from the point before");
  expect("speed: 0.8", "speed: -1", "people[0].speed: must be >= 0");
  expect("speed: 0.8", "speed: 100", "people[0].speed: at most 10 m/s");
  expect("speed: 0.8, ", "", "people[0].speed: missing required key");
  expect("start_offset_m: 0.5", "start_offset_m: -1", "people[0].start_offset_m: must be >= 0");
  expect("height: 1.7,", "height: 2.6,", "people[0].height: exceeds the ceiling height");
  expect("speed_mps: 0.5", "speed_mps: 0", "robot.speed_mps: must be > 0");
  expect("speed_mps: 0.5", "speed_mps: 50", "robot.speed_mps: at most 10 m/s");
  expect("turn_rate_dps: 45.0", "turn_rate_dps: -45", "robot.turn_rate_dps: must be > 0");
  expect("stop_time_s: 2.0", "stop_time_s: -1", "robot.stop_time_s: must be >= 0");
  expect("stop_time_s: 2.0", "stop: 2.0", "robot.stop: unknown key");
  // The start must be clear of the objects (and of the people where they are at time 0).
  expect("center: [0.5, 3.0]", "center: [0.2, 1.0]",
         "start.position: the robot disk (radius 0.3 m) overlaps a wall or box here");
  std::string near_start = with_objects();
  near_start = replace_once(near_start, "[[-0.5, 4.0], [0.6, 6.0]]", "[[0.0, 1.3], [0.6, 6.0]]");
  near_start = replace_once(near_start, "start_offset_m: 0.5", "start_offset_m: 0.0");
  const std::string msg = error_of(near_start);
  EXPECT_NE(msg.find("start.position: the robot disk (radius 0.3 m) overlaps a person here at "
                     "time 0"),
            std::string::npos)
      << msg;
}

TEST(WorldIo, PeopleWalkBackAndForthAlongTheirPath) {
  Person p;
  p.path = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}};  // 3 m long
  p.speed_mps = 1.0;
  EXPECT_DOUBLE_EQ(p.path_length_m(), 3.0);
  EXPECT_TRUE(p.position_at(0.0).isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(p.position_at(1.5).isApprox(Eigen::Vector2d(1.5, 0.0)));
  EXPECT_TRUE(p.position_at(2.5).isApprox(Eigen::Vector2d(2.0, 0.5)));
  EXPECT_TRUE(p.position_at(3.0).isApprox(Eigen::Vector2d(2.0, 1.0)));  // the far end
  EXPECT_TRUE(p.position_at(4.0).isApprox(Eigen::Vector2d(2.0, 0.0)));  // walking back
  EXPECT_TRUE(p.position_at(5.5).isApprox(Eigen::Vector2d(0.5, 0.0)));
  EXPECT_TRUE(p.position_at(6.0 + 1.5).isApprox(p.position_at(1.5)));  // period 2 L / speed
  p.start_offset_m = 1.0;
  EXPECT_TRUE(p.position_at(0.5).isApprox(Eigen::Vector2d(1.5, 0.0)));
  p.speed_mps = 0.0;  // standing
  EXPECT_TRUE(p.position_at(100.0).isApprox(Eigen::Vector2d(1.0, 0.0)));
}

TEST(WorldIo, ClearanceCountsCylindersTablesAndPeople) {
  const World w = parse_world(with_objects(), "w.yaml");
  // Cylinder of radius 0.2 at (0.5, 3): the walls are 0.5 m from x = 0.5.
  EXPECT_NEAR(clearance_m(w, {0.0, 3.0}), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(clearance_m(w, {0.55, 3.0}), 0.0);
  // The table's footprint (1.2 x 0.7 at (-0.3, 7), 10 deg): its centre and a point under its top
  // between the legs are obstacles, not only the legs.
  EXPECT_DOUBLE_EQ(clearance_m(w, {-0.3, 7.0}), 0.0);
  EXPECT_DOUBLE_EQ(clearance_m(w, {-0.3, 7.2}), 0.0);
  // People count only with a time.
  const Eigen::Vector2d on_path = w.people[0].position_at(2.0);
  EXPECT_GT(clearance_m(w, on_path), 0.0);
  EXPECT_DOUBLE_EQ(clearance_m(w, on_path, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(people_clearance_m(w, on_path, 2.0), 0.0);
  EXPECT_GT(people_clearance_m(w, on_path, 2.0 + w.people[0].path_length_m() / 0.8), 0.1);
  // The obstacle segments enclose every object (free-path and the top view use them).
  const auto segments = obstacle_segments(w);
  EXPECT_EQ(segments.size(), 2u + 4u + 4u + 16u);
  for (const Segment2& s : segments) {
    EXPECT_GE(std::min(clearance_m(w, s.a), clearance_m(w, s.b)), 0.0);
  }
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
