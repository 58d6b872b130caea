// Simulation benchmark (issue 4): full trials (close + gravity6 + shake) on the bundled mug with
// its decomposition-based collision shape and the parallel jaw, next to the bare-Bullet floor
// (the same number of steps of the same world, nothing else) and the harness overhead above it.
// Also per-step cost by number of hulls, two-thread scaling of the same trials (one world per
// thread), and the validate runner with 1 and 2 jobs.
// Times are thread CPU seconds, so other jobs on the machine do not inflate them.
//
// Run (one core):  taskset -c 0 build/bench/sim_bench --benchmark_filter=-TwoThreads
// Two threads:     build/bench/sim_bench --benchmark_filter=TwoThreads   (on a quiet machine)
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "planner/acd.h"
#include "planner/collision_shape.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"
#include "sim/calibration.h"
#include "sim/simulate.h"
#include "validation/validate_run.h"

namespace graspcheck {
namespace {

double ThreadCpu() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct MugSetup {
  std::shared_ptr<const GripperModel> gripper;
  SimObject object;
  Decomposition decomposition;  // for shapes with other piece caps
  TriangleMesh object_O;        // the mesh, for the shape within the fidelity budget
  std::vector<GraspCandidate> grasps;  // geometric_ok candidates that close and hold
  std::string error;
};

const MugSetup& Mug() {
  static MugSetup m = [] {
    MugSetup s;
    Scene scene = SceneFromMesh(std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/mug.obj");
    scene.gripper = "parallel_jaw";
    auto problem = MakePlanningProblem(scene, LoadOptions{});
    if (!problem) {
      s.error = problem.error().ToString();
      return s;
    }
    PlanParams pp;
    pp.candidates = 500;
    PlanLoopParams loop;
    auto plan = PlanWithDecomposition(*problem, pp, loop);
    if (!plan) {
      s.error = plan.error().ToString();
      return s;
    }
    auto d = DecomposeConvex(problem->object_O, PlanLoopParams::DefaultLoopAcdParams());
    auto shape = d ? MakeCollisionShape(*d, CollisionShapeParams::Legacy()) : MakeHullCollisionShape(problem->object_O);
    if (!shape) {
      s.error = shape.error().ToString();
      return s;
    }
    if (d) s.decomposition = *d;
    s.object_O = problem->object_O;
    s.gripper = problem->gripper;
    s.object.name = "mug";
    s.object.shape = *shape;
    s.object.mass = problem->object_mass;
    s.object.rho = problem->rho;
    // Full trials: keep grasps whose close holds (failed closes end early and would flatter
    // the figure), up to 16.
    auto ctx = MakeSimContext(s.gripper, s.object, SimParams{});
    if (!ctx) {
      s.error = ctx.error().ToString();
      return s;
    }
    for (const auto& c : plan->ranked) {
      if (!c.filters.geometric_ok() || s.grasps.size() >= 16) continue;
      TrialRecord rec = RunTrial(**ctx, c, {"close"});
      if (rec.protocols[0].outcome == Outcome::kHeld) s.grasps.push_back(c);
    }
    return s;
  }();
  return m;
}

double Monotonic() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Host speed index: 1e8 dependent multiply-adds on one thread. This VM's host has slow spells in
// which every row of a bench runs 1.4-1.6x slower at once, idle or not; printing this beside
// the figures tells such a run apart.
double ReferenceLoopSeconds() {
  const double t0 = ThreadCpu();
  volatile double x = 1.0;
  for (long i = 0; i < 100000000; ++i) x = x * 1.0000001 + 1e-9;
  return ThreadCpu() - t0;
}

// Trials/s for close + gravity6 + shake, with the floor and overhead as counters.
// Two passes over the same trials. The timed pass reads the thread CPU clock around each trial
// only: trials/s is what a run costs. The floor pass runs the same trials in the same order with
// the monotonic clock (a vDSO read, ~30 ns) around each trial and each stepSimulation call: the
// overhead is the ratio of the two sums, i.e. everything outside stepSimulation (world builds,
// restores, contact queries, verdicts, records), and the floor's trials/s is the timed rate times
// that ratio. (The thread CPU clock is a system call here, 1.5-1.9 us: around every step it had
// weighed ~3 % on the trials, more while the host was slow.)
// Argument: the piece cap (0 = validate's default shape, -1 = the shape within the fidelity
// budget); the grasps are the same.
void BM_MugStandardTrial(benchmark::State& state) {
  const MugSetup& m = Mug();
  if (!m.error.empty() || m.grasps.empty()) {
    state.SkipWithError(("mug setup: " + m.error).c_str());
    return;
  }
  SimObject object = m.object;
  if (state.range(0) < 0) {  // the shape within the fidelity budget (MakeSimulationShape)
    auto shape = MakeSimulationShape(m.object_O);
    if (!shape) {
      state.SkipWithError(shape.error().ToString().c_str());
      return;
    }
    object.shape = *shape;
  } else if (state.range(0) > 0 && !m.decomposition.leaves.empty()) {
    CollisionShapeParams cp = CollisionShapeParams::Legacy();
    cp.max_pieces = static_cast<int>(state.range(0));
    auto shape = MakeCollisionShape(m.decomposition, cp);
    if (!shape) {
      state.SkipWithError(shape.error().ToString().c_str());
      return;
    }
    object.shape = *shape;
  }
  auto ctx = MakeSimContext(m.gripper, object, SimParams{});
  if (!ctx) {
    state.SkipWithError(ctx.error().ToString().c_str());
    return;
  }
  double harness = 0;
  long trials = 0, steps = 0, held_all = 0;
  std::map<std::string, long> protocol_steps;
  size_t i = 0;
  for (auto _ : state) {
    const GraspCandidate& g = m.grasps[i++ % m.grasps.size()];
    const double t0 = ThreadCpu();
    TrialRecord rec = RunTrial(**ctx, g, StandardProtocols());
    harness += ThreadCpu() - t0;
    ++trials;
    held_all += rec.held_all;
    for (const auto& p : rec.protocols) {
      steps += p.steps;
      protocol_steps[p.protocol] += p.steps;
    }
  }
  // Floor pass: the same trials in the same order.
  SetSteppingTimer(**ctx, true);
  double harness_wall = 0;
  for (long k = 0; k < trials; ++k) {
    const double t0 = Monotonic();
    benchmark::DoNotOptimize(RunTrial(**ctx, m.grasps[k % m.grasps.size()], StandardProtocols()));
    harness_wall += Monotonic() - t0;
  }
  const SteppingTime stepping = GetSteppingTime(**ctx);
  SetSteppingTimer(**ctx, false);
  const double ratio = harness_wall / stepping.seconds;  // harness time over time inside stepSimulation
  const double rate = trials / harness, floor_rate = rate * ratio;
  const double reference = ReferenceLoopSeconds();
  state.counters["trials_per_s"] = rate;
  state.counters["steps_per_trial"] = double(steps) / trials;
  state.counters["us_per_step"] = 1e6 * harness / steps;
  state.counters["floor_trials_per_s"] = floor_rate;
  state.counters["overhead_pct"] = 100.0 * (ratio - 1.0);
  state.counters["pieces"] = object.shape.pieces.size();
  state.counters["held_all"] = double(held_all) / trials;
  state.counters["reference_loop_ms"] = 1e3 * reference;
  state.counters["volume_ratio"] = object.shape.volume_ratio;
  state.counters["hausdorff_mm"] = 1e3 * object.shape.hausdorff;
  std::printf("mug close+gravity6+shake: %.1f trials/s with %zu hulls, volume ratio %.3f, H %.2f mm (budget %.2f mm: %s)\n",
              rate, object.shape.pieces.size(), object.shape.volume_ratio, 1e3 * object.shape.hausdorff,
              1e3 * object.shape.budget_hausdorff, object.shape.budget_met ? "met" : "NOT met");
  std::printf("mug close+gravity6+shake: %.1f trials/s (%.0f steps/trial, %.0f us/step); bare Bullet floor "
              "%.1f trials/s (%.0f us/step inside stepSimulation); harness overhead %+.1f %% (%ld trials, %zu "
              "grasps; host reference loop %.0f ms)\n",
              rate, double(steps) / trials, 1e6 * harness / steps, floor_rate, 1e6 * harness / steps / ratio,
              100.0 * (ratio - 1.0), trials, m.grasps.size(), 1e3 * reference);
  std::printf("  steps per trial by protocol:");
  for (const auto& [name, n] : protocol_steps) std::printf(" %s %.0f", name.c_str(), double(n) / trials);
  std::printf(" (%zu pieces, %d hull vertices, added volume %.1f %%; held in all %ld of %ld)\n",
              object.shape.pieces.size(), GetSimContextInfo(**ctx).object_hull_vertices,
              100 * object.shape.added_volume_fraction, held_all, trials);
}
BENCHMARK(BM_MugStandardTrial)->Arg(0)->Arg(8)->Arg(-1)->Unit(benchmark::kMillisecond)->Iterations(48);

// Records without their timing field, for the determinism check across threads.
std::string Canonical(TrialRecord r) {
  r.wall_time = 0;
  return ToJson(r).dump();
}

// The same mug trials on 1 and then 2 threads (one SimContext, so one world at a time, per
// thread): wall-clock trials/s and the speed-up (needs 2 free cores), and a determinism check
// (every thread's records bit-identical to the single-thread ones).
void BM_MugTwoThreads(benchmark::State& state) {
  const MugSetup& m = Mug();
  if (!m.error.empty() || m.grasps.empty()) {
    state.SkipWithError("mug setup failed");
    return;
  }
  const int per_thread = 2 * static_cast<int>(m.grasps.size());
  auto run = [&](std::vector<std::string>* out) {
    auto ctx = MakeSimContext(m.gripper, m.object, SimParams{});
    if (!ctx) return;
    for (int k = 0; k < per_thread; ++k)
      out->push_back(Canonical(RunTrial(**ctx, m.grasps[k % m.grasps.size()], StandardProtocols())));
  };
  double wall[2] = {0, 0};
  bool identical = true;
  for (auto _ : state) {
    std::vector<std::string> single;
    auto t0 = std::chrono::steady_clock::now();
    run(&single);
    wall[0] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> a, b;
    t0 = std::chrono::steady_clock::now();
    std::thread ta(run, &a), tb(run, &b);
    ta.join();
    tb.join();
    wall[1] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    identical = identical && a == single && b == single && single.size() == static_cast<size_t>(per_thread);
  }
  const double n = static_cast<double>(per_thread) * state.iterations();
  state.counters["trials_per_s_1_thread"] = n / wall[0];
  state.counters["trials_per_s_2_threads"] = 2 * n / wall[1];
  state.counters["speedup"] = (2 * n / wall[1]) / (n / wall[0]);
  state.counters["identical"] = identical ? 1 : 0;
  std::printf("mug trials, wall clock: %.1f trials/s on 1 thread, %.1f on 2 threads: speed-up %.2f; records %s\n",
              n / wall[0], 2 * n / wall[1], (2 * n / wall[1]) / (n / wall[0]),
              identical ? "bit-identical across threads" : "DIFFER across threads");
  if (!identical) state.SkipWithError("trial records differ between 1 and 2 threads");
}
BENCHMARK(BM_MugTwoThreads)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// Per-step cost of a pinched box with the object split into N hull pieces (slabs), with the
// default compliant contacts and with rigid ones.
void BM_StepByHulls(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  SimObject box = MakeBoxObject(size);
  box.shape.pieces.clear();
  for (int k = 0; k < n; ++k) {
    ConvexPiece p;
    const double x0 = -0.5 * size.x() + size.x() * k / n, x1 = -0.5 * size.x() + size.x() * (k + 1) / n;
    for (int i = 0; i < 8; ++i)
      p.hull_O.vertices.push_back(Eigen::Vector3d((i & 1) ? x1 : x0, (i & 2) ? 0.5 * size.y() : -0.5 * size.y(),
                                                  (i & 4) ? 0.5 * size.z() : -0.5 * size.z()));
    box.shape.pieces.push_back(p);
  }
  SimParams params;
  if (state.range(1) == 0) params.world.contact_stiffness = 0;  // rigid (ERP-corrected) contacts
  auto ctx = MakeSimContext(MakeCalibrationJaw(20, 0.5), box, params);
  if (!ctx) {
    state.SkipWithError(ctx.error().ToString().c_str());
    return;
  }
  const int steps = 240;
  double cpu = 0;
  for (auto _ : state) {
    auto t = TimeBareStepping(**ctx, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y()), steps);
    if (!t) {
      state.SkipWithError(t.error().ToString().c_str());
      return;
    }
    cpu += *t;
  }
  state.counters["us_per_step"] = 1e6 * cpu / (steps * state.iterations());
}
// Arguments: hulls, compliant contacts (1 = the default, 0 = rigid).
BENCHMARK(BM_StepByHulls)->Args({1, 1})->Args({8, 1})->Args({32, 1})->Args({8, 0})->Unit(benchmark::kMillisecond)->Iterations(3);

// Two workers through the validate runner: wall-clock speed-up over one (needs 2 free cores).
void BM_ValidateScaling(benchmark::State& state) {
  const MugSetup& m = Mug();
  if (!m.error.empty() || m.grasps.empty()) {
    state.SkipWithError("mug setup failed");
    return;
  }
  ValidationJob job;
  job.gripper = m.gripper;
  job.object = m.object;
  job.grasps = m.grasps;
  double wall[2] = {0, 0};
  for (auto _ : state) {
    for (int jobs = 1; jobs <= 2; ++jobs) {
      ValidateOptions opt;
      opt.jobs = jobs;
      opt.keep_states = false;
      auto t0 = std::chrono::steady_clock::now();
      auto sum = RunValidation(job, opt);
      wall[jobs - 1] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!sum) state.SkipWithError(sum.error().ToString().c_str());
    }
  }
  const double n = static_cast<double>(m.grasps.size() * state.iterations());
  state.counters["trials_per_s_1_job"] = n / wall[0];
  state.counters["trials_per_s_2_jobs"] = n / wall[1];
  state.counters["speedup"] = wall[0] / wall[1];
  std::printf("validate runner (wall clock): %.1f trials/s with 1 job, %.1f with 2 jobs: speed-up %.2f\n", n / wall[0],
              n / wall[1], wall[0] / wall[1]);
}
BENCHMARK(BM_ValidateScaling)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---------------------------------------------------------------------------------------------
// Real grippers (issue 14 item 6): the bundled parallel jaw, the corpus Franka hand and the
// corpus Robotiq 2F-85 on corpus YCB scans, with the gripper link hulls simplified within their
// budget (GripperHullBudget, pads exact) and, for reference, exact.

const std::string kCorpus = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus";

// The job validate builds (decomposition shape, exact mesh for the start) for the first
// `max_grasps` candidates of a plan that passed the geometric filters, in ranked order.
struct GripperJob {
  ValidationJob job;
  double plan_cpu = 0;  // s, thread CPU of the plan
  std::string error;
};

GripperJob PlanJob(const std::string& object_path, const std::string& gripper, int candidates, int max_grasps) {
  GripperJob out;
  Scene scene = SceneFromMesh(object_path);
  scene.gripper = gripper;
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  if (!problem) {
    out.error = problem.error().ToString();
    return out;
  }
  PlanParams pp;
  pp.candidates = candidates;
  const double t0 = ThreadCpu();
  auto plan = PlanWithDecomposition(*problem, pp, PlanLoopParams{});
  out.plan_cpu = ThreadCpu() - t0;
  if (!plan) {
    out.error = plan.error().ToString();
    return out;
  }
  std::vector<GraspCandidate> grasps;
  for (const auto& c : plan->ranked)
    if (c.filters.geometric_ok() && static_cast<int>(grasps.size()) < max_grasps) grasps.push_back(c);
  auto job = MakeValidationJob(scene, grasps, "acd", SimParams{}, nullptr);
  if (!job) {
    out.error = job.error().ToString();
    return out;
  }
  out.job = std::move(*job);
  return out;
}

// Each grasp once with `hulls`: records in grasp order and the thread CPU they took.
std::vector<TrialRecord> RunJob(const ValidationJob& job, const GripperHullBudget& hulls, double* cpu,
                                SimContextInfo* info) {
  std::vector<TrialRecord> records;
  auto ctx = MakeSimContext(job.gripper, job.object, job.params, hulls);
  if (!ctx) return records;
  if (info) *info = GetSimContextInfo(**ctx);
  const double t0 = ThreadCpu();
  for (const GraspCandidate& g : job.grasps) records.push_back(RunTrial(**ctx, g, StandardProtocols()));
  *cpu = ThreadCpu() - t0;
  return records;
}

// Two records of the same trial equal in every field but the timing and the label of the
// contact generation (pruned or Bullet's own separating-axis search).
bool SameOutcome(TrialRecord a, TrialRecord b) {
  a.wall_time = b.wall_time = 0;
  auto ja = ToJson(a), jb = ToJson(b);
  for (auto* j : {&ja, &jb})
    if (j->contains("sim_params") && (*j)["sim_params"].contains("world")) (*j)["sim_params"]["world"].erase("contact_generation");
  return ja == jb;
}

// Verdict slots (every protocol of every trial) equal between two runs of the same grasps.
void CountAgreement(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b, long* same, long* slots) {
  for (size_t t = 0; t < a.size() && t < b.size(); ++t)
    for (size_t k = 0; k < a[t].protocols.size() && k < b[t].protocols.size(); ++k) {
      ++*slots;
      *same += a[t].protocols[k].outcome == b[t].protocols[k].outcome;
    }
}

// Trials/s (close + gravity6 + shake, one core's thread CPU) for the three grippers on the YCB
// mug, side by side, with simplified and with exact link hulls; 16 planned grasps each.
void BM_GrippersOnYcbMug(benchmark::State& state) {
  const std::string mug = kCorpus + "/objects/ycb_025_mug/nontextured.ply";
  if (!std::filesystem::exists(mug)) {
    state.SkipWithError(("corpus absent: " + mug).c_str());
    return;
  }
  struct Row {
    std::string gripper;
    int grasps = 0;
    double rate = 0, rate_exact = 0, rate_bullet_sat = 0, plan_cpu = 0;
    long held = 0, same = 0, slots = 0, steps = 0, same_sat = 0, slots_sat = 0, identical_sat = 0;
    SimContextInfo info, info_exact;
  };
  std::vector<Row> rows;
  for (auto _ : state) {
    rows.clear();
    for (const char* gripper : {"parallel_jaw", "franka_hand", "robotiq_2f85"}) {
      GripperJob j = PlanJob(mug, gripper, 200, 16);
      if (!j.error.empty() || j.job.grasps.empty()) {
        state.SkipWithError((std::string(gripper) + ": " + (j.error.empty() ? "no feasible grasp" : j.error)).c_str());
        return;
      }
      Row r;
      r.gripper = gripper;
      r.grasps = static_cast<int>(j.job.grasps.size());
      r.plan_cpu = j.plan_cpu;
      double cpu = 0, cpu_exact = 0;
      GripperHullBudget exact;
      exact.simplify = false;
      const auto recs = RunJob(j.job, GripperHullBudget{}, &cpu, &r.info);
      const auto recs_exact = RunJob(j.job, exact, &cpu_exact, &r.info_exact);
      // The same trials with Bullet's own separating-axis search over every edge pair.
      ValidationJob bullet_sat = j.job;
      bullet_sat.params.world.prune_edge_pairs = false;
      double cpu_bullet_sat = 0;
      const auto recs_bullet_sat = RunJob(bullet_sat, GripperHullBudget{}, &cpu_bullet_sat, nullptr);
      r.rate = recs.size() / cpu;
      r.rate_exact = recs_exact.size() / cpu_exact;
      r.rate_bullet_sat = recs_bullet_sat.size() / cpu_bullet_sat;
      CountAgreement(recs, recs_bullet_sat, &r.same_sat, &r.slots_sat);
      for (size_t t = 0; t < recs.size() && t < recs_bullet_sat.size(); ++t)
        r.identical_sat += SameOutcome(recs[t], recs_bullet_sat[t]);
      for (const auto& rec : recs) {
        r.held += rec.held_all;
        for (const auto& p : rec.protocols) r.steps += p.steps;
      }
      CountAgreement(recs, recs_exact, &r.same, &r.slots);
      rows.push_back(r);
    }
  }
  std::printf("YCB mug, close+gravity6+shake, trials/s of one core (thread CPU):\n");
  std::printf("  %-14s %6s %12s %12s %12s %11s %18s %10s %10s %10s %13s %9s\n", "gripper", "grasps", "simplified", "exact hulls",
              "Bullet SAT", "steps/trial", "hull vertices", "held all", "agreement", "same SAT", "records = SAT", "plan CPU");
  for (const Row& r : rows) {
    char verts[40];
    std::snprintf(verts, sizeof verts, "%d / %d", r.info.gripper_hull_vertices, r.info_exact.gripper_hull_vertices);
    std::printf("  %-14s %6d %12.1f %12.1f %12.1f %11.0f %18s %6ld/%-3d %9.1f%% %9.1f%% %9ld/%-3d %8.1f s\n", r.gripper.c_str(),
                r.grasps, r.rate, r.rate_exact, r.rate_bullet_sat, double(r.steps) / std::max(1, r.grasps), verts, r.held,
                r.grasps, 100.0 * r.same / std::max(1L, r.slots), 100.0 * r.same_sat / std::max(1L, r.slots_sat),
                r.identical_sat, r.grasps, r.plan_cpu);
    state.counters[r.gripper + "_trials_per_s"] = r.rate;
    state.counters[r.gripper + "_trials_per_s_exact_hulls"] = r.rate_exact;
    state.counters[r.gripper + "_trials_per_s_bullet_sat"] = r.rate_bullet_sat;
  }
}
BENCHMARK(BM_GrippersOnYcbMug)->Unit(benchmark::kMillisecond)->Iterations(1);

// One gripper's simplified-hull trials on the YCB mug only, repeated (the planned grasps of
// BM_GrippersOnYcbMug): the row to profile, e.g.
//   perf record -g build/bench/sim_bench --benchmark_filter=BM_GripperTrialsOnYcbMug/2
// Argument: 0 parallel_jaw, 1 franka_hand, 2 robotiq_2f85.
void BM_GripperTrialsOnYcbMug(benchmark::State& state) {
  const std::string mug = kCorpus + "/objects/ycb_025_mug/nontextured.ply";
  if (!std::filesystem::exists(mug)) {
    state.SkipWithError(("corpus absent: " + mug).c_str());
    return;
  }
  const char* grippers[] = {"parallel_jaw", "franka_hand", "robotiq_2f85"};
  GripperJob j = PlanJob(mug, grippers[state.range(0)], 200, 16);
  if (!j.error.empty() || j.job.grasps.empty()) {
    state.SkipWithError(j.error.empty() ? "no feasible grasp" : j.error.c_str());
    return;
  }
  double cpu = 0;
  long trials = 0;
  for (auto _ : state) {
    double c = 0;
    trials += static_cast<long>(RunJob(j.job, GripperHullBudget{}, &c, nullptr).size());
    cpu += c;
  }
  state.counters["trials_per_s"] = trials / cpu;
  state.counters["plan_cpu_s"] = j.plan_cpu;
}
BENCHMARK(BM_GripperTrialsOnYcbMug)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(3);

// Verdicts with simplified link hulls against exact ones, the Franka hand and the Robotiq on the
// YCB mug, mustard bottle and cracker box: up to 40 planned grasps each (>= 200 trials), every
// verdict slot of close + gravity6 + shake compared.
void BM_GripperHullAgreement(benchmark::State& state) {
  const std::vector<std::string> objects = {kCorpus + "/objects/ycb_025_mug/nontextured.ply",
                                            kCorpus + "/objects/ycb_006_mustard_bottle/textured.obj",
                                            kCorpus + "/objects/ycb_003_cracker_box/nontextured.ply"};
  for (const auto& o : objects)
    if (!std::filesystem::exists(o)) {
      state.SkipWithError(("corpus absent: " + o).c_str());
      return;
    }
  long trials = 0, same = 0, slots = 0, trials_same = 0;
  for (auto _ : state) {
    for (const char* gripper : {"franka_hand", "robotiq_2f85"})
      for (const auto& o : objects) {
        GripperJob j = PlanJob(o, gripper, 200, 40);
        if (!j.error.empty()) {
          state.SkipWithError((std::string(gripper) + ": " + j.error).c_str());
          return;
        }
        double cpu = 0, cpu_exact = 0;
        GripperHullBudget exact;
        exact.simplify = false;
        const auto a = RunJob(j.job, GripperHullBudget{}, &cpu, nullptr);
        const auto b = RunJob(j.job, exact, &cpu_exact, nullptr);
        long s = 0, n = 0;
        CountAgreement(a, b, &s, &n);
        for (size_t t = 0; t < a.size() && t < b.size(); ++t) {
          bool all = a[t].protocols.size() == b[t].protocols.size();
          for (size_t k = 0; all && k < a[t].protocols.size(); ++k) all = a[t].protocols[k].outcome == b[t].protocols[k].outcome;
          trials_same += all;
        }
        std::printf("  %-13s %-60s %3zu trials: %ld of %ld verdicts equal; %.1f trials/s simplified, %.1f exact\n",
                    gripper, o.substr(kCorpus.size() + 1).c_str(), a.size(), s, n, a.size() / cpu, b.size() / cpu_exact);
        trials += static_cast<long>(a.size());
        same += s;
        slots += n;
      }
  }
  std::printf("simplified vs exact gripper hulls: %ld trials, %ld of %ld verdicts equal (%.1f %%), %ld trials identical\n",
              trials, same, slots, 100.0 * same / std::max(1L, slots), trials_same);
  state.counters["trials"] = trials;
  state.counters["verdict_agreement_pct"] = 100.0 * same / std::max(1L, slots);
}
BENCHMARK(BM_GripperHullAgreement)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace graspcheck

BENCHMARK_MAIN();
