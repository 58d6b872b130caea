#include "validation/calibration_gate.h"

#include <chrono>
#include <cmath>

#include "sim/calibration.h"

namespace graspcheck {

CalibrationGate RunCalibrationGate(const SimParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationGate g;
  const SlipThresholdResult slip = CalibrateSlipThreshold(kGateMu, kGateGripForce, params, kGateBisections);
  const bool slip_ok = std::abs(slip.relative_error) <= kSlipThresholdTolerance;
  auto check = [](const ProtocolCheck& c) {
    return nlohmann::json{{"passed", c.passed}, {"expected", c.expected}, {"observed", c.observed}};
  };
  const ProtocolCheck fall = CheckFreeFall(params), same = CheckDeterminism(params);
  g.passed = slip_ok && fall.passed && same.passed;
  g.figures = {{"passed", g.passed},
               {"time_step", params.world.time_step},
               {"solver_iterations", params.world.solver_iterations},
               {"slip_threshold",
                {{"passed", slip_ok},
                 {"mu", slip.mu},
                 {"grip_force", slip.grip_force},
                 {"predicted_mass", slip.predicted_mass},
                 {"sim_mass", slip.sim_mass},
                 {"bracket", {slip.bracket_low, slip.bracket_high}},
                 {"relative_error", slip.relative_error},
                 {"tolerance", kSlipThresholdTolerance},
                 {"trials", slip.trials}}},
               {"free_fall", check(fall)},
               {"determinism", check(same)}};
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

}  // namespace graspcheck
