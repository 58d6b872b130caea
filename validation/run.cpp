#include "validation/run.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <time.h>

#include "planner/file_io.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Linux's per-thread scheduler statistics: seconds on a CPU and waiting for one (runnable
// but preempted); false where /proc does not tell. Wall time minus both is time blocked
// (locks, I/O, waiting for work).
bool ThreadSchedStat(double* on_cpu, double* runnable) {
  std::ifstream in("/proc/thread-self/schedstat");
  unsigned long long run_ns = 0, wait_ns = 0;
  if (!(in >> run_ns >> wait_ns)) return false;
  *on_cpu = 1e-9 * double(run_ns);
  *runnable = 1e-9 * double(wait_ns);
  return true;
}

// One task of the schedule, for RunOptions::trace_path.
struct TraceEvent {
  std::string name, category;
  int worker = 0;
  double start = 0, wall = 0, cpu = 0;  // s since the run started; wall and thread-CPU s
  double runnable = -1;                 // s preempted (worker summaries only)
};

// Times one task on the calling worker.
struct TaskTimer {
  Clock::time_point start = Clock::now();
  double cpu0 = ThreadCpuSeconds();
  TraceEvent Finish(Clock::time_point run_start, std::string name, std::string category, int worker) const {
    return {std::move(name), std::move(category), worker, Seconds(run_start, start), Seconds(start, Clock::now()),
            ThreadCpuSeconds() - cpu0};
  }
};

std::string GripperStem(const std::string& g) { return fs::path(g).stem().string(); }

struct TrialKey {
  std::string object, gripper;
  int grasp_id;
  bool operator<(const TrialKey& o) const {
    return std::tie(object, gripper, grasp_id) < std::tie(o.object, o.gripper, o.grasp_id);
  }
};

enum class TaskKind { kPlan, kFigures, kTrial, kFinish };

struct Task {
  TaskKind kind = TaskKind::kPlan;
  size_t unit = 0;
  int grasp_id = -1;  // kTrial only
};

// A-priori cost of a unit, to plan the expensive ones first (their trials then overlap with
// everything else, and the run ends on cheap trials instead of one long tail): the size of
// the input file, a proxy for its facet count. Deterministic; only the order depends on it.
uintmax_t UnitCostEstimate(const SuiteUnit& u) {
  std::error_code ec;
  const std::string& path = u.object.mesh_path.empty() ? u.object.scene_path : u.object.mesh_path;
  const uintmax_t size = fs::file_size(path, ec);
  return ec ? 0 : size;
}

// Shared state of one run. Every member is guarded by `mutex`.
struct RunState {
  std::mutex mutex;
  std::condition_variable cv;
  // Ready tasks by kind; a worker takes finish, then figures, then trials, then plans: the
  // first two are short and release a unit's memory, trials before plans bound how many
  // units are in flight at once.
  std::deque<Task> finish_queue, figures_queue, trial_queue, plan_queue;
  std::vector<SuiteUnit> units;
  std::vector<std::shared_ptr<PlannedUnit>> planned;
  std::vector<int> pending;                      // trials and figure tasks left per unit
  std::vector<std::optional<UnitResult>> figure_info;  // what the figures task added
  std::vector<std::vector<int>> grasp_ids;       // per unit planned in this session
  std::vector<bool> replanned;                   // planned (or its plan reloaded) in this session
  std::vector<bool> unit_done;
  std::vector<std::vector<TrialRecord>> unit_trials;  // trials of each unit (old and new)
  std::vector<UnitResult> results;
  int busy = 0;
  int units_done = 0;
  int trials_done = 0;           // this session's new trials plus resumed ones
  int trials_planned = 0;        // trial count of planned units
  int units_planned = 0;
  Status io_status = Ok{};
  Clock::time_point start;
  std::function<void(const ProgressState&)> progress;
  int suite_grasps_per_object = 1;
  std::vector<TraceEvent> trace;

  ProgressState Snapshot(const std::string& current) const {
    ProgressState s;
    s.units_done = units_done;
    s.units_total = static_cast<int>(units.size());
    s.trials_done = trials_done;
    const int unplanned = s.units_total - units_planned;
    // Until every unit is planned, assume the others yield as many trials as the planned ones.
    const double per_unit = units_planned > 0 ? double(trials_planned) / units_planned : suite_grasps_per_object;
    s.trials_total = trials_planned + static_cast<int>(unplanned * per_unit + 0.5);
    s.trials_estimated = unplanned > 0;
    s.elapsed_seconds = Seconds(start, Clock::now());
    s.current = current;
    return s;
  }

  bool PopTask(Task* t) {
    for (auto* q : {&finish_queue, &figures_queue, &trial_queue, &plan_queue})
      if (!q->empty()) {
        *t = q->front();
        q->pop_front();
        return true;
      }
    return false;
  }

  // One task of unit i is done; with none left, its finish task becomes ready.
  void TaskDone(size_t i) {
    if (--pending[i] == 0) finish_queue.push_back({TaskKind::kFinish, i, -1});
  }
};

nlohmann::json TraceJson(const std::vector<TraceEvent>& events) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : events)
    list.push_back({{"name", e.name}, {"cat", e.category}, {"ph", "X"}, {"pid", 1}, {"tid", e.worker},
                    {"ts", std::llround(e.start * 1e6)}, {"dur", std::llround(e.wall * 1e6)},
                    {"args", e.runnable >= 0 ? nlohmann::json{{"cpu_ms", e.cpu * 1e3}, {"runnable_ms", e.runnable * 1e3},
                                                              {"blocked_ms", (e.wall - e.cpu - e.runnable) * 1e3}}
                                             : nlohmann::json{{"cpu_ms", e.cpu * 1e3}}}});
  return {{"traceEvents", list}, {"displayTimeUnit", "ms"}};
}

const char* KindName(TaskKind k) {
  switch (k) {
    case TaskKind::kPlan: return "plan";
    case TaskKind::kFigures: return "figures";
    case TaskKind::kTrial: return "trial";
    case TaskKind::kFinish: return "finish";
  }
  return "?";
}

}  // namespace

Expected<RunResults> RunSuite(const Suite& suite, const Pipeline& pipeline, const RunOptions& options) {
  if (!pipeline.plan || !pipeline.simulate)
    return MakeError(ErrorCode::kInvalidArgument, "the pipeline lacks a plan or simulate stage");
  if (options.out_dir.empty()) return MakeError(ErrorCode::kInvalidArgument, "no output folder given");
  if (options.jobs < 1) return MakeError(ErrorCode::kInvalidArgument, "jobs must be >= 1");
  const std::string out = options.out_dir;
  const fs::path run_json = fs::path(out) / "run.json";
  const std::string trials_path = (fs::path(out) / "trials.jsonl").string();
  const nlohmann::json manifest = RunManifest(suite, options.shard);
  std::error_code ec;

  // Resume: same suite and shard, reuse finished units and trials.
  std::set<TrialKey> done_trials;
  std::vector<TrialRecord> old_trials;
  std::map<std::string, UnitResult> done_units;
  if (options.resume) {
    auto text = ReadFile(run_json.string());
    if (!text) return MakeError(ErrorCode::kFileNotFound, "--resume: " + out + " holds no run.json to resume");
    nlohmann::json old = nlohmann::json::parse(*text, nullptr, false);
    if (old.is_discarded() || old.value("suite_hash", "") != manifest["suite_hash"] ||
        old.value("shard", nlohmann::json()) != manifest["shard"])
      return MakeError(ErrorCode::kInvalidArgument, "--resume: " + out + " was run with another suite or shard");
    auto loaded = LoadResultsFolder(out);
    if (!loaded) return loaded.error();
    for (auto& t : loaded->trials) {
      done_trials.insert({t.object, GripperStem(t.gripper), t.grasp_id});
      old_trials.push_back(t);
    }
    for (auto& u : loaded->units) done_units[u.key] = u;
  } else {
    if (fs::exists(run_json, ec))
      return MakeError(ErrorCode::kInvalidArgument,
                       out + " already holds a run; use --resume to finish it or choose another --out");
    if (auto s = MakeDirectories(out); !s) return s.error();
    if (auto s = WriteFileAtomic(run_json.string(), manifest.dump(2) + "\n"); !s) return s.error();
  }
  if (auto s = MakeDirectories((fs::path(out) / "units").string()); !s) return s.error();

  RunState st;
  st.start = Clock::now();
  st.progress = options.progress;
  st.suite_grasps_per_object = suite.grasps_per_object;
  st.units = ShardUnits(SuiteUnits(suite), options.shard);
  const size_t n = st.units.size();
  st.planned.resize(n);
  st.pending.assign(n, 0);
  st.figure_info.resize(n);
  st.grasp_ids.resize(n);
  st.replanned.assign(n, false);
  st.unit_done.assign(n, false);
  st.unit_trials.resize(n);
  st.results.resize(n);
  std::map<std::pair<std::string, std::string>, size_t> unit_of;
  for (size_t i = 0; i < n; ++i) unit_of[{st.units[i].object.name, GripperStem(st.units[i].gripper)}] = i;
  for (const auto& t : old_trials)
    if (auto it = unit_of.find({t.object, GripperStem(t.gripper)}); it != unit_of.end())
      st.unit_trials[it->second].push_back(t);
  std::vector<size_t> to_plan;
  for (size_t i = 0; i < n; ++i) {
    st.trials_done += static_cast<int>(st.unit_trials[i].size());
    auto it = done_units.find(st.units[i].key);
    if (it != done_units.end()) {  // finished before: nothing to redo
      st.results[i] = it->second;
      st.unit_done[i] = true;
      ++st.units_done;
      ++st.units_planned;
      st.trials_planned += static_cast<int>(st.unit_trials[i].size());
    } else {
      to_plan.push_back(i);
    }
  }
  std::vector<uintmax_t> cost(n, 0);
  for (size_t i : to_plan) cost[i] = UnitCostEstimate(st.units[i]);
  std::stable_sort(to_plan.begin(), to_plan.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  for (size_t i : to_plan) st.plan_queue.push_back({TaskKind::kPlan, i, -1});

  auto unit_dir_of = [](const SuiteUnit& u) { return (fs::path("units") / u.key).string(); };
  auto figures_json_of = [&](const SuiteUnit& u) { return (fs::path(out) / "units" / u.key / "figures.json").string(); };

  // Each Run* below is called without the lock and returns what to merge under it.
  auto run_plan = [&](size_t i) {
    const SuiteUnit& u = st.units[i];
    const auto t0 = Clock::now();
    Expected<PlannedUnit> planned = MakeError(ErrorCode::kFileNotFound, "not planned");
    bool reused = false;
    if (options.resume && pipeline.load_plan) {
      try {
        planned = pipeline.load_plan(suite, u, out, unit_dir_of(u));
        reused = planned.ok();
      } catch (const std::exception&) {
        planned = MakeError(ErrorCode::kFileNotFound, "stored plan unreadable");
      }
    }
    if (!reused) {
      try {
        planned = pipeline.plan(suite, u, out, unit_dir_of(u));
      } catch (const std::exception& e) {
        planned = MakeError(ErrorCode::kInternal, std::string("planning crashed: ") + e.what());
      }
    }
    auto p = std::make_shared<PlannedUnit>();
    if (planned) {
      *p = std::move(*planned);
      if (p->grasp_ids.empty()) {
        p->info.ok = false;
        p->info.error_code = ErrorCodeName(ErrorCode::kNoGrasp);
        p->info.error = "no candidate passed the geometric filters";
      }
    } else {
      p->info.ok = false;
      p->info.error_code = ErrorCodeName(planned.error().code);
      p->info.error = planned.error().message;
    }
    if (p->info.plan_seconds <= 0) p->info.plan_seconds = Seconds(t0, Clock::now());
    p->info.planned_trials = static_cast<int>(p->grasp_ids.size());
    // Figures a previous session already drew are kept.
    std::optional<UnitResult> figs;
    if (options.resume && p->info.ok && pipeline.figures)
      if (auto text = ReadFile(figures_json_of(u))) {
        nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
        if (!j.is_discarded()) figs = UnitResultFromJson(j);
      }
    std::lock_guard<std::mutex> lock(st.mutex);
    st.planned[i] = p;
    st.grasp_ids[i] = p->grasp_ids;
    st.replanned[i] = true;
    ++st.units_planned;
    st.trials_planned += static_cast<int>(p->grasp_ids.size());
    st.pending[i] = 1;  // released below, once every task of the unit is queued
    if (p->info.ok && pipeline.figures) {
      if (figs) {
        st.figure_info[i] = std::move(figs);
      } else {
        st.figures_queue.push_back({TaskKind::kFigures, i, -1});
        ++st.pending[i];
      }
    }
    for (int gid : p->grasp_ids)
      if (!done_trials.count({u.object.name, GripperStem(u.gripper), gid})) {
        st.trial_queue.push_back({TaskKind::kTrial, i, gid});
        ++st.pending[i];
      }
    st.TaskDone(i);
    if (st.progress) st.progress(st.Snapshot(u.key));
  };

  auto run_figures = [&](size_t i) {
    const SuiteUnit& u = st.units[i];
    UnitResult figs;
    const auto t0 = Clock::now();
    try {
      pipeline.figures(suite, u, *st.planned[i], out, unit_dir_of(u), &figs);
    } catch (const std::exception& e) {
      figs.warnings.push_back(std::string("figures failed: ") + e.what());
    }
    figs.render_seconds += Seconds(t0, Clock::now());
    // Kept for resume: an interrupted unit does not draw its figures again.
    Status s = MakeDirectories((fs::path(out) / unit_dir_of(u)).string());
    if (s) s = WriteFileAtomic(figures_json_of(u), ToJson(figs).dump(1) + "\n");
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!s && st.io_status) st.io_status = s;
    st.figure_info[i] = std::move(figs);
    st.TaskDone(i);
  };

  auto run_trial = [&](size_t i, int gid) {
    const SuiteUnit& u = st.units[i];
    const auto t0 = Clock::now();
    TrialRecord rec;
    try {
      rec = pipeline.simulate(suite, u, *st.planned[i], gid, out, unit_dir_of(u));
    } catch (const std::exception& e) {
      rec.error = std::string("trial crashed: ") + e.what();
    }
    // The harness names trials, so that resume, merge and regress can match them.
    rec.object = u.object.name;
    rec.gripper = GripperStem(u.gripper);
    rec.grasp_id = gid;
    if (rec.wall_time <= 0) rec.wall_time = Seconds(t0, Clock::now());
    // On disk before the trial counts as done (one O_APPEND write per line: never interleaved).
    const Status s = AppendLine(trials_path, ToJson(rec).dump());
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!s && st.io_status) st.io_status = s;
    st.unit_trials[i].push_back(std::move(rec));
    ++st.trials_done;
    st.TaskDone(i);
    if (st.progress) st.progress(st.Snapshot(u.key));
  };

  auto run_finish = [&](size_t i) {
    const SuiteUnit& u = st.units[i];
    UnitResult info;
    std::vector<TrialRecord> trials;
    std::optional<UnitResult> figs;
    {
      std::lock_guard<std::mutex> lock(st.mutex);
      info = st.planned[i] ? st.planned[i]->info : st.results[i];
      trials = st.unit_trials[i];
      figs = st.figure_info[i];
    }
    info.index = u.index;
    info.key = u.key;
    info.object = u.object.name;
    info.gripper = GripperStem(u.gripper);
    if (figs) {
      info.figures.insert(info.figures.end(), figs->figures.begin(), figs->figures.end());
      info.warnings.insert(info.warnings.end(), figs->warnings.begin(), figs->warnings.end());
      info.render_seconds += figs->render_seconds;
    }
    if (info.ok && pipeline.render && st.planned[i]) {
      const auto t0 = Clock::now();
      std::sort(trials.begin(), trials.end(), [](const auto& a, const auto& b) { return a.grasp_id < b.grasp_id; });
      try {
        pipeline.render(suite, u, *st.planned[i], trials, out, unit_dir_of(u), &info);
      } catch (const std::exception& e) {
        info.warnings.push_back(std::string("rendering failed: ") + e.what());
      }
      info.render_seconds += Seconds(t0, Clock::now());
    }
    info.sim_seconds = 0;
    for (const auto& t : trials) info.sim_seconds += t.wall_time;
    const Status s = WriteFileAtomic((fs::path(out) / "units" / (u.key + ".json")).string(), ToJson(info).dump(2) + "\n");
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!s && st.io_status) st.io_status = s;
    st.results[i] = info;
    st.planned[i].reset();  // the unit's state (meshes, Bullet worlds, frames) is no longer needed
    st.unit_done[i] = true;
    ++st.units_done;
    if (st.progress) st.progress(st.Snapshot(u.key));
  };

  const bool tracing = !options.trace_path.empty();
  auto worker = [&](int worker_index) {
    const auto worker_start = Clock::now();
    double cpu0 = 0, runnable0 = 0;
    const bool schedstat = tracing && ThreadSchedStat(&cpu0, &runnable0);
    std::unique_lock<std::mutex> lock(st.mutex);
    for (;;) {
      Task t;
      if (st.PopTask(&t)) {
        ++st.busy;
        lock.unlock();
        const TaskTimer timer;
        switch (t.kind) {
          case TaskKind::kPlan: run_plan(t.unit); break;
          case TaskKind::kFigures: run_figures(t.unit); break;
          case TaskKind::kTrial: run_trial(t.unit, t.grasp_id); break;
          case TaskKind::kFinish: run_finish(t.unit); break;
        }
        TraceEvent e;
        if (tracing)
          e = timer.Finish(st.start, st.units[t.unit].key + (t.kind == TaskKind::kTrial ? " #" + std::to_string(t.grasp_id) : ""),
                           KindName(t.kind), worker_index);
        lock.lock();
        if (tracing) st.trace.push_back(std::move(e));
        --st.busy;
        st.cv.notify_all();
        continue;
      }
      if (st.busy == 0) {
        st.cv.notify_all();
        // The worker's whole life: on a CPU, preempted, and blocked (the rest).
        double cpu1 = 0, runnable1 = 0;
        if (schedstat && ThreadSchedStat(&cpu1, &runnable1)) {
          TraceEvent e{"worker " + std::to_string(worker_index), "worker", worker_index,
                       Seconds(st.start, worker_start), Seconds(worker_start, Clock::now()), cpu1 - cpu0};
          e.runnable = runnable1 - runnable0;
          st.trace.push_back(std::move(e));
        }
        return;
      }
      st.cv.wait(lock);
    }
  };

  std::vector<std::thread> threads;
  for (int k = 1; k < options.jobs; ++k) threads.emplace_back(worker, k);
  worker(0);
  for (auto& t : threads) t.join();
  if (!st.io_status) return st.io_status.error();

  RunResults r;
  r.suite = suite;
  r.shard = options.shard;
  r.units = st.results;
  for (auto& ts : st.unit_trials)
    for (auto& t : ts) r.trials.push_back(std::move(t));
  // Only trials the suite asks for: a resumed folder may hold stale extras.
  std::set<TrialKey> wanted;
  for (size_t i = 0; i < n; ++i)
    for (int gid : st.grasp_ids[i]) wanted.insert({st.units[i].object.name, GripperStem(st.units[i].gripper), gid});
  r.trials.erase(std::remove_if(r.trials.begin(), r.trials.end(),
                                [&](const TrialRecord& t) {
                                  auto it = unit_of.find({t.object, GripperStem(t.gripper)});
                                  return it != unit_of.end() && st.replanned[it->second] &&
                                         !wanted.count({t.object, GripperStem(t.gripper), t.grasp_id});
                                }),
                 r.trials.end());
  NormalizeResults(&r);
  for (const auto& u : r.units) {
    r.timing.plan_seconds += u.plan_seconds;
    r.timing.sim_seconds += u.sim_seconds;
    r.timing.render_seconds += u.render_seconds;
  }
  r.timing.jobs = options.jobs;
  const TaskTimer report_timer;
  const AgreementReport agreement = AnalyzeRun(r, options.jobs);  // the bootstrap: the report's main cost
  r.timing.report_seconds = Seconds(report_timer.start, Clock::now());
  r.timing.wall_seconds = Seconds(st.start, Clock::now());
  const nlohmann::json timing = {{"wall_seconds", r.timing.wall_seconds}, {"plan_seconds", r.timing.plan_seconds},
                                 {"sim_seconds", r.timing.sim_seconds},   {"render_seconds", r.timing.render_seconds},
                                 {"report_seconds", r.timing.report_seconds}, {"jobs", r.timing.jobs}};
  if (auto s = WriteFileAtomic((fs::path(out) / "timing.json").string(), timing.dump(2) + "\n"); !s) return s.error();
  if (tracing) st.trace.push_back(report_timer.Finish(st.start, "statistics", "report", 0));
  const TaskTimer write_timer;
  if (auto s = WriteResultsFolder(r, agreement, out); !s) return s.error();
  r.agreement = agreement;
  if (tracing) {
    st.trace.push_back(write_timer.Finish(st.start, "summary, csv, junit, report.html", "report", 0));
    if (auto s = WriteFileAtomic(options.trace_path, TraceJson(st.trace).dump() + "\n"); !s) return s.error();
  }
  return r;
}

Expected<RunResults> ReportFolder(const std::string& dir) {
  auto r = LoadResultsFolder(dir);
  if (!r) return r.error();
  if (auto s = WriteResultsFolder(*r, dir); !s) return s.error();
  return r;
}

}  // namespace graspcheck
