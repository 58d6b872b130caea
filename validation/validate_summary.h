// validate.json: what `graspcheck validate` ran and how the trials ended, per protocol and
// against the planner's force-closure prediction.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/trial.h"
#include "validation/results.h"
#include "validation/validate_run.h"

namespace graspcheck {

struct OutcomeCounts {
  std::map<std::string, std::map<std::string, int>> per_protocol;  // protocol -> outcome name -> trials
  // Trials that ran (no error): predicted force closure x held in every protocol.
  int fc_held = 0, fc_failed = 0, not_fc_held = 0, not_fc_failed = 0;
};
OutcomeCounts CountOutcomes(const std::vector<TrialRecord>& records);

// The validate.json document.
nlohmann::json ValidateSummaryJson(const ValidationInputs& inputs, const ValidationJob& job, const ValidateSummary& sum,
                                   const OutcomeCounts& counts, int jobs, const std::vector<std::string>& notes);

// validate's trials as the results of a suite of one unit (the job's object and gripper and
// protocols, the statistics' defaults: AgreementParams' seed and samples, as validate.json's
// dataset_agreement uses), for report.html.
RunResults ValidationRunResults(const ValidationJob& job, const ValidateSummary& sum, int jobs);

}  // namespace graspcheck
