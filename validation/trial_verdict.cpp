#include "validation/trial_verdict.h"

#include <algorithm>
#include <set>

#include <Eigen/Geometry>

#include "planner/metrics.h"

namespace graspcheck {

const ProtocolResult* DecidingProtocol(const TrialRecord& t) {
  if (!t.error.empty() || t.held_all) return nullptr;
  for (const auto& p : t.protocols)
    if (p.outcome != Outcome::kHeld && p.outcome != Outcome::kNotRun) return &p;
  return nullptr;
}

std::string TrialOutcome(const TrialRecord& t) {
  if (!t.error.empty()) return "error";
  if (t.held_all) return "held";
  const ProtocolResult* p = DecidingProtocol(t);
  return p ? OutcomeName(p->outcome) : "not-run";
}

int DecidingSnapshot(const TrialRecord& t) {
  if (t.snapshots.empty()) return -1;
  if (const ProtocolResult* p = DecidingProtocol(t)) {
    const std::string suffix = "_" + p->protocol + ".png";
    for (size_t i = 0; i < t.snapshots.size(); ++i) {
      const std::string& s = t.snapshots[i];
      if (s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0)
        return static_cast<int>(i);
    }
  }
  return static_cast<int>(t.snapshots.size()) - 1;  // held, or the deciding protocol has no picture
}

bool TrialCounts(const TrialRecord& t) {
  if (!t.error.empty() || t.protocols.empty()) return false;
  for (const auto& p : t.protocols) {
    if (p.outcome == Outcome::kUnstable) return false;
    if (p.protocol == "close" && p.outcome == Outcome::kInvalidStart) return false;
  }
  return true;
}

void RecordPrediction(const GraspCandidate& grasp, TrialRecord* t) {
  const Eigen::Quaterniond q(grasp.X_OG.linear());
  const Eigen::Vector3d& p = grasp.X_OG.translation();
  std::array<double, 7> x = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  // q and -q are one rotation: spell it with its first nonzero component (w first) positive,
  // and no -0.
  double sign = 1;
  for (int i = 3; i < 7; ++i)
    if (x[i] != 0) {
      sign = x[i] < 0 ? -1 : 1;
      break;
    }
  for (int i = 3; i < 7; ++i) x[i] = sign * x[i] + 0.0;
  t->X_OG = x;
  t->predicted_force_closure = grasp.quality.force_closure;
  t->epsilon = grasp.quality.epsilon;
  t->metrics = MetricsToJson(grasp.quality);
  t->metrics["score"] = grasp.score;
}

bool TrialMetric(const TrialRecord& t, const std::string& name, double* value) {
  if (t.metrics.is_object() && t.metrics.contains(name) && t.metrics[name].is_number()) {
    *value = t.metrics[name].get<double>();
    return true;
  }
  if (t.metrics.is_object() && t.metrics.contains(name) && t.metrics[name].is_null()) return false;  // null: not scored
  if (name == "epsilon") {
    *value = t.epsilon;
    return true;
  }
  return false;
}

std::vector<std::string> MetricNames(const std::vector<TrialRecord>& trials) {
  std::set<std::string> present;
  for (const auto& t : trials) {
    present.insert("epsilon");
    if (t.metrics.is_object())
      for (const auto& [k, v] : t.metrics.items())
        if (v.is_number() && !v.is_boolean() && k != "score") present.insert(k);  // score = the ranking key, a copy
  }
  std::vector<std::string> names;
  for (const MetricInfo& m : Metrics())
    if (present.count(m.name)) names.push_back(m.name);
  for (const auto& m : present)
    if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
  return names;
}

AgreementReport AnalyzeRun(const RunResults& results, int threads) {
  std::vector<AgreementSample> samples;
  const std::vector<std::string> names = MetricNames(results.trials);
  for (const auto& t : results.trials) {
    if (!TrialCounts(t)) continue;
    AgreementSample s;
    s.group = t.object;
    s.gripper = GripperStem(t.gripper);
    for (const auto& m : names) {
      double v;
      if (!TrialMetric(t, m, &v)) continue;
      const MetricInfo* info = FindMetric(m);
      s.metrics[m] = info && info->sign < 0 ? -v : v;  // the statistics take larger as better
    }
    s.held_all = t.held_all;
    s.empirical_epsilon = t.empirical_epsilon;
    s.predicted_force_closure = t.predicted_force_closure;
    samples.push_back(s);
  }
  AgreementParams params;
  params.bootstrap_samples = results.suite.bootstrap_samples;
  params.reliability_bins = results.suite.reliability_bins;
  params.seed = results.suite.seed;
  params.threads = threads;
  return ComputeAgreement(samples, names, params);
}

}  // namespace graspcheck
