// The real pipeline through the graspcheck binary: a killed run resumes without redoing
// trials, a bad object is reported while the others run, and --jobs does not change results.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "tests/validation/synthetic_pipeline.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using namespace graspcheck::testing;

const std::string kAssets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets";

int Tool(const std::string& args, std::string* out = nullptr) {
  const std::string log = fs::temp_directory_path() / ("pipeline_test_" + std::to_string(getpid()) + ".log");
  const int status = std::system((std::string(GRASPCHECK_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  if (out) *out = ReadAll(log);
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string WriteSuite(const std::string& dir, const std::string& extra_object = "") {
  fs::create_directories(dir);
  const std::string path = dir + "/suite.json";
  std::string objects = "{\"name\": \"box\", \"mesh\": \"" + kAssets + "/objects/box.obj\"}, {\"name\": \"cylinder\", \"mesh\": \"" +
                        kAssets + "/objects/cylinder.obj\"}, {\"name\": \"sphere\", \"mesh\": \"" + kAssets + "/objects/sphere.obj\"}";
  if (!extra_object.empty()) objects += ", " + extra_object;
  WriteFileAtomic(path, "{\"name\": \"pipeline-test\", \"objects\": [" + objects +
                            "], \"grippers\": [\"parallel_jaw\"], \"grasps_per_object\": 8, \"candidates\": 60,"
                            " \"strategy\": \"first-feasible\", \"protocols\": [\"close\", \"gravity6\"],"
                            " \"snapshots\": false, \"figures\": false, \"bootstrap_samples\": 100}");
  return path;
}

TEST(Pipeline, KilledRunResumesWithoutRedoingTrials) {
  const std::string root = FreshDir("pipeline_resume");
  const std::string suite = WriteSuite(root);
  ASSERT_EQ(Tool("run " + suite + " --out " + root + "/whole --progress none"), 0);
  const std::string whole_jsonl = ReadAll(root + "/whole/trials.jsonl");
  const int total = Lines(whole_jsonl);
  ASSERT_GT(total, 6);

  const std::string dir = root + "/killed";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int null_fd = ::open("/dev/null", O_WRONLY);
    dup2(null_fd, 1);
    dup2(null_fd, 2);
    execl(GRASPCHECK_BINARY, GRASPCHECK_BINARY, "run", suite.c_str(), "--out", dir.c_str(), "--progress", "none",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (Lines(ReadAll(dir + "/trials.jsonl")) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  const std::string before = ReadAll(dir + "/trials.jsonl");
  const int kept = Lines(before);
  if (!WIFSIGNALED(status) || kept >= total)
    GTEST_SKIP() << "the run finished before it could be killed (" << kept << " of " << total << " trials)";
  ASSERT_GT(kept, 0);
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  // Plans that finished before the kill (planned.json, written last by planning) must be
  // reloaded, not redone: planning again would rewrite them (they hold the plan's time).
  std::map<std::string, std::string> plans_before;
  for (const char* object : {"box", "cylinder", "sphere"}) {
    const std::string key = std::string(object) + "__parallel_jaw";
    if (fs::exists(dir + "/units/" + key + "/planned.json") && !fs::exists(dir + "/units/" + key + ".json"))
      plans_before[key] = ReadAll(dir + "/units/" + key + "/planned.json");
  }
  EXPECT_FALSE(plans_before.empty()) << "the kill should leave a planned, unfinished unit";
  // A plain rerun into an unfinished folder is refused: it would lose the kept trials.
  EXPECT_EQ(Tool("run " + suite + " --out " + dir + " --progress none"), 2);

  std::string out;
  ASSERT_EQ(Tool("run --resume " + dir + " --jobs 2 --progress none", &out), 0) << out;
  const std::string after = ReadAll(dir + "/trials.jsonl");
  // Finished trials are kept byte for byte (their wall_time too, so none was simulated again),
  // and none is there twice. The finished run puts the journal in canonical order, so the kept
  // lines are found anywhere in it, not as its first lines.
  std::set<std::string> after_lines;
  {
    std::istringstream in(after);
    for (std::string l; std::getline(in, l);) after_lines.insert(l);
  }
  std::istringstream kept_in(before.substr(0, before.rfind('\n') + 1));
  int found = 0;
  for (std::string l; std::getline(kept_in, l); ++found) EXPECT_TRUE(after_lines.count(l)) << "a kept trial changed: " << l.substr(0, 120);
  EXPECT_GT(found, 0);
  EXPECT_EQ(Lines(after), total);
  EXPECT_EQ(static_cast<int>(after_lines.size()), total);
  for (const auto& [key, text] : plans_before)
    EXPECT_EQ(ReadAll(dir + "/units/" + key + "/planned.json"), text) << key << " was planned again";
  EXPECT_EQ(ReadAll(root + "/whole/trials.csv"), ReadAll(dir + "/trials.csv"));
  EXPECT_EQ(SummaryWithoutTiming(root + "/whole"), SummaryWithoutTiming(dir));
  fs::remove_all(root);
}

TEST(Pipeline, ABadObjectIsReportedAndTheOthersRun) {
  const std::string root = FreshDir("pipeline_bad");
  fs::create_directories(root);
  WriteFileAtomic(root + "/empty.obj", "# no geometry\n");
  const std::string suite = WriteSuite(root, "{\"name\": \"empty\", \"mesh\": \"" + root + "/empty.obj\"}");
  std::string out;
  ASSERT_EQ(Tool("run " + suite + " --out " + root + "/out --jobs 2 --progress none", &out), 0) << out;
  EXPECT_NE(out.find("empty__parallel_jaw failed"), std::string::npos) << out;
  EXPECT_EQ(Tool("run " + suite + " --out " + root + "/strict --progress none --strict"), 1);
  const auto summary = nlohmann::json::parse(ReadAll(root + "/out/summary.json"));
  EXPECT_EQ(summary["verdict"]["failed_units"], 1);
  int ran = 0;
  for (const auto& u : summary["units"]) {
    if (u["object"] == "empty") {
      EXPECT_FALSE(u["ok"].get<bool>());
      EXPECT_FALSE(u["error_code"].get<std::string>().empty());
    } else {
      EXPECT_TRUE(u["ok"].get<bool>()) << u.dump();
      ran += u["trials"].get<int>() + u["excluded_trials"].get<int>();
    }
  }
  EXPECT_GT(ran, 0);
  const std::string junit = ReadAll(root + "/out/junit.xml");
  EXPECT_NE(junit.find("graspcheck.pipeline-test.empty"), std::string::npos);
  EXPECT_NE(junit.find("<error type=\"unit-failed\""), std::string::npos);
  fs::remove_all(root);
}

TEST(Pipeline, OneOrTwoJobsGiveTheSameResults) {
  const std::string root = FreshDir("pipeline_jobs");
  const std::string suite = WriteSuite(root);
  ASSERT_EQ(Tool("run " + suite + " --out " + root + "/j1 --jobs 1 --progress none"), 0);
  ASSERT_EQ(Tool("run " + suite + " --out " + root + "/j2 --jobs 2 --progress none"), 0);
  EXPECT_EQ(ReadAll(root + "/j1/trials.csv"), ReadAll(root + "/j2/trials.csv"));
  EXPECT_EQ(SummaryWithoutTiming(root + "/j1"), SummaryWithoutTiming(root + "/j2"));
  EXPECT_EQ(Tool("regress " + root + "/j1 " + root + "/j2"), 0);
  fs::remove_all(root);
}

}  // namespace
}  // namespace graspcheck
