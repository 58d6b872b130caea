// graspcheck calibrate: the simulation against analytic physics, printed as a table
// (the same experiments as tests/sim/calibration_test.cpp; docs/protocols.md).
#include <cmath>
#include <cstdio>

#include "planner/file_io.h"
#include "sim/calibration.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {
namespace {

int RunCalibrate(const std::vector<std::string>& argv) {
  SimParams params;
  double F = 10.0;
  std::string out;
  Parser p("calibrate",
           "Checks the simulator against closed-form physics: slip threshold m g = 2 mu F for mu in\n"
           "{0.3, 0.5, 1.0} with a prismatic and a revolute jaw (bisected, must be within +-10 %), a\n"
           "frictionless sphere drops, a mu = 1 box holds gravity6, a long bar rotates out at low grip\n"
           "force and holds at high, free fall follows g t^2 / 2 and a trial repeats bit for bit. Exit code 1 when a check fails.");
  p.Real("--grip-force", {"grip_force", F, 0.0, true, 1e5, "N", "grip force per finger"}, &F);
  p.Real("--time-step", settings::kTimeStep, &params.world.time_step);
  p.Int("--solver-iterations", settings::kSolverIterations, &params.world.solver_iterations);
  p.Text("-o,--out", &out, "also write the results as JSON", "FILE.json");
  if (int rc = p.Parse(argv); rc >= 0) return rc;

  bool all = true;
  nlohmann::json report = {{"time_step", params.world.time_step},
                            {"solver_iterations", params.world.solver_iterations},
                            {"grip_force", F}};
  // The prismatic jaw, then the revolute jaw (F the pad force; its joint torque is F x lever arm).
  for (const bool revolute : {false, true}) {
    std::printf("%sslip threshold, %s jaw: box pinched through its COM, gravity along the pads, F = %.1f N per pad\n",
                revolute ? "\n" : "", revolute ? "revolute" : "prismatic", F);
    std::printf("  %-5s %-14s %-14s %-22s %-8s %s\n", "mu", "2muF/g (kg)", "sim (kg)", "bracket (kg)", "error", "verdict");
    for (double mu : {0.3, 0.5, 1.0}) {
      SlipThresholdResult r =
          revolute ? CalibrateRevoluteSlipThreshold(mu, F, params) : CalibrateSlipThreshold(mu, F, params);
      const bool ok = std::abs(r.relative_error) <= kSlipThresholdTolerance;
      all = all && ok;
      std::printf("  %-5.1f %-14.4f %-14.4f [%.4f, %.4f]       %+6.1f %%  %s\n", mu, r.predicted_mass, r.sim_mass,
                  r.bracket_low, r.bracket_high, 100 * r.relative_error, ok ? "pass" : "FAIL");
      report[revolute ? "revolute_slip_threshold" : "slip_threshold"].push_back(
          {{"mu", mu}, {"predicted_mass", r.predicted_mass}, {"sim_mass", r.sim_mass},
           {"bracket", {r.bracket_low, r.bracket_high}}, {"relative_error", r.relative_error}, {"trials", r.trials},
           {"passed", ok}});
    }
  }
  std::printf("\nchecks:\n");
  for (const ProtocolCheck& c : {CheckFrictionlessSphereDrops(params), CheckBoxHoldsGravity6(params),
                                 CheckBarTorque(params, 5.0, 150.0), CheckFreeFall(params), CheckDeterminism(params)}) {
    all = all && c.passed;
    std::printf("  %-30s %s\n      expected: %s\n      observed: %s\n", c.name.c_str(), c.passed ? "pass" : "FAIL",
                c.expected.c_str(), c.observed.c_str());
    report["checks"].push_back({{"name", c.name}, {"passed", c.passed}, {"expected", c.expected}, {"observed", c.observed}});
  }
  report["passed"] = all;
  if (!out.empty())
    if (auto st = WriteFileAtomic(out, report.dump(1) + "\n"); !st.ok())
      return Fail(kExitIoError, st.error().ToString());
  std::printf("\ncalibration: %s\n", all ? "all checks pass" : "SOME CHECKS FAIL");
  return all ? kExitOk : kExitFailure;
}

}  // namespace

GRASPCHECK_COMMAND("calibrate", "check the simulator against analytic physics (slip, friction, torque, free fall)",
                   RunCalibrate);

}  // namespace graspcheck::cli
