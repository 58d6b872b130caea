// A contacts file (`graspcheck quality CONTACTS.json`, docs/metrics.md) on hostile bytes. The
// target runs the quality command in-process (its JSON parse, then planner's
// QualityInputFromJson), then every wrench-space metric but the 6-D hull volume
// (--no-volume; its cost is bounded by issue 18 item 3, not by the reader).
#include "tests/fuzz/fuzz_util.h"
#include "validation/cli/command.h"

GRASPCHECK_FUZZ_TARGET(contacts) {
  using namespace graspcheck;
  const std::string path = fuzz::WriteInput("contacts.json", data, size);
  const auto& commands = cli::Commands();
  const auto quality = commands.find("quality");
  fuzz::Require(quality != commands.end(), "the quality command is not registered");
  const int code = quality->second.run({path, "--no-volume"});
  fuzz::Require(code == cli::kExitOk || code == cli::kExitUsage || code == cli::kExitInputError,
                "quality exited " + std::to_string(code) + ", not 0, 2 or 3");
  return 0;
}
