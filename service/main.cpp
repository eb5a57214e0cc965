#include <iostream>
#include <string>
#include <vector>

#include "service/cli/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return buoyplan::service::run_cli(args, std::cin, std::cout, std::cerr);
}
