#include "planner/json_util.h"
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
#include "validation/calibration_gate.h"
#include "validation/results_folder.h"
#include "validation/results_writers.h"
#include "validation/trial_verdict.h"
#include "validation/trials_jsonl.h"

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
  std::vector<int> grasp_ids;  // kTrial only: one, or a batch of one unit (RunOptions::trial_batch)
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

// What a resumed folder already holds.
struct Prior {
  std::vector<TrialRecord> trials;
  std::map<std::string, UnitResult> units;  // finished units by key
};

// The one trial runner: the scheduler's shared state and its four kinds of task. Each Run*
// task is called without the lock and merges its result under it. Every member below `mutex`
// is guarded by it. With a folder (RunSuite) it keeps a suite's results-folder layout: unit
// folders, figures.json, units/<key>.json, and it names every trial after its unit; without
// one (RunUnits) it only journals the trials and the pipeline names them.
class SuiteRun {
 public:
  SuiteRun(const Suite& suite, const Pipeline& pipeline, const RunOptions& options, RunFolder* folder,
           std::string journal_path)
      : suite_(suite), pipeline_(pipeline), options_(options), folder_(folder), out_(options.out_dir),
        trials_path_(std::move(journal_path)), tracing_(!options.trace_path.empty()) {}

  void Schedule(std::vector<SuiteUnit> units, const Prior& prior);
  void Work(int worker_index);
  Expected<RunResults> Report();
  // The calibration gate's record and time, for the summary (RunSuite).
  void SetCalibrationGate(nlohmann::json gate, double seconds) {
    gate_ = std::move(gate);
    gate_seconds_ = seconds;
  }
  // The status of the run's writes, the units' results and the trials (RunUnits).
  Expected<UnitsRun> Collect() {
    if (!io_status_) return io_status_.error();
    return UnitsRun{results_, WantedTrials()};
  }
  // Runs every task on options.jobs workers (this thread and jobs - 1 more), with the
  // progress thread.
  void RunAll();
  // Calls options.progress every progress_period until StopProgress, then once more.
  void ReportProgress();
  void StopProgress() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_progress_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::string UnitDir(const SuiteUnit& u) const { return (fs::path("units") / u.key).string(); }
  std::string FiguresJson(const SuiteUnit& u) const { return (fs::path(out_) / UnitDir(u) / "figures.json").string(); }
  Expected<PlannedUnit> PlanOrReload(size_t i);
  void RunPlan(size_t i);
  void RunFigures(size_t i);
  void RunTrials(size_t i, const std::vector<int>& gids);
  void RunFinish(size_t i);
  void RunTask(const Task& t);
  // Claims and writes a file of the folder (relative path).
  Status WriteOwned(const std::string& rel, const std::string& text);
  // Under the lock: the first failed write stops the run (no new task starts).
  void Record(const Status& s) {
    if (!s && io_status_) io_status_ = s;
  }
  bool PopTask(Task* t);
  void TaskDone(size_t i) {
    if (--pending_[i] == 0) finish_queue_.push_back({TaskKind::kFinish, i, {}});
  }
  ProgressState Snapshot() const;  // under the lock
  std::vector<TrialRecord> WantedTrials();

  const Suite& suite_;
  const Pipeline& pipeline_;
  const RunOptions& options_;
  RunFolder* folder_;
  const std::string out_, trials_path_;
  const bool tracing_;
  const Clock::time_point start_ = Clock::now();
  nlohmann::json gate_ = nlohmann::json::object();
  double gate_seconds_ = 0;
  std::set<TrialKey> done_trials_;  // read-only once scheduled
  std::map<std::pair<std::string, std::string>, size_t> unit_of_;

  std::mutex mutex_;
  std::condition_variable cv_;
  // Ready tasks by kind; a worker takes finish, then figures, then trials, then plans: the
  // first two are short and release a unit's memory, trials before plans bound how many
  // units are in flight at once.
  std::deque<Task> finish_queue_, figures_queue_, trial_queue_, plan_queue_;
  std::vector<SuiteUnit> units_;
  std::vector<std::shared_ptr<PlannedUnit>> planned_;
  std::vector<int> pending_;                      // trials and figure tasks left per unit
  std::vector<std::optional<UnitResult>> figure_info_;  // what the figures task added
  std::vector<std::vector<int>> grasp_ids_;       // per unit planned in this session
  std::vector<bool> replanned_;                   // planned (or its plan reloaded) in this session
  std::vector<std::vector<TrialRecord>> unit_trials_;  // trials of each unit (old and new)
  std::vector<UnitResult> results_;
  int busy_ = 0;
  int units_done_ = 0;
  int trials_done_ = 0;     // this session's new trials plus resumed ones
  int trials_planned_ = 0;  // trial count of planned units
  int units_planned_ = 0;
  // For progress: the unit a worker started last and its stage, units being planned, and
  // the measured costs of this session's plans and trials (the ETA).
  std::string active_object_, active_gripper_;
  const char* active_stage_ = "";
  int units_planning_ = 0;
  std::vector<char> planning_;                                // per unit: being planned now
  std::vector<std::unique_ptr<PlanProgress>> plan_progress_;  // per unit; read without the lock
  double plan_cost_sum_ = 0, trial_cost_sum_ = 0;
  int plan_cost_n_ = 0, trial_cost_n_ = 0;
  bool stop_progress_ = false;
  Status io_status_ = Ok{};
  std::vector<TraceEvent> trace_;
};

ProgressState SuiteRun::Snapshot() const {
  ProgressState s;
  s.units_done = units_done_;
  s.units_total = static_cast<int>(units_.size());
  s.trials_done = trials_done_;
  const int unplanned = s.units_total - units_planned_;
  // Until every unit is planned, assume the others yield as many trials as the planned ones.
  const double per_unit = units_planned_ > 0 ? double(trials_planned_) / units_planned_ : suite_.grasps_per_object;
  s.trials_total = trials_planned_ + static_cast<int>(unplanned * per_unit + 0.5);
  s.trials_estimated = unplanned > 0;
  s.elapsed_seconds = Seconds(start_, Clock::now());
  s.object = active_object_;
  s.gripper = active_gripper_;
  s.stage = active_stage_;
  s.units_planning = units_planning_;
  for (size_t k = 0; k < planning_.size(); ++k)
    if (planning_[k]) {
      s.candidates_screened += plan_progress_[k]->screened;
      s.candidates_total += plan_progress_[k]->generated;
    }
  s.eta_seconds = EstimateSecondsLeft(unplanned, plan_cost_n_ ? plan_cost_sum_ / plan_cost_n_ : -1,
                                      std::max(0, s.trials_total - s.trials_done),
                                      trial_cost_n_ ? trial_cost_sum_ / trial_cost_n_ : -1, options_.jobs);
  return s;
}

void SuiteRun::ReportProgress() {
  if (!options_.progress) return;
  const auto period = std::chrono::duration<double>(std::max(0.01, options_.progress_period));
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const bool stop = cv_.wait_for(lock, period, [&] { return stop_progress_; });
    const ProgressState s = Snapshot();
    lock.unlock();
    options_.progress(s);  // outside the lock: printing never holds up a worker
    if (stop) return;
    lock.lock();
  }
}

bool SuiteRun::PopTask(Task* t) {
  if (!io_status_) return false;  // a write failed: finish what runs, start nothing
  for (auto* q : {&finish_queue_, &figures_queue_, &trial_queue_, &plan_queue_})
    if (!q->empty()) {
      *t = q->front();
      q->pop_front();
      if (t->kind == TaskKind::kTrial) {
        // A batch: more trials of the same unit, at most an even share of what is left so
        // that the run does not end on one worker's batch.
        const size_t share = std::max<size_t>(1, (trial_queue_.size() + 1) / static_cast<size_t>(std::max(1, options_.jobs)));
        const size_t batch = std::min<size_t>(static_cast<size_t>(std::max(1, options_.trial_batch)), share);
        while (t->grasp_ids.size() < batch && !trial_queue_.empty() && trial_queue_.front().unit == t->unit) {
          t->grasp_ids.push_back(trial_queue_.front().grasp_ids.front());
          trial_queue_.pop_front();
        }
      }
      return true;
    }
  return false;
}

Status SuiteRun::WriteOwned(const std::string& rel, const std::string& text) {
  if (auto s = folder_->Claim(rel); !s) return s;
  return WriteFileAtomic((fs::path(out_) / rel).string(), text);
}

void SuiteRun::Schedule(std::vector<SuiteUnit> units, const Prior& prior) {
  for (const auto& t : prior.trials) done_trials_.insert({t.object, GripperStem(t.gripper), t.grasp_id});
  units_ = std::move(units);
  const size_t n = units_.size();
  planned_.resize(n);
  plan_progress_.clear();
  for (size_t k = 0; k < n; ++k) plan_progress_.push_back(std::make_unique<PlanProgress>());
  planning_.assign(n, 0);
  pending_.assign(n, 0);
  figure_info_.resize(n);
  grasp_ids_.resize(n);
  replanned_.assign(n, false);
  unit_trials_.resize(n);
  results_.resize(n);
  for (size_t i = 0; i < n; ++i) unit_of_[{units_[i].object.name, GripperStem(units_[i].gripper)}] = i;
  for (const auto& t : prior.trials)
    if (auto it = unit_of_.find({t.object, GripperStem(t.gripper)}); it != unit_of_.end())
      unit_trials_[it->second].push_back(t);
  std::vector<size_t> to_plan;
  for (size_t i = 0; i < n; ++i) {
    trials_done_ += static_cast<int>(unit_trials_[i].size());
    auto it = prior.units.find(units_[i].key);
    // Finished before, and the journal still holds every trial it planned: nothing to redo. A
    // unit whose record survived but whose last trial line was lost (torn, or a journal that a
    // crash cut shorter than the unit file) is finished again from its stored plan.
    const bool complete = it != prior.units.end() &&
                          static_cast<int>(unit_trials_[i].size()) >= it->second.planned_trials;
    if (complete) {
      results_[i] = it->second;
      ++units_done_;
      ++units_planned_;
      trials_planned_ += static_cast<int>(unit_trials_[i].size());
    } else {
      to_plan.push_back(i);
    }
  }
  std::vector<uintmax_t> cost(n, 0);
  for (size_t i : to_plan) cost[i] = UnitCostEstimate(units_[i]);
  std::stable_sort(to_plan.begin(), to_plan.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  for (size_t i : to_plan) plan_queue_.push_back({TaskKind::kPlan, i, {}});
}

Expected<PlannedUnit> SuiteRun::PlanOrReload(size_t i) {
  const SuiteUnit& u = units_[i];
  if (options_.resume && pipeline_.load_plan) {
    try {
      auto planned = pipeline_.load_plan(suite_, u, out_, UnitDir(u));
      if (planned) return planned;
    } catch (const std::exception&) {
      // a stored plan that cannot be read is planned again
    }
  }
  try {
    return pipeline_.plan(suite_, u, out_, UnitDir(u), plan_progress_[i].get());
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("planning crashed: ") + e.what());
  }
}

void SuiteRun::RunPlan(size_t i) {
  const SuiteUnit& u = units_[i];
  const auto t0 = Clock::now();
  // The unit's folder belongs to the run that creates it.
  std::error_code ec;
  Status claimed = !folder_ || fs::exists(fs::path(out_) / UnitDir(u), ec) ? Status(Ok{})
                                                                           : folder_->ClaimFolder(UnitDir(u), true);
  Expected<PlannedUnit> planned =
      claimed ? PlanOrReload(i) : Expected<PlannedUnit>(MakeError(ErrorCode::kIoError, claimed.error().message));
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
  if (options_.resume && folder_ && p->info.ok && pipeline_.figures)
    if (auto text = ReadFile(FiguresJson(u))) {
      auto j = ParseJsonText(*text, FiguresJson(u));
      if (auto f = j ? UnitResultFromJson(*j) : Expected<UnitResult>(j.error())) figs = std::move(*f);
    }
  std::lock_guard<std::mutex> lock(mutex_);
  Record(claimed);
  planned_[i] = p;
  grasp_ids_[i] = p->grasp_ids;
  replanned_[i] = true;
  ++units_planned_;
  --units_planning_;
  planning_[i] = 0;
  plan_cost_sum_ += p->info.plan_seconds;
  ++plan_cost_n_;
  trials_planned_ += static_cast<int>(p->grasp_ids.size());
  pending_[i] = 1;  // released below, once every task of the unit is queued
  if (p->info.ok && pipeline_.figures && folder_) {
    if (figs) {
      figure_info_[i] = std::move(figs);
    } else {
      figures_queue_.push_back({TaskKind::kFigures, i, {}});
      ++pending_[i];
    }
  }
  for (int gid : p->grasp_ids)
    if (!done_trials_.count({u.object.name, GripperStem(u.gripper), gid})) {
      trial_queue_.push_back({TaskKind::kTrial, i, {gid}});
      ++pending_[i];
    }
  TaskDone(i);
}

void SuiteRun::RunFigures(size_t i) {
  const SuiteUnit& u = units_[i];
  UnitResult figs;
  const auto t0 = Clock::now();
  try {
    pipeline_.figures(suite_, u, *planned_[i], out_, UnitDir(u), &figs);
  } catch (const std::exception& e) {
    figs.warnings.push_back(std::string("figures failed: ") + e.what());
  }
  figs.render_seconds += Seconds(t0, Clock::now());
  // Kept for resume: an interrupted unit does not draw its figures again.
  Status s = MakeDirectories((fs::path(out_) / UnitDir(u)).string());
  if (s) s = WriteFileAtomic(FiguresJson(u), ToJson(figs).dump(1) + "\n");
  std::lock_guard<std::mutex> lock(mutex_);
  Record(s);
  figure_info_[i] = std::move(figs);
  TaskDone(i);
}

void SuiteRun::RunTrials(size_t i, const std::vector<int>& gids) {
  const SuiteUnit& u = units_[i];
  std::vector<TrialRecord> recs(gids.size());
  for (size_t k = 0; k < gids.size(); ++k) {
    const auto t0 = Clock::now();
    TrialRecord& rec = recs[k];
    try {
      rec = pipeline_.simulate(suite_, u, *planned_[i], gids[k], out_, UnitDir(u));
    } catch (const std::exception& e) {
      rec.error = std::string("trial crashed: ") + e.what();
    }
    if (folder_) {
      // The harness names a suite's trials, so that resume, merge and regress can match them.
      rec.object = u.object.name;
      rec.gripper = GripperStem(u.gripper);
      rec.grasp_id = gids[k];
    }
    if (rec.wall_time <= 0) rec.wall_time = Seconds(t0, Clock::now());
  }
  if (pipeline_.after_trials) {
    try {
      pipeline_.after_trials(suite_, u, *planned_[i], &recs);
    } catch (const std::exception& e) {
      for (auto& rec : recs) rec.snapshot_error = std::string("snapshot failed: ") + e.what();
    }
  }
  // On disk before a trial counts as done (one O_APPEND write per line: never interleaved).
  Status s = Ok{};
  if (!trials_path_.empty())
    for (const auto& rec : recs)
      if (s) s = AppendTrial(trials_path_, rec);
  std::lock_guard<std::mutex> lock(mutex_);
  Record(s);
  for (auto& rec : recs) {
    trial_cost_sum_ += rec.wall_time;
    ++trial_cost_n_;
    unit_trials_[i].push_back(std::move(rec));
    ++trials_done_;
    TaskDone(i);
  }
}

void SuiteRun::RunFinish(size_t i) {
  const SuiteUnit& u = units_[i];
  UnitResult info;
  std::vector<TrialRecord> trials;
  std::optional<UnitResult> figs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    info = planned_[i] ? planned_[i]->info : results_[i];
    trials = unit_trials_[i];
    figs = figure_info_[i];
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
  if (info.ok && pipeline_.render && planned_[i]) {
    const auto t0 = Clock::now();
    std::sort(trials.begin(), trials.end(), [](const auto& a, const auto& b) { return a.grasp_id < b.grasp_id; });
    try {
      pipeline_.render(suite_, u, *planned_[i], trials, out_, UnitDir(u), &info);
    } catch (const std::exception& e) {
      info.warnings.push_back(std::string("rendering failed: ") + e.what());
    }
    info.render_seconds += Seconds(t0, Clock::now());
  }
  info.sim_seconds = 0;
  for (const auto& t : trials) info.sim_seconds += t.wall_time;
  const Status s = folder_ ? WriteOwned("units/" + u.key + ".json", ToJson(info).dump(2) + "\n") : Status(Ok{});
  std::lock_guard<std::mutex> lock(mutex_);
  Record(s);
  results_[i] = info;
  planned_[i].reset();  // the unit's state (meshes, Bullet worlds, frames) is no longer needed
  ++units_done_;
}

void SuiteRun::RunTask(const Task& t) {
  switch (t.kind) {
    case TaskKind::kPlan: RunPlan(t.unit); break;
    case TaskKind::kFigures: RunFigures(t.unit); break;
    case TaskKind::kTrial: RunTrials(t.unit, t.grasp_ids); break;
    case TaskKind::kFinish: RunFinish(t.unit); break;
  }
}

void SuiteRun::Work(int worker_index) {
  const auto worker_start = Clock::now();
  double cpu0 = 0, runnable0 = 0;
  const bool schedstat = tracing_ && ThreadSchedStat(&cpu0, &runnable0);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    Task t;
    if (PopTask(&t)) {
      ++busy_;
      active_object_ = units_[t.unit].object.name;
      active_gripper_ = GripperStem(units_[t.unit].gripper);
      active_stage_ = t.kind == TaskKind::kPlan    ? "planning"
                      : t.kind == TaskKind::kTrial ? "simulating"
                                                   : "rendering";
      if (t.kind == TaskKind::kPlan) {
        ++units_planning_;
        planning_[t.unit] = 1;
      }
      lock.unlock();
      const TaskTimer timer;
      RunTask(t);
      TraceEvent e;
      if (tracing_)
        e = timer.Finish(start_, units_[t.unit].key + (t.kind == TaskKind::kTrial ? " #" + std::to_string(t.grasp_ids.front()) : ""),
                         KindName(t.kind), worker_index);
      lock.lock();
      if (tracing_) trace_.push_back(std::move(e));
      --busy_;
      cv_.notify_all();
      continue;
    }
    if (busy_ == 0) {
      cv_.notify_all();
      // The worker's whole life: on a CPU, preempted, and blocked (the rest).
      double cpu1 = 0, runnable1 = 0;
      if (schedstat && ThreadSchedStat(&cpu1, &runnable1)) {
        TraceEvent e{"worker " + std::to_string(worker_index), "worker", worker_index,
                     Seconds(start_, worker_start), Seconds(worker_start, Clock::now()), cpu1 - cpu0};
        e.runnable = runnable1 - runnable0;
        trace_.push_back(std::move(e));
      }
      return;
    }
    cv_.wait(lock);
  }
}

void SuiteRun::RunAll() {
  std::thread progress([this] { ReportProgress(); });
  std::vector<std::thread> threads;
  for (int k = 1; k < options_.jobs; ++k) threads.emplace_back([this, k] { Work(k); });
  Work(0);
  for (auto& t : threads) t.join();
  StopProgress();
  progress.join();
}

// Every trial, without those a resumed folder holds for grasps its unit no longer plans.
std::vector<TrialRecord> SuiteRun::WantedTrials() {
  std::vector<TrialRecord> trials;
  for (auto& ts : unit_trials_)
    for (auto& t : ts) trials.push_back(std::move(t));
  std::set<TrialKey> wanted;
  for (size_t i = 0; i < units_.size(); ++i)
    for (int gid : grasp_ids_[i]) wanted.insert({units_[i].object.name, GripperStem(units_[i].gripper), gid});
  trials.erase(std::remove_if(trials.begin(), trials.end(),
                              [&](const TrialRecord& t) {
                                auto it = unit_of_.find({t.object, GripperStem(t.gripper)});
                                return it != unit_of_.end() && replanned_[it->second] &&
                                       !wanted.count({t.object, GripperStem(t.gripper), t.grasp_id});
                              }),
               trials.end());
  return trials;
}

Expected<RunResults> SuiteRun::Report() {
  if (!io_status_) return io_status_.error();
  RunResults r;
  r.suite = suite_;
  r.shard = options_.shard;
  r.units = results_;
  r.trials = WantedTrials();
  r.calibration_gate = gate_;
  r.timing.calibration_gate_seconds = gate_seconds_;
  NormalizeResults(&r);
  for (const auto& u : r.units) {
    r.timing.plan_seconds += u.plan_seconds;
    r.timing.sim_seconds += u.sim_seconds;
    r.timing.render_seconds += u.render_seconds;
  }
  r.timing.jobs = options_.jobs;
  const TaskTimer report_timer;
  const AgreementReport agreement = AnalyzeRun(r, options_.jobs);  // the bootstrap: the report's main cost
  r.timing.report_seconds = Seconds(report_timer.start, Clock::now());
  r.timing.wall_seconds = Seconds(start_, Clock::now());
  if (auto s = WriteOwned("timing.json", ToJson(r.timing).dump(2) + "\n"); !s) return s.error();
  if (tracing_) trace_.push_back(report_timer.Finish(start_, "statistics", "report", 0));
  const TaskTimer write_timer;
  for (const auto& f : ResultsFolderOutputs())
    if (auto s = folder_->Claim(f); !s) return s.error();
  for (const auto& f : ResultsFolderOutputFolders())
    if (auto s = folder_->ClaimFolder(f, /*whole=*/true); !s) return s.error();
  if (auto s = WriteResultsFolder(r, agreement, out_); !s) return s.error();
  r.agreement = agreement;
  if (tracing_) {
    trace_.push_back(write_timer.Finish(start_, "summary, csv, junit, report.html", "report", 0));
    if (auto s = WriteFileAtomic(options_.trace_path, TraceJson(trace_).dump() + "\n"); !s) return s.error();
  }
  return r;
}

// Makes the folder ready for this run: a resume checks it is the same job, cuts a torn last
// line off the journal and removes orphan temporaries, and returns what it holds; a fresh run
// replaces a previous run's files only as options.replace allows.
Expected<Prior> PrepareFolder(const Suite& suite, const RunOptions& options, RunFolder* folder) {
  const std::string& out = options.out_dir;
  const fs::path run_json = fs::path(out) / "run.json";
  const nlohmann::json manifest = RunManifest(suite, options.shard);
  std::error_code ec;
  Prior prior;
  if (options.resume) {
    auto text = ReadFile(run_json.string());
    if (!text) return MakeError(ErrorCode::kFileNotFound, "--resume: " + out + " holds no run.json to resume");
    auto parsed = ParseJsonText(*text, run_json.string());
    if (!parsed) return parsed.error();
    const nlohmann::json& old = *parsed;
    if (!old.is_object() || old.value("suite_hash", nlohmann::json()) != manifest["suite_hash"] ||
        old.value("shard", nlohmann::json()) != manifest["shard"])
      return MakeError(ErrorCode::kInvalidArgument, "--resume: " + out + " belongs to another job (another suite or shard)");
    const std::string trials_path = (fs::path(out) / "trials.jsonl").string();
    auto journal = ReadTrialsJournal(trials_path);
    if (!journal) return journal.error();
    if (auto s = TruncateTornTail(trials_path, *journal); !s) return s.error();
    folder->RemoveOrphanTemporaries();
    auto loaded = LoadResultsFolder(out);
    if (!loaded) return loaded.error();
    prior.trials = std::move(loaded->trials);
    for (auto& u : loaded->units) prior.units[u.key] = u;
    return prior;
  }
  const bool holds_run = fs::exists(run_json, ec) || fs::exists(fs::path(out) / "owned.txt", ec);
  if (holds_run) {
    const bool finished = fs::exists(fs::path(out) / "summary.json", ec);
    if (options.replace == RunOptions::Replace::kNever)
      return MakeError(ErrorCode::kInvalidArgument,
                       out + " already holds a run; use --resume to finish it or choose another --out");
    if (options.replace == RunOptions::Replace::kFinished && !finished)
      return MakeError(ErrorCode::kInvalidArgument, out + " holds an unfinished run: use --resume " + out +
                                                        " to finish it, --overwrite to replace it, or another --out");
    if (auto s = folder->ClearOwned(); !s) return s.error();
  }
  if (auto s = folder->Claim("run.json"); !s) return s.error();
  if (auto s = WriteFileAtomic(run_json.string(), manifest.dump(2) + "\n"); !s) return s.error();
  if (auto s = folder->Claim("trials.jsonl"); !s) return s.error();
  if (!fs::exists(fs::path(out) / "units", ec))
    if (auto s = folder->ClaimFolder("units", false); !s) return s.error();
  return prior;
}

}  // namespace

Expected<RunResults> RunSuite(const Suite& suite, const Pipeline& pipeline, const RunOptions& options) {
  if (!pipeline.plan || !pipeline.simulate)
    return MakeError(ErrorCode::kInvalidArgument, "the pipeline lacks a plan or simulate stage");
  if (options.out_dir.empty()) return MakeError(ErrorCode::kInvalidArgument, "no output folder given");
  if (options.jobs < 1) return MakeError(ErrorCode::kInvalidArgument, "jobs must be >= 1");
  auto folder = RunFolder::Open(options.out_dir);
  if (!folder) return folder.error();
  auto prior = PrepareFolder(suite, options, folder->get());
  if (!prior) return prior.error();
  if (auto s = MakeDirectories((fs::path(options.out_dir) / "units").string()); !s) return s.error();
  SuiteRun run(suite, pipeline, options, folder->get(), (fs::path(options.out_dir) / "trials.jsonl").string());
  // The calibration gate, before any trial (label) is written, on the suite's own world.
  if (options.calibration_gate != RunOptions::Gate::kNone) {
    nlohmann::json gate = {{"skipped", true}, {"passed", nullptr}};
    double seconds = 0;
    if (options.calibration_gate == RunOptions::Gate::kRun) {
      SimParams world;
      if (auto s = ApplySimOverrides(suite.sim, suite.source.empty() ? "suite" : suite.source, "/sim", &world); !s)
        return s.error();
      const CalibrationGate g = RunCalibrationGate(world);
      gate = g.figures;
      gate["skipped"] = false;
      seconds = g.seconds;
    }
    gate["labels_released"] = gate["skipped"].get<bool>() || gate["passed"].get<bool>();
    if (auto s = (*folder)->Claim(kCalibrationGateFile); !s) return s.error();
    if (auto s = WriteFileAtomic((fs::path(options.out_dir) / kCalibrationGateFile).string(), gate.dump(2) + "\n"); !s)
      return s.error();
    run.SetCalibrationGate(std::move(gate), seconds);
  }
  run.Schedule(ShardUnits(SuiteUnits(suite), options.shard), *prior);
  run.RunAll();
  return run.Report();
}

Expected<UnitsRun> RunUnits(const Suite& suite, const std::vector<SuiteUnit>& units, const Pipeline& pipeline,
                            const RunOptions& options, const std::string& journal_path,
                            const std::vector<TrialRecord>& prior) {
  if (!pipeline.plan || !pipeline.simulate)
    return MakeError(ErrorCode::kInvalidArgument, "the pipeline lacks a plan or simulate stage");
  if (options.jobs < 1) return MakeError(ErrorCode::kInvalidArgument, "jobs must be >= 1");
  Prior p;
  p.trials = prior;
  SuiteRun run(suite, pipeline, options, nullptr, journal_path);
  run.Schedule(units, p);
  run.RunAll();
  return run.Collect();
}

Expected<RunResults> ReportFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "run.json", ec)) return LoadResultsFolder(dir).error();
  auto folder = RunFolder::Open(dir);
  if (!folder) return folder.error();
  auto r = LoadResultsFolder(dir);
  if (!r) return r.error();
  if (auto s = WriteResultsFolder(*r, dir); !s) return s.error();
  return r;
}

}  // namespace graspcheck
