#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "app/cli.h"
#include "camera/calibration.h"
#include "common/atomic_write.h"
#include "common/error.h"
#include "common/text_parse.h"
#include "sim/world_generator.h"
#include "sim/world_io.h"

namespace omninav::app {
namespace {

struct GenerateArgs {
  int count = 10;
  std::uint64_t seed = 0;
  std::string out;
  double clutter = 0.0;
  int people = 0;
  bool no_wall_features = false;
  double building_m = 0.0;
};

std::string kind_label(const sim::GeneratedWorld& g) {
  if (g.kind != sim::CorridorKind::kLTurn) return std::string(sim::corridor_kind_name(g.kind));
  return g.turns_left ? "L (left)" : "L (right)";
}

std::string joined(const std::vector<double>& values, const char* separator) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  for (size_t i = 0; i < values.size(); ++i) s << (i ? separator : "") << values[i];
  return s.str();
}

// Writes worlds 0..count-1 of the seed as DIR/<name>.yaml, one line per world on `out`.
void run_generate(const GenerateArgs& args, const Streams& io) {
  constexpr int kMaxCount = 10000;
  if (args.count < 1 || args.count > kMaxCount) {
    throw InputError("worlds generate: --count: must be in [1, " + std::to_string(kMaxCount) +
                     "] (got " + std::to_string(args.count) + ")");
  }
  if (args.building_m != 0.0 && !(args.building_m >= 25.0 && args.building_m <= 2000.0)) {
    throw InputError("worlds generate: --building: must be in [25, 2000] m (got " +
                     std::to_string(args.building_m) + ")");
  }
  if (args.out.empty()) throw InputError("worlds generate: --out DIR is required");
  const std::filesystem::path dir(args.out);
  OutputBatch outputs;  // every world or none, in a directory made for them or there before
  make_out_directory(outputs, args.out, "worlds generate: --out");
  if (!(args.clutter >= 0.0 && args.clutter <= 20.0)) {
    throw InputError("worlds generate: --clutter: must be in [0, 20] obstacles per 10 m (got " +
                     std::to_string(args.clutter) + ")");
  }
  if (args.people < 0 || args.people > static_cast<int>(sim::kMaxPeople)) {
    throw InputError("worlds generate: --people: must be in [0, " +
                     std::to_string(sim::kMaxPeople) + "] (got " + std::to_string(args.people) +
                     ")");
  }
  sim::WorldGeneratorOptions options;
  options.building_length_m = args.building_m;
  options.clutter_per_10m = args.clutter;
  options.people = args.people;
  options.wall_features = !args.no_wall_features;
  // Named on every file's first line when not the default, so a file says how it was made.
  std::ostringstream extra_flags;
  if (args.clutter > 0.0) extra_flags << " --clutter " << args.clutter;
  if (args.people > 0) extra_flags << " --people " << args.people;
  if (args.no_wall_features) extra_flags << " --no-wall-features";
  if (args.building_m > 0.0) extra_flags << " --building " << args.building_m;
  std::map<std::string, int> kinds;
  int with_boxes = 0;
  double shortest = 0.0, longest = 0.0, sum = 0.0;
  for (int i = 0; i < args.count; ++i) {
    const sim::GeneratedWorld g = sim::generate_world(i, args.seed, options);
    std::ostringstream header;
    header << std::fixed << std::setprecision(2) << "# omninav worlds generate --seed " << args.seed
           << extra_flags.str() << ": world " << i << ", " << kind_label(g) << ", legs "
           << joined(g.leg_lengths_m, " + ") << " m, widths " << joined(g.widths_m, " / ")
           << " m, shortest free path " << g.shortest_path_m << " m\n";
    outputs.add_text(dir / safe_file_name(g.world.name + ".yaml"),
                     header.str() + sim::world_to_yaml(g.world));
    std::ostringstream line;  // formatted apart, so that io.out keeps its flags
    line << std::left << std::setw(12) << g.world.name << std::setw(11) << kind_label(g)
         << std::setw(17) << ("length " + joined({g.length_m}, "") + " m") << std::setw(20)
         << ("widths " + joined(g.widths_m, "/") + " m ") << "boxes " << g.world.boxes.size();
    if (args.clutter > 0.0) {
      line << "  cylinders " << g.world.cylinders.size() << "  tables " << g.world.tables.size();
    }
    if (args.people > 0) line << "  people " << g.world.people.size();
    if (g.kind == sim::CorridorKind::kBuilding) {
      line << "  junctions " << g.junctions << "  rooms " << g.rooms << "  walls "
           << g.world.walls.size();
    }
    line << "  shortest free path " << joined({g.shortest_path_m}, "") << " m\n";
    io.out << line.str();
    ++kinds[std::string(sim::corridor_kind_name(g.kind))];
    with_boxes += !g.world.boxes.empty();
    shortest = i == 0 ? g.shortest_path_m : std::min(shortest, g.shortest_path_m);
    longest = std::max(longest, g.shortest_path_m);
    sum += g.shortest_path_m;
  }
  outputs.commit();
  io.out << "wrote " << args.count << " worlds to " << args.out << " (seed " << args.seed << "): "
         << (args.building_m > 0.0
                 ? std::to_string(kinds["building"]) + " building"
                 : std::to_string(kinds["straight"]) + " straight, " + std::to_string(kinds["L"]) +
                       " L, " + std::to_string(kinds["T"]) + " T")
         << "; " << with_boxes << " with boxes; shortest free paths " << joined({shortest}, "")
         << "-" << joined({longest}, "") << " m, mean " << joined({sum / args.count}, "") << " m\n";
}

}  // namespace

void add_worlds_command(CLI::App& app, const Streams& io) {
  CLI::App* cmd = app.add_subcommand(
      "worlds",
      "Worlds: list and show the built-in ones, check a world file, generate random ones");
  cmd->require_subcommand(1);

  cmd->add_subcommand("list", "List the built-in worlds")->callback([&io]() {
    for (const std::string& name : sim::builtin_world_names()) io.out << name << "\n";
  });

  auto show_name = std::make_shared<std::string>();
  CLI::App* show = cmd->add_subcommand("show", "Print a built-in world's YAML");
  show->add_option("name", *show_name, "Built-in world name")->required();
  show->callback([show_name, &io]() {
    const std::string text = sim::builtin_world_text(*show_name);
    if (text.empty()) throw InputError("worlds show: no built-in world named '" + *show_name + "'");
    io.out << text;
  });

  auto check_name = std::make_shared<std::string>();
  CLI::App* check = cmd->add_subcommand("check", "Validate a world file (exit 2 with the error)");
  check->add_option("world", *check_name, "World YAML file or built-in name")->required();
  check->callback([check_name, &io]() {
    const sim::World world = sim::load_world(*check_name);
    std::ostringstream objects;  // listed when present, so plain worlds read as before
    if (!world.cylinders.empty()) objects << world.cylinders.size() << " cylinders, ";
    if (!world.tables.empty()) objects << world.tables.size() << " tables, ";
    if (!world.people.empty()) objects << world.people.size() << " people, ";
    io.out << world.source << ": ok (" << world.walls.size() << " walls, " << world.boxes.size()
           << " boxes, " << objects.str() << world.panels.size() << " panels, "
           << world.lights.size() << (world.default_lighting ? " default" : "") << " lights)\n";
  });

  auto gen = std::make_shared<GenerateArgs>();
  CLI::App* generate = cmd->add_subcommand(
      "generate", "Write random corridor worlds (straight, L turn, T junction) as DIR/<name>.yaml");
  generate->add_option("--count", gen->count, "Number of worlds")->capture_default_str();
  generate->add_option("--seed", gen->seed, "Seed; world i of a seed is always the same")
      ->check(seed_value())
      ->capture_default_str();
  // --out is checked in run_generate (as render does), so a mistyped option is reported as such.
  generate->add_option("--out", gen->out, "Output directory (created if missing)");
  generate
      ->add_option("--clutter", gen->clutter,
                   "Obstacles per 10 m of corridor: pillars, bins, tables, chairs (a free path "
                   "to a goal is kept)")
      ->capture_default_str();
  generate->add_option("--people", gen->people, "People per world walking across the corridor")
      ->capture_default_str();
  generate->add_flag("--no-wall-features", gen->no_wall_features,
                     "No doors, posters or baseboards: plain walls");
  generate
      ->add_option("--building", gen->building_m,
                   "Building floors instead of corridors: a main corridor of about this many "
                   "metres in parallel runs, with cross passages, side corridors and rooms")
      ->capture_default_str();
  generate->callback([gen, &io]() { run_generate(*gen, io); });
}

}  // namespace omninav::app
