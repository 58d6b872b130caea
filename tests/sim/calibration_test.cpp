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
  int same = 0, total = 0, raw_same = 0, raw_total = 0, unstable = 0;
  const char* objects[] = {"box",   "bottle", "cylinder", "glass",   "l_bracket",
                           "mug",   "sphere", "t_handle", "torus",   "u_bracket"};
  for (const char* gripper : {"parallel_jaw", "three_contact"})
    for (const char* name : objects) {
      Scene scene = SceneFromMesh(std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/" + name + ".obj");
      scene.gripper = gripper;
      auto problem = MakePlanningProblem(scene, LoadOptions{});
      ASSERT_TRUE(problem.ok()) << name << ": " << problem.error().ToString();
      PlanParams pp;
      pp.candidates = 80;
      PlanResult plan = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, pp);
      ValidationJob job;
      job.gripper = problem->gripper;
      job.object.name = name;
      job.object.mass = problem->object_mass;
      job.object.rho = problem->rho;
      auto d = DecomposeConvex(problem->object_O, PlanLoopParams::DefaultLoopAcdParams());
      auto shape = d ? MakeCollisionShape(*d) : MakeHullCollisionShape(problem->object_O);
      ASSERT_TRUE(shape.ok()) << name;
      job.object.shape = *shape;
      for (const auto& c : plan.candidates)
        if (c.filters.geometric_ok() && static_cast<int>(job.grasps.size()) < kGraspsPerPair) job.grasps.push_back(c);
      std::vector<std::vector<TrialRecord>> runs;
      const double base_dt = SimParams{}.world.time_step;
      for (double dt : {base_dt, 0.5 * base_dt}) {
        job.params = SimParams{};
        job.params.world.time_step = dt;
        ValidateOptions opt;
        opt.jobs = 2;
        opt.keep_states = false;
        auto sum = RunValidation(job, opt);
        ASSERT_TRUE(sum.ok()) << sum.error().ToString();
        runs.push_back(sum->records);
      }
      // A verdict is compared where both runs produced one: a protocol not run (close failed)
      // is the close verdict's consequence, not another verdict; unstable is no verdict at all
      // (issue 4: never success or failure). Raw counts are printed too.
      int obj_same = 0, obj_total = 0;
      for (size_t i = 0; i < runs[0].size(); ++i)
        for (size_t p = 0; p < runs[0][i].protocols.size(); ++p) {
          const ProtocolResult &ra = runs[0][i].protocols[p], &rb = runs[1][i].protocols[p];
          const Outcome a = ra.outcome, b = rb.outcome;
          ++raw_total;
          raw_same += a == b;
          if (a == Outcome::kUnstable || b == Outcome::kUnstable) ++unstable;
          if (a == Outcome::kNotRun || b == Outcome::kNotRun || a == Outcome::kUnstable || b == Outcome::kUnstable)
            continue;
          ++obj_total;
          obj_same += a == b;
          if (a != b)
            std::printf("  %s %s grasp %d %s: %s -> %s (%.1f mm %.1f deg / %.1f mm %.1f deg)\n", gripper, name,
                        runs[0][i].grasp_id, ra.protocol.c_str(), OutcomeName(a), OutcomeName(b),
                        1e3 * ra.max_translation, ra.max_rotation * 180 / 3.14159265358979,
                        1e3 * rb.max_translation, rb.max_rotation * 180 / 3.14159265358979);
        }
      std::printf("%-13s %-10s %d of %d verdicts unchanged at dt/2\n", gripper, name, obj_same, obj_total);
      same += obj_same;
      total += obj_total;
    }
  ASSERT_GT(total, 0);
  std::printf("time step halving: %d of %d verdicts unchanged (%.1f %%); raw, counting not-run and unstable: %d of %d "
              "(%d unstable in either run)\n",
              same, total, 100.0 * same / total, raw_same, raw_total, unstable);
  EXPECT_GE(double(same) / total, kMinVerdictAgreement);
}

}  // namespace
}  // namespace graspcheck
