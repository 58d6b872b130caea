// Simulation parameter ranges (issue 18): a suite's "sim" overrides are checked for exact types
// and documented ranges, and no protocol can count as held in zero steps.
#include <gtest/gtest.h>

#include "sim/calibration.h"
#include "sim/sim_params.h"
#include "sim/simulate.h"

namespace graspcheck {
namespace {

using nlohmann::json;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(SimParamsRanges, SuiteOverridesOutOfRangeAreNamed) {
  struct Case {
    json sim;
    const char* message;
  };
  const Case cases[] = {
      {{{"time_step", 0}}, "suite.json: /sim/time_step: must be a number in (0, 0.1] s, got 0"},
      {{{"time_step", -1}}, "suite.json: /sim/time_step: must be a number in (0, 0.1] s, got -1"},
      {{{"density", -1000}}, "suite.json: /sim/density: must be a number in (0, 100000] kg/m^3, got -1000"},
      {{{"solver_iterations", 1e12}}, "suite.json: /sim/solver_iterations: must be an integer in [1, 100000]"},
      {{{"solver_iterations", 2.5}}, "suite.json: /sim/solver_iterations: must be an integer in [1, 100000], got 2.5"},
      {{{"wrench_directions", 0}}, "suite.json: /sim/wrench_directions: must be an integer in [1, 1000], got 0"},
      {{{"wrench_directions", -5}}, "suite.json: /sim/wrench_directions: must be an integer in [1, 1000], got -5"},
      {{{"wrench_directions", 1e10}}, "suite.json: /sim/wrench_directions: must be an integer in [1, 1000]"},
      {{{"shake_duration", 0}}, "suite.json: /sim/shake_duration: must be a number in (0, 60] s, got 0"},
      {{{"shake_duration", -1}}, "suite.json: /sim/shake_duration: must be a number in (0, 60] s, got -1"},
      {{{"shake_duration", 1e9}}, "suite.json: /sim/shake_duration: must be a number in (0, 60] s"},
      {{{"gravity6_hold_time", -5}}, "suite.json: /sim/gravity6_hold_time: must be a number in (0, 60] s, got -5"},
      {{{"friction", -1}}, "suite.json: /sim/friction: must be a number in [0, 10], got -1"},
      {{{"time_stepp", 0.001}}, "suite.json: /sim/time_stepp: unknown key"},
      {{{"time_step", "0.001"}}, "suite.json: /sim/time_step: must be a number in (0, 0.1] s, got a string"},
  };
  for (const Case& c : cases) {
    SimParams p;
    const Status st = ApplySimOverrides(c.sim, "suite.json", "/sim", &p);
    ASSERT_FALSE(st.ok()) << c.sim.dump();
    EXPECT_EQ(st.error().code, ErrorCode::kSchemaViolation) << c.sim.dump();
    EXPECT_TRUE(Contains(st.error().message, c.message)) << c.sim.dump() << " -> " << st.error().message;
  }
  SimParams p;
  ASSERT_TRUE(ApplySimOverrides({{"time_step", 0.002}, {"solver_iterations", 50}, {"wrench_directions", 12}}, "s", "/sim", &p).ok());
  EXPECT_EQ(p.world.time_step, 0.002);
  EXPECT_EQ(p.world.solver_iterations, 50);
  EXPECT_EQ(p.wrench.directions, 12);
  // Each value alone is in range, but 60 s at 1 ms is 60,000 steps: fine; the step bound is
  // what the combined check adds.
  EXPECT_TRUE(ApplySimOverrides({{"time_step", 0.001}, {"shake_duration", 60}}, "s", "/sim", &p).ok());
}

TEST(SimParamsRanges, ValidateRefusesZeroLengthProtocols) {
  auto refused = [](auto edit, const char* name) {
    SimParams p;
    edit(&p);
    const Status st = ValidateSimParams(p);
    EXPECT_FALSE(st.ok()) << name;
    if (!st.ok()) {
      EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
      EXPECT_TRUE(Contains(st.error().message, name)) << st.error().message;
    }
  };
  EXPECT_TRUE(ValidateSimParams(SimParams{}).ok());
  refused([](SimParams* p) { p->shake.duration = 0; }, "shake.duration");
  refused([](SimParams* p) { p->shake.duration = -1; }, "shake.duration");
  refused([](SimParams* p) { p->shake.duration = 1e9; }, "shake.duration");  // 2.4e11 steps
  refused([](SimParams* p) { p->gravity6.hold_time = -5; }, "gravity6.hold_time");
  refused([](SimParams* p) { p->wrench.directions = 0; }, "wrench.directions");
  refused([](SimParams* p) { p->wrench.directions = -5; }, "wrench.directions");
  refused([](SimParams* p) { p->world.time_step = 0; }, "world.time_step");
  refused([](SimParams* p) { p->world.time_step = -1; }, "world.time_step");
  refused([](SimParams* p) { p->world.solver_iterations = -727379968; }, "world.solver_iterations");
  refused([](SimParams* p) { p->material.density = -1000; }, "material.density");
}

// The trial itself refuses such parameters (a caller that skips the suite check): an error,
// with no protocol held.
TEST(SimParamsRanges, TrialWithAZeroLengthShakeIsAnError) {
  SimParams p;
  p.shake.duration = 0;
  auto ctx = MakeSimContext(MakeCalibrationJaw(20.0, 0.5), MakeBoxObject(Eigen::Vector3d(0.04, 0.05, 0.04)), p);
  ASSERT_TRUE(ctx.ok()) << ctx.error().ToString();
  const TrialRecord rec = RunTrial(**ctx, PinchAt(Eigen::Vector3d::Zero(), 0.025), StandardProtocols());
  EXPECT_TRUE(Contains(rec.error, "shake.duration")) << rec.error;
  EXPECT_FALSE(rec.held_all);
  for (const auto& pr : rec.protocols) EXPECT_NE(pr.outcome, Outcome::kHeld) << pr.protocol;
}

}  // namespace
}  // namespace graspcheck
