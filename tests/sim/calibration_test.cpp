// The simulation against analytic physics (issue 4, "The simulation must prove itself").
#include <gtest/gtest.h>

#include <cstdio>

#include "planner/acd.h"
#include "planner/collision_shape.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"
#include "sim/calibration.h"
#include "validation/validate_run.h"
#include "validation/verdict_set.h"

namespace graspcheck {
namespace {

// Issue 4: the bisected threshold mass must be within +-10 % of 2 mu F / g.
constexpr double kSlipThresholdTolerance = 0.10;

class SlipThreshold : public ::testing::TestWithParam<double> {};

TEST_P(SlipThreshold, MatchesTwoMuF) {
  const double mu = GetParam();
  const double F = 10.0;  // N per finger
  SlipThresholdResult r = CalibrateSlipThreshold(mu, F, SimParams{});
  std::printf("mu %.1f F %.0f N: predicted %.4f kg, sim %.4f kg [%.4f, %.4f], error %+.1f %%\n", mu, F,
              r.predicted_mass, r.sim_mass, r.bracket_low, r.bracket_high, 100 * r.relative_error);
  EXPECT_NEAR(r.predicted_mass, 2 * mu * F / 9.81, 1e-12);
  EXPECT_LT(std::abs(r.relative_error), kSlipThresholdTolerance)
      << "mu " << mu << ": sim threshold " << r.sim_mass << " kg, predicted " << r.predicted_mass << " kg";
  // The bracket itself must straddle the prediction closely (both ends within tolerance).
  EXPECT_GT(r.bracket_high, r.predicted_mass * (1 - kSlipThresholdTolerance));
  EXPECT_LT(r.bracket_low, r.predicted_mass * (1 + kSlipThresholdTolerance));
}

INSTANTIATE_TEST_SUITE_P(Mu, SlipThreshold, ::testing::Values(0.3, 0.5, 1.0));

TEST(Calibration, FrictionlessSphereDrops) {
  ProtocolCheck c = CheckFrictionlessSphereDrops(SimParams{});
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, BoxWithMuOneHoldsGravity6) {
  ProtocolCheck c = CheckBoxHoldsGravity6(SimParams{});
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, LongBarRotatesOutAtLowForceHoldsAtHigh) {
  ProtocolCheck c = CheckBarTorque(SimParams{}, 5.0, 150.0);
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, FreeFall) {
  ProtocolCheck c = CheckFreeFall(SimParams{});
  EXPECT_TRUE(c.passed) << c.expected << " vs " << c.observed;
}

// Issue 4: halving the time step leaves >= 95 % of verdicts unchanged on the bundled objects.
// The set (docs/protocols.md): every bundled object (assets/objects) x the bundled parallel jaw
// and three-finger grippers, the first kGraspsPerPair candidates in the planner's ranked order
// that pass the geometric filters (what `validate` runs; not chosen by outcome), standard
// protocols (close, gravity6, shake), 1/240 s against 1/480 s.
constexpr double kMinVerdictAgreement = 0.95;
constexpr int kGraspsPerPair = 6;

TEST(Calibration, HalvingTheTimeStepKeepsVerdicts) {
  auto cases = BundledVerdictSet(GRASPCHECK_SOURCE_DIR, kGraspsPerPair);
  ASSERT_TRUE(cases.ok()) << cases.error().ToString();
  VerdictAgreement all;
  for (VerdictSetCase& c : *cases) {
    std::vector<std::vector<TrialRecord>> runs;
    const double base_dt = SimParams{}.world.time_step;
    for (double dt : {base_dt, 0.5 * base_dt}) {
      c.job.params = SimParams{};
      c.job.params.world.time_step = dt;
      ValidateOptions opt;
      opt.jobs = 2;
      opt.keep_states = false;
      auto sum = RunValidation(c.job, opt);
      ASSERT_TRUE(sum.ok()) << sum.error().ToString();
      runs.push_back(sum->records);
    }
    const VerdictAgreement v = CompareVerdicts(runs[0], runs[1]);
    for (const std::string& change : v.changes) std::printf("  %s %s %s\n", c.gripper.c_str(), c.object.c_str(), change.c_str());
    std::printf("%-13s %-10s %d of %d verdicts unchanged at dt/2\n", c.gripper.c_str(), c.object.c_str(), v.same, v.total);
    all.Add(v);
  }
  ASSERT_GT(all.total, 0);
  std::printf("time step halving: %d of %d verdicts unchanged (%.1f %%); raw, counting not-run and unstable: %d of %d "
              "(%d unstable in either run)\n",
              all.same, all.total, 100.0 * all.fraction(), all.raw_same, all.raw_total, all.unstable);
  EXPECT_GE(all.fraction(), kMinVerdictAgreement);
}

}  // namespace
}  // namespace graspcheck
