#include <CLI/CLI.hpp>
#include <sstream>

#include "app/cli.h"
#include "common/options.h"
#include "navigator/method.h"
#include "navigator/navigator.h"

namespace omninav::app {
namespace {

struct OptionsArgs {
  std::string method = "full";
  bool yaml = false;
  std::string only;  // a name prefix
};

// The options as an options file: nested maps, each option's doc a comment above it.
std::string options_yaml(const OptionTable& table, const std::string& header) {
  std::ostringstream out;
  out << header;
  std::vector<std::string> open;  // the nested maps the last option was in
  for (const OptionEntry& e : table.entries()) {
    std::vector<std::string> parts;
    std::istringstream in(e.name);
    for (std::string p; std::getline(in, p, '.');) parts.push_back(p);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (size_t k = common; k + 1 < parts.size(); ++k) {
      out << std::string(2 * k, ' ') << parts[k] << ":\n";
      open.push_back(parts[k]);
    }
    const std::string indent(2 * (parts.size() - 1), ' ');
    out << indent << "# " << e.doc;
    if (const std::string b = e.bounds.text(); !b.empty()) out << " [" << b << "]";
    out << "\n" << indent << parts.back() << ": ";
    const std::string value = value_text(e.ref);
    const bool list = std::holds_alternative<std::vector<double>*>(e.ref) ||
                      std::holds_alternative<std::vector<std::string>*>(e.ref);
    out << (list ? "[" + value + "]" : value) << "\n";
  }
  return out.str();
}

void run_options(const OptionsArgs& args, const Streams& io) {
  NavigatorOptions options;
  apply_method(method_flag(args.method), &options);
  const OptionTable all = option_table(&options);
  OptionTable shown;
  for (const OptionEntry& e : all.entries()) {
    if (e.name.rfind(args.only, 0) == 0) shown.add_entry(e);
  }
  if (shown.entries().empty())
    throw InputError("--only: no option's name begins with '" + args.only + "'");
  if (args.yaml) {
    io.out << options_yaml(shown, "# omninav options (--method " + args.method +
                                      "): an options file for --options, every value its "
                                      "default; delete what you do not change\n");
  } else {
    io.out << options_listing(shown);
  }
}

}  // namespace

void add_options_command(CLI::App& app, const Streams& io) {
  auto args = std::make_shared<OptionsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "options",
      "List every option (name, type, default, bounds, doc) that --set and --options take");
  cmd->add_option("--method", args->method, kMethodFlagHelp)->capture_default_str();
  cmd->add_flag("--yaml", args->yaml, "Write them as an options file (YAML) instead");
  cmd->add_option("--only", args->only, "Only the options whose names begin with this");
  cmd->callback([args, &io]() { run_options(*args, io); });
}

}  // namespace omninav::app
