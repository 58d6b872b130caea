// Running many Bullet trials: `graspcheck validate`. The job is a suite of one unit, run by the
// one trial runner of `run` (run.h, RunUnits) on --jobs workers: each record is appended to
// trials.jsonl as its trial finishes, so an interrupted run keeps its finished trials (--resume
// skips them), and when the run ends the file is rewritten in grasp order, identical for any job
// count. A trial that throws or diverges is recorded (error / unstable) and never ends the run.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/grasp_io.h"
#include "planner/gripper.h"
#include "planner/scene.h"
#include "sim/preset.h"
#include "sim/simulate.h"
#include "sim/trial.h"
#include "validation/perturb.h"

namespace graspcheck {

// One object with one gripper and the grasps to validate on it.
struct ValidationJob {
  std::shared_ptr<const GripperModel> gripper;
  SimObject object;
  SimParams params;
  std::vector<GraspCandidate> grasps;      // run in this order
  std::vector<std::string> protocols = StandardProtocols();
  TriangleMesh object_O;                   // the object mesh (for snapshots)
  std::string grasps_hash;                 // FNV-1a of the grasps file's bytes (ValidationJobIdentity)
  ObjectDescription description;           // what the object is (grasps.json's object block)
  std::vector<Preset> presets;             // protocol presets run on every grasp too (sim/preset.h)
  PerturbParams perturb;                   // soft labels: samples 0 = off (validation/perturb.h)
  // Imported grasps (not from a grasps.json), parallel to `grasps` or empty: the dataset's label
  // for each record (DatasetLabelJson; empty objects for graspcheck's own JSON/CSV import), and
  // why its metrics are null ("" = scored by closing, ScoreGraspsAtPoses).
  std::vector<nlohmann::json> dataset_labels;
  std::vector<std::string> unscored_reasons;
};

struct ValidateOptions {
  int jobs = 1;
  bool resume = false;
  std::string trials_path;                 // trials.jsonl ("" = keep in memory only)
  bool keep_states = true;                 // SimState in each record (for snapshots)
  // Called on the worker thread after each trial (e.g. to render snapshots); may fill
  // record->snapshots / snapshot_error. Never ends the run.
  std::function<void(TrialRecord* record, const std::vector<SimState>& states)> after_trial;
  // Trials a worker runs before it calls after_trial on them, one after another, and hands
  // their records over: rendering a batch of snapshots in a row keeps the simulator's and the
  // renderer's caches warm instead of alternating them. A record reaches trials.jsonl after its
  // batch, so an interrupted run may rerun up to after_trial_batch - 1 finished trials per worker.
  int after_trial_batch = 1;
  // Progress: (done, total), resumed trials counted as done, every half second while the count
  // moved and once at the end; never two calls at once.
  std::function<void(int done, int total)> progress;
};

struct ValidateSummary {
  std::vector<TrialRecord> records;        // every grasp, in job order (resumed ones read back)
  int resumed = 0;                         // records taken from an existing trials.jsonl
  int ran = 0;
  int errors = 0;                          // trials that could not run (record.error set)
  int unstable = 0;                        // trials with an unstable protocol
  double seconds = 0;                      // wall time of the run
  double trials_per_second = 0;            // ran / seconds
};

// Runs the job. Errors only for what stops the whole run: no gripper, an unwritable output
// (the first failed write stops the run), a context that cannot be built (bad object or
// parameters), a folder another run is writing, and a --resume into a folder of another job
// (kInvalidArgument). trials.jsonl is read and written by validation/trials_jsonl.h.
Expected<ValidateSummary> RunValidation(const ValidationJob& job, const ValidateOptions& options);

// Where the grasps come from and how the object is simulated.
struct ValidationInputs {
  std::string grasps_path;                 // a grasps.json from `plan`, or other planners' JSON / CSV
  std::string object_path;                 // needed for other planners' grasps (else from the file)
  double object_scale = 1.0;               // with object_path; a grasps.json's own object keeps its scale
  std::string object_units = "m";          // recorded with object_path
  std::string gripper;                     // bundled name or profile; "" = the file's (or parallel_jaw)
  std::string collision = "acd";           // "acd": the planner's decomposition (16 pieces); "budget": hulls
                                           // within the fidelity budget; "hull": one convex hull; else an OBJ
                                           // of hulls made elsewhere (one object or group per hull)
  int max_grasps = -1;                     // first N eligible grasps (-1 = all)
  bool all_candidates = false;             // also grasps that failed the planner's geometric filters
  // Other planners' and datasets' grasps: the format ("" = from the extension and contents,
  // docs/datasets.md; "graspcheck" = the JSON/CSV of docs/grasps_format.md), the grasp frame the
  // poses are in ("" = the format's, grasp_frames.h), and the threads that score them by closing.
  std::string format;
  std::string frame;
  int score_threads = 1;
};

// Loads the grasps, the object (as the planner did: same frame, scale, mass properties, rho),
// the gripper, and builds the collision shape. Imported grasps (another planner's JSON/CSV or a
// dataset file) are scored by closing the gripper at their poses (ScoreGraspsAtPoses); a
// dataset's object block gives the mesh (relative to the file's folder) and its scale (times
// --scale) when no --object is given, and its material like a grasps.json's. A grasps.json's object description fills the
// material where `params` leave it unset (mass_override <= 0, friction < 0, density at its
// default). Errors: kFileNotFound, kUnreadableFormat, loader errors, object_mismatch (the mesh
// loaded now, at the recorded scale, is not the one the grasps were planned on).
Expected<ValidationJob> MakeValidationJob(const ValidationInputs& inputs, const SimParams& params,
                                          std::vector<std::string>* notes);

// The same for grasps already in memory (e.g. poses from Python): the object (scene.object_path,
// scene.object_scale) loaded as the planner does, scene.gripper ("" = parallel_jaw), `collision`
// "acd" or "hull", every grasp run in the order given.
Expected<ValidationJob> MakeValidationJob(const Scene& scene, std::vector<GraspCandidate> grasps,
                                          const std::string& collision, const SimParams& params,
                                          std::vector<std::string>* notes);

// What a resume must match (written as job.json beside trials.jsonl): object, gripper, the
// hash of the grasps, protocols and simulation parameters.
nlohmann::json ValidationJobIdentity(const ValidationJob& job);

}  // namespace graspcheck
