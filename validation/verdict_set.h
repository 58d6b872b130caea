// The bundled verdict set: every bundled object x the bundled parallel jaw and three-contact
// grippers, the first N candidates in the planner's ranked order that pass the geometric filters
// (what `validate` runs; not chosen by outcome). The time-step calibration (issue 4) and the
// settings study (tests/bench/sim_settings_bench.cpp) compare verdicts on it.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "sim/trial.h"
#include "validation/validate_run.h"

namespace graspcheck {

struct VerdictSetCase {
  std::string gripper;  // bundled gripper name
  std::string object;   // bundled object name (assets/objects/NAME.obj)
  ValidationJob job;    // params are SimParams{}; set them before running
};

// The bundled objects the set uses, in its order.
const std::vector<std::string>& VerdictSetObjects();

// Plans each pair (80 candidates, seed 1, whole object) and keeps the first `grasps_per_pair`
// filter-passing candidates; the collision shape is the loop's default decomposition (one hull
// when it fails). `source_dir` is the repository root (assets/ under it).
Expected<std::vector<VerdictSetCase>> BundledVerdictSet(const std::string& source_dir, int grasps_per_pair);
// One pair of the set, planned the same way.
Expected<VerdictSetCase> BundledVerdictCase(const std::string& source_dir, const std::string& gripper,
                                            const std::string& object, int grasps);

// Per-protocol verdicts of two runs of the same trials. A verdict is compared where both runs
// produced one: a protocol not run (close failed) is the close verdict's consequence, and
// unstable is no verdict at all (never success or failure). Raw counts include those.
struct VerdictAgreement {
  int same = 0, total = 0;          // compared verdicts
  int raw_same = 0, raw_total = 0;  // every protocol slot
  int unstable = 0;                 // slots unstable in either run
  std::vector<std::string> changes; // "grasp 12 shake: held -> slipped (3.1 mm 2.0 deg / 11.2 mm 4.0 deg)"
  double fraction() const { return total > 0 ? static_cast<double>(same) / total : 0.0; }
  void Add(const VerdictAgreement& o);
};
VerdictAgreement CompareVerdicts(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b);

}  // namespace graspcheck
