#include "planner/json_util.h"
#include "validation/validate_run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>

#include "planner/acd.h"
#include "planner/collision_shape.h"
#include "planner/decomposition_io.h"
#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"
#include "planner/quality.h"
#include "validation/dataset_grasps.h"
#include "validation/run.h"
#include "validation/results_folder.h"
#include "validation/suite.h"
#include "validation/trials_jsonl.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {

using Clock = std::chrono::steady_clock;

TrialRecord ErrorRecord(const ValidationJob& job, const GraspCandidate& g, const std::string& error) {
  TrialRecord r;
  r.object = job.object.name;
  r.gripper = job.gripper ? job.gripper->profile.name : "";
  r.grasp_id = g.id;
  r.component = g.component;
  RecordPrediction(g, &r);
  r.error = error;
  return r;
}

// An imported grasp's record: the dataset's label, and null metrics with the reason where closing
// found no contact (never 0).
void AddImportInfo(const ValidationJob& job, size_t i, TrialRecord* rec) {
  if (i < job.dataset_labels.size() && !job.dataset_labels[i].empty()) rec->dataset = job.dataset_labels[i];
  if (i < job.unscored_reasons.size() && !job.unscored_reasons[i].empty()) {
    nlohmann::json nulls = nlohmann::json::object();
    for (const auto& [k, v] : rec->metrics.items()) nulls[k] = nullptr;
    rec->metrics = nulls;
    rec->metrics_reason = job.unscored_reasons[i];
  }
}

// The job for `scene` and `grasps`; `planned` (a grasps.json's object, or null) must match the
// mesh loaded now and fills the material where `params` leave it unset.
// Where the grasps come from besides a grasps.json: imported ones are scored by closing.
struct ImportSource {
  bool imported = false;                 // not from a grasps.json: score by closing
  const DatasetGrasps* dataset = nullptr;  // a dataset file (else `grasps` are given)
  std::string frame;                     // its poses' frame ("" = the file's)
  int threads = 1;
};

// Scores the imported grasps at their poses with the planner's own closing and metrics (the plan
// defaults: the gripper's friction, soft-finger contacts); where closing touches nothing the
// reason is kept and the metrics are left for the records to report as null. Metrics come from
// the contacts even where a later filter (collision, reachability) rejects the pose.
void ScoreImported(const PlanningProblem& problem, int threads, ValidationJob* job) {
  std::vector<Eigen::Isometry3d> X_OG;
  for (const auto& g : job->grasps) X_OG.push_back(g.X_OG);
  PlanParams pp;
  pp.threads = std::max(1, threads);
  std::vector<GraspCandidate> scored = ScoreGraspsAtPoses(problem, X_OG, pp);
  job->unscored_reasons.assign(job->grasps.size(), "");
  for (size_t k = 0; k < scored.size(); ++k) {
    GraspCandidate& s = scored[k];
    GraspCandidate& g = job->grasps[k];
    g.filters = s.filters;
    g.contacts = s.contacts;
    if (s.filters.contacts != Verdict::kPass) {
      job->unscored_reasons[k] = "closing found no contact: " + s.filters.reason;
      continue;
    }
    if (s.filters.force_closure == Verdict::kFail && s.filters.reason.rfind("force closure: origin", 0) != 0) {
      job->unscored_reasons[k] = "metrics: " + s.filters.reason;  // the metrics could not be computed
      continue;
    }
    g.quality = s.quality;
    g.score = s.score;
  }
}

Expected<ValidationJob> BuildJob(const Scene& scene, std::vector<GraspCandidate> grasps, const std::string& collision,
                                 const SimParams& params, const ObjectDescription* planned,
                                 std::vector<std::string>* notes, const ImportSource& source = {}) {
  ValidationJob job;
  job.params = params;
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  if (!problem) return problem.error();
  job.description = DescribeObject(*problem);
  if (source.dataset) {
    auto imported = ImportedCandidates(*source.dataset, *problem->gripper, source.frame);
    if (!imported) return imported.error();
    grasps = std::move(*imported);
    for (size_t k = 0; k < grasps.size(); ++k) job.dataset_labels.push_back(DatasetLabelJson(*source.dataset, k));
    const ObjectDescription& o = source.dataset->object;
    job.description.mass = o.mass;
    job.description.density = o.density;
    job.description.friction = o.friction;
    MaterialParams& m = job.params.material;
    if (o.mass && m.mass_override <= 0) m.mass_override = *o.mass;
    if (o.friction && m.friction < 0) m.friction = *o.friction;
    if (o.density && m.density == MaterialParams{}.density) m.density = *o.density;
  } else if (source.imported) {
    job.dataset_labels.assign(grasps.size(), nlohmann::json::object());
  }
  if (planned) {
    if (auto st = CheckObjectHash(*planned, problem->mesh_hash, scene.object_path); !st) return st.error();
    job.description = *planned;
    MaterialParams& m = job.params.material;
    if (planned->mass && m.mass_override <= 0) m.mass_override = *planned->mass;
    if (planned->friction && m.friction < 0) m.friction = *planned->friction;
    if (planned->density && m.density == MaterialParams{}.density) m.density = *planned->density;
  }
  if (notes)
    for (const auto& w : problem->warnings) notes->push_back(w);
  job.gripper = problem->gripper;
  job.object.name = problem->object_name;
  job.object.mass = problem->object_mass;
  job.object.rho = problem->rho;
  job.object.mesh_O = problem->object_O;  // the start is judged on the exact mesh
  // The simulator's shape: within the fidelity budget (planner/collision_shape.h), the convex
  // hull on request, or hulls made elsewhere (--collision FILE.obj, one object or group per hull,
  // in the object's units). A shape that misses the budget is warned about, never silently.
  Expected<CollisionShape> shape = MakeError(ErrorCode::kInternal, "no collision shape");
  if (collision == "acd") {
    // Today's default, kept until the baseline is refreshed: the planner's decomposition,
    // merged to 16 pieces; its fidelity is measured and warned about like any other shape.
    auto d = DecomposeConvex(problem->object_O, PlanLoopParams::DefaultLoopAcdParams());
    if (d) shape = MakeCollisionShape(*d, CollisionShapeParams::Legacy());
    if (!shape && notes) notes->push_back("decomposition failed (" + (d ? shape.error().ToString() : d.error().ToString()) +
                                          "): simulating the convex hull");
    if (!shape) shape = MakeHullCollisionShape(problem->object_O);
  } else if (collision == "budget") {
    shape = MakeSimulationShape(problem->object_O);
  } else if (collision == "hull") {
    shape = MakeHullCollisionShape(problem->object_O);
  } else {
    auto hulls = ReadHullsObj(collision, scene.object_scale);
    if (!hulls) return MakeError(hulls.error().code, "--collision: " + hulls.error().message);
    shape = CollisionShapeFromHulls(*hulls, problem->object_O, collision);
  }
  if (shape && notes) {
    for (const auto& w : shape->warnings) notes->push_back("collision shape: " + w);
    if (!shape->budget_met) notes->push_back(FidelityBudgetNote(*shape));
  }
  if (!shape) return shape.error();
  job.object.shape = std::move(*shape);
  job.object_O = problem->object_O;
  job.grasps = std::move(grasps);
  if (source.imported) ScoreImported(*problem, source.threads, &job);
  return job;
}

}  // namespace

Expected<ValidationJob> MakeValidationJob(const ValidationInputs& in, const SimParams& params,
                                          std::vector<std::string>* notes) {
  Scene scene;
  std::vector<GraspCandidate> grasps;
  bool from_planner = false;
  ImportSource source;
  DatasetGrasps dataset;
  auto file = ReadGraspFile(in.grasps_path);
  if (file.ok()) {
    from_planner = true;
    const GraspFileInfo& info = file->info;
    if (!info.scene_path.empty()) {
      auto sc = LoadScene(info.scene_path);
      if (!sc) return sc.error();
      scene = *sc;
      scene.object_scale = info.object.scale;  // the scale planned at (scene scale x --units)
    } else {
      scene = SceneFromMesh(in.object_path.empty() ? info.object.mesh_path : in.object_path,
                            in.object_path.empty() ? info.object.scale : in.object_scale);
    }
    scene.gripper = !in.gripper.empty() ? in.gripper : info.gripper_profile;
    grasps = file->candidates;
  } else {
    if (file.error().code == ErrorCode::kFileNotFound) return file.error();
    source.imported = true;
    source.frame = in.frame;
    source.threads = in.score_threads;
    const std::string format =
        in.format == "graspcheck" ? "" : in.format.empty() ? DetectDatasetFormat(in.grasps_path) : in.format;
    if (!format.empty()) {
      auto d = ReadDatasetGrasps(in.grasps_path, format);
      if (!d) return d.error();
      dataset = std::move(*d);
      if (in.max_grasps >= 0 && static_cast<int>(dataset.X_OA.size()) > in.max_grasps) dataset.X_OA.resize(in.max_grasps);
      source.dataset = &dataset;
      std::string mesh = in.object_path;
      if (mesh.empty() && !dataset.object.mesh_path.empty()) {
        const std::filesystem::path beside = std::filesystem::path(in.grasps_path).parent_path() / dataset.object.mesh_path;
        mesh = std::filesystem::exists(beside) ? beside.string() : dataset.object.mesh_path;
      }
      if (mesh.empty())
        return MakeError(ErrorCode::kInvalidArgument, in.grasps_path + " names no object mesh: give --object MESH");
      scene = SceneFromMesh(mesh, in.object_scale * dataset.object.scale);
      scene.gripper = in.gripper;
      if (scene.gripper.empty() && !dataset.gripper.empty() && LoadGripper(dataset.gripper).ok()) scene.gripper = dataset.gripper;
      if (scene.gripper.empty() && format == "acronym") scene.gripper = "franka_hand";  // ACRONYM's grasps are the Franka hand's
    } else {
      auto ext = ReadExternalGrasps(in.grasps_path);
      if (!ext) return ext.error();
      if (in.object_path.empty())
        return MakeError(ErrorCode::kInvalidArgument,
                         "grasps from another planner name no object: give --object MESH (and --gripper G)");
      scene = SceneFromMesh(in.object_path, in.object_scale);
      scene.gripper = in.gripper;
      grasps = *ext;
    }
  }
  if (from_planner && !in.all_candidates) {
    std::vector<GraspCandidate> eligible;
    for (auto& g : grasps)
      if (g.filters.geometric_ok()) eligible.push_back(std::move(g));
    grasps = std::move(eligible);
  }
  if (in.max_grasps >= 0 && static_cast<int>(grasps.size()) > in.max_grasps) grasps.resize(in.max_grasps);
  auto job = BuildJob(scene, std::move(grasps), in.collision, params, from_planner ? &file->info.object : nullptr, notes,
                      source);
  if (!job) return job;
  if (!from_planner) job->description.units = in.object_units;
  if (auto bytes = ReadFile(in.grasps_path)) job->grasps_hash = HashStringHex(*bytes);
  return job;
}

Expected<ValidationJob> MakeValidationJob(const Scene& scene, std::vector<GraspCandidate> grasps,
                                          const std::string& collision, const SimParams& params,
                                          std::vector<std::string>* notes) {
  ImportSource source;
  source.imported = true;  // poses from memory: scored by closing, like any imported grasp
  return BuildJob(scene, std::move(grasps), collision, params, nullptr, notes, source);
}

nlohmann::json ValidationJobIdentity(const ValidationJob& job) {
  nlohmann::json j = nlohmann::json::object();
  j["kind"] = "validate";
  j["object"] = job.object.name;
  j["object_volume"] = job.object.mass.volume;
  j["object_triangles"] = static_cast<long long>(job.object_O.triangles.size());
  j["gripper"] = job.gripper ? job.gripper->profile.name : std::string();
  j["grasps_hash"] = job.grasps_hash;
  j["protocols"] = job.protocols;
  j["sim_params"] = job.params.ToJson();
  if (!job.presets.empty()) {  // absent without presets: job.json as before
    nlohmann::json presets = nlohmann::json::array();
    for (const auto& p : job.presets) presets.push_back(ToJson(p));
    j["presets"] = presets;
  }
  if (job.perturb.samples > 0) j["perturb"] = job.perturb.ToJson();  // absent without soft labels
  return j;
}

namespace {

// Resume: the folder must hold this job's trials (job.json, and every record's object and
// gripper); returns its records by grasp id with their lines as they are on disk.
Status ReadResumedTrials(const ValidationJob& job, const std::string& trials_path, const nlohmann::json& identity,
                         std::map<int, TrialRecord>* finished, std::map<int, std::string>* finished_line) {
  const std::filesystem::path dir = std::filesystem::path(trials_path).parent_path();
  const std::string job_path = (dir / "job.json").string();
  const std::string refused = "--resume: " + dir.string() + " belongs to another job";
  if (auto text = ReadFile(job_path)) {
    auto parsed = ParseJsonText(*text, job_path);
    if (!parsed && parsed.error().code == ErrorCode::kLimitExceeded) return parsed.error();
    const nlohmann::json old = parsed ? std::move(*parsed) : nlohmann::json();  // unreadable: another job
    if (old != identity) {
      std::string what;
      for (const char* k : {"object", "gripper", "grasps_hash", "protocols", "sim_params", "object_volume", "object_triangles"})
        if (old.is_object() && old.contains(k) && old[k] != identity[k]) what += (what.empty() ? "" : ", ") + std::string(k);
      return MakeError(ErrorCode::kInvalidArgument, refused + " (" + (what.empty() ? "job.json differs" : what + " differ") +
                                                        "); choose another --out or drop --resume");
    }
  }
  auto journal = ReadTrialsJournal(trials_path);
  if (!journal) return journal.error();
  const std::string gripper = job.gripper->profile.name;
  for (size_t k = 0; k < journal->records.size(); ++k) {
    TrialRecord& r = journal->records[k];
    if (r.object != job.object.name || r.gripper != gripper)
      return MakeError(ErrorCode::kInvalidArgument, refused + ": its trials are of " + r.object + " with " + r.gripper +
                                                        ", this job is " + job.object.name + " with " + gripper);
    (*finished_line)[r.grasp_id] = journal->lines[k];
    (*finished)[r.grasp_id] = std::move(r);
  }
  return Ok{};
}

// Locks the folder of opt.trials_path and, on resume, reads this job's records into
// records/done; then the journal is rewritten to hold exactly them, in grasp order, before new
// ones are appended, and job.json records the job.
Expected<std::unique_ptr<RunFolder>> OpenJournal(const ValidationJob& job, const ValidateOptions& opt,
                                                 std::vector<TrialRecord>* records, std::vector<char>* done,
                                                 std::vector<std::string>* lines) {
  const std::filesystem::path dir = std::filesystem::path(opt.trials_path).parent_path();
  auto folder = RunFolder::Open(dir.empty() ? "." : dir.string());
  if (!folder) return folder.error();
  const nlohmann::json identity = ValidationJobIdentity(job);
  std::map<int, TrialRecord> finished;
  std::map<int, std::string> finished_line;  // kept byte for byte
  if (opt.resume) {
    if (auto s = ReadResumedTrials(job, opt.trials_path, identity, &finished, &finished_line); !s) return s.error();
    (*folder)->RemoveOrphanTemporaries();
  }
  if (auto st = WriteFileAtomic((dir / "job.json").string(), identity.dump(1) + "\n"); !st) return st.error();
  std::vector<std::string> kept;
  for (size_t i = 0; i < job.grasps.size(); ++i) {
    auto it = finished.find(job.grasps[i].id);
    if (it == finished.end()) continue;
    (*records)[i] = it->second;
    (*done)[i] = 1;
    (*lines)[i] = finished_line[job.grasps[i].id];
    kept.push_back((*lines)[i]);
  }
  if (auto st = WriteTrialLines(opt.trials_path, kept); !st.ok()) return st.error();
  return folder;
}

// What the validate pipeline's stages share (a suite of one unit: the job).
struct JobState {
  const ValidationJob* job = nullptr;
  const ValidateOptions* options = nullptr;
  std::map<int, size_t> index_of_id;      // grasp id -> position in job.grasps
  std::shared_ptr<PresetRunner> presets;  // thread-safe: one for every worker
  std::shared_ptr<const PerturbSetup> perturb;  // soft labels (null: off)
  std::vector<char> threw;                // per grasp: RunTrial threw (no after_trial for it)
  // Bullet contexts are not thread-safe: a worker takes one, uses it, puts it back.
  mutable std::mutex mutex;
  mutable std::vector<std::shared_ptr<SimContext>> contexts;
};

TrialRecord SimulateJobTrial(JobState& st, int grasp_id) {
  const ValidationJob& job = *st.job;
  const size_t i = st.index_of_id.at(grasp_id);
  const GraspCandidate& g = job.grasps[i];
  std::shared_ptr<SimContext> ctx;
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!st.contexts.empty()) {
      ctx = st.contexts.back();
      st.contexts.pop_back();
    }
  }
  TrialRecord rec;
  try {
    if (!ctx) {
      auto made = MakeSimContext(job.gripper, job.object, job.params);
      if (!made) throw std::runtime_error(made.error().ToString());
      ctx = *made;
    }
    std::vector<SimState> states;
    rec = RunTrial(*ctx, g, job.protocols, &states);
    RecordPrediction(g, &rec);
    AddImportInfo(job, i, &rec);
    if (st.presets) rec.presets = st.presets->Run(g, rec);
    if (st.perturb) rec.perturb = RunPerturbedSamples(*st.perturb, g, rec);
    rec.states = std::move(states);
  } catch (const std::exception& e) {
    rec = ErrorRecord(job, g, std::string("internal: trial threw: ") + e.what());
    AddImportInfo(job, i, &rec);
    st.threw[i] = 1;
    ctx.reset();  // rebuild: the world may be in any state
  }
  if (ctx) {
    std::lock_guard<std::mutex> lock(st.mutex);
    st.contexts.push_back(std::move(ctx));
  }
  return rec;
}

// Snapshots (after_trial) for a worker's batch of finished trials, before they are journaled.
void AfterJobTrials(const JobState& st, std::vector<TrialRecord>* records) {
  const ValidateOptions& opt = *st.options;
  for (TrialRecord& r : *records) {
    if (opt.after_trial && !st.threw[st.index_of_id.at(r.grasp_id)]) {
      try {
        opt.after_trial(&r, r.states);
      } catch (const std::exception& e) {
        r.snapshot_error = std::string("snapshot failed: ") + e.what();
      }
    }
    if (!opt.keep_states) r.states.clear();
  }
}

}  // namespace

// The job is a suite of one unit, run by the one trial runner (run.h, RunUnits): its plan stage
// hands out the job's grasps, its simulate stage runs one.
Expected<ValidateSummary> RunValidation(const ValidationJob& job, const ValidateOptions& opt) {
  if (!job.gripper) return MakeError(ErrorCode::kInvalidArgument, "no gripper");
  if (auto st = CheckProtocols(job.protocols); !st.ok()) return st.error();
  if (opt.jobs < 1) return MakeError(ErrorCode::kInvalidArgument, "jobs must be >= 1");
  const auto t0 = Clock::now();
  auto state = std::make_shared<JobState>();
  state->job = &job;
  state->options = &opt;
  state->threw.assign(job.grasps.size(), 0);
  for (size_t i = 0; i < job.grasps.size(); ++i)
    if (!state->index_of_id.emplace(job.grasps[i].id, i).second)
      return MakeError(ErrorCode::kInvalidArgument,
                       "grasp id " + std::to_string(job.grasps[i].id) + " appears twice: trials are named by grasp id");
  const int n = static_cast<int>(job.grasps.size());
  std::vector<TrialRecord> records(n);
  std::vector<char> done(n, 0);
  std::vector<std::string> lines(n);  // resumed records' lines, byte for byte

  // Resume: keep this job's finished records (trials_jsonl.h: a torn last line is not one),
  // skip those grasps. The folder stays locked while the trials run.
  std::unique_ptr<RunFolder> folder;
  if (!opt.trials_path.empty()) {
    auto opened = OpenJournal(job, opt, &records, &done, &lines);
    if (!opened) return opened.error();
    folder = std::move(*opened);
  }
  ValidateSummary sum;
  std::vector<TrialRecord> prior;
  for (int i = 0; i < n; ++i)
    if (done[i]) prior.push_back(records[i]);
  sum.resumed = static_cast<int>(prior.size());
  // One context up front: a bad object or parameter set stops the run with a clear error.
  auto first = MakeSimContext(job.gripper, job.object, job.params);
  if (!first) return first.error();
  state->contexts.push_back(*first);
  if (!job.presets.empty()) {
    auto made = PresetRunner::Make(job.gripper, job.object, job.params, job.presets);
    if (!made) return made.error();
    state->presets = *made;
  }
  if (job.perturb.samples > 0) {
    auto setup = std::make_shared<PerturbSetup>();
    setup->gripper = job.gripper;
    setup->object = job.object;
    setup->params = job.params;
    setup->protocols = job.protocols;
    setup->presets = job.presets;
    setup->perturb = job.perturb;
    setup->gripper_name = job.gripper->profile.name;
    state->perturb = setup;
  }

  Suite suite;
  suite.name = "validate";
  suite.protocols = job.protocols;
  suite.grasps_per_object = n;
  SuiteUnit unit;
  unit.object.name = job.object.name;
  unit.gripper = job.gripper->profile.name;
  unit.key = job.object.name;
  Pipeline pipeline;
  pipeline.description = "validate: the job's grasps in Bullet";
  pipeline.plan = [state](const Suite&, const SuiteUnit&, const std::string&, const std::string&,
                          PlanProgress*) -> Expected<PlannedUnit> {
    PlannedUnit pu;
    for (const auto& g : state->job->grasps) {
      pu.grasp_ids.push_back(g.id);
      pu.epsilons.push_back(g.quality.epsilon);
    }
    pu.state = state;
    return pu;
  };
  pipeline.simulate = [state](const Suite&, const SuiteUnit&, const PlannedUnit&, int grasp_id, const std::string&,
                              const std::string&) { return SimulateJobTrial(*state, grasp_id); };
  pipeline.after_trials = [state](const Suite&, const SuiteUnit&, const PlannedUnit&, std::vector<TrialRecord>* trials) {
    AfterJobTrials(*state, trials);
  };
  RunOptions ro;
  ro.jobs = std::max(1, std::min(opt.jobs, std::max(1, n - sum.resumed)));
  ro.trial_batch = opt.after_trial ? std::max(1, opt.after_trial_batch) : 1;
  if (opt.progress) {
    ro.progress_period = 0.5;
    ro.progress = [&opt, n, last = -1](const ProgressState& s) mutable {
      if (s.trials_done == last) return;
      last = s.trials_done;
      opt.progress(s.trials_done, n);
    };
  }
  auto ran = RunUnits(suite, {unit}, pipeline, ro, opt.trials_path, prior);
  if (!ran) return ran.error();

  // Every record in job order; the journal rewritten in that order (resumed lines kept byte
  // for byte), so the file is identical for any job count.
  for (auto& r : ran->trials) {
    auto it = state->index_of_id.find(r.grasp_id);
    if (it == state->index_of_id.end()) continue;
    if (!done[it->second]) lines[it->second] = TrialLine(r);
    records[it->second] = std::move(r);
    done[it->second] = 1;
  }
  if (!opt.trials_path.empty()) {
    lines.erase(std::remove(lines.begin(), lines.end(), std::string()), lines.end());
    if (auto st = WriteTrialLines(opt.trials_path, lines); !st.ok()) return st.error();
  }
  sum.ran = n - sum.resumed;
  sum.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  sum.trials_per_second = sum.seconds > 0 ? sum.ran / sum.seconds : 0;
  for (auto& r : records) {
    if (!r.error.empty()) ++sum.errors;
    for (const auto& p : r.protocols)
      if (p.outcome == Outcome::kUnstable) {
        ++sum.unstable;
        break;
      }
    if (!opt.keep_states) r.states.clear();
  }
  sum.records = std::move(records);
  return sum;
}

}  // namespace graspcheck
