// Settings study (issue 4: "make the protocols cheap without losing accuracy"). Runs the bundled
// verdict set (validation/verdict_set.h: every bundled object x parallel jaw and three-contact,
// the first N filter-passing candidates) under a reference setting and under each variant, and
// prints per variant: steps and CPU time per trial, verdicts unchanged against the reference and
// against today's defaults. A cheaper variant loses no accuracy when it agrees with the reference
// as well as the defaults do. "previous" is the session-2 defaults: 100 iterations, approach at
// 0.5 m/s, gravity6 min_time 0.1 s, settle_time 0.1 s, stall_time 0.03 s.
//   build/bench/sim_settings_bench [--grasps N] [--variants a,b,...] [--jobs J] [--list] [--changes] [--halving]
// --halving also runs each variant at half its time step and prints the verdicts kept (the
// time-step calibration of issue 4, >= 95 %, for that variant).
// The reference is the most converged world this machine affords: a quarter of the time step,
// 200 solver iterations, and every hold run to its full time (no early stop); the protocols are
// the standard ones (close, gravity6, shake). ~3 min on 2 cores for the default variant list.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "planner/strings.h"
#include "validation/validate_run.h"
#include "validation/verdict_set.h"

namespace {

using graspcheck::SimParams;

struct Variant {
  std::string name;
  std::string what;
  std::function<void(SimParams*)> apply;
};

const std::vector<Variant>& Variants() {
  static const std::vector<Variant> v = {
      {"reference", "dt/4, 200 iterations, no early stop",
       [](SimParams* p) {
         p->world.time_step *= 0.25;
         p->world.solver_iterations = 200;
         p->outcome.early_stop = false;
       }},
      {"default", "today's SimParams{}", [](SimParams*) {}},
      {"dt_half", "dt/2", [](SimParams* p) { p->world.time_step *= 0.5; }},
      {"iter50", "50 solver iterations", [](SimParams* p) { p->world.solver_iterations = 50; }},
      {"iter60", "60 solver iterations", [](SimParams* p) { p->world.solver_iterations = 60; }},
      {"iter70", "70 solver iterations", [](SimParams* p) { p->world.solver_iterations = 70; }},
      {"iter80", "80 solver iterations", [](SimParams* p) { p->world.solver_iterations = 80; }},
      {"iter90", "90 solver iterations", [](SimParams* p) { p->world.solver_iterations = 90; }},
      {"iter100", "100 solver iterations", [](SimParams* p) { p->world.solver_iterations = 100; }},
      {"iter150", "150 solver iterations", [](SimParams* p) { p->world.solver_iterations = 150; }},
      {"slowzone3", "slow zone 3 mm", [](SimParams* p) { p->close.slow_zone = 0.003; }},
      {"slow0.1", "slow close speed 0.1 m/s", [](SimParams* p) { p->close.slow_close_speed = 0.1; }},
      {"ramp0.03", "force_ramp_time 0.03 s", [](SimParams* p) { p->close.force_ramp_time = 0.03; }},
      {"approach2", "approach at 2 m/s", [](SimParams* p) { p->close.approach_speed = 2.0; }},
      {"previous", "session-2 defaults (iter100 ...)",
       [](SimParams* p) {
         p->world.solver_iterations = 100;
         p->close.approach_speed = 0.5;
         p->gravity6.min_time = 0.1;
         p->close.settle_time = 0.1;
         p->close.stall_time = 0.03;
       }},
  };
  return v;
}

double ProcessCpu() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
}

struct RunResult {
  std::vector<std::vector<graspcheck::TrialRecord>> records;  // per case
  double cpu_s = 0;
  long steps = 0, trials = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int grasps = 6, jobs = 2;
  bool changes = false, halving = false;
  std::vector<std::string> names = {"default", "previous", "iter50", "iter60", "iter100"};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--list") {
      for (const Variant& v : Variants()) std::printf("%-12s %s\n", v.name.c_str(), v.what.c_str());
      return 0;
    }
    if (k == "--changes" || k == "--halving") {
      (k == "--changes" ? changes : halving) = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", k.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--grasps") grasps = std::max(1, std::atoi(v.c_str()));
    else if (k == "--jobs") jobs = std::max(1, std::atoi(v.c_str()));
    else if (k == "--variants") names = graspcheck::SplitList(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  auto cases = graspcheck::BundledVerdictSet(GRASPCHECK_SOURCE_DIR, grasps);
  if (!cases) {
    std::fprintf(stderr, "verdict set: %s\n", cases.error().ToString().c_str());
    return 1;
  }
  auto find = [](const std::string& n) -> const Variant* {
    for (const Variant& v : Variants())
      if (v.name == n) return &v;
    return nullptr;
  };
  auto run = [&](const Variant& v, double dt_scale = 1.0) {
    RunResult r;
    const double c0 = ProcessCpu();
    for (graspcheck::VerdictSetCase& c : *cases) {
      c.job.params = SimParams{};
      v.apply(&c.job.params);
      c.job.params.world.time_step *= dt_scale;
      graspcheck::ValidateOptions opt;
      opt.jobs = jobs;
      opt.keep_states = false;
      auto sum = graspcheck::RunValidation(c.job, opt);
      if (!sum) {
        std::fprintf(stderr, "%s %s %s: %s\n", v.name.c_str(), c.gripper.c_str(), c.object.c_str(),
                     sum.error().ToString().c_str());
        std::exit(1);
      }
      for (const auto& t : sum->records)
        for (const auto& p : t.protocols) r.steps += p.steps;
      r.trials += static_cast<long>(sum->records.size());
      r.records.push_back(sum->records);
    }
    r.cpu_s = ProcessCpu() - c0;
    return r;
  };
  auto agree = [&](const RunResult& a, const RunResult& b) {
    graspcheck::VerdictAgreement all;
    for (size_t i = 0; i < a.records.size(); ++i) {
      graspcheck::VerdictAgreement v = graspcheck::CompareVerdicts(a.records[i], b.records[i]);
      for (std::string& c : v.changes) c = (*cases)[i].gripper + " " + (*cases)[i].object + " " + c;
      all.Add(v);
    }
    return all;
  };
  const RunResult ref = run(*find("reference"));
  const Variant* def_v = find("default");
  const RunResult def = run(*def_v);
  std::printf("sim_settings_bench: %zu object x gripper pairs, up to %d grasps each, %ld trials; jobs %d; CPU is the "
              "process's (all threads)\n",
              cases->size(), grasps, def.trials, jobs);
  std::printf("reference (dt/4, 200 iterations, no early stop): %.0f steps/trial, %.1f ms CPU/trial\n", double(ref.steps) / ref.trials,
              1e3 * ref.cpu_s / ref.trials);
  std::printf("%-12s %-28s %10s %12s %16s %16s%s\n", "variant", "what", "steps/trial", "cpu_ms/trial", "same_as_ref",
              "same_as_default", halving ? "    same_at_dt/2" : "");
  for (const std::string& n : names) {
    const Variant* v = find(n);
    if (!v) {
      std::fprintf(stderr, "unknown variant %s (--list)\n", n.c_str());
      return 2;
    }
    const RunResult r = n == "default" ? def : run(*v);
    const graspcheck::VerdictAgreement to_ref = agree(ref, r), to_def = agree(def, r);
    char a[64], b[64];
    std::snprintf(a, sizeof a, "%d/%d %.1f%%", to_ref.same, to_ref.total, 100 * to_ref.fraction());
    std::snprintf(b, sizeof b, "%d/%d %.1f%%", to_def.same, to_def.total, 100 * to_def.fraction());
    std::string half;
    if (halving) {
      const graspcheck::VerdictAgreement h = agree(r, run(*v, 0.5));
      char c[64], d[64];
      std::snprintf(c, sizeof c, "%d/%d %.1f%%", h.same, h.total, 100 * h.fraction());
      std::snprintf(d, sizeof d, "%16s", c);
      half = d;
    }
    std::printf("%-12s %-28s %10.0f %12.1f %16s %16s%s\n", v->name.c_str(), v->what.c_str(), double(r.steps) / r.trials,
                1e3 * r.cpu_s / r.trials, a, b, half.c_str());
    std::fflush(stdout);
    if (changes)
      for (const std::string& c : to_ref.changes) std::printf("    vs reference: %s\n", c.c_str());
  }
  return 0;
}
