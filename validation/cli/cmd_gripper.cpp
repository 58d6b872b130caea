// graspcheck gripper NAME|PROFILE [--json]: loads a gripper (bundled name or profile path)
// and prints its links, joints, limits, profile and the loader's warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "planner/gripper.h"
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

int RunGripper(const std::vector<std::string>& argv) {
  std::string name;
  bool json = false;
  Parser p("gripper", "Loads a gripper (bundled: parallel_jaw, three_contact, franka_hand) and prints its model:\n"
                      "links, joints, limits, profile, opening and the loader's warnings.");
  p.Positional("GRIPPER", &name, "bundled gripper name or profile path");
  p.Flag("--json", &json, "print JSON");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  auto model = LoadGripper(name);
  if (!model.ok()) return Fail(kExitInputError, model.error().ToString());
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
