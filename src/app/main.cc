#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "common/atomic_write.h"

int main(int argc, char** argv) {
  // Interrupted (Ctrl-C, kill), a command leaves no temporary and no directory it made.
  omninav::remove_outputs_on_signals();
  std::vector<std::string> args(argv, argv + argc);
  return omninav::app::run_cli(args, std::cout, std::cerr, std::cin);
}
