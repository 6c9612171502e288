#include "sim/world_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include "common/error.h"
#include "common/text_parse.h"
#include "common/units.h"
#include "common/yaml_util.h"
#include "robot/robot_geometry.h"
#include "sim/renderer.h"

namespace omninav {
extern const std::vector<std::pair<std::string_view, std::string_view>> kBuiltinWorlds;
}

namespace omninav::sim {
namespace {

double optional_fraction(const YamlField& map, std::string_view key, double fallback) {
  return map.has(key) ? map[key].as_fraction() : fallback;
}

// A list of at most `limit` elements (the simulator's bounds, world.h).
size_t bounded_size(const YamlField& list, size_t limit) {
  const size_t n = list.size();
  list.require(n <= limit,
               "at most " + std::to_string(limit) + " elements (got " + std::to_string(n) + ")");
  return n;
}

std::string at_most(double limit, const char* unit) {
  return "at most " + quantity(limit, unit);
}

std::string at_least(double limit, const char* unit) {
  return "at least " + quantity(limit, unit);
}

double angle_deg(const YamlField& field) {
  const double deg = field.as_double();
  field.require(std::abs(deg) <= kMaxAngleDeg, "magnitude " + at_most(kMaxAngleDeg, "degrees"));
  return deg;
}

// The world's extent so far: each position read grows it, and the field that would take it
// beyond kMaxWorldSpanM along either axis is named (a start at 2e9 m would make the default
// lighting and the light maps unbounded).
class WorldExtent {
 public:
  void include(const YamlField& field, const Eigen::Vector2d& p) {
    field.require(p.cwiseAbs().maxCoeff() <= kMaxCoordinateM,
                  "coordinates must be within +-" + quantity(kMaxCoordinateM, "m"));
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
    if ((hi_ - lo_).maxCoeff() <= kMaxWorldSpanM) return;
    std::ostringstream out;
    out << "the world would span x [" << lo_.x() << ", " << hi_.x() << "], y [" << lo_.y() << ", "
        << hi_.y() << "]: " << at_most(kMaxWorldSpanM, "m along each axis");
    field.fail(out.str());
  }

 private:
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi_ = -lo_;
};

// A panel lies on a wall when both its ends are within 1 cm of the wall's segment.
bool panel_on_wall(const Panel& p, const Wall& w) {
  constexpr double kTolerance = 0.01;
  return distance_to_segment(p.from, w.from, w.to) <= kTolerance &&
         distance_to_segment(p.to, w.from, w.to) <= kTolerance;
}

void parse_surfaces(const YamlField& root, World& world) {
  const YamlField floor = root["floor"];
  floor.check_keys({}, {"albedo"});
  world.floor_albedo = optional_fraction(floor, "albedo", world.floor_albedo);

  const YamlField ceiling = root["ceiling"];
  ceiling.check_keys({"height"}, {"albedo"});
  world.ceiling_height_m = ceiling["height"].as_positive();
  ceiling["height"].require(
      world.ceiling_height_m >= kMinCeilingM && world.ceiling_height_m <= kMaxCeilingM,
      "must be between " + quantity(kMinCeilingM, "") + " and " + quantity(kMaxCeilingM, "m"));
  world.ceiling_albedo = optional_fraction(ceiling, "albedo", world.ceiling_albedo);
}

void parse_walls(const YamlField& walls, WorldExtent& extent, World& world) {
  walls.require(walls.size() > 0, "a world needs at least one wall");
  for (size_t i = 0, n = bounded_size(walls, kMaxWalls); i < n; ++i) {
    const YamlField w = walls.at(i);
    w.check_keys({"from", "to"}, {"albedo", "height"});
    Wall wall;
    wall.from = w["from"].as_vec2();
    wall.to = w["to"].as_vec2();
    extent.include(w["from"], wall.from);
    extent.include(w["to"], wall.to);
    w.require((wall.to - wall.from).norm() > 1e-3, "from and to must differ");
    wall.albedo = optional_fraction(w, "albedo", wall.albedo);
    wall.height_m = w.has("height") ? w["height"].as_positive() : world.ceiling_height_m;
    if (w.has("height")) {
      w["height"].require(wall.height_m <= world.ceiling_height_m + 1e-9,
                          "exceeds the ceiling height");
    }
    world.walls.push_back(wall);
  }
}

void parse_boxes(const YamlField& boxes, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(boxes, kMaxBoxes); i < n; ++i) {
    const YamlField b = boxes.at(i);
    b.check_keys({"center", "size", "height"}, {"yaw_deg", "albedo"});
    Box box;
    box.center = b["center"].as_vec2();
    extent.include(b["center"], box.center);
    box.size_m = b["size"].as_vec2();
    b["size"].require(box.size_m.minCoeff() > 0.0, "both sizes must be > 0");
    b["size"].require(box.size_m.maxCoeff() <= kMaxWorldSpanM, at_most(kMaxWorldSpanM, "m"));
    box.height_m = b["height"].as_positive();
    b["height"].require(box.height_m <= world.ceiling_height_m + 1e-9,
                        "exceeds the ceiling height");
    if (b.has("yaw_deg")) box.yaw_rad = angle_deg(b["yaw_deg"]) * kRadPerDeg;
    for (const Eigen::Vector2d& corner : box.corners()) extent.include(b["size"], corner);
    box.albedo = optional_fraction(b, "albedo", box.albedo);
    world.boxes.push_back(box);
  }
}

// A height from the floor, at most the ceiling's.
double object_height(const YamlField& field, const World& world) {
  const double h = field.as_positive();
  field.require(h <= world.ceiling_height_m + 1e-9, "exceeds the ceiling height");
  return h;
}

double object_radius(const YamlField& field) {
  const double r = field.as_positive();
  field.require(r <= kMaxObjectRadiusM, at_most(kMaxObjectRadiusM, "m"));
  field.require(r >= kMinObjectRadiusM, at_least(kMinObjectRadiusM, "m"));
  return r;
}

void parse_cylinders(const YamlField& cylinders, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(cylinders, kMaxCylinders); i < n; ++i) {
    const YamlField c = cylinders.at(i);
    c.check_keys({"center", "radius", "height"}, {"albedo"});
    Cylinder cylinder;
    cylinder.center = c["center"].as_vec2();
    extent.include(c["center"], cylinder.center);
    cylinder.radius_m = object_radius(c["radius"]);
    cylinder.height_m = object_height(c["height"], world);
    cylinder.albedo = optional_fraction(c, "albedo", cylinder.albedo);
    world.cylinders.push_back(cylinder);
  }
}

void parse_tables(const YamlField& tables, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(tables, kMaxTables); i < n; ++i) {
    const YamlField t = tables.at(i);
    t.check_keys({"center", "size", "height"},
                 {"yaw_deg", "top_thickness", "leg_radius", "albedo"});
    Table table;
    table.center = t["center"].as_vec2();
    extent.include(t["center"], table.center);
    table.size_m = t["size"].as_vec2();
    t["size"].require(table.size_m.minCoeff() > 0.0, "both sizes must be > 0");
    t["size"].require(table.size_m.maxCoeff() <= kMaxWorldSpanM, at_most(kMaxWorldSpanM, "m"));
    table.height_m = object_height(t["height"], world);
    if (t.has("yaw_deg")) table.yaw_rad = angle_deg(t["yaw_deg"]) * kRadPerDeg;
    for (const Eigen::Vector2d& corner : table.footprint().corners()) {
      extent.include(t["size"], corner);
    }
    if (t.has("top_thickness")) table.top_thickness_m = t["top_thickness"].as_positive();
    (t.has("top_thickness") ? t["top_thickness"] : t["height"])
        .require(table.top_thickness_m < table.height_m,
                 "the top (thickness " + quantity(table.top_thickness_m, "m") +
                     ") must be thinner than the table is high");
    if (t.has("leg_radius")) table.leg_radius_m = object_radius(t["leg_radius"]);
    (t.has("leg_radius") ? t["leg_radius"] : t["size"])
        .require(
            2.0 * table.leg_radius_m <= table.size_m.minCoeff(),
            "the legs (radius " + quantity(table.leg_radius_m, "m") + ") must fit under the top");
    table.albedo = optional_fraction(t, "albedo", table.albedo);
    world.tables.push_back(table);
  }
}

void parse_people(const YamlField& people, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(people, kMaxPeople); i < n; ++i) {
    const YamlField p = people.at(i);
    p.check_keys({"path", "speed"}, {"radius", "height", "albedo", "start_offset_m"});
    Person person;
    const YamlField path = p["path"];
    const size_t points = bounded_size(path, kMaxPathPoints);
    path.require(points >= 2,
                 "a path needs at least 2 points (got " + std::to_string(points) + ")");
    for (size_t k = 0; k < points; ++k) {
      const Eigen::Vector2d q = path.at(k).as_vec2();
      extent.include(path.at(k), q);
      if (k > 0) {
        path.at(k).require((q - person.path.back()).norm() > 1e-3,
                           "must differ from the point before");
      }
      person.path.push_back(q);
    }
    person.speed_mps = p["speed"].as_nonnegative();
    p["speed"].require(person.speed_mps <= kMaxPersonSpeedMps, at_most(kMaxPersonSpeedMps, "m/s"));
    if (p.has("radius")) person.radius_m = object_radius(p["radius"]);
    if (p.has("height")) person.height_m = object_height(p["height"], world);
    p.require(
        person.height_m <= world.ceiling_height_m + 1e-9,
        "the person (height " + quantity(person.height_m, "m") + ") is taller than the ceiling");
    person.albedo = optional_fraction(p, "albedo", person.albedo);
    if (p.has("start_offset_m")) {
      person.start_offset_m = p["start_offset_m"].as_nonnegative();
      p["start_offset_m"].require(person.start_offset_m <= kMaxWorldSpanM * kMaxPathPoints,
                                  at_most(kMaxWorldSpanM * kMaxPathPoints, "m"));
    }
    world.people.push_back(person);
  }
}

void parse_robot(const YamlField& robot, World& world) {
  robot.check_keys({}, {"radius", "speed_mps", "turn_rate_dps", "stop_time_s"});
  if (robot.has("radius")) {
    world.robot_radius_m = robot["radius"].as_positive();
    robot["radius"].require(world.robot_radius_m <= kMaxRobotRadiusM,
                            at_most(kMaxRobotRadiusM, "m"));
    robot["radius"].require(world.robot_radius_m >= kMinRobotRadiusM,
                            at_least(kMinRobotRadiusM, "m"));
  }
  if (robot.has("speed_mps")) {
    world.robot_speed_mps = robot["speed_mps"].as_positive();
    robot["speed_mps"].require(world.robot_speed_mps <= kMaxRobotSpeedMps,
                               at_most(kMaxRobotSpeedMps, "m/s"));
  }
  if (robot.has("turn_rate_dps")) {
    const double dps = robot["turn_rate_dps"].as_positive();
    robot["turn_rate_dps"].require(dps <= kMaxTurnRateDps, at_most(kMaxTurnRateDps, "deg/s"));
    world.robot_turn_rate_rad_s = dps * kRadPerDeg;
  }
  if (robot.has("stop_time_s")) {
    world.stop_time_s = robot["stop_time_s"].as_nonnegative();
    robot["stop_time_s"].require(world.stop_time_s <= kMaxStopTimeS, at_most(kMaxStopTimeS, "s"));
  }
}

void parse_panels(const YamlField& panels, World& world) {
  for (size_t i = 0, n = bounded_size(panels, kMaxPanels); i < n; ++i) {
    const YamlField p = panels.at(i);
    p.check_keys({"from", "to", "bottom", "top"}, {"albedo"});
    Panel panel;
    panel.from = p["from"].as_vec2();
    panel.to = p["to"].as_vec2();
    p.require((panel.to - panel.from).norm() > 1e-3, "from and to must differ");
    panel.bottom_m = p["bottom"].as_nonnegative();
    panel.top_m = p["top"].as_positive();
    p["top"].require(panel.top_m > panel.bottom_m, "must be above bottom");
    p["top"].require(panel.top_m <= world.ceiling_height_m + 1e-9, "exceeds the ceiling height");
    panel.albedo = optional_fraction(p, "albedo", panel.albedo);
    bool on_wall = false;
    for (const Wall& w : world.walls) on_wall = on_wall || panel_on_wall(panel, w);
    p.require(on_wall, "does not lie on any wall (both ends must be within 1 cm of one wall)");
    world.panels.push_back(panel);
  }
}

void parse_lights(const YamlField& lights, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(lights, kMaxLights); i < n; ++i) {
    const YamlField l = lights.at(i);
    l.check_keys({"position"}, {"intensity", "size"});
    Light light;
    light.position = l["position"].as_vec3();
    extent.include(l["position"], light.position.head<2>());
    l["position"].require(
        light.position.z() > 0.0 && light.position.z() <= world.ceiling_height_m + 1e-9,
        "height must be between the floor and the ceiling");
    if (l.has("intensity")) {
      light.intensity = l["intensity"].as_nonnegative();
      l["intensity"].require(light.intensity <= kMaxLightIntensity,
                             at_most(kMaxLightIntensity, "(the default lamp's is 1)"));
    }
    if (l.has("size")) {
      light.size_m = l["size"].as_nonnegative();
      l["size"].require(light.size_m <= kMaxLampSizeM, at_most(kMaxLampSizeM, "m"));
    }
    world.lights.push_back(light);
  }
}

void parse_start(const YamlField& start, WorldExtent& extent, World& world) {
  start.check_keys({"position", "heading_deg"});
  world.start.position_m = start["position"].as_vec2();
  extent.include(start["position"], world.start.position_m);
  world.start.heading_rad = angle_deg(start["heading_deg"]) * kRadPerDeg;
  start["position"].require(clearance_m(world, world.start.position_m) > world.robot_radius_m,
                            "the robot disk (radius " + quantity(world.robot_radius_m, "m") +
                                ") overlaps a wall or box here");
  start["position"].require(
      people_clearance_m(world, world.start.position_m, 0.0) > world.robot_radius_m,
      "the robot disk (radius " + quantity(world.robot_radius_m, "m") +
          ") overlaps a person here at time 0");
}

void parse_goals(const YamlField& goals, WorldExtent& extent, World& world) {
  for (size_t i = 0, n = bounded_size(goals, kMaxGoals); i < n; ++i) {
    const YamlField g = goals.at(i);
    g.check_keys({"position"}, {"radius"});
    Goal goal;
    goal.position = g["position"].as_vec2();
    extent.include(g["position"], goal.position);
    if (g.has("radius")) {
      goal.radius_m = g["radius"].as_positive();
      g["radius"].require(goal.radius_m <= kMaxWorldSpanM, at_most(kMaxWorldSpanM, "m"));
      g["radius"].require(goal.radius_m >= kMinGoalRadiusM, at_least(kMinGoalRadiusM, "m"));
    }
    world.goals.push_back(goal);
  }
}

World parse_root(const YamlField& root) {
  root.check_keys({"name", "floor", "ceiling", "walls", "start"},
                  {"boxes", "cylinders", "tables", "people", "panels", "lights", "goals", "robot",
                   "max_stops"});
  World world;
  world.name = root["name"].as_string();
  // A name is shown in tables and lines (and becomes a file name only through safe_file_name):
  // one line of printable text.
  // (UTF-8: no C0 control, no DEL, no C1 control U+0080-U+009F such as NEL, no U+2028 or U+2029,
  // the line and paragraph separators.)
  const std::string& n = world.name;
  bool printable = std::all_of(n.begin(), n.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  });
  for (size_t i = 0; printable && i + 1 < n.size(); ++i) {
    const auto b = [&](size_t k) { return static_cast<unsigned char>(n[k]); };
    if (b(i) == 0xC2 && b(i + 1) >= 0x80 && b(i + 1) <= 0x9F) printable = false;
    if (i + 2 < n.size() && b(i) == 0xE2 && b(i + 1) == 0x80 &&
        (b(i + 2) == 0xA8 || b(i + 2) == 0xA9))
      printable = false;
  }
  root["name"].require(!world.name.empty() && world.name.size() <= 200 && printable,
                       "must be one line of printable text, 1 to 200 characters");
  world.source = root.file();
  parse_surfaces(root, world);
  WorldExtent extent;
  parse_walls(root["walls"], extent, world);
  if (root.has("boxes")) parse_boxes(root["boxes"], extent, world);
  if (root.has("cylinders")) parse_cylinders(root["cylinders"], extent, world);
  if (root.has("tables")) parse_tables(root["tables"], extent, world);
  if (root.has("people")) parse_people(root["people"], extent, world);
  if (root.has("panels")) parse_panels(root["panels"], world);
  if (root.has("lights")) parse_lights(root["lights"], extent, world);
  if (root.has("robot")) parse_robot(root["robot"], world);
  parse_start(root["start"], extent, world);
  if (root.has("goals")) parse_goals(root["goals"], extent, world);
  if (root.has("max_stops")) {
    const YamlField m = root["max_stops"];
    world.max_stops = m.as_int();
    m.require(world.max_stops >= 1 && world.max_stops <= kMaxStops,
              "must be >= 1 and " + at_most(kMaxStops, ""));
  }
  world.default_lighting = world.lights.empty();
  if (world.default_lighting) world.lights = default_lights(world);
  // Each count within its limit, the light maps' bake may still be out of reach (every lamp near
  // a texel times every occluder): the world as a whole is bounded too.
  const double bake_tests = estimated_bake_tests(world);
  root[world.default_lighting ? "walls" : "lights"].require(
      bake_tests <= kMaxBakeTests,
      "beyond what the renderer bakes in bounded time: about " +
          quantity(bake_tests, "shadow tests") +
          " for the light maps (texels x lamps within 12 m x occluders), " +
          at_most(kMaxBakeTests, "") + ": fewer lamps, walls or objects");
  return world;
}

}  // namespace

Pose2 parse_pose(std::string_view text, const std::string& file, int line,
                 const std::string& field) {
  const auto v = parse_numbers(text, 3);
  if (!v) {
    throw_input_error(file, line, field,
                      "expected 'x,y,heading_deg', got '" + std::string(text) + "'");
  }
  if (std::max(std::abs((*v)[0]), std::abs((*v)[1])) > kMaxCoordinateM) {
    throw_input_error(file, line, field,
                      "x and y must be within +-" + quantity(kMaxCoordinateM, "m"));
  }
  if (std::abs((*v)[2]) > kMaxAngleDeg) {
    throw_input_error(file, line, field, "heading magnitude " + at_most(kMaxAngleDeg, "degrees"));
  }
  Pose2 pose;
  pose.position_m = {(*v)[0], (*v)[1]};
  pose.heading_rad = (*v)[2] * kRadPerDeg;
  return pose;
}

std::vector<Pose2> parse_poses_csv(const std::string& text, const std::string& display_name) {
  check_plain_text(text, display_name);
  std::vector<Pose2> poses;
  for (const auto& [line_no, line] : data_lines(text)) {
    if (poses.empty() && line.find_first_of("0123456789") > line.find_first_of("xXhH")) {
      continue;  // header such as "x,y,heading_deg"
    }
    if (poses.size() == kMaxPoses) {
      throw_input_error(display_name, line_no, "", at_most(kMaxPoses, "poses"));
    }
    poses.push_back(parse_pose(line, display_name, line_no, ""));
  }
  if (poses.empty()) throw_input_error(display_name, 0, "", "no poses in file");
  return poses;
}

std::vector<std::string> builtin_world_names() {
  std::vector<std::string> names;
  for (const auto& [stem, text] : kBuiltinWorlds) names.emplace_back(stem);
  return names;
}

std::string builtin_world_text(const std::string& name) {
  for (const auto& [stem, text] : kBuiltinWorlds) {
    if (stem == name) return std::string(text);
  }
  return {};
}

World parse_world(const std::string& yaml_text, const std::string& display_name) {
  return parse_root(load_yaml_string(yaml_text, display_name));
}

World load_world(const std::string& name_or_path) {
  const std::string builtin = builtin_world_text(name_or_path);
  // A link loop is an error of its own (read_text_file names it), not a missing file.
  std::error_code ec;
  const bool exists = std::filesystem::exists(name_or_path, ec) || ec.value() == ELOOP;
  if (!builtin.empty() && !exists) {
    return parse_world(builtin, "builtin:" + name_or_path);
  }
  if (!exists) {
    std::string names;
    for (const auto& n : builtin_world_names()) names += (names.empty() ? "" : ", ") + n;
    throw_input_error(name_or_path, 0, "",
                      "no such world file, and not a built-in world (built-in: " + names + ")");
  }
  return parse_root(load_yaml_file(name_or_path));
}

std::string world_to_yaml(const World& world) {
  std::ostringstream out;
  out << std::setprecision(10);
  const auto v2 = [](const Eigen::Vector2d& v) {
    std::ostringstream s;
    s << std::setprecision(10) << "[" << v.x() << ", " << v.y() << "]";
    return s.str();
  };
  out << "name: " << world.name << "\n";
  out << "floor: {albedo: " << world.floor_albedo << "}\n";
  out << "ceiling: {height: " << world.ceiling_height_m << ", albedo: " << world.ceiling_albedo
      << "}\n";
  out << "walls:\n";
  for (const Wall& w : world.walls) {
    out << "  - {from: " << v2(w.from) << ", to: " << v2(w.to) << ", height: " << w.height_m
        << ", albedo: " << w.albedo << "}\n";
  }
  if (!world.boxes.empty()) {
    out << "boxes:\n";
    for (const Box& b : world.boxes) {
      out << "  - {center: " << v2(b.center) << ", size: " << v2(b.size_m)
          << ", height: " << b.height_m << ", yaw_deg: " << b.yaw_rad / kRadPerDeg
          << ", albedo: " << b.albedo << "}\n";
    }
  }
  if (!world.cylinders.empty()) {
    out << "cylinders:\n";
    for (const Cylinder& c : world.cylinders) {
      out << "  - {center: " << v2(c.center) << ", radius: " << c.radius_m
          << ", height: " << c.height_m << ", albedo: " << c.albedo << "}\n";
    }
  }
  if (!world.tables.empty()) {
    out << "tables:\n";
    for (const Table& t : world.tables) {
      out << "  - {center: " << v2(t.center) << ", size: " << v2(t.size_m)
          << ", height: " << t.height_m << ", yaw_deg: " << t.yaw_rad / kRadPerDeg
          << ", top_thickness: " << t.top_thickness_m << ", leg_radius: " << t.leg_radius_m
          << ", albedo: " << t.albedo << "}\n";
    }
  }
  if (!world.people.empty()) {
    out << "people:\n";
    for (const Person& p : world.people) {
      out << "  - {path: [";
      for (size_t k = 0; k < p.path.size(); ++k) out << (k ? ", " : "") << v2(p.path[k]);
      out << "], speed: " << p.speed_mps << ", radius: " << p.radius_m << ", height: " << p.height_m
          << ", albedo: " << p.albedo << ", start_offset_m: " << p.start_offset_m << "}\n";
    }
  }
  if (!world.panels.empty()) {
    out << "panels:\n";
    for (const Panel& p : world.panels) {
      out << "  - {from: " << v2(p.from) << ", to: " << v2(p.to) << ", bottom: " << p.bottom_m
          << ", top: " << p.top_m << ", albedo: " << p.albedo << "}\n";
    }
  }
  if (!world.default_lighting) {
    out << "lights:\n";
    for (const Light& l : world.lights) {
      out << "  - {position: [" << l.position.x() << ", " << l.position.y() << ", "
          << l.position.z() << "], intensity: " << l.intensity << ", size: " << l.size_m << "}\n";
    }
  }
  out << "start: {position: " << v2(world.start.position_m)
      << ", heading_deg: " << world.start.heading_rad / kRadPerDeg << "}\n";
  if (!world.goals.empty()) {
    out << "goals:\n";
    for (const Goal& g : world.goals) {
      out << "  - {position: " << v2(g.position) << ", radius: " << g.radius_m << "}\n";
    }
  }
  // The timing only when it is not the default, so that worlds written before it read the same.
  const World defaults;
  out << "robot: {radius: " << world.robot_radius_m;
  if (world.robot_speed_mps != defaults.robot_speed_mps ||
      world.robot_turn_rate_rad_s != defaults.robot_turn_rate_rad_s ||
      world.stop_time_s != defaults.stop_time_s) {
    out << ", speed_mps: " << world.robot_speed_mps
        << ", turn_rate_dps: " << world.robot_turn_rate_rad_s / kRadPerDeg
        << ", stop_time_s: " << world.stop_time_s;
  }
  out << "}\n";
  out << "max_stops: " << world.max_stops << "\n";
  return out.str();
}

}  // namespace omninav::sim
