// A results folder: what a run leaves behind, and how it is read back (for resume, merge,
// regress and re-reporting). Layout (docs/suite.md):
//   run.json              suite (resolved), shard, versions: written when the run starts
//   trials.jsonl          one TrialRecord per line, appended as trials finish (crash-safe)
//   units/<key>.json      one UnitResult per object x gripper, written when the unit is done
//   units/<key>/...       that unit's plan, figures, snapshots and contact sheet
//   summary.json, trials.csv, junit.xml, report.html   written at the end
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "sim/trial.h"
#include "validation/statistics.h"
#include "validation/suite.h"

namespace graspcheck {

// What happened to one object x gripper, besides its trials.
struct UnitResult {
  int index = 0;                 // SuiteUnit::index
  std::string key, object, gripper;
  bool ok = true;                // false: the unit failed (bad mesh, no grasp, ...)
  std::string error_code;        // ErrorCodeName, when !ok
  std::string error;             // message, when !ok
  nlohmann::json plan = nlohmann::json::object();  // filter counts, components, mesh hash, ...
  int planned_trials = 0;        // candidates that passed the geometric filters and were simulated
  std::vector<std::string> figures;    // relative to the results folder
  std::string contact_sheet;           // relative path, "" if none
  std::vector<std::string> warnings;
  double plan_seconds = 0;       // wall time of planning (with decomposition)
  double sim_seconds = 0;        // sum of the unit's trial wall times
  double render_seconds = 0;     // figures + contact sheet (snapshots count in sim trials)
};

struct RunTiming {
  double wall_seconds = 0;      // end to end
  double plan_seconds = 0;      // summed over units (CPU-seconds across workers)
  double sim_seconds = 0;
  double render_seconds = 0;
  double report_seconds = 0;
  int jobs = 1;
};

struct RunResults {
  Suite suite;
  Shard shard;                   // {0, 1} for an unsharded or merged run
  std::vector<UnitResult> units;     // in unit order
  std::vector<TrialRecord> trials;   // in unit order, then grasp id
  RunTiming timing;
  // RunSuite's analysis of the trials (what summary.json holds), so that callers need not
  // bootstrap again; empty for folders read back from disk.
  std::optional<AgreementReport> agreement;
};

nlohmann::json ToJson(const UnitResult& u);
UnitResult UnitResultFromJson(const nlohmann::json& j);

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

// Analytic metric of a trial by name ("epsilon" falls back to TrialRecord::epsilon).
bool TrialMetric(const TrialRecord& t, const std::string& name, double* value);

// Metric names present in the trials: epsilon, epsilon_inf, volume, sigma_min,
// facet_centrality first (those present), then any other numeric metric alphabetically.
std::vector<std::string> MetricNames(const std::vector<TrialRecord>& trials);

// The agreement analysis of a run's trials (per object = per object name), bootstrapped on
// `threads` threads (same result for any count).
AgreementReport AnalyzeRun(const RunResults& results, int threads = 1);

// Sorts units by index and trials by (unit order, grasp id); drops duplicate trials
// (same object, gripper, grasp id), keeping the first.
void NormalizeResults(RunResults* results);

// Reads trials.jsonl; a truncated last line (a killed run) is ignored, any other bad line
// is an error. A missing file gives no trials.
Expected<std::vector<TrialRecord>> ReadTrialsJsonl(const std::string& path);

// Everything but timing-free outputs: the CSV, one row per trial per protocol (a trial that
// could not run gets one row with an empty protocol). No wall times, so two runs of the same
// suite give the same bytes.
std::string TrialsCsv(const std::vector<TrialRecord>& trials, const std::vector<std::string>& metric_names);

// JUnit XML: one test case per object x gripper x protocol; a failed unit is an <error>, an
// unstable or crashed trial a <failure>.
std::string JunitXml(const RunResults& results);

// summary.json: verdict (agreement), per-unit results, suite, inputs, versions, seeds and a
// separate "timing" block (the only part that differs between identical runs).
nlohmann::json SummaryJson(const RunResults& results, const AgreementReport& agreement);

// Writes summary.json, trials.csv, junit.xml and report.html (atomically).
Status WriteResultsFolder(const RunResults& results, const std::string& dir);
Status WriteResultsFolder(const RunResults& results, const AgreementReport& agreement, const std::string& dir);

// Reads run.json, units/*.json and trials.jsonl back. kFileNotFound without run.json.
Expected<RunResults> LoadResultsFolder(const std::string& dir);

// run.json content: suite, shard, version.
nlohmann::json RunManifest(const Suite& suite, const Shard& shard);

}  // namespace graspcheck
