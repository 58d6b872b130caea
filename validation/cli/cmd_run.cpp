// graspcheck run [SUITE] [--out DIR] [--jobs N] [--shard K/N] [--resume DIR]: the main job.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "planner/gripper.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/progress.h"
#include "validation/results_folder.h"
#include "validation/run.h"
#include "validation/trial_verdict.h"

namespace graspcheck::cli {
namespace {
namespace fs = std::filesystem;

constexpr const char* kDefaultOut = "results/latest";

constexpr const char* kAbout =
    "Plans, simulates and renders every object x gripper of SUITE, then writes one results folder:\n"
    "summary.json, trials.csv, junit.xml, report.html (docs/suite.md). SUITE is a suite file or the name\n"
    "of a bundled suite (assets/suites/NAME.json); default: assets/suites/default.json.\n"
    "A finished run in --out is replaced; an unfinished one is kept for --resume unless --overwrite.\n"
    "Results are identical for any --jobs. --trace writes the schedule as Chrome trace-event JSON\n"
    "(chrome://tracing, ui.perfetto.dev). --report-only DIR rewrites summary, CSV, JUnit and report from\n"
    "DIR's trials. Before the first trial a calibration gate (a fast subset of `graspcheck calibrate`: slip\n"
    "threshold at one mu, free fall, determinism) checks the simulator; when it fails the labels are marked as\n"
    "not released in summary.json and the exit code is 1 (--skip-calibration-gate skips it, and says so there).";

int RunRun(const std::vector<std::string>& argv) {
  std::string suite_arg, out = kDefaultOut, shard, resume_dir, report_only, trace, mode;
  int jobs = static_cast<int>(settings::kJobs.default_value);
  double period = settings::kProgressPeriod.default_value;
  bool overwrite = false, strict = false, skip_gate = false;
  Parser p("run", kAbout);
  p.Positional("SUITE", &suite_arg, "suite file or bundled suite name", /*required=*/false);
  p.Text("-o,--out", &out, std::string("results folder [default ") + kDefaultOut + "]", "DIR");
  p.Int("-j,--jobs", settings::kJobs, &jobs);
  p.Text("--shard", &shard, "run only the K-th of N parts (0-based); combine with `graspcheck merge`", "K/N");
  p.Text("--resume", &resume_dir, "finish an interrupted run in DIR without redoing finished trials", "DIR");
  p.Flag("--overwrite", &overwrite, "replace an unfinished run in --out instead of refusing");
  p.Text("--progress", &mode,
         "bar (default on a terminal: redrawn every second, as wide as the terminal), plain (default otherwise: "
         "a line every --progress-period seconds) or none",
         "bar|plain|none");
  p.Real("--progress-period", settings::kProgressPeriod, &period);
  p.Flag("--strict", &strict, "exit 1 when an object failed (bad mesh, no grasp, simulation blow-up)");
  p.Text("--trace", &trace, "write the schedule as Chrome trace-event JSON", "FILE");
  p.Text("--report-only", &report_only, "rewrite the report of DIR from its trials", "DIR");
  p.Flag("--skip-calibration-gate", &skip_gate,
         "do not run the calibration gate before the trials (the skip is recorded in summary.json)");
  if (int rc = p.Parse(argv); rc >= 0) return rc;

  if (p.Given("--report-only")) {
    auto r = ReportFolder(report_only);
    if (!r) return Fail(r.error());
    for (const auto& w : r->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
    std::printf("run: rewrote the report of %s (%zu trials)\n", report_only.c_str(), r->trials.size());
    return kExitOk;
  }
  if (mode.empty()) mode = isatty(fileno(stderr)) ? "bar" : "plain";
  if (mode == "lines") mode = "plain";  // the name before 0.1.0+
  if (mode != "bar" && mode != "plain" && mode != "none")
    return Fail(kExitUsage, "bad_value: --progress must be bar, plain or none, got '" + mode + "'");

  RunOptions options;
  options.jobs = jobs;
  options.trace_path = trace;
  options.calibration_gate = skip_gate ? RunOptions::Gate::kSkip : RunOptions::Gate::kRun;
  if (p.Given("--shard")) {
    auto s = ParseShard(shard);
    if (!s) return Fail(kExitUsage, "bad_value: " + s.error().message);
    options.shard = *s;
  }

  const std::string asset_dir = AssetDirectory();
  Suite suite;
  if (p.Given("--resume")) {
    options.out_dir = resume_dir;
    options.resume = true;
    if (p.Given("--out") && out != options.out_dir)
      return Fail(kExitUsage, "bad_flag_combination: --resume DIR writes into DIR; do not also give --out");
    auto loaded = LoadResultsFolder(options.out_dir);
    if (!loaded) return Fail(loaded.error(), "--resume");
    suite = loaded->suite;
    if (!p.Given("--shard")) options.shard = loaded->shard;
  } else {
    if (!suite_arg.empty()) {
      std::string path = suite_arg;
      std::error_code ec;
      if (!fs::exists(path, ec)) {
        const fs::path bundled = fs::path(asset_dir) / "suites" / (path + ".json");
        if (fs::exists(bundled, ec)) path = bundled.string();
      }
      auto s = LoadSuite(path, asset_dir);
      if (!s) return Fail(s.error());
      suite = *s;
    } else {
      const fs::path bundled = fs::path(asset_dir) / "suites" / "default.json";
      std::error_code ec;
      auto s = fs::exists(bundled, ec) ? LoadSuite(bundled.string(), asset_dir) : DefaultSuite(asset_dir);
      if (!s) return Fail(s.error());
      suite = *s;
    }
    options.out_dir = out;
    // A finished run is replaced (the README's command is idempotent); an unfinished one is
    // kept for --resume unless --overwrite says otherwise.
    options.replace = overwrite ? RunOptions::Replace::kAny : RunOptions::Replace::kFinished;
  }

  // One level of parallelism: the harness's workers. OSMesa contexts share one llvmpipe
  // screen, so with LP_NUM_THREADS=1 every worker's snapshots queue on a single shared
  // rasteriser thread (measured: --jobs 2 only 1.15x faster than --jobs 1 on the default
  // suite). 0 rasterises in the calling thread, so workers render in parallel (1.97x).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  auto pipeline = MakeDefaultPipeline();
  if (!pipeline) return Fail(kExitFailure, pipeline.error().ToString());

  // The run reports on a clock of its own (every second for the bar, every --progress-period
  // seconds for plain lines), also while a long planning step runs; this only prints.
  if (mode != "none") {
    options.progress_period = mode == "bar" ? 1.0 : period;
    options.progress = [mode](const ProgressState& s) {
      if (mode == "bar") {
        std::fprintf(stderr, "\r%s\x1b[K", FormatProgressBar(s, TerminalColumns(fileno(stderr))).c_str());
        std::fflush(stderr);
      } else {
        std::fprintf(stderr, "%s\n", FormatProgressLine(s).c_str());
        std::fflush(stderr);
      }
    };
  }
  std::fprintf(stderr, "run: suite '%s', %zu objects x %zu grippers, shard %d/%d, %d job(s)\nrun: into %s\n",
               suite.name.c_str(), suite.objects.size(), suite.grippers.size(), options.shard.index,
               options.shard.count, options.jobs, options.out_dir.c_str());
  auto r = RunSuite(suite, *pipeline, options);
  if (mode == "bar") std::fprintf(stderr, "\n");
  if (!r) return Fail(r.error());
  int failed = 0;
  for (const auto& u : r->units)
    if (!u.ok) {
      ++failed;
      std::fprintf(stderr, "run: %s failed: %s: %s\n", u.key.c_str(), u.error_code.c_str(), u.error.c_str());
    }
  const AgreementReport a = r->agreement ? *r->agreement : AnalyzeRun(*r, options.jobs);
  std::printf("run: %zu trials in %.1f s (%.2f trials/s, %d job(s)); %zu units, %d failed\n", r->trials.size(),
              r->timing.wall_seconds, r->timing.wall_seconds > 0 ? r->trials.size() / r->timing.wall_seconds : 0.0,
              r->timing.jobs, r->units.size(), failed);
  if (!a.winner.empty()) {
    for (const auto& m : a.overall.metrics)
      if (m.metric == a.winner)
        std::printf("run: best metric %s, ROC-AUC %.3f [%.3f, %.3f]", m.metric.c_str(), m.roc_auc.value, m.roc_auc.lo,
                    m.roc_auc.hi);
    std::printf("\n");
    if (!a.runner_up.empty())
      std::printf("run: ahead of %s by %.3f [%.3f, %.3f]\n", a.runner_up.c_str(), a.auc_margin.value, a.auc_margin.lo,
                  a.auc_margin.hi);
  }
  std::printf("run: report %s\n", (fs::path(options.out_dir) / "report.html").string().c_str());
  const nlohmann::json& gate = r->calibration_gate;
  if (gate.value("skipped", false)) std::fprintf(stderr, "run: calibration gate skipped (recorded in summary.json)\n");
  else
    std::printf("run: calibration gate %s in %.2f s (%.1f %% of the run)\n", gate.value("passed", false) ? "passed" : "FAILED",
                r->timing.calibration_gate_seconds,
                r->timing.wall_seconds > 0 ? 100 * r->timing.calibration_gate_seconds / r->timing.wall_seconds : 0.0);
  if (!gate.value("labels_released", true)) {
    std::fprintf(stderr, "run: the calibration gate failed: the labels are NOT released (summary.json labels_released "
                         "false; calibration_gate.json has the figures)\n");
    return kExitFailure;
  }
  return failed > 0 && strict ? kExitFailure : kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("run", "the main job: plan, simulate and report on a suite", RunRun);

}  // namespace graspcheck::cli
