// Cross-protocol agreement: the same grasps judged by several presets (sim/preset.h). Raw
// agreement and Cohen's kappa between every pair of presets, each preset's prevalence, and each
// metric's ROC-AUC and Spearman under each preset, all with seeded 95 % bootstrap intervals.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "validation/results.h"
#include "validation/statistics.h"

namespace graspcheck {

// One trial's verdicts: preset name -> held (presets that excluded the trial are absent).
struct PresetVerdicts {
  std::string object, gripper;
  std::map<std::string, bool> held;
  std::map<std::string, double> metrics;
  double empirical_epsilon = -1;
};

// The trial's verdicts from its record's "presets" object.
PresetVerdicts VerdictsOf(const TrialRecord& t, const std::vector<std::string>& metric_names);

// Cohen's kappa of two binary labelings of the same items: (p_o - p_e) / (1 - p_e). NaN when
// undefined (no items, or p_e = 1: both raters constant and equal).
double CohensKappa(const std::vector<bool>& a, const std::vector<bool>& b);

// Raw agreement and Cohen's kappa of two labelings with their bootstrap intervals (params'
// samples and confidence, resampled from `seed`): {"n", "raw", "kappa"}.
nlohmann::json PairAgreement(const std::vector<bool>& a, const std::vector<bool>& b, const AgreementParams& params,
                             uint64_t seed);

// Imported grasps' dataset labels (TrialRecord::dataset, label >= threshold = the dataset's
// success) against graspcheck's held-in-every-protocol, on the trials that count:
// PairAgreement plus "label_name", "threshold" and "confusion" {label_success_held,
// label_success_failed, label_failure_held, label_failure_failed}; {} without labels.
nlohmann::json DatasetAgreement(const std::vector<TrialRecord>& trials, const AgreementParams& params,
                                double threshold = 0.5);

// The whole analysis; an empty object when no trial carries preset verdicts. Keys: "presets"
// (names, sorted), "prevalence" {name: {n, held, share, per_object, per_gripper}},
// "agreement" [[{n, raw, kappa}]] (row/column order of "presets"), "kappa_range",
// "metrics" {name: {metric: {n, held, roc_auc, spearman}}}, "winner" {name: {metric, runner_up,
// auc_margin}}, "best_preset" {metric: name}, "ranking_changes" (winners differ between presets).
nlohmann::json PresetAgreement(const std::vector<TrialRecord>& trials, const AgreementParams& params);

// The bootstrap parameters a run's preset analysis uses (the suite's samples and seed).
AgreementParams PresetAgreementParams(const Suite& suite);

// The report's section (HTML) for PresetAgreement's JSON; "" when it is empty.
std::string PresetAgreementHtml(const nlohmann::json& analysis);

// The report's section (HTML, id "dataset") for DatasetAgreement's JSON: the confusion matrix,
// raw agreement and kappa with their intervals; "" when it is empty.
std::string DatasetAgreementHtml(const nlohmann::json& agreement);

}  // namespace graspcheck
