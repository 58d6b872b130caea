#include "validation/cli/command.h"

#include <cstdio>

namespace graspcheck::cli {
namespace {
std::map<std::string, Command>& Registry() {
  static std::map<std::string, Command> registry;
  return registry;
}
}  // namespace

bool RegisterCommand(const Command& command) {
  Registry()[command.name] = command;
  return true;
}

const std::map<std::string, Command>& Commands() { return Registry(); }

int Fail(int code, const std::string& message) {
  std::fprintf(stderr, "graspcheck: error: %s\n", message.c_str());
  return code;
}

int Fail(const Error& error, const std::string& context) {
  return Fail(ExitCodeFor(error.code), (context.empty() ? "" : context + ": ") + error.ToString());
}

}  // namespace graspcheck::cli
