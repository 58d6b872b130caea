// graspcheck gripper NAME|PROFILE [--json]: loads a gripper (bundled name or profile path)
// and prints its links, joints, limits, profile and the loader's warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/gripper_init.h"
#include "planner/gripper_opening.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {
namespace {

const char* JointTypeName(GripperJoint::Type t) {
  switch (t) {
    case GripperJoint::Type::kFixed: return "fixed";
    case GripperJoint::Type::kRevolute: return "revolute";
    case GripperJoint::Type::kContinuous: return "continuous";
    case GripperJoint::Type::kPrismatic: return "prismatic";
  }
  return "unknown";
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// graspcheck gripper init URDF: a skeleton profile guessed from the URDF (planner/gripper_init.h).
int RunGripperInit(const std::vector<std::string>& argv) {
  std::string urdf, out, name;
  bool force = false, yes = false;
  Parser p("gripper init", "Writes a skeleton gripper profile guessed from a URDF as it ships: palm link, finger joints,\n"
                           "close directions, pads, approach and closing axes, opening and grip force. Each guess is\n"
                           "printed with its reason; check them (graspcheck render gripper PROFILE --axes) before use.");
  p.Positional("URDF", &urdf, "the gripper's URDF");
  p.Text("--out", &out, "profile to write [default NAME.profile.json in the working folder]", "PATH");
  p.Text("--name", &name, "the profile's name [default the URDF's robot name]", "NAME");
  p.Flag("--force", &force, "replace an existing profile");
  p.Flag("--yes,-y", &yes, "write without asking (asked only on a terminal)");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  const std::string dir = out.empty() ? "." : std::filesystem::path(out).parent_path().string();
  auto guess = GuessGripperProfile(urdf, dir.empty() ? "." : dir, name);
  if (!guess) return Fail(guess.error());
  if (out.empty()) out = guess->profile["name"].get<std::string>() + ".profile.json";
  for (const auto& n : guess->notes) std::printf("  %s\n", n.c_str());
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !force)
    return Fail(kExitUsage, "gripper init: " + out + " exists; pass --force to replace it");
  if (!yes && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO)) {
    std::printf("write %s? [y/N] ", out.c_str());
    std::fflush(stdout);
    char answer[16] = {0};
    if (!std::fgets(answer, sizeof answer, stdin) || (answer[0] != 'y' && answer[0] != 'Y')) {
      std::printf("nothing written\n");
      return kExitOk;
    }
  }
  if (auto s = WriteFileAtomic(out, guess->profile.dump(2) + "\n"); !s) return Fail(kExitIoError, s.error().ToString());
  std::printf("wrote %s; check it: graspcheck render gripper %s --axes --out gripper.png\n", out.c_str(), out.c_str());
  return kExitOk;
}

int RunGripper(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "init") return RunGripperInit({argv.begin() + 1, argv.end()});
  std::string name;
  bool json = false;
  Parser p("gripper", "Loads a gripper (bundled: parallel_jaw, three_contact, franka_hand) and prints its model:\n"
                      "links, joints, limits, profile, opening and the loader's warnings.\n"
                      "graspcheck gripper init URDF writes a skeleton profile for a URDF (gripper init --help).");
  p.Positional("GRIPPER", &name, "bundled gripper name or profile path");
  p.Flag("--json", &json, "print JSON");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  auto model = LoadGripper(name);
  if (!model.ok()) return Fail(model.error());
  const GripperModel& m = *model;
  const GripperConfiguration open = OpenConfiguration(m), closed = ClosedConfiguration(m);
  nlohmann::ordered_json out;
  out["name"] = m.profile.name;
  out["urdf"] = m.profile.urdf_path;
  out["palm_link"] = m.profile.palm_link;
  out["root_link"] = m.links[m.root_link].name;
  out["approach_axis"] = Vec(m.profile.approach_G);
  out["closing_axis"] = Vec(m.profile.closing_G);
  out["max_grip_force"] = m.profile.max_grip_force;
  out["friction"] = m.profile.friction;
  out["pregrasp_distance"] = m.profile.pregrasp_distance;
  out["max_opening"] = m.profile.max_opening;
  out["opening_open"] = PadOpening(m, open);
  out["opening_closed"] = PadOpening(m, closed);
  double total_mass = 0;
  for (const GripperLink& l : m.links) {
    size_t triangles = 0;
    for (const auto& g : l.collisions) triangles += g.mesh_Geo.num_triangles();
    out["links"].push_back({{"name", l.name}, {"mass", l.mass}, {"com", Vec(l.p_LLcm_L)},
                            {"inertial_from_urdf", l.inertial_from_urdf}, {"collisions", l.collisions.size()},
                            {"collision_triangles", triangles}, {"visuals", l.visuals.size()}});
    total_mass += l.mass;
  }
  out["total_mass"] = total_mass;
  for (const GripperJoint& j : m.joints) {
    nlohmann::ordered_json jj = {{"name", j.name}, {"type", JointTypeName(j.type)},
                                 {"parent", m.links[j.parent_link].name}, {"child", m.links[j.child_link].name}};
    if (j.type != GripperJoint::Type::kFixed) {
      jj["axis"] = Vec(j.axis_J);
      if (j.type != GripperJoint::Type::kContinuous) jj["limits"] = {j.lower, j.upper};
      jj["effort"] = j.effort;
      jj["velocity"] = j.velocity;
    }
    if (j.mimic_of >= 0) jj["mimic"] = {{"joint", m.joints[j.mimic_of].name}, {"multiplier", j.mimic_multiplier}, {"offset", j.mimic_offset}};
    out["joints"].push_back(jj);
  }
  for (const FingerSpec& f : m.profile.fingers)
    out["fingers"].push_back({{"joint", f.joint}, {"close_direction", f.close_sign}, {"pad_links", f.pad_links}});
  out["warnings"] = m.warnings;
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("gripper %s (%s)\n  palm %s, %zu links, %zu joints, %.3f kg\n", m.profile.name.c_str(),
              m.profile.urdf_path.c_str(), m.profile.palm_link.c_str(), m.links.size(), m.joints.size(), total_mass);
  std::printf("  opening %.4f m open, %.4f m closed; %g N per finger, mu %g\n", PadOpening(m, open), PadOpening(m, closed),
              m.profile.max_grip_force, m.profile.friction);
  for (const GripperJoint& j : m.joints) {
    std::printf("  joint %-22s %-10s %s -> %s", j.name.c_str(), JointTypeName(j.type), m.links[j.parent_link].name.c_str(),
                m.links[j.child_link].name.c_str());
    if (j.type == GripperJoint::Type::kPrismatic || j.type == GripperJoint::Type::kRevolute)
      std::printf("  [%g, %g] effort %g", j.lower, j.upper, j.effort);
    if (j.mimic_of >= 0) std::printf("  mimics %s", m.joints[j.mimic_of].name.c_str());
    std::printf("\n");
  }
  for (const std::string& w : m.warnings) std::printf("  warning: %s\n", w.c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("gripper", "load a gripper (bundled name or profile) and print its model", RunGripper);

}  // namespace graspcheck::cli
