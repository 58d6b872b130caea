// A suite file (JSON, docs/suite.md: objects, grippers, protocols, planner and sim settings) on
// hostile bytes, read through LoadSuite, then expanded into its units as `run` does. Written in
// work/, so "../objects/box.obj" is the bundled box.
#include "planner/gripper.h"
#include "tests/fuzz/fuzz_util.h"
#include "validation/suite.h"

GRASPCHECK_FUZZ_TARGET(suite) {
  using namespace graspcheck;
  const Expected<Suite> suite = LoadSuite(fuzz::WriteInput("input.json", data, size), AssetDirectory());
  if (!suite) {
    fuzz::RequireNamedError(suite.error(), "LoadSuite");
    return 0;
  }
  (void)SuiteUnits(*suite);
  (void)ToJson(*suite).dump();
  return 0;
}
