// Soft labels in the report: each grasp's P(held) per label (validation/perturb.h), and each
// metric's Spearman against it and its reliability curve (mean P(held) in equal-count bins of the
// metric), with bootstrap intervals. summary.json, validate.json and report.html hold the same
// numbers.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/trial.h"
#include "validation/statistics.h"

namespace graspcheck {

// {} when no trial carries soft labels. Keys: "params" (the first labelled record's), "labels"
// (names: "standard", then the presets), "grasps" [{object, gripper, grasp_id, p_held}] in trial
// order, "p_held" {label: {"grasps", "mean"}}, "metrics" {label: [ToJson(SoftLabelAgreement), ...]}
// in MetricNames' order. Trials with an error or without soft labels are left out; a grasp counts
// for a label when at least one of its samples judged it.
nlohmann::json SoftLabelAnalysis(const std::vector<TrialRecord>& trials, const AgreementParams& params);

// The report's section (HTML, id "soft-labels") for SoftLabelAnalysis's JSON; "" when it is empty.
std::string SoftLabelHtml(const nlohmann::json& analysis);

}  // namespace graspcheck
