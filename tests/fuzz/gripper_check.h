// What a loaded gripper promises (planner/gripper.h), checked by the URDF and profile fuzzers,
// and the model exercised the way planning first uses it (configurations, link poses).
#pragma once

#include "planner/gripper.h"
#include "tests/fuzz/fuzz_util.h"

namespace graspcheck::fuzz {

inline void CheckGripper(const Expected<GripperModel>& loaded) {
  if (!loaded) {
    RequireNamedError(loaded.error(), "LoadGripper");
    return;
  }
  const GripperModel& g = *loaded;
  const int links = static_cast<int>(g.links.size());
  const int joints = g.num_joints();
  auto link_ok = [&](int i) { return i >= 0 && i < links; };
  Require(link_ok(g.root_link), "LoadGripper: root link index out of range");
  Require(link_ok(g.palm_link), "LoadGripper: palm link index out of range");
  for (const GripperJoint& j : g.joints) {
    Require(link_ok(j.parent_link) && link_ok(j.child_link), "LoadGripper: joint " + j.name + " names a missing link");
    Require(j.mimic_of >= -1 && j.mimic_of < joints, "LoadGripper: joint " + j.name + " mimics a missing joint");
  }
  for (const FingerSpec& f : g.profile.fingers) {
    Require(f.joint_index >= 0 && f.joint_index < joints, "LoadGripper: finger joint index out of range");
    for (int p : f.pad_link_indices) Require(link_ok(p), "LoadGripper: pad link index out of range");
  }
  for (const GripperLink& l : g.links)
    for (const auto* geometries : {&l.collisions, &l.visuals})
      for (const LinkGeometry& geo : *geometries) {
        const int n = static_cast<int>(geo.mesh_Geo.vertices.size());
        for (const auto& t : geo.mesh_Geo.triangles)
          Require((t.array() >= 0).all() && (t.array() < n).all(), "LoadGripper: link " + l.name + " geometry index out of range");
      }
  for (GripperConfiguration q : {OpenConfiguration(g), ClosedConfiguration(g)}) {
    Require(q.size() == joints, "LoadGripper: a configuration without one value per joint");
    ApplyMimic(g, &q);
    Require(static_cast<int>(ComputeLinkPoses(g, q).size()) == links, "ComputeLinkPoses: not one pose per link");
  }
}

}  // namespace graspcheck::fuzz
