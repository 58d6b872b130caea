// graspcheck regress BASELINE_DIR CURRENT_DIR: grasp-by-grasp comparison of two runs.
#include <cstdio>
#include <filesystem>

#include "planner/file_io.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/regress.h"

namespace graspcheck::cli {
namespace {
namespace fs = std::filesystem;

int RunRegress(const std::vector<std::string>& argv) {
  std::string bdir, cdir, out;
  RegressTolerances tol;
  Parser p("regress",
           "Compares two results folders grasp by grasp: verdict flips, metric drifts, per-object success\n"
           "rate (Fisher exact test) and timing. Writes regress.md and regress.html into --out (default\n"
           "CURRENT_DIR). Exit code 1 on a regression, 0 otherwise.");
  p.Positional("BASELINE_DIR", &bdir, "the baseline results folder");
  p.Positional("CURRENT_DIR", &cdir, "the results folder to check");
  p.Text("-o,--out", &out, "where regress.md and regress.html go (default CURRENT_DIR)", "DIR");
  p.Real("--metric-rtol", {"metric_rtol", tol.metric_relative, 0.0, false, 1e6, "", "relative drift of an analytic metric"},
         &tol.metric_relative);
  p.Real("--empirical-rtol", {"empirical_rtol", tol.empirical_relative, 0.0, false, 1e6, "",
                              "relative drift of the empirical epsilon"},
         &tol.empirical_relative);
  p.Real("--alpha", {"alpha", tol.alpha, 0.0, true, 1.0, "", "significance of the success-rate test"}, &tol.alpha);
  p.Real("--timing-ratio", {"timing_ratio", tol.timing_ratio, 0.0, true, 1e6, "", "slow-down counted as a timing change"},
         &tol.timing_ratio);
  p.Flag("--fail-on-timing", &tol.fail_on_timing, "a timing change is a regression");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (out.empty()) out = cdir;
  auto base = LoadResultsFolder(bdir);
  if (!base) return Fail(base.error(), "baseline");
  auto cur = LoadResultsFolder(cdir);
  if (!cur) return Fail(cur.error(), "current");
  const RegressReport rep = CompareRuns(*base, *cur, tol);
  if (auto s = MakeDirectories(out); !s) return Fail(kExitIoError, s.error().ToString());
  const std::string md = RegressMarkdown(rep, bdir, cdir);
  if (auto s = WriteFileAtomic((fs::path(out) / "regress.md").string(), md); !s) return Fail(kExitIoError, s.error().ToString());
  if (auto s = WriteFileAtomic((fs::path(out) / "regress.html").string(), RegressHtml(rep, bdir, cdir)); !s)
    return Fail(kExitIoError, s.error().ToString());
  std::printf("regress: %d grasps compared, %zu verdict flips, %zu metric drifts, %zu missing: %s\n",
              rep.compared_trials, rep.flips.size(), rep.drifts.size(), rep.missing.size(),
              rep.regression ? "REGRESSION" : "no regression");
  for (const auto& r : rep.reasons) std::printf("regress:   %s\n", r.c_str());
  std::printf("regress: wrote %s/regress.md and regress.html\n", out.c_str());
  return rep.regression ? kExitFailure : kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("regress", "compare two results folders grasp by grasp (nightly regression)", RunRegress);

}  // namespace graspcheck::cli
