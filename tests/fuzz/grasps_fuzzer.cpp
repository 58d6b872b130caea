// Grasp files on hostile bytes: a graspcheck grasps.json (ReadGraspFile) and other planners'
// grasps (ReadExternalGrasps, JSON or CSV; docs/grasps_format.md). An even first byte makes the
// rest a .json file, read by both readers; an odd one a .csv file.
#include "planner/grasp_io.h"
#include "tests/fuzz/fuzz_util.h"

GRASPCHECK_FUZZ_TARGET(grasps) {
  using namespace graspcheck;
  if (size < 1) return 0;
  const bool json = data[0] % 2 == 0;
  const std::string path = fuzz::WriteInput(json ? "input.json" : "input.csv", data + 1, size - 1);
  if (json) {
    const Expected<GraspFile> file = ReadGraspFile(path);
    if (!file) fuzz::RequireNamedError(file.error(), "ReadGraspFile");
  }
  const Expected<std::vector<GraspCandidate>> external = ReadExternalGrasps(path);
  if (!external) fuzz::RequireNamedError(external.error(), "ReadExternalGrasps");
  return 0;
}
