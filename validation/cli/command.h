// Subcommand registry of the graspcheck tool: each cmd_*.cpp registers itself with
// GRASPCHECK_COMMAND; main.cpp dispatches. Flags are parsed by cli/parse.h.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "planner/error.h"

namespace graspcheck::cli {

using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string name;
  std::string summary;  // one line, shown by `graspcheck help`
  CommandFn run;
};

bool RegisterCommand(const Command& command);
const std::map<std::string, Command>& Commands();

#define GRASPCHECK_COMMAND(NAME, SUMMARY, FN) \
  static const bool graspcheck_registered_##FN = ::graspcheck::cli::RegisterCommand({NAME, SUMMARY, FN})

// Exit codes shared by every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;     // the command ran and found a failure (e.g. a regression)
constexpr int kExitUsage = 2;       // bad command line
constexpr int kExitInputError = 3;  // bad input file (mesh, URDF, scene, JSON)
constexpr int kExitIoError = 4;     // cannot write output
constexpr int kExitInternal = 70;   // a bug reached the top (never a crash)

// Prints "graspcheck: error: <message>" to stderr and returns `code`.
int Fail(int code, const std::string& message);
// The same for a library error, with the exit code of its code (ExitCodeFor, docs/errors.md);
// `context` (e.g. a path) prefixes the message.
int Fail(const Error& error, const std::string& context = "");

}  // namespace graspcheck::cli
