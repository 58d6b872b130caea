// Nightly regression: two runs of the same suite compared grasp by grasp.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "validation/results_folder.h"

namespace graspcheck {

struct RegressTolerances {
  // Analytic metrics are deterministic; this only absorbs last-bit differences between
  // compilers or libm versions.
  double metric_relative = 1e-6;
  double metric_absolute = 1e-9;
  // Empirical epsilon comes from a ramped wrench: a 5 % change is beyond one ramp step.
  double empirical_relative = 0.05;
  double empirical_absolute = 1e-3;
  // Per-object success-rate change is a regression when it falls and Fisher's p < alpha.
  double alpha = 0.05;
  // Wall-time ratio (current / baseline) reported as a timing change.
  double timing_ratio = 1.5;
  bool fail_on_timing = false;  // timing is noisy on shared machines: report only by default
};

struct VerdictFlip {
  std::string object, gripper, protocol;  // protocol "all" = held in every protocol; "preset:NAME" a preset's verdict
  int grasp_id = 0;
  std::string baseline, current;          // outcome names (or held/failed for "all")
};

struct MetricDrift {
  std::string object, gripper, metric;
  int grasp_id = 0;
  double baseline = 0, current = 0;
};

struct RateChange {
  std::string object;
  int baseline_held = 0, baseline_n = 0, current_held = 0, current_n = 0;
  double p_value = 1;      // two-sided Fisher exact
  bool regression = false; // fell with p < alpha
};

struct TimingChange {
  std::string what;        // "wall", "planning", "simulation", "rendering", "trials/s"
  double baseline = 0, current = 0;
  double ratio = 1;        // current / baseline (for trials/s: baseline / current)
  bool flagged = false;    // beyond timing_ratio
};

struct RegressReport {
  std::vector<VerdictFlip> flips;
  std::vector<MetricDrift> drifts;
  std::vector<RateChange> rates;
  std::vector<TimingChange> timing;
  std::vector<std::string> missing;        // grasps or units in the baseline, absent now
  std::vector<std::string> added;          // new in the current run (not a regression)
  std::vector<std::string> newly_failed;   // units that ran in the baseline and fail now
  bool suite_differs = false;              // the two runs used different suites
  int compared_trials = 0;
  bool regression = false;                 // what the exit code reflects
  std::vector<std::string> reasons;        // why regression is true
};

RegressReport CompareRuns(const RunResults& baseline, const RunResults& current, const RegressTolerances& tol = {});

std::string RegressMarkdown(const RegressReport& report, const std::string& baseline_dir, const std::string& current_dir);
std::string RegressHtml(const RegressReport& report, const std::string& baseline_dir, const std::string& current_dir);

}  // namespace graspcheck
