// run's calibration gate (issue 15): before any label is written, a fast subset of `graspcheck
// calibrate` (sim/calibration.h, the one home of the checks) on the run's own world: the slip
// threshold at one mu, free fall and determinism. summary.json records its figures; a failed gate
// marks the run's labels as not released and makes `run` exit 1; `run --skip-calibration-gate`
// skips it and the skip is recorded (docs/protocols.md, "Calibration gate").
#pragma once

#include <nlohmann/json.hpp>

#include "sim/sim_params.h"

namespace graspcheck {

// The gate's slip check: mu and grip force of the pinched box, bisection steps.
constexpr double kGateMu = 0.5;
constexpr double kGateGripForce = 10.0;  // N
constexpr int kGateBisections = 5;       // the bracket's width: 1/32 of [0.5, 1.5] x 2 mu F / g

struct CalibrationGate {
  bool passed = false;
  // {"passed", "time_step", "solver_iterations", "slip_threshold": {...}, "free_fall": {...},
  //  "determinism": {...}}: deterministic figures only (its time is `seconds`).
  nlohmann::json figures;
  double seconds = 0;
};

// Runs the gate in the world `params` describes (the run's time step and solver iterations).
CalibrationGate RunCalibrationGate(const SimParams& params);

}  // namespace graspcheck
