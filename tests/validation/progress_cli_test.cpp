// `graspcheck run` progress as users watch it: in an 80-column terminal (tmux) no line wraps
// and no line repeats; piped, a line arrives on time even while a long planning step runs.
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace {
namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("graspcheck_progress_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A suite whose planning step takes a few seconds (many candidates on the mug).
std::string WriteSuite(const fs::path& dir, int candidates) {
  const fs::path path = dir / "slow_plan.json";
  std::ofstream(path) << R"({"name": "slow_plan", "objects": [{"name": "mug", "mesh": ")" << GRASPCHECK_SOURCE_DIR
                      << R"(/assets/objects/mug.obj"}], "grippers": ["parallel_jaw"], "grasps_per_object": 4, )"
                      << R"("candidates": )" << candidates << R"(, "protocols": ["close", "gravity6"], "seed": 3, )"
                      << R"("snapshots": false, "figures": false, "bootstrap_samples": 50})";
  return path.string();
}

bool HaveTmux() { return std::system("command -v tmux > /dev/null 2>&1") == 0; }

TEST(ProgressInATerminal, NoLineWrapsOrRepeatsAtEightyColumns) {
  if (!HaveTmux()) GTEST_SKIP() << "tmux is not installed (Debian package `tmux`); terminal progress not checked";
  const fs::path dir = Scratch("tmux");
  const std::string suite = WriteSuite(dir, 600);
  const std::string socket = "graspcheck_test_" + std::to_string(getpid());
  const fs::path done = dir / "done";
  const std::string run = std::string(GRASPCHECK_BINARY) + " run " + suite + " --out " + (dir / "out").string() +
                          " --jobs 2 --progress bar; echo $? > " + done.string() + "; sleep 30";
  const std::string start = "tmux -L " + socket + " new-session -d -x 80 -y 50 -s gc '" + run + "'";
  ASSERT_EQ(std::system(start.c_str()), 0) << start;
  for (int k = 0; k < 600 && !fs::exists(done); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(fs::exists(done)) << "the run did not finish within 300 s";
  const fs::path pane = dir / "pane.txt";
  // -J joins wrapped lines: a line that wrapped comes back longer than the terminal.
  const std::string capture = "tmux -L " + socket + " capture-pane -p -J -S -500 -t gc > " + pane.string();
  ASSERT_EQ(std::system(capture.c_str()), 0);
  std::system(("tmux -L " + socket + " kill-server > /dev/null 2>&1").c_str());
  std::ifstream in(pane);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  std::ifstream code(done);
  int rc = -1;
  code >> rc;
  EXPECT_EQ(rc, 0);
  ASSERT_GE(lines.size(), 3u);
  std::set<std::string> seen;
  bool bar = false;
  for (const auto& l : lines) {
    // A path longer than the terminal is the one thing that may wrap (the folder is printed alone).
    if (l.find(dir.string()) == std::string::npos) EXPECT_LE(l.size(), 80u) << "wrapped: " << l;
    EXPECT_TRUE(seen.insert(l).second) << "repeated: " << l;
    bar = bar || l.find("trials") != std::string::npos;
  }
  EXPECT_TRUE(bar) << "no progress bar on the screen";
  fs::remove_all(dir);
}

TEST(ProgressPiped, ALineArrivesEveryPeriodDuringALongPlanningStep) {
  const fs::path dir = Scratch("piped");
  const std::string suite = WriteSuite(dir, 1500);
  const std::string cmd = std::string(GRASPCHECK_BINARY) + " run " + suite + " --out " + (dir / "out").string() +
                          " --jobs 1 --progress plain --progress-period 1 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  using Clock = std::chrono::steady_clock;
  std::vector<std::pair<double, std::string>> progress;
  const auto t0 = Clock::now();
  char buf[4096];
  while (fgets(buf, sizeof buf, pipe)) {
    const std::string l = buf;
    if (l.rfind("progress:", 0) == 0) progress.push_back({std::chrono::duration<double>(Clock::now() - t0).count(), l});
  }
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_GE(progress.size(), 2u);
  int planning = 0;
  double worst_gap = 0;
  for (size_t k = 0; k < progress.size(); ++k) {
    if (progress[k].second.find("mug x parallel_jaw planning (") != std::string::npos) ++planning;
    if (k > 0) worst_gap = std::max(worst_gap, progress[k].first - progress[k - 1].first);
  }
  EXPECT_GE(planning, 1) << "no line while planning; first: " << progress.front().second;
  // Every second, with slack for a loaded machine; never the old silence until a unit finished.
  EXPECT_LT(worst_gap, 3.0);
  fs::remove_all(dir);
}

}  // namespace
