#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "camera/calibration.h"
#include "common/error.h"
#include "sim/world_io.h"

namespace omninav::app {

void add_worlds_command(CLI::App& app, const Streams& io) {
  CLI::App* cmd = app.add_subcommand("worlds", "Built-in worlds: list, show, check");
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
    io.out << world.source << ": ok (" << world.walls.size() << " walls, " << world.boxes.size()
           << " boxes, " << world.panels.size() << " panels, " << world.lights.size()
           << (world.default_lighting ? " default" : "") << " lights)\n";
  });
}

}  // namespace omninav::app
