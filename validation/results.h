// What a run produces, as values: one UnitResult per object x gripper, the run's timing, and
// RunResults (units, trials, suite, shard). Their JSON forms are read back with named errors:
// a results file whose field has the wrong type is kUnreadableFormat naming the file and the
// field, never an exception.
//
// The rest of a results folder lives by concern:
//   validation/trials_jsonl.h     trials.jsonl: the one writer, the one reader, the torn-line rule
//   validation/trial_verdict.h    how one trial counts and ended (outcome, metrics, analysis)
//   validation/results_writers.h  summary.json, trials.csv, junit.xml, report.html
//   validation/results_folder.h   the folder: layout, run.json, reading back, ownership and lock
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
  double calibration_gate_seconds = 0;  // run's calibration gate (0: not run)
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
  // run's calibration gate (validation/calibration_gate.h): its figures, "skipped", and
  // "labels_released"; empty when the run had none (calibration_gate.json in the folder).
  nlohmann::json calibration_gate = nlohmann::json::object();
  // Warnings from reading the folder back (a torn last line of trials.jsonl).
  std::vector<std::string> warnings;
};

nlohmann::json ToJson(const UnitResult& u);
// `where` names the file (or the place) in the error. Absent fields keep their defaults.
Expected<UnitResult> UnitResultFromJson(const nlohmann::json& j, const std::string& where = "unit result");

nlohmann::json ToJson(const RunTiming& t);
Expected<RunTiming> RunTimingFromJson(const nlohmann::json& j, const std::string& where = "timing");

// Sorts units by index and trials by (unit order, grasp id); drops duplicate trials
// (same object, gripper, grasp id), keeping the first.
void NormalizeResults(RunResults* results);


}  // namespace graspcheck
