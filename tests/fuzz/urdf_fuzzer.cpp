// A gripper's URDF on hostile bytes, read through LoadGripper (urdfdom, then graspcheck's model
// building: kinematic tree, mimic joints, primitive tessellation, mesh references). The first
// byte chooses which bundled profile (parallel_jaw, three_contact) points at the URDF, so that
// mutations of a bundled URDF get past the profile's joint and link names; the rest is the URDF.
#include <fstream>
#include <iterator>
#include <string>

#include "tests/fuzz/gripper_check.h"

namespace {

// The bundled profile, pointing at work/input.urdf instead of its own URDF; written once.
std::string ProfileFor(const std::string& gripper) {
  using namespace graspcheck;
  std::ifstream in(AssetDirectory() + "/grippers/" + gripper + ".profile.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "\"" + gripper + ".urdf\"";
  const size_t at = text.find(from);
  fuzz::Require(at != std::string::npos, "bundled profile " + gripper + " does not name " + from);
  text.replace(at, from.size(), "\"input.urdf\"");
  return fuzz::WriteInput(gripper + ".profile.json", text);
}

}  // namespace

GRASPCHECK_FUZZ_TARGET(urdf) {
  using namespace graspcheck;
  if (size < 1) return 0;
  static const std::string profiles[] = {ProfileFor("parallel_jaw"), ProfileFor("three_contact")};
  const std::string& profile = profiles[data[0] % 2];
  fuzz::WriteInput("input.urdf", data + 1, size - 1);
  fuzz::CheckGripper(LoadGripper(profile));
  return 0;
}
