// The harness's figures: the statistics' cost, the scheduler's overhead per trial, and the
// whole pipeline's --jobs 2 speedup on the small suite (target >= 1.7x, identical results).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <sys/resource.h>

#include "planner/gripper.h"
#include "validation/run.h"
#include "validation/statistics.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

std::vector<AgreementSample> Samples(int n) {
  std::mt19937_64 rng(1);
  std::vector<AgreementSample> out;
  for (int i = 0; i < n; ++i) {
    AgreementSample s;
    s.group = "obj" + std::to_string(i % 10);
    const double u = double(rng() >> 11) / double(1ull << 53);
    for (const char* m : {"epsilon", "epsilon_inf", "volume", "sigma_min", "facet_centrality"})
      s.metrics[m] = u + double(rng() >> 11) / double(1ull << 53);
    s.held_all = u > 0.5;
    s.empirical_epsilon = u;
    out.push_back(s);
  }
  return out;
}

// The full agreement analysis (5 metrics, overall + 10 objects, 1000 resamples).
void BM_Agreement(benchmark::State& state) {
  const auto samples = Samples(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto r = ComputeAgreement(samples, {"epsilon", "epsilon_inf", "volume", "sigma_min", "facet_centrality"});
    benchmark::DoNotOptimize(r);
  }
  state.counters["trials"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_Agreement)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

// Harness overhead: trials that do nothing, so every second is scheduling, JSONL append
// (fsync) and the final reports.
void BM_HarnessOverheadPerTrial(benchmark::State& state) {
  Suite suite;
  suite.name = "overhead";
  for (int i = 0; i < 10; ++i) suite.objects.push_back({"o" + std::to_string(i), "/dev/null", "", 1.0, ""});
  suite.grippers = {"g"};
  suite.bootstrap_samples = 0;
  Pipeline p;
  p.plan = [](const Suite&, const SuiteUnit&, const std::string&, const std::string&,
              PlanProgress*) -> Expected<PlannedUnit> {
    PlannedUnit u;
    for (int k = 0; k < 20; ++k) u.grasp_ids.push_back(k);
    return u;
  };
  p.simulate = [](const Suite&, const SuiteUnit&, const PlannedUnit&, int, const std::string&, const std::string&) {
    TrialRecord t;
    t.protocols.push_back(ProtocolResult{"close", Outcome::kHeld});
    t.held_all = true;
    return t;
  };
  int run = 0;
  for (auto _ : state) {
    const std::string dir = (fs::temp_directory_path() / ("gc_overhead_" + std::to_string(run++))).string();
    fs::remove_all(dir);
    RunOptions o;
    o.out_dir = dir;
    o.jobs = static_cast<int>(state.range(0));
    auto r = RunSuite(suite, p, o);
    if (!r) state.SkipWithError(r.error().ToString().c_str());
    fs::remove_all(dir);
  }
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(BM_HarnessOverheadPerTrial)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// CPU seconds (user + system) of this process so far, every thread.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// The real pipeline with 1 and 2 jobs: end-to-end trials/s and speedup, and the CPU seconds
// of each (equal work: the speedup is parallelism, not less work). The suite is
// assets/suites/$GRASPCHECK_BENCH_SUITE.json (default: the default suite, the README's run).
// The load average is printed: on a shared machine the wall times mean little above ~1.
void BM_PipelineJobsSpeedup(benchmark::State& state) {
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);  // as `graspcheck run` does (cmd_run.cpp)
  auto pipeline = MakeDefaultPipeline();
  if (!pipeline) {
    state.SkipWithError(pipeline.error().ToString().c_str());
    return;
  }
  const std::string assets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets";
  const char* name = std::getenv("GRASPCHECK_BENCH_SUITE");
  auto suite = LoadSuite(assets + "/suites/" + std::string(name && *name ? name : "default") + ".json", assets);
  if (!suite) {
    state.SkipWithError(suite.error().ToString().c_str());
    return;
  }
  for (auto _ : state) {
    double seconds[3] = {0, 0, 0}, cpu[3] = {0, 0, 0};
    const std::string load_before = LoadAverage();
    size_t trials = 0;
    std::string csv[3];
    for (int jobs : {1, 2}) {
      const std::string dir = (fs::temp_directory_path() / ("gc_speedup_" + std::to_string(jobs))).string();
      fs::remove_all(dir);
      RunOptions o;
      o.out_dir = dir;
      o.jobs = jobs;
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = ProcessCpuSeconds();
      auto r = RunSuite(*suite, *pipeline, o);
      seconds[jobs] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cpu[jobs] = ProcessCpuSeconds() - c0;
      if (!r) {
        state.SkipWithError(r.error().ToString().c_str());
        return;
      }
      trials = r->trials.size();
      csv[jobs] = ReadAll(dir + "/trials.csv");
      fs::remove_all(dir);
    }
    state.counters["trials"] = static_cast<double>(trials);
    state.counters["jobs1_s"] = seconds[1];
    state.counters["jobs2_s"] = seconds[2];
    state.counters["trials_per_s_jobs2"] = trials / seconds[2];
    state.counters["speedup"] = seconds[1] / seconds[2];
    state.counters["jobs1_cpu_s"] = cpu[1];
    state.counters["jobs2_cpu_s"] = cpu[2];
    state.counters["identical"] = csv[1] == csv[2] ? 1 : 0;
    std::printf("pipeline on suite '%s': %zu trials, --jobs 1 %.2f s (%.2f CPU s), --jobs 2 %.2f s (%.2f CPU s), "
                "speedup %.2fx (target 1.7x), results %s; load average %s before, %s after\n",
                suite->name.c_str(), trials, seconds[1], cpu[1], seconds[2], cpu[2], seconds[1] / seconds[2],
                csv[1] == csv[2] ? "identical" : "DIFFERENT", load_before.c_str(), LoadAverage().c_str());
  }
}
BENCHMARK(BM_PipelineJobsSpeedup)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace graspcheck

BENCHMARK_MAIN();
