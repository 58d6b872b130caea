// Planner figures: contact computation per candidate (hand placement along the approach plus
// closing every finger onto the object) and plan time for 500 candidates on each Table 1
// object with the bundled parallel jaw. Run: build/bench/plan_bench
#include <chrono>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "planner/contacts.h"
#include "planner/mesh_io.h"
#include "planner/plan.h"
#include "planner/sampling.h"
#include "planner/scene_io.h"

namespace graspcheck {
namespace {

const char* kTable1[] = {"u_bracket", "bottle", "mug", "glass"};

const PlanningProblem& Problem(int i) {
  static std::vector<PlanningProblem> problems = [] {
    std::vector<PlanningProblem> out;
    for (const char* name : kTable1) {
      auto p = MakePlanningProblem(SceneFromMesh(std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/" + name + ".obj"),
                                   LoadOptions{});
      if (!p) std::abort();
      out.push_back(std::move(p).value());
    }
    return out;
  }();
  return problems[i];
}

void BM_ContactsPerCandidate(benchmark::State& state) {
  const PlanningProblem& p = Problem(static_cast<int>(state.range(0)));
  const GripperModel& model = *p.gripper;
  const GripperCollision gc = BuildGripperCollision(model);
  const MeshBvh object = BuildBvh(p.object_O);
  GripperConfiguration q_open = OpenConfiguration(model);
  ApplyMimic(model, &q_open);
  const Eigen::Vector3d centre = GraspCentre_G(model, gc, q_open);
  const PrincipalExtent ext = ComputePrincipalExtent(p.object_O, p.object_mass);
  SamplingParams sp;
  int id = 0, touched = 0;
  for (auto _ : state) {
    const GraspFrame f = SampleGraspFrame(p.object_mass, ext, sp, id++ % 500);
    const Eigen::Isometry3d X_OG = PlaceOnApproach(model, gc, q_open, centre, object, f, 1e-3);
    const ClosureResult r = CloseFingers(model, gc, object, X_OG, q_open);
    touched += r.all_touched;
    benchmark::DoNotOptimize(r.opening);
  }
  state.SetLabel(std::string(kTable1[state.range(0)]) + " (" + std::to_string(p.object_O.num_triangles()) + " triangles)");
  state.counters["candidates/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["touched_share"] = static_cast<double>(touched) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ContactsPerCandidate)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_Plan500(benchmark::State& state) {
  const PlanningProblem& p = Problem(static_cast<int>(state.range(0)));
  PlanParams params;
  params.candidates = 500;
  int feasible = 0;
  for (auto _ : state) {
    const PlanResult r = PlanGrasps(p, PlanTarget{&p.object_O, p.object_mass, -1}, params);
    feasible = r.counts.feasible;
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.SetLabel(std::string(kTable1[state.range(0)]) + " (" + std::to_string(p.object_O.num_triangles()) +
                 " triangles), 500 candidates, 1 thread");
  state.counters["feasible"] = feasible;
}
BENCHMARK(BM_Plan500)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2);

// A plan with a real gripper on a YCB scan at the default candidate count (issue 14: <= 2 s of
// CPU), duplicates removed as plan removes them. The scans and grippers are ../shared/corpus's;
// the case is skipped when it is absent. Loading the mesh and gripper is not timed (plan does
// it once per job): load_s gives it.
struct RealCase {
  const char* object;
  const char* mesh;
  const char* gripper;
};
const RealCase kRealCases[] = {
    {"ycb_025_mug", "nontextured.ply", "franka_hand"},          {"ycb_025_mug", "nontextured.ply", "robotiq_2f85"},
    {"ycb_006_mustard_bottle", "textured.obj", "franka_hand"},  {"ycb_006_mustard_bottle", "textured.obj", "robotiq_2f85"},
    {"ycb_003_cracker_box", "nontextured.ply", "franka_hand"},  {"ycb_003_cracker_box", "nontextured.ply", "robotiq_2f85"},
};

void BM_PlanRealGripperOnYcb(benchmark::State& state) {
  const RealCase& rc = kRealCases[state.range(0)];
  const std::string mesh = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus/objects/" + rc.object + "/" + rc.mesh;
  Scene scene = SceneFromMesh(mesh);
  scene.gripper = rc.gripper;
  const auto t0 = std::chrono::steady_clock::now();
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!problem) {
    state.SkipWithError(("../shared/corpus absent or unreadable: " + problem.error().message).c_str());
    return;
  }
  const PlanParams params;  // the defaults: 200 candidates, duplicates removed
  int feasible = 0, duplicates = 0;
  for (auto _ : state) {
    const PlanResult r = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, params);
    feasible = r.counts.feasible;
    duplicates = r.counts.duplicates;
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.SetLabel(std::string(rc.object) + " (" + std::to_string(problem->object_O.num_triangles()) + " triangles) with " +
                 rc.gripper + ", " + std::to_string(params.candidates) + " candidates, 1 thread");
  state.counters["feasible"] = feasible;
  state.counters["duplicates"] = duplicates;
  state.counters["load_s"] = load_s;
}
BENCHMARK(BM_PlanRealGripperOnYcb)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace graspcheck

BENCHMARK_MAIN();
