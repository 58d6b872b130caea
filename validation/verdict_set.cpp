#include "validation/verdict_set.h"

#include <cstdio>

#include "planner/acd.h"
#include "planner/collision_shape.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"

namespace graspcheck {

const std::vector<std::string>& VerdictSetObjects() {
  static const std::vector<std::string> names = {"box", "bottle", "cylinder", "glass",    "l_bracket",
                                                 "mug", "sphere", "t_handle", "torus",    "u_bracket"};
  return names;
}

Expected<VerdictSetCase> BundledVerdictCase(const std::string& source_dir, const std::string& gripper,
                                            const std::string& object, int grasps) {
  Scene scene = SceneFromMesh(source_dir + "/assets/objects/" + object + ".obj");
  scene.gripper = gripper;
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  if (!problem) return problem.error();
  PlanParams pp;
  pp.candidates = 80;
  PlanResult plan = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, pp);
  VerdictSetCase c;
  c.gripper = gripper;
  c.object = object;
  c.job.gripper = problem->gripper;
  c.job.object.name = object;
  c.job.object.mass = problem->object_mass;
  c.job.object.rho = problem->rho;
  c.job.object.mesh_O = problem->object_O;  // the start is judged on the exact mesh
  c.job.object_O = problem->object_O;
  auto d = DecomposeConvex(problem->object_O, PlanLoopParams::DefaultLoopAcdParams());
  auto shape = d ? MakeCollisionShape(*d, CollisionShapeParams::Legacy()) : MakeHullCollisionShape(problem->object_O);
  if (!shape) return shape.error();
  c.job.object.shape = *shape;
  for (const auto& g : plan.candidates)
    if (g.filters.geometric_ok() && static_cast<int>(c.job.grasps.size()) < grasps) c.job.grasps.push_back(g);
  return c;
}

Expected<std::vector<VerdictSetCase>> BundledVerdictSet(const std::string& source_dir, int grasps_per_pair) {
  std::vector<VerdictSetCase> cases;
  for (const char* gripper : {"parallel_jaw", "three_contact"})
    for (const std::string& name : VerdictSetObjects()) {
      auto c = BundledVerdictCase(source_dir, gripper, name, grasps_per_pair);
      if (!c) return c.error();
      cases.push_back(std::move(*c));
    }
  return cases;
}

void VerdictAgreement::Add(const VerdictAgreement& o) {
  same += o.same;
  total += o.total;
  raw_same += o.raw_same;
  raw_total += o.raw_total;
  unstable += o.unstable;
  changes.insert(changes.end(), o.changes.begin(), o.changes.end());
}

VerdictAgreement CompareVerdicts(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b) {
  VerdictAgreement v;
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    for (size_t p = 0; p < a[i].protocols.size() && p < b[i].protocols.size(); ++p) {
      const ProtocolResult &ra = a[i].protocols[p], &rb = b[i].protocols[p];
      const Outcome x = ra.outcome, y = rb.outcome;
      ++v.raw_total;
      v.raw_same += x == y;
      if (x == Outcome::kUnstable || y == Outcome::kUnstable) ++v.unstable;
      if (x == Outcome::kNotRun || y == Outcome::kNotRun || x == Outcome::kUnstable || y == Outcome::kUnstable) continue;
      ++v.total;
      v.same += x == y;
      if (x != y) {
        char line[256];
        std::snprintf(line, sizeof line, "grasp %d %s: %s -> %s (%.1f mm %.1f deg / %.1f mm %.1f deg)", a[i].grasp_id,
                      ra.protocol.c_str(), OutcomeName(x), OutcomeName(y), 1e3 * ra.max_translation,
                      ra.max_rotation * kDeg, 1e3 * rb.max_translation, rb.max_rotation * kDeg);
        v.changes.push_back(line);
      }
    }
  return v;
}

}  // namespace graspcheck
