// graspcheck: plan grasps analytically, then prove or disprove them in physics.
#include <cstdio>
#include <string>
#include <vector>

#include "planner/version.h"
#include "validation/cli/command.h"

namespace {
void PrintUsage() {
  std::printf("usage: graspcheck COMMAND [ARGS...]\n\ncommands:\n");
  for (const auto& [name, command] : graspcheck::cli::Commands())
    std::printf("  %-12s %s\n", name.c_str(), command.summary.c_str());
  std::printf("\n`graspcheck COMMAND --help` describes one command.\n");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "help" || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    PrintUsage();
    return argc < 2 ? graspcheck::cli::kExitUsage : graspcheck::cli::kExitOk;
  }
  if (std::string(argv[1]) == "--version") {
    std::printf("graspcheck %s\n", graspcheck::Version());
    return 0;
  }
  const auto& commands = graspcheck::cli::Commands();
  auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::fprintf(stderr, "graspcheck: error: unknown_command: unknown command '%s'\n", argv[1]);
    PrintUsage();
    return graspcheck::cli::kExitUsage;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  try {
    return it->second.run(args);
  } catch (const std::exception& e) {
    // Libraries return errors as values; reaching here is a bug, but never a crash.
    std::fprintf(stderr, "graspcheck: internal error: %s\n", e.what());
    return graspcheck::cli::kExitInternal;
  }
}
