// A gripper profile (JSON, docs/gripper_profile.md) on hostile bytes, read through LoadGripper.
// The profile is written next to links to the bundled URDFs (work/parallel_jaw.urdf,
// work/three_contact.urdf), so a mutated bundled profile still finds its URDF.
#include "tests/fuzz/gripper_check.h"

GRASPCHECK_FUZZ_TARGET(profile) {
  using namespace graspcheck;
  static const bool linked = [] {
    fuzz::LinkIntoWork("grippers/parallel_jaw.urdf");
    fuzz::LinkIntoWork("grippers/three_contact.urdf");
    return true;
  }();
  (void)linked;
  fuzz::CheckGripper(LoadGripper(fuzz::WriteInput("input.profile.json", data, size)));
  return 0;
}
