#include "validation/validate_run.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "planner/acd.h"
#include "planner/collision_shape.h"
#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"

namespace graspcheck {
namespace {

using Clock = std::chrono::steady_clock;

TrialRecord ErrorRecord(const ValidationJob& job, const GraspCandidate& g, const std::string& error) {
  TrialRecord r;
  r.object = job.object.name;
  r.gripper = job.gripper ? job.gripper->profile.name : "";
  r.grasp_id = g.id;
  r.component = g.component;
  r.predicted_force_closure = g.quality.force_closure;
  r.epsilon = g.quality.epsilon;
  r.error = error;
  return r;
}

}  // namespace

Expected<ValidationJob> MakeValidationJob(const ValidationInputs& in, const SimParams& params,
                                          std::vector<std::string>* notes) {
  ValidationJob job;
  job.params = params;
  Scene scene;
  std::vector<GraspCandidate> grasps;
  bool from_planner = false;
  auto file = ReadGraspFile(in.grasps_path);
  if (file.ok()) {
    from_planner = true;
    const GraspFileInfo& info = file->info;
    if (!info.scene_path.empty()) {
      auto sc = LoadScene(info.scene_path);
      if (!sc) return sc.error();
      scene = *sc;
    } else {
      scene = SceneFromMesh(in.object_path.empty() ? info.object_path : in.object_path,
                            in.object_path.empty() ? info.object_scale : in.object_scale);
    }
    scene.gripper = !in.gripper.empty() ? in.gripper : info.gripper_profile;
    grasps = file->candidates;
  } else {
    if (file.error().code == ErrorCode::kFileNotFound) return file.error();
    auto ext = ReadExternalGrasps(in.grasps_path);
    if (!ext) return ext.error();
    if (in.object_path.empty())
      return MakeError(ErrorCode::kInvalidArgument,
                       "grasps from another planner name no object: give --object MESH (and --gripper G)");
    scene = SceneFromMesh(in.object_path, in.object_scale);
    scene.gripper = in.gripper;
    grasps = *ext;
  }
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  if (!problem) return problem.error();
  if (notes)
    for (const auto& w : problem->warnings) notes->push_back(w);
  job.gripper = problem->gripper;
  job.object.name = problem->object_name;
  job.object.mass = problem->object_mass;
  job.object.rho = problem->rho;
  // The simulator's shape: decomposition hulls (a non-convex object is not its hull), falling
  // back to one hull when the decomposition fails (e.g. an open scan).
  Expected<CollisionShape> shape = MakeError(ErrorCode::kInternal, "no collision shape");
  if (in.collision == "acd") {
    auto d = DecomposeConvex(problem->object_O, PlanLoopParams::DefaultLoopAcdParams());
    if (d) shape = MakeCollisionShape(*d);
    if (!shape && notes) notes->push_back("decomposition failed (" + (d ? shape.error().ToString() : d.error().ToString()) +
                                          "): simulating the convex hull");
  } else if (in.collision != "hull") {
    return MakeError(ErrorCode::kInvalidArgument, "--collision must be acd or hull");
  }
  if (!shape) shape = MakeHullCollisionShape(problem->object_O);
  if (!shape) return shape.error();
  job.object.shape = std::move(*shape);
  job.object_O = problem->object_O;
  for (const auto& g : grasps) {
    if (from_planner && !in.all_candidates && !g.filters.geometric_ok()) continue;
    if (in.max_grasps >= 0 && static_cast<int>(job.grasps.size()) >= in.max_grasps) break;
    job.grasps.push_back(g);
  }
  return job;
}

Expected<std::vector<TrialRecord>> ReadTrials(const std::string& path) {
  std::vector<TrialRecord> out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  auto text = ReadFile(path);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      out.push_back(TrialRecordFromJson(nlohmann::json::parse(line)));
    } catch (const std::exception&) {
      // A torn line from an interrupted append: that trial simply runs again.
    }
  }
  return out;
}

Expected<ValidateSummary> RunValidation(const ValidationJob& job, const ValidateOptions& opt) {
  if (!job.gripper) return MakeError(ErrorCode::kInvalidArgument, "no gripper");
  if (auto st = CheckProtocols(job.protocols); !st.ok()) return st.error();
  const auto t0 = Clock::now();
  ValidateSummary sum;
  const int n = static_cast<int>(job.grasps.size());
  std::vector<TrialRecord> records(n);
  std::vector<char> done(n, 0);

  // Resume: keep the valid finished records (rewritten without torn lines), skip those grasps.
  std::map<int, TrialRecord> finished;
  std::map<int, std::string> finished_line;  // kept byte for byte
  if (!opt.trials_path.empty()) {
    std::error_code ec;
    if (opt.resume && std::filesystem::exists(opt.trials_path, ec)) {
      auto text = ReadFile(opt.trials_path);
      if (!text) return text.error();
      std::istringstream lines(*text);
      std::string line;
      while (std::getline(lines, line)) {
        if (line.empty()) continue;
        try {
          TrialRecord r = TrialRecordFromJson(nlohmann::json::parse(line));
          finished_line[r.grasp_id] = line;
          finished[r.grasp_id] = std::move(r);
        } catch (const std::exception&) {
          // torn line: that trial runs again
        }
      }
    }
    std::string kept;
    for (int i = 0; i < n; ++i) {
      auto it = finished.find(job.grasps[i].id);
      if (it == finished.end()) continue;
      records[i] = it->second;
      done[i] = 1;
      ++sum.resumed;
    }
    // The file holds exactly the resumed records, in grasp order, before new ones are appended.
    for (int i = 0; i < n; ++i)
      if (done[i]) kept += finished_line[job.grasps[i].id] + "\n";
    if (auto st = WriteFileAtomic(opt.trials_path, kept); !st.ok()) return st.error();
  }
  // One context up front: a bad object or parameter set stops the run with a clear error.
  auto first = MakeSimContext(job.gripper, job.object, job.params);
  if (!first) return first.error();

  std::vector<int> todo;
  for (int i = 0; i < n; ++i)
    if (!done[i]) todo.push_back(i);
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable cv;
  int written_upto = 0;  // records [0, written_upto) are on disk (or resumed)
  Status write_status = Ok{};
  int progress_done = sum.resumed;

  // Appends every record whose predecessors are all done (called with the mutex held).
  auto flush = [&]() {
    while (written_upto < n && done[written_upto]) {
      const int i = written_upto++;
      if (!opt.trials_path.empty() && finished.find(job.grasps[i].id) == finished.end()) {
        TrialRecord line = records[i];
        if (!opt.keep_states) line.states.clear();
        if (auto st = AppendLine(opt.trials_path, ToJson(line).dump()); !st.ok() && write_status.ok())
          write_status = st;
        ++progress_done;
        if (opt.progress) opt.progress(progress_done, n);
      }
    }
  };

  struct Finished {
    int index;
    TrialRecord record;  // with its states (cleared when written, unless keep_states)
    bool ran = false;    // RunTrial returned (a trial that threw gets no after_trial)
  };
  const size_t batch = static_cast<size_t>(std::max(1, opt.after_trial_batch));
  // Snapshots (after_trial) for a worker's finished trials, then their records to the writer.
  auto hand_over = [&](std::vector<Finished>* finished) {
    for (Finished& f : *finished) {
      if (!opt.after_trial || !f.ran) continue;
      try {
        opt.after_trial(&f.record, f.record.states);
      } catch (const std::exception& e) {
        f.record.snapshot_error = std::string("snapshot failed: ") + e.what();
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    for (Finished& f : *finished) {
      records[f.index] = std::move(f.record);
      done[f.index] = 1;
    }
    finished->clear();
    flush();
    cv.notify_all();
  };

  auto worker = [&](std::shared_ptr<SimContext> ctx) {
    std::vector<Finished> finished;
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) break;
      const int i = todo[k];
      const GraspCandidate& g = job.grasps[i];
      TrialRecord rec;
      bool ran = false;
      try {
        if (!ctx) {
          auto made = MakeSimContext(job.gripper, job.object, job.params);
          if (!made) throw std::runtime_error(made.error().ToString());
          ctx = *made;
        }
        std::vector<SimState> states;
        rec = RunTrial(*ctx, g, job.protocols, &states);
        rec.states = std::move(states);
        ran = true;
      } catch (const std::exception& e) {
        rec = ErrorRecord(job, g, std::string("internal: trial threw: ") + e.what());
        ctx.reset();  // rebuild: the world may be in any state
      }
      finished.push_back({i, std::move(rec), ran});
      if (finished.size() >= batch) hand_over(&finished);
    }
    if (!finished.empty()) hand_over(&finished);
  };

  const int jobs = std::max(1, std::min<int>(opt.jobs, std::max<int>(1, static_cast<int>(todo.size()))));
  {
    std::lock_guard<std::mutex> lock(mutex);
    flush();  // resumed prefix
  }
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker, nullptr);
  worker(*first);
  for (auto& t : threads) t.join();
  if (!write_status.ok()) return write_status.error();

  sum.ran = static_cast<int>(todo.size());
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
