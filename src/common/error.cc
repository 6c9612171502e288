#include "common/error.h"

#include <sstream>

namespace omninav {

std::string input_error_message(const std::string& file, int line, const std::string& field,
                                const std::string& problem) {
  std::ostringstream out;
  if (!file.empty()) {  // a command-line value has no file
    out << file;
    if (line > 0) out << ':' << line;
    out << ": ";
  }
  if (!field.empty()) out << field << ": ";
  out << problem;
  std::string msg = out.str();
  // Keep it one line whatever the problem text contains.
  for (char& ch : msg) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return msg;
}

InputError::InputError(const std::string& file, int line, const std::string& field,
                       const std::string& problem)
    : std::runtime_error(input_error_message(file, line, field, problem)),
      file_(file),
      line_(line),
      field_(field),
      problem_(problem) {}

void throw_input_error(const std::string& file, int line, const std::string& field,
                       const std::string& problem) {
  throw InputError(file, line, field, problem);
}

void expect_checked(bool holds, const char* function, const char* field) {
  if (!holds) {
    throw std::invalid_argument(std::string(function) + ": unchecked options: " + field);
  }
}

std::string quantity(double v, const char* unit) {
  std::ostringstream out;
  out << v << (*unit ? " " : "") << unit;
  return out.str();
}

}  // namespace omninav
