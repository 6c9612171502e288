#pragma once

#include <functional>
#include <initializer_list>
#include <iosfwd>
#include <string>
#include <vector>

#include "common/atomic_write.h"
#include "common/error.h"
#include "common/options.h"
#include "motion/leg_motion.h"
#include "navigator/method.h"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace omninav::app {

// Runs the omninav command line. Exit status: 0 success; 2 bad input (unknown option, missing or
// malformed file, impossible parameter) with a one-line "omninav: error: ..." on `err`; 1 when a
// command ran but its outcome is a failure (a run that did not reach its goal); 3 a programming
// error (exit_status_of).
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
            std::istream& in);

// Runs `body` and returns its status, or what it threw as a status with one line on `err`: an
// InputError (bad input) 2, "omninav: error: ..."; anything else (a violated invariant inside the
// library: std::logic_error, a failed OpenCV assertion, ...) 3, "omninav: internal error: ...".
int exit_status_of(const std::function<int()>& body, std::ostream& err);

// Subcommand registration; each returns after adding its options and callback to `app`.
struct Streams {
  std::ostream& out;
  std::ostream& err;
  std::istream& in;
  int& status;  // a command's own exit status when it ran (0 unless it sets one)
};
void add_render_command(CLI::App& app, const Streams& io);
void add_camera_command(CLI::App& app, const Streams& io);
void add_worlds_command(CLI::App& app, const Streams& io);
void add_process_command(CLI::App& app, const Streams& io);
void add_run_command(CLI::App& app, const Streams& io);
void add_eval_command(CLI::App& app, const Streams& io);
void add_inspect_command(CLI::App& app, const Streams& io);
void add_calibrate_command(CLI::App& app, const Streams& io);
void add_options_command(CLI::App& app, const Streams& io);

// `--options FILE.yaml` and `--set NAME=VALUE` (repeatable) of run, eval and process: the
// user's settings of the declared options (common/options.h; `omninav options` lists them),
// applied after the method's preset and the other flags, the file's before --set's.
struct SettingsFlags {
  std::string options_file;
  std::vector<std::string> set;
  std::vector<Setting> settings() const;  // reads the file (InputError naming it)
};
void add_settings_flags(CLI::App* cmd, SettingsFlags* flags);

// `--motion NAME` (process, run, eval) applied to motion options: auto or planar (the solver,
// with the floor prior in bundle adjustment) or 8point (the papers' path: the 8-point and
// adjustment on the rays alone). InputError naming the flag for anything else.
void apply_motion_flag(const std::string& value, MotionOptions* options);
// The decision's search range a flag may give (--range-m of run and eval), metres: from a tenth
// of a metre to the world's span (sim/world.h's kMaxWorldSpanM).
inline constexpr double kMinRangeM = 0.1;
inline constexpr double kMaxRangeM = 1000.0;

inline constexpr const char* kMotionFlagHelp =
    "Motion estimation: auto (planar 2-point hypotheses, 8-point refit with enough inliers, floor "
    "prior), planar (planar 2-point, floor prior) or 8point (the papers' path)";

// `--method NAME` (run, eval): full or seeds (navigator/method.h). InputError naming the flag for
// anything else.
Method method_flag(const std::string& value);
inline constexpr const char* kMethodFlagHelp =
    "full (every extension to the papers) or seeds (the papers' pipeline alone; a goal still "
    "applies)";
// --motion where a method chooses the default.
inline constexpr const char* kMotionFlagMethodHelp =
    "Motion estimation: auto, planar or 8point (as `process --motion`); default: the method's "
    "(auto for full, 8point for seeds)";

// The library names its own inputs, the CLI its flags: which flag sets a library field. `source`
// is the library's name for the options holding the field ("eval options", "board"), dropped
// from the message since the flag says it all; or "" for a field of any file, whose name (the
// user's path) stays.
struct FlagOf {
  const char* source;
  const char* field;
  const char* flag;
};

// Rethrows the InputError being handled naming the flag of its field, if `flags` has it, e.g.
// "leg: images folder: not a directory" -> "leg: --images: not a directory"; as it is otherwise.
// Only for use inside a catch block (naming_flags).
[[noreturn]] void rethrow_naming_flag(const InputError& e, std::initializer_list<FlagOf> flags);

// Runs a command's body, its InputErrors naming the command's flags.
template <typename Body>
auto naming_flags(std::initializer_list<FlagOf> flags, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const InputError& e) {
    rethrow_naming_flag(e, flags);
  }
}

// `batch.make_directories(dir)` for a command's output flag: InputError "<flag>: cannot create
// directory '<dir>'". The batch removes it again unless the command's outputs are committed.
void make_out_directory(OutputBatch& batch, const std::string& dir, const char* flag);

// Strict flag values. CLI11's own conversions accept "nan", "inf" and hex floats for doubles and
// wrap "-1" to 2^64 - 1 for unsigned types; these validators (option->check(...)) refuse them:
// a finite decimal number, and a seed of decimal digits within 64 bits.
CLI::Validator finite_number();
CLI::Validator seed_value();

}  // namespace omninav::app
