#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  return omninav::app::run_cli(args, std::cout, std::cerr, std::cin);
}
