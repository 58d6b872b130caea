// The main job: run a suite (or one shard of it) into a results folder. For each object x
// gripper: plan (with decomposition), simulate every candidate that passed the geometric
// filters, render; then the statistics, CSV, JUnit and report. Trials run in parallel across
// `jobs` workers; every finished trial is appended to trials.jsonl at once, so a killed run
// keeps it and `resume` finishes the rest without redoing it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planner/error.h"
#include "planner/plan.h"
#include "sim/trial.h"
#include "validation/progress.h"
#include "validation/results.h"
#include "validation/suite.h"

namespace graspcheck {

// A unit after planning: the grasps to simulate and whatever the stages share.
struct PlannedUnit {
  std::vector<int> grasp_ids;         // candidates to simulate, in order
  std::vector<double> epsilons;       // predicted epsilon per grasp_ids entry (for ordering sheets)
  std::shared_ptr<const void> state;  // stage-private data (problem, candidates, collision shape)
  UnitResult info;                    // plan summary, warnings, figures; filled by the stages
};

// The stages a run strings together. MakeDefaultPipeline() (run.cpp) wires the real planner,
// decomposition loop, simulator and renderer. Each stage reports errors as values:
//  - plan: Expected error = the unit failed (bad mesh, no grasp...); the others still run.
//  - simulate: one trial; problems go into TrialRecord::error, never an exception.
//  - render: figures and contact sheet for a finished unit (paths into UnitResult).
// `unit_dir` is relative to the results folder (units/<key>), `out_dir` the folder itself.
// plan's `progress` (never null) counts the candidates it screens, for the progress display.
struct Pipeline {
  std::function<Expected<PlannedUnit>(const Suite&, const SuiteUnit&, const std::string& out_dir,
                                      const std::string& unit_dir, PlanProgress* progress)>
      plan;
  std::function<TrialRecord(const Suite&, const SuiteUnit&, const PlannedUnit&, int grasp_id,
                            const std::string& out_dir, const std::string& unit_dir)>
      simulate;
  std::function<void(const Suite&, const SuiteUnit&, const PlannedUnit&, const std::vector<TrialRecord>&,
                     const std::string& out_dir, const std::string& unit_dir, UnitResult* info)>
      render;
  // Optional: the figures that need only the plan (decomposition, best grasp). They run as a
  // task of their own as soon as the unit is planned, in parallel with its trials; they add
  // figure paths, warnings and render_seconds to *info.
  std::function<void(const Suite&, const SuiteUnit&, const PlannedUnit&, const std::string& out_dir,
                     const std::string& unit_dir, UnitResult* info)>
      figures;
  // Optional: called on the worker with the trials it just simulated (up to
  // RunOptions::trial_batch of one unit, in task order) before they are journaled; it may fill
  // their snapshot fields. Drawing a batch of snapshots in a row keeps the simulator's and the
  // renderer's caches warm instead of alternating them.
  std::function<void(const Suite&, const SuiteUnit&, const PlannedUnit&, std::vector<TrialRecord>* trials)>
      after_trials;
  // Optional, for resume: the plan an interrupted run finished and stored under unit_dir,
  // without planning again (kFileNotFound when there is none, then the unit is planned).
  std::function<Expected<PlannedUnit>(const Suite&, const SuiteUnit&, const std::string& out_dir,
                                      const std::string& unit_dir)>
      load_plan;
  std::string description;  // what the stages are, recorded in summary.json
};

// The real pipeline. Error kInternal when a stage is not available in this build.
Expected<Pipeline> MakeDefaultPipeline();

struct RunOptions {
  std::string out_dir;
  int jobs = 1;                  // worker threads; results identical for any value
  Shard shard;                   // {0, 1}: the whole suite
  bool resume = false;           // keep finished units and trials found in out_dir
  // Without resume, what may happen to a run already in out_dir: its files (and only those,
  // validation/results_folder.h) are removed when the run is finished (kFinished) or in any
  // case (kAny); kNever refuses the folder.
  enum class Replace { kNever, kFinished, kAny } replace = Replace::kNever;
  // Called every progress_period seconds of wall time while the run works (from a thread of
  // its own, never two calls at once), and once more when it ends: time-based, so a long
  // planning step still reports. ProgressState says what each stage is doing.
  std::function<void(const ProgressState&)> progress;
  double progress_period = 1.0;  // s
  // When set, the schedule (every plan, trial, figure and finish task with its worker, wall
  // and thread-CPU time) is written there as Chrome trace-event JSON (chrome://tracing,
  // ui.perfetto.dev): where the time goes with several jobs.
  std::string trace_path;
  // Trials a worker takes at once (Pipeline::after_trials sees them together). A trial reaches
  // trials.jsonl after its batch, so a killed run may rerun up to trial_batch - 1 finished
  // trials per worker.
  int trial_batch = 1;
  // run's calibration gate (validation/calibration_gate.h), before any trial is written: kNone
  // (nothing run or recorded), kRun, or kSkip (the skip is recorded). Its figures are written to
  // calibration_gate.json and summary.json; a failed gate marks the labels as not released.
  enum class Gate { kNone, kRun, kSkip } calibration_gate = Gate::kNone;
};

// Runs the suite into options.out_dir, which it locks (a second run on it is kInvalidArgument).
// With resume, out_dir/run.json must describe the same suite and shard (kInvalidArgument
// otherwise); a torn last line of trials.jsonl is cut off and orphan temporary files are
// removed first. The first failed write (kIoError) stops the run: no further task starts.
Expected<RunResults> RunSuite(const Suite& suite, const Pipeline& pipeline, const RunOptions& options);

// The one trial runner under RunSuite and RunValidation (validate_run.h: a suite of one unit),
// for a folder that is not laid out as a suite's results folder. It plans each unit, runs its
// trials on options.jobs workers (options.out_dir, shard, replace, resume's folder checks and
// trace_path are not read) and appends every finished trial to `journal_path` at once ("" =
// none); the caller locks and prepares the folder. `prior` holds trials a resume keeps; they
// are not run again. Trials are named by the pipeline's simulate stage (not by the unit).
// Returns every unit's result and every trial (prior and new) in unit order, then task order.
struct UnitsRun {
  std::vector<UnitResult> units;
  std::vector<TrialRecord> trials;
};
Expected<UnitsRun> RunUnits(const Suite& suite, const std::vector<SuiteUnit>& units, const Pipeline& pipeline,
                            const RunOptions& options, const std::string& journal_path,
                            const std::vector<TrialRecord>& prior);

// Rewrites the summary, CSV, JUnit and report of an existing results folder from its
// trials.jsonl and unit files (no planning or simulation).
Expected<RunResults> ReportFolder(const std::string& dir);

}  // namespace graspcheck
