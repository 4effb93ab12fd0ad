// allanite-cli: the headless face of Allanite. Subcommands live in cmd_*.cpp.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>

#include "cli_common.hpp"

using namespace allanite::cli;

namespace {

void printHelp() {
  std::cout << "allanite-cli " ALLANITE_VERSION " - Allan-variance analysis of inertial sensors\n\n"
               "usage: allanite-cli COMMAND [options] FILE...\n\ncommands:\n";
  auto list = commands();
  std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return std::strcmp(a->name, b->name) < 0; });
  for (const auto* c : list) std::cout << "  " << c->name << std::string(16 - std::min<size_t>(15, std::strlen(c->name)), ' ') << c->summary << '\n';
  std::cout << "\n'allanite-cli COMMAND --help' describes a command's options.\n"
               "exit codes: 0 ok, 1 usage, 2 input error, 3 computation error, 4 cancelled\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
      printHelp();
      return argc < 2 ? kExitUsage : kExitOk;
    }
    if (std::strcmp(argv[1], "--version") == 0) {
      std::cout << "allanite-cli " ALLANITE_VERSION "\n";
      return kExitOk;
    }
    for (const auto* c : commands()) {
      if (std::strcmp(c->name, argv[1]) == 0) {
        Args args(std::vector<std::string>(argv + 2, argv + argc));
        return c->fn(args);
      }
    }
    printUsageError(std::string("unknown command '") + argv[1] + "'");
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "allanite: error: out of memory\n";
    return kExitComputation;
  } catch (const std::exception& e) {
    std::cerr << "allanite: error: internal: " << e.what() << '\n';
    return kExitComputation;
  }
}
