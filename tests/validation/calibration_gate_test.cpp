// run's calibration gate (validation/calibration_gate.h): real Bullet checks against analytic
// physics, recorded before any trial; a failed gate marks the labels as not released.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim/calibration.h"
#include "tests/validation/synthetic_pipeline.h"
#include "validation/calibration_gate.h"
#include "validation/results_folder.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using namespace graspcheck::testing;

TEST(CalibrationGate, PassesInTheDefaultWorld) {
  const CalibrationGate g = RunCalibrationGate(SimParams{});
  std::printf("gate: %s in %.2f s\n%s\n", g.passed ? "passed" : "FAILED", g.seconds, g.figures.dump(1).c_str());
  EXPECT_TRUE(g.passed) << g.figures.dump(1);
  const auto& slip = g.figures["slip_threshold"];
  EXPECT_DOUBLE_EQ(slip["predicted_mass"].get<double>(), 2 * kGateMu * kGateGripForce / 9.81);
  EXPECT_LE(std::abs(slip["relative_error"].get<double>()), kSlipThresholdTolerance);
  EXPECT_TRUE(g.figures["free_fall"]["passed"].get<bool>());
  EXPECT_TRUE(g.figures["determinism"]["passed"].get<bool>());
  EXPECT_EQ(g.figures["determinism"]["observed"].get<std::string>().rfind("3 of 3", 0), 0u);
  EXPECT_GT(g.seconds, 0);
}

// A solver of one iteration per step cannot hold the box up to its friction limit: the gate must
// say so (a gate that cannot fail is no gate).
TEST(CalibrationGate, FailsInABrokenWorld) {
  SimParams broken;
  broken.world.solver_iterations = 1;
  const CalibrationGate g = RunCalibrationGate(broken);
  std::printf("1 iteration: slip threshold error %+.1f %%\n",
              100 * g.figures["slip_threshold"]["relative_error"].get<double>());
  EXPECT_FALSE(g.passed) << g.figures.dump(1);
  EXPECT_FALSE(g.figures["slip_threshold"]["passed"].get<bool>());
}

nlohmann::json Summary(const std::string& dir) { return nlohmann::json::parse(ReadAll(dir + "/summary.json")); }

TEST(CalibrationGate, RunRecordsTheGateSkipAndRelease) {
  Suite suite = SyntheticSuite();
  suite.objects.resize(1);
  suite.grippers.resize(1);
  RunOptions o;
  o.calibration_gate = RunOptions::Gate::kRun;
  o.out_dir = FreshDir("gate_run");
  auto r = RunSuite(suite, SyntheticPipeline(), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / kCalibrationGateFile));
  nlohmann::json s = Summary(o.out_dir);
  EXPECT_TRUE(s["labels_released"].get<bool>());
  EXPECT_TRUE(s["calibration_gate"]["passed"].get<bool>());
  EXPECT_FALSE(s["calibration_gate"]["skipped"].get<bool>());
  EXPECT_GT(s["timing"]["calibration_gate_seconds"].get<double>(), 0);
  // --report-only keeps the gate (read back from calibration_gate.json).
  ASSERT_TRUE(ReportFolder(o.out_dir).ok());
  EXPECT_EQ(Summary(o.out_dir)["calibration_gate"], s["calibration_gate"]);

  o.calibration_gate = RunOptions::Gate::kSkip;
  o.out_dir = FreshDir("gate_skip");
  ASSERT_TRUE(RunSuite(suite, SyntheticPipeline(), o).ok());
  s = Summary(o.out_dir);
  EXPECT_TRUE(s["calibration_gate"]["skipped"].get<bool>());
  EXPECT_TRUE(s["labels_released"].get<bool>());

  // The gate runs in the suite's own world: one solver iteration fails it, and the labels are
  // marked as not released (the run still writes them).
  suite.sim = {{"solver_iterations", 1}};
  o.calibration_gate = RunOptions::Gate::kRun;
  o.out_dir = FreshDir("gate_fail");
  r = RunSuite(suite, SyntheticPipeline(), o);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  s = Summary(o.out_dir);
  EXPECT_FALSE(s["labels_released"].get<bool>());
  EXPECT_FALSE(s["calibration_gate"]["passed"].get<bool>());
  EXPECT_FALSE(r->trials.empty());

  o.calibration_gate = RunOptions::Gate::kNone;  // library callers: nothing run, nothing recorded
  o.out_dir = FreshDir("gate_none");
  ASSERT_TRUE(RunSuite(suite, SyntheticPipeline(), o).ok());
  EXPECT_FALSE(Summary(o.out_dir).contains("calibration_gate"));
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / kCalibrationGateFile));
}

}  // namespace
}  // namespace graspcheck
