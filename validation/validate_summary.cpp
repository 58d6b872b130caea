#include "validation/validate_summary.h"

#include "planner/version.h"
#include "validation/perturb_labels.h"
#include "validation/preset_agreement.h"

namespace graspcheck {

OutcomeCounts CountOutcomes(const std::vector<TrialRecord>& records) {
  OutcomeCounts c;
  for (const auto& r : records) {
    for (const auto& p : r.protocols) ++c.per_protocol[p.protocol][OutcomeName(p.outcome)];
    if (!r.error.empty()) continue;
    (r.predicted_force_closure ? (r.held_all ? c.fc_held : c.fc_failed) : (r.held_all ? c.not_fc_held : c.not_fc_failed))++;
  }
  return c;
}

nlohmann::json ValidateSummaryJson(const ValidationInputs& in, const ValidationJob& job, const ValidateSummary& sum,
                                   const OutcomeCounts& c, int jobs, const std::vector<std::string>& notes) {
  nlohmann::json j = {{"graspcheck_version", Version()},
          {"grasps_file", in.grasps_path},
          {"object", job.object.name},
          {"object_description", ObjectDescriptionToJson(job.description)},
          {"gripper", job.gripper ? job.gripper->profile.name : ""},
          {"protocols", job.protocols},
          {"collision", in.collision},
          {"collision_pieces", static_cast<int>(job.object.shape.pieces.size())},
          {"collision_volume_ratio", job.object.shape.volume_ratio},
          {"collision_hausdorff", job.object.shape.hausdorff},
          {"collision_budget_met", job.object.shape.budget_met},
          {"trials", static_cast<int>(sum.records.size())},
          {"ran", sum.ran},
          {"resumed", sum.resumed},
          {"errors", sum.errors},
          {"unstable", sum.unstable},
          {"jobs", jobs},
          {"seconds", sum.seconds},
          {"trials_per_second", sum.trials_per_second},
          {"outcomes", c.per_protocol},
          {"force_closure_vs_held",
           {{"fc_held", c.fc_held}, {"fc_failed", c.fc_failed}, {"not_fc_held", c.not_fc_held},
            {"not_fc_failed", c.not_fc_failed}}},
          {"sim_params", job.params.ToJson()},
          {"notes", notes}};
  // Protocol presets: their agreement on these grasps (only when presets ran).
  if (auto presets = PresetAgreement(sum.records, AgreementParams{}); !presets.empty()) j["presets"] = presets;
  // Soft labels (--perturb): P(held) per grasp, Spearman and reliability per metric.
  if (auto soft = SoftLabelAnalysis(sum.records, AgreementParams{}); !soft.empty()) j["soft_labels"] = soft;
  // Imported grasps: the dataset's own labels against graspcheck's verdicts (docs/datasets.md).
  if (auto d = DatasetAgreement(sum.records, AgreementParams{}); !d.empty()) j["dataset_agreement"] = d;
  return j;
}

RunResults ValidationRunResults(const ValidationJob& job, const ValidateSummary& sum, int jobs) {
  RunResults r;
  const AgreementParams stats;
  r.suite.name = "validate " + job.object.name;
  r.suite.protocols = job.protocols;
  r.suite.seed = stats.seed;
  r.suite.bootstrap_samples = stats.bootstrap_samples;
  r.suite.reliability_bins = stats.reliability_bins;
  UnitResult u;
  u.object = job.object.name;
  u.gripper = job.gripper ? job.gripper->profile.name : "";
  u.key = u.object + "__" + u.gripper;
  u.planned_trials = static_cast<int>(sum.records.size());
  for (const auto& t : sum.records) u.sim_seconds += t.wall_time;
  r.units = {u};
  r.trials = sum.records;
  r.timing.wall_seconds = sum.seconds;
  r.timing.sim_seconds = u.sim_seconds;
  r.timing.jobs = jobs;
  return r;
}

}  // namespace graspcheck
