#pragma once

#include <stdexcept>
#include <string>

namespace omninav {

// Bad user input: a missing or unreadable file, malformed YAML, an unknown or missing key, an
// impossible parameter. The message is one line and names the file and field (and the line when
// known), e.g. "calib.yaml:4: mirror.a: must be > 0 (got -0.03)". The CLI prints it and exits 2.
// Geometric failure is never an InputError: it is a return value of the algorithm.
//
// The library names its own inputs (a file, an options struct, a field such as "images folder");
// the CLI, which knows its flags, may rethrow an error about one of them naming the flag instead
// (app/cli.h, naming_flags), from the parts kept here.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // a message given whole: its parts are empty
  // "<file>:<line>: <field>: <problem>" as input_error_message formats it.
  InputError(const std::string& file, int line, const std::string& field,
             const std::string& problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string field_;
  std::string problem_;
};

// `v` and its unit, as a message quotes a limit or a value: "0.25 m", "5e+12 shadow tests"
// (six significant digits); no unit: the number alone.
std::string quantity(double v, const char* unit);

// Formats "<file>:<line>: <field>: <problem>"; line <= 0 omits the line, an empty file or field
// omits it.
std::string input_error_message(const std::string& file, int line, const std::string& field,
                                const std::string& problem);

[[noreturn]] void throw_input_error(const std::string& file, int line, const std::string& field,
                                    const std::string& problem);

// Options are checked once, where they enter (a CLI command, the Navigator, an evaluation), by
// their check(), which throws InputError naming the field. A library function that takes them
// expects checked options and guards only the values that would crash it or let a wrong answer
// pass as ok: such a value is the caller's bug, not bad input. Throws std::invalid_argument
// "<function>: unchecked options: <field>" (the CLI's exit status 3) unless `holds`.
void expect_checked(bool holds, const char* function, const char* field);

}  // namespace omninav
