// What `validate --snapshots` adds to a validation run (issue 5: at most 15 %).
// Plans a bundled object with the real `graspcheck plan`, then runs the real
// `graspcheck validate` on its grasps with and without --snapshots (same grasps, protocols,
// --jobs 1), alternating, several times, and prints the CPU and wall time of each run and the
// overhead. CPU time (user + sys of the child) is the figure to trust on a busy machine.
// cpu_ovh% compares the medians of the runs with and without; paired% is the median over the
// repeats of (on - off) / off for the two runs of one repeat, taken back to back, so that a slow
// spell of the host (every process ~1.4x slower for a while) falls on both runs of a pair.
//   build/bench/snapshot_overhead_bench [--objects mug,box,...] [--gripper G] [--grasps N]
//                                       [--protocols P,Q] [--repeats R] [--keep DIR]
// The graspcheck binary is found next to this one's folder (build/bench/.. = build/).
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "planner/strings.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct RunTime {
  double cpu_s = 0;   // user + sys of the child
  double wall_s = 0;
  int exit_code = -1;
};

double Seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

// Runs argv with stdout/stderr to `log`; returns its CPU and wall time.
RunTime Run(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  RunTime rt;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    return rt;
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  rt.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rt.cpu_s = Seconds(ru.ru_utime) + Seconds(ru.ru_stime);
  rt.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  posix_spawn_file_actions_destroy(&fa);
  return rt;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

}  // namespace

int main(int argc, char** argv) {
  std::string objects = "mug,box,bottle,t_handle", gripper = "parallel_jaw", grasps = "24", protocols, keep;
  int repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--objects") objects = v;
    else if (k == "--gripper") gripper = v;
    else if (k == "--grasps") grasps = v;
    else if (k == "--protocols") protocols = v;
    else if (k == "--repeats") repeats = std::max(1, std::atoi(v.c_str()));
    else if (k == "--keep") keep = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const fs::path self = fs::absolute(argv[0]);
  const std::string tool = (self.parent_path().parent_path() / "graspcheck").string();
  if (!fs::exists(tool)) {
    std::fprintf(stderr, "snapshot_overhead_bench: %s not found (build the graspcheck target)\n", tool.c_str());
    return 1;
  }
  const std::string src = GRASPCHECK_SOURCE_DIR;
  const fs::path work = keep.empty() ? fs::temp_directory_path() / ("graspcheck_snapshot_overhead_" + std::to_string(getpid()))
                                     : fs::path(keep);
  fs::create_directories(work);
  // Each worker rasterises its own snapshots (as validate sets it; explicit here for clarity).
  setenv("LP_NUM_THREADS", "0", 0);
  std::printf("snapshot_overhead_bench: graspcheck validate --jobs 1 --grasps %s, gripper %s, %d repeats (alternating)\n",
              grasps.c_str(), gripper.c_str(), repeats);
  std::printf("%-10s %6s %10s %10s %10s %10s %9s %9s %9s\n", "object", "shots", "cpu_off_s", "cpu_on_s", "wall_off_s",
              "wall_on_s", "cpu_ovh%", "wall_ovh%", "paired%");
  double sum_off = 0, sum_on = 0, sum_woff = 0, sum_won = 0;
  int failures = 0;
  for (const auto& object : graspcheck::SplitList(objects)) {
    const fs::path dir = work / object;
    const std::string plan_out = (dir / "plan").string();
    fs::create_directories(dir);
    const RunTime plan = Run({tool, "plan", src + "/assets/objects/" + object + ".obj", "--gripper", gripper, "--candidates",
                              "200", "--seed", "1", "--out", plan_out},
                             (dir / "plan.log").string());
    if (plan.exit_code != 0) {
      std::printf("%-10s plan failed (exit %d), see %s\n", object.c_str(), plan.exit_code, (dir / "plan.log").c_str());
      ++failures;
      continue;
    }
    std::vector<double> off, on, woff, won, paired;
    size_t shots = 0;
    for (int r = 0; r < repeats; ++r) {
      for (int with : {0, 1}) {
        const fs::path out = dir / (with ? "on" : "off");
        fs::remove_all(out);
        std::vector<std::string> cmd = {tool, "validate", plan_out + "/grasps.json", "--out", out.string(),
                                        "--jobs", "1", "--grasps", grasps};
        if (!protocols.empty()) cmd.insert(cmd.end(), {"--protocols", protocols});
        if (with) cmd.push_back("--snapshots");
        const RunTime t = Run(cmd, out.string() + ".log");
        if (t.exit_code != 0) {
          std::printf("%-10s validate failed (exit %d), see %s.log\n", object.c_str(), t.exit_code, out.c_str());
          ++failures;
          continue;
        }
        (with ? on : off).push_back(t.cpu_s);
        (with ? won : woff).push_back(t.wall_s);
        if (with && off.size() == on.size()) paired.push_back((on.back() - off.back()) / off.back());
        if (with) {
          shots = 0;
          for (const auto& e : fs::directory_iterator(out / "snapshots"))
            if (e.path().extension() == ".png") ++shots;
        }
      }
    }
    if (off.empty() || on.empty()) continue;
    const double c0 = Median(off), c1 = Median(on), w0 = Median(woff), w1 = Median(won);
    sum_off += c0; sum_on += c1; sum_woff += w0; sum_won += w1;
    std::printf("%-10s %6zu %10.3f %10.3f %10.3f %10.3f %8.1f%% %8.1f%% %8.1f%%\n", object.c_str(), shots, c0, c1, w0, w1,
                100 * (c1 - c0) / c0, 100 * (w1 - w0) / w0, 100 * Median(paired));
  }
  if (sum_off > 0)
    std::printf("%-10s %6s %10.3f %10.3f %10.3f %10.3f %8.1f%% %8.1f%%   (target: <= 15%%)\n", "all", "", sum_off, sum_on,
                sum_woff, sum_won, 100 * (sum_on - sum_off) / sum_off, 100 * (sum_won - sum_woff) / sum_woff);
  if (keep.empty()) fs::remove_all(work);
  return failures ? 1 : 0;
}
