#include "app/cli.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <iostream>

#include "common/error.h"
#include "common/text_parse.h"

namespace omninav::app {
namespace {

// A message on one line: line breaks (OpenCV's messages end with one) become spaces, trailing
// blanks go, and what it quotes is cut to kMaxErrorChars (a 1 MB number in a file made a 1 MB
// line): its start, which names the file and the field, stays.
constexpr size_t kMaxErrorChars = 500;

std::string one_line(std::string text) {
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.size() > kMaxErrorChars) {
    size_t keep = kMaxErrorChars;  // not inside a UTF-8 sequence
    while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
    const size_t cut = text.size() - keep;
    text = text.substr(0, keep) + "... (" + std::to_string(cut) + " more characters)";
  }
  return text;
}

// Every number a flag takes is checked as the files' numbers are: a FLOAT flag takes a finite
// decimal number (CLI11 alone took "nan", "inf", hex floats and '' as its default), an INT flag
// a decimal integer ('' and "0x10" too). Flags that check already (finite_number, seed_value)
// are checked twice, to the same answer.
CLI::Validator integer_value() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        long long n = 0;
        const char* begin = value.data();
        const char* end = value.data() + value.size();
        const auto [ptr, ec] = std::from_chars(begin, end, n);
        if (!value.empty() && ec == std::errc() && ptr == end) return "";
        return "expected a whole number, got '" + value + "'";
      },
      "");
}

void strict_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size() == 0) continue;  // a flag without a value
    const std::string type = option->get_type_name();
    if (type.rfind("FLOAT", 0) == 0) {
      CLI::Validator number = finite_number();
      number.name("");
      option->check(number);
    } else if (type.rfind("INT", 0) == 0) {
      option->check(integer_value());
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) strict_numbers(*sub);
}

}  // namespace

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            std::istream& in) {
  CLI::App app{
      "omninav: map and navigate textureless indoor spaces with one omnidirectional "
      "(hyperboloid-mirror) camera"};
  app.name("omninav");
  app.set_version_flag("--version", std::string("omninav ") + OMNINAV_VERSION);
  app.require_subcommand(1);
  int status = 0;
  const Streams io{out, err, in, status};
  add_run_command(app, io);
  add_eval_command(app, io);
  add_render_command(app, io);
  add_camera_command(app, io);
  add_process_command(app, io);
  add_inspect_command(app, io);
  add_calibrate_command(app, io);
  add_worlds_command(app, io);
  add_options_command(app, io);
  strict_numbers(app);

  std::vector<std::string> rev(args.rbegin(), args.rend());
  if (!rev.empty()) rev.pop_back();  // the program name
  // Name an unknown command plainly (CLI11 would only say that a subcommand is required).
  if (args.size() > 1 && !args[1].empty() && args[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == args[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      err << "omninav: error: unknown command '" << args[1] << "' (commands: " << names
          << "; see omninav --help)\n";
      return 2;
    }
  }
  return exit_status_of(
      [&] {
        try {
          app.parse(rev);
        } catch (const CLI::CallForHelp&) {
          // Help of the deepest subcommand named on the line.
          const CLI::App* shown = &app;
          for (bool deeper = true; deeper;) {
            deeper = false;
            for (const CLI::App* sub : shown->get_subcommands()) {
              shown = sub;
              deeper = true;
              break;
            }
          }
          out << shown->help();
          return 0;
        } catch (const CLI::CallForAllHelp&) {
          out << app.help("", CLI::AppFormatMode::All);
          return 0;
        } catch (const CLI::CallForVersion&) {
          out << app.version() << "\n";
          return 0;
        } catch (const CLI::ParseError& e) {
          err << "omninav: error: " << one_line(e.what()) << " (see omninav --help)\n";
          return 2;
        }
        return status;
      },
      err);
}

int exit_status_of(const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const InputError& e) {
    err << "omninav: error: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "omninav: internal error: " << one_line(e.what()) << "\n";
    return 3;
  } catch (...) {
    err << "omninav: internal error: an exception of unknown type\n";
    return 3;
  }
}

}  // namespace omninav::app

namespace omninav::app {

void apply_motion_flag(const std::string& value, MotionOptions* options) {
  const auto solver = parse_relative_pose_solver(value);
  if (!solver) {
    throw InputError("--motion: expected auto, planar or 8point, got '" + value + "'");
  }
  set_motion_solver(*solver, options);
}

std::vector<Setting> SettingsFlags::settings() const {
  std::vector<Setting> all;
  if (!options_file.empty()) all = read_options_file(options_file);
  for (const std::string& s : set) all.push_back(parse_setting(s, "--set"));
  return all;
}

void add_settings_flags(CLI::App* cmd, SettingsFlags* flags) {
  cmd->add_option("--options", flags->options_file,
                  "Options file (YAML: option names as keys, nested or dotted; `omninav options "
                  "--yaml` writes one with every default)");
  cmd->add_option("--set", flags->set,
                  "NAME=VALUE: set one option (repeatable; after --options; `omninav options` "
                  "lists every name)")
      ->take_all();
}

Method method_flag(const std::string& value) {
  const auto method = parse_method(value);
  if (!method) throw InputError("--method: expected full or seeds, got '" + value + "'");
  return *method;
}

void rethrow_naming_flag(const InputError& e, std::initializer_list<FlagOf> flags) {
  for (const FlagOf& f : flags) {
    const bool options_field = *f.source != '\0';
    if (e.field() != f.field || (options_field && e.file() != f.source)) continue;
    throw_input_error(options_field ? "" : e.file(), options_field ? 0 : e.line(), f.flag,
                      e.problem());
  }
  throw;  // the error being handled, unchanged
}

void make_out_directory(OutputBatch& batch, const std::string& dir, const char* flag) {
  try {
    batch.make_directories(dir);
  } catch (const InputError&) {
    throw InputError(std::string(flag) + ": cannot create directory '" + dir + "'");
  }
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        return parse_numbers(value, 1) ? ""
                                       : "expected a finite decimal number, got '" + value + "'";
      },
      "NUMBER");
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        uint64_t seed = 0;
        const char* end = value.data() + value.size();
        // from_chars takes decimal digits only (no sign, blank or prefix) and reports overflow.
        const auto [ptr, ec] = std::from_chars(value.data(), end, seed);
        if (!value.empty() && ec == std::errc() && ptr == end) return "";
        return "expected a seed from 0 to " + std::to_string(UINT64_MAX) + ", got '" + value + "'";
      },
      "UINT64");
}

}  // namespace omninav::app
