// How one trial counts and how it ended: the verdict helpers every report, CSV, contact sheet
// and statistic uses, and the agreement analysis of a run's trials.
#pragma once

#include <string>
#include <vector>

#include "planner/grasp.h"
#include "sim/trial.h"
#include "validation/results.h"
#include "validation/statistics.h"

namespace graspcheck {

// Trials whose verdict counts for the statistics: ran, no error, no protocol unstable, and a
// valid start. The rest are reported, never counted as success or failure.
bool TrialCounts(const TrialRecord& t);

// The protocol whose outcome decided a trial that did not hold: the first one that ran and did
// not hold. Null when the trial held in everything that ran, failed with an error, or ran nothing.
const ProtocolResult* DecidingProtocol(const TrialRecord& t);

// How a trial ended, in one word: "error", "held" (every protocol that ran held), else the
// outcome of the first protocol that did not hold ("slipped", "dropped", ...), else "not-run".
std::string TrialOutcome(const TrialRecord& t);

// The snapshot that shows how the trial ended: the one taken at the end of the protocol whose
// outcome TrialOutcome gives (its file name ends in "_<protocol>.png", as RenderTrialSnapshots
// names them), else the last one. An index into t.snapshots; -1 when there are none. A contact
// sheet cell that shows it has the trial's outcome in its caption and in its picture's frame.
int DecidingSnapshot(const TrialRecord& t);

// The planner's prediction for a trial of `grasp`, the one writer of a record's analytic fields:
// the planned pose X_OG, predicted_force_closure, epsilon, and metrics = every metric of
// planner/metrics.h plus "score" (the ranking key the grasp was chosen by).
void RecordPrediction(const GraspCandidate& grasp, TrialRecord* t);

// Analytic metric of a trial by name ("epsilon" falls back to TrialRecord::epsilon).
bool TrialMetric(const TrialRecord& t, const std::string& name, double* value);

// Metric names present in the trials: the metrics of planner/metrics.h first, in its order
// (those present), then any other numeric metric alphabetically ("score" is not one: it is a
// copy of the ranking metric).
std::vector<std::string> MetricNames(const std::vector<TrialRecord>& trials);

// The agreement analysis of a run's trials (per object = per object name), bootstrapped on
// `threads` threads (same result for any count).
AgreementReport AnalyzeRun(const RunResults& results, int threads = 1);

}  // namespace graspcheck
