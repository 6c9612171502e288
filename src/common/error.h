#pragma once

#include <stdexcept>
#include <string>

namespace omninav {

// Bad user input: a missing or unreadable file, malformed YAML, an unknown or missing key, an
// impossible parameter. The message is one line and names the file and field (and the line when
// known), e.g. "calib.yaml:4: mirror.a: must be > 0 (got -0.03)". The CLI prints it and exits 2.
// Geometric failure is never an InputError: it is a return value of the algorithm.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Formats "<file>:<line>: <field>: <problem>"; line <= 0 omits the line, an empty file or field
// omits it.
std::string input_error_message(const std::string& file, int line, const std::string& field,
                                const std::string& problem);

[[noreturn]] void throw_input_error(const std::string& file, int line, const std::string& field,
                                    const std::string& problem);

}  // namespace omninav
