// Statistics of metric agreement: does an analytic metric predict what holds in physics?
// Every estimate carries a seeded, deterministic 95 % percentile bootstrap interval.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace graspcheck {

// A point estimate with its 95 % bootstrap interval. NaN value: undefined on this sample
// (e.g. ROC-AUC with no positives). lo/hi NaN: too few valid resamples.
struct Interval {
  double value = 0;
  double lo = 0;
  double hi = 0;
  int valid_resamples = 0;  // resamples on which the statistic was defined
};

// Ranks 1..n, ties get the average of the ranks they span.
std::vector<double> AverageRanks(const std::vector<double>& x);

// Mann-Whitney form of the ROC area: P(score_pos > score_neg) + 0.5 P(tie). NaN without
// both classes. scores.size() == labels.size().
double RocAuc(const std::vector<double>& scores, const std::vector<bool>& labels);

struct RocPoint {
  double threshold = 0;  // predict positive when score >= threshold
  double fpr = 0;
  double tpr = 0;
};
// ROC curve from (0,0) to (1,1), one point per distinct score (descending).
std::vector<RocPoint> RocCurve(const std::vector<double>& scores, const std::vector<bool>& labels);

// Spearman rank correlation (Pearson on average ranks). NaN for n < 3 or a constant input.
double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided Fisher exact test on [[a, b], [c, d]]: the sum of the probabilities of every
// table with the same margins no more likely than the observed one.
double FisherExactTwoSided(int a, int b, int c, int d);

// Uniform integer in [0, n) from one raw 64-bit draw (multiply-shift; portable bit for bit).
uint64_t UniformIndex(uint64_t raw, uint64_t n);

// Percentile interval of bootstrap replicates around `value` (NaN replicates dropped; lo/hi NaN
// with fewer than 20 defined replicates or a NaN value).
Interval BootstrapInterval(double value, std::vector<double> replicates, double confidence);

// Linear-interpolation quantile (type 7) of a sorted sample; q in [0, 1].
double SortedQuantile(const std::vector<double>& sorted, double q);

struct AgreementParams {
  int bootstrap_samples = 1000;  // resamples per interval
  uint64_t seed = 20240607;      // bootstrap seed; same seed, same intervals
  int reliability_bins = 5;      // equal-count bins of the metric
  double confidence = 0.95;
  int threads = 1;               // groups (overall, each object) bootstrap in parallel; same results
};

// One trial as the statistics see it. Only trials whose verdict counts (not unstable,
// not invalid-start, no error) should be passed in.
struct AgreementSample {
  std::string group;                      // object name (per-object tables)
  std::string gripper;                    // gripper name (per-gripper tables); "" = none
  std::map<std::string, double> metrics;  // analytic metrics by name
  bool held_all = false;                  // held in every protocol
  double empirical_epsilon = -1;          // from the wrench protocol, < 0 when not measured
  bool predicted_force_closure = false;
};

struct ReliabilityBin {
  double metric_lo = 0, metric_hi = 0, metric_mean = 0;
  int n = 0;
  int held = 0;
  Interval success_rate;  // held / n with its bootstrap interval
};

// Predicted positive (metric > threshold) against held in all protocols.
struct ConfusionTable {
  double threshold = 0;
  int predicted_held = 0;       // predicted positive and held
  int predicted_not_held = 0;   // predicted positive, failed in physics
  int rejected_held = 0;        // predicted negative, held anyway
  int rejected_not_held = 0;    // predicted negative and failed
  Interval accuracy;
  Interval precision;           // P(held | predicted positive)
  Interval negative_predictive; // P(not held | predicted negative)
};

// The bootstrap band of an ROC curve: at each false positive rate of a fixed grid, the
// percentile interval of the true positive rate over the resamples (the curve's step value).
struct RocBandPoint {
  double fpr = 0;
  double tpr_lo = 0;
  double tpr_hi = 0;
};
constexpr int kRocBandPoints = 51;  // fpr 0, 0.02, ..., 1

struct MetricAgreement {
  std::string metric;
  int n = 0;            // trials with this metric
  int held = 0;         // of which held in all protocols
  Interval roc_auc;
  std::vector<RocPoint> roc;
  std::vector<RocBandPoint> roc_band;  // empty when too few resamples had both classes
  // At its threshold the metric predicts the same class for every trial (the volume metric on
  // a run where every grasp has volume > 0): its 2x2 table and accuracy say nothing about the
  // metric and are not scored.
  bool degenerate = false;
  Interval spearman;    // against empirical epsilon
  int spearman_n = 0;   // trials with an empirical epsilon
  std::vector<ReliabilityBin> reliability;
  ConfusionTable table;
};

struct AgreementGroup {
  std::string group;  // "" = overall
  int n = 0;
  int held = 0;
  std::vector<MetricAgreement> metrics;  // in the order of the metric names given
};

struct AgreementReport {
  AgreementGroup overall;
  std::vector<AgreementGroup> per_object;   // sorted by group name
  std::vector<AgreementGroup> per_gripper;  // sorted by gripper name; group = the gripper
  // Only the trials the planner predicted force closure: does a metric still rank the grasps
  // it calls good? group = "force_closure".
  AgreementGroup force_closure_only;
  // The metric with the highest overall ROC-AUC, the runner-up, and the paired-bootstrap
  // interval of the AUC difference (winner minus runner-up).
  std::string winner;
  std::string runner_up;
  Interval auc_margin;
  // Force-closure prediction (the planner's verdict) against the simulated verdict.
  ConfusionTable force_closure;
};

// Threshold for a metric's 2x2 table: 0 for the metrics where "> 0" means force closure
// (MetricThreshold::kPositive in planner/metrics.h), the median otherwise (docs/suite.md).
bool MetricThresholdIsZero(const std::string& metric);

// The whole agreement analysis over `metric_names` (metrics missing from a sample are skipped
// for that sample). Deterministic for a given params.seed.
AgreementReport ComputeAgreement(const std::vector<AgreementSample>& samples,
                                 const std::vector<std::string>& metric_names,
                                 const AgreementParams& params = {});

// Soft labels (validation/perturb.h): a probability of success per item, P(held) over a grasp's
// perturbed samples.
// Wilson score interval of the proportion k / n (z = 1.96: 95 %): value = k / n; all NaN for n = 0.
constexpr double kZ95 = 1.959963984540054;
Interval WilsonInterval(int k, int n, double z = kZ95);

struct SoftReliabilityBin {
  double metric_lo = 0, metric_hi = 0, metric_mean = 0;
  int n = 0;
  Interval mean_p_held;  // mean P(held) of the bin's items with its bootstrap interval
};
struct SoftLabelAgreement {
  std::string metric;
  int n = 0;                                  // items with this metric
  Interval spearman;                          // metric against P(held)
  std::vector<SoftReliabilityBin> reliability;  // equal-count bins of the metric (empty ones left out)
};
// Every metric of `metric_names` against p_held (items missing a metric skipped for it), each
// Spearman and bin mean with a paired bootstrap interval over the items (params' samples and
// bins; resampled from params.seed and `group`). metrics.size() == p_held.size().
std::vector<SoftLabelAgreement> ComputeSoftLabelAgreement(const std::vector<std::map<std::string, double>>& metrics,
                                                          const std::vector<double>& p_held,
                                                          const std::vector<std::string>& metric_names,
                                                          const AgreementParams& params, const std::string& group);

nlohmann::json ToJson(const SoftLabelAgreement& a);
nlohmann::json ToJson(const Interval& i);
nlohmann::json ToJson(const ConfusionTable& t);
nlohmann::json ToJson(const MetricAgreement& m);
nlohmann::json ToJson(const AgreementGroup& g);
nlohmann::json ToJson(const AgreementReport& r);

}  // namespace graspcheck
