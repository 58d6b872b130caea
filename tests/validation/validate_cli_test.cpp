// `graspcheck validate` as a user runs it: trials.jsonl, determinism across runs and job
// counts, --resume after an interruption, other planners' grasps, every bundled object and
// gripper, and exit codes for bad input.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;

CliRun Tool(const std::string& args) { return testing::RunGraspcheck(args); }

std::string TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("graspcheck_validate_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// A record without its wall time: the only field that is not deterministic.
std::string Canonical(const std::string& line) {
  nlohmann::json j = nlohmann::json::parse(line);
  j.erase("wall_time");
  return j.dump();
}

const std::string kAssets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/";

// One plan of the bundled box, shared by the tests.
const std::string& BoxPlan() {
  static const std::string dir = [] {
    const std::string d = TempDir("plan_box");
    CliRun r = Tool("plan " + kAssets + "box.obj --candidates 80 --out " + d);
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

TEST(ValidateCli, WritesOneRecordPerGraspWithEveryField) {
  const std::string out = TempDir("basic");
  CliRun r = Tool("validate " + BoxPlan() + "/grasps.json --grasps 6 --protocols close,gravity6,shake,lift --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto lines = Lines(out + "/trials.jsonl");
  ASSERT_EQ(lines.size(), 6u);
  for (const auto& l : lines) {
    nlohmann::json j = nlohmann::json::parse(l);
    for (const char* k : {"object", "gripper", "grasp_id", "predicted_force_closure", "epsilon", "metrics", "protocols",
                          "held_all", "sim_params", "states", "empirical_epsilon"})
      EXPECT_TRUE(j.contains(k)) << k;
    ASSERT_EQ(j["protocols"].size(), 4u);
    EXPECT_EQ(j["protocols"][0]["protocol"], "close");
    EXPECT_TRUE(j["protocols"][1]["params"].contains("hold_time"));
    EXPECT_DOUBLE_EQ(j["sim_params"]["world"]["time_step"].get<double>(), 1.0 / 240.0);
  }
  auto summary = nlohmann::json::parse(*ReadFile(out + "/validate.json"));
  EXPECT_EQ(summary["trials"], 6);
  EXPECT_GT(summary["collision_pieces"].get<int>(), 0);
}

TEST(ValidateCli, DeterministicAcrossRunsAndJobCounts) {
  std::vector<std::vector<std::string>> runs;
  for (const char* jobs : {"1", "1", "2"}) {
    const std::string out = TempDir(std::string("det_") + jobs + std::to_string(runs.size()));
    CliRun r = Tool("validate " + BoxPlan() + "/grasps.json --grasps 8 --jobs " + jobs + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    runs.push_back(Lines(out + "/trials.jsonl"));
  }
  ASSERT_EQ(runs[0].size(), 8u);
  for (size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    for (size_t i = 0; i < runs[0].size(); ++i) EXPECT_EQ(Canonical(runs[k][i]), Canonical(runs[0][i])) << "run " << k << " line " << i;
  }
}

TEST(ValidateCli, ResumeKeepsFinishedTrialsAndDropsATornLine) {
  const std::string out = TempDir("resume");
  const std::string grasps = BoxPlan() + "/grasps.json";
  ASSERT_EQ(Tool("validate " + grasps + " --grasps 6 --out " + out).code, 0);
  const auto full = Lines(out + "/trials.jsonl");
  ASSERT_EQ(full.size(), 6u);
  // An interrupted run: three whole records and half of the fourth.
  {
    std::ofstream f(out + "/trials.jsonl", std::ios::trunc);
    for (int i = 0; i < 3; ++i) f << full[i] << "\n";
    f << full[3].substr(0, full[3].size() / 2);
  }
  // Every reader applies the one torn-line rule (validation/trials_jsonl.h): read-only
  // consumers keep the three whole records and name the torn line in a warning.
  CliRun sheet = Tool("render sheet " + out + " -o " + out + "/sheet.png");
  EXPECT_EQ(sheet.code, 0) << sheet.out;
  EXPECT_NE(sheet.out.find("trials.jsonl:4: torn last line"), std::string::npos) << sheet.out;
  EXPECT_NE(sheet.out.find("wrote " + out + "/sheet.png (3 trials"), std::string::npos) << sheet.out;
  CliRun exported = Tool("export " + grasps + " --trials " + out + "/trials.jsonl --format npy -o " + out + "/x.npy");
  EXPECT_EQ(exported.code, 0) << exported.out;
  EXPECT_NE(exported.out.find("trials.jsonl:4: torn last line"), std::string::npos) << exported.out;
  EXPECT_EQ(Tool("export " + grasps + " --trials " + out + "/missing.jsonl --format npy -o " + out + "/x.npy").code, 3);
  fs::remove(out + "/sheet.png");
  fs::remove(out + "/x.npy");
  fs::remove(out + "/x_labels.csv");
  CliRun r = Tool("validate " + grasps + " --grasps 6 --resume --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 run, 3 resumed"), std::string::npos) << r.out;
  const auto resumed = Lines(out + "/trials.jsonl");
  ASSERT_EQ(resumed.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(resumed[i], full[i]);  // untouched, byte for byte
  for (int i = 3; i < 6; ++i) EXPECT_EQ(Canonical(resumed[i]), Canonical(full[i]));
}

TEST(ValidateCli, AcceptsOtherPlannersGrasps) {
  const std::string dir = TempDir("external");
  // A palm pose from "another planner": approach along -z of the box from above, fingers along y.
  {
    std::ofstream f(dir + "/grasps.csv");
    f << "x,y,z,qw,qx,qy,qz,opening\n";
    f << "0,0,0.14,0,1,0,0,0.04\n";
  }
  CliRun r = Tool("validate " + dir + "/grasps.csv --object " + kAssets + "box.obj --gripper parallel_jaw --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Lines(dir + "/trials.jsonl").size(), 1u);
  // Without --object the file names no object: a usage error, not a crash.
  EXPECT_EQ(Tool("validate " + dir + "/grasps.csv --out " + dir).code, 2);
}

TEST(ValidateCli, BadInputsGiveClearExitCodes) {
  const std::string out = TempDir("bad");
  EXPECT_EQ(Tool("validate /nonexistent/grasps.json --out " + out).code, 3);
  EXPECT_EQ(Tool("validate " + BoxPlan() + "/grasps.json --protocols close,juggle --out " + out).code, 2);
  EXPECT_EQ(Tool("validate " + BoxPlan() + "/grasps.json").code, 2);
  EXPECT_EQ(Tool("validate " + BoxPlan() + "/grasps.json --jobs 0 --out " + out).code, 2);
  // A JSON file that is neither a grasps.json nor a list of grasps, with a "format" that is not a
  // string (a run's planned.json has a number there): an input error that says so, not a crash.
  {
    std::ofstream f(out + "/planned.json");
    f << R"({"format": 1, "candidates": [], "info": {}})";
  }
  CliRun r = Tool("validate " + out + "/planned.json --out " + out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("expected a list of grasps"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
}

// Issue 15: --preset runs protocol presets on every grasp; the same verdicts with 1 and 2 jobs.
TEST(ValidateCli, PresetsGiveEveryTrialAVerdictPerPreset) {
  std::vector<std::vector<std::string>> runs;
  for (const char* jobs : {"1", "2"}) {
    const std::string out = TempDir(std::string("presets_") + jobs);
    CliRun r = Tool("validate " + BoxPlan() + "/grasps.json --grasps 4 --preset graspgen,dexgraspnet2,graspcheck --jobs " +
                    jobs + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("preset graspgen"), std::string::npos) << r.out;
    runs.push_back(Lines(out + "/trials.jsonl"));
    const auto summary = nlohmann::json::parse(ReadFile(out + "/validate.json").value());
    EXPECT_EQ(summary["presets"]["presets"], nlohmann::json({"dexgraspnet2", "graspcheck", "graspgen"}));
  }
  ASSERT_EQ(runs[0].size(), 4u);
  for (size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(Canonical(runs[1][i]), Canonical(runs[0][i])) << "line " << i;
    const auto j = nlohmann::json::parse(runs[0][i]);
    for (const char* name : {"graspgen", "dexgraspnet2", "graspcheck"}) {
      ASSERT_TRUE(j["presets"].contains(name)) << runs[0][i];
      const std::string v = j["presets"][name]["verdict"];
      EXPECT_TRUE(v == "held" || v == "failed" || v == "excluded") << v;
    }
    // The graspcheck preset is today's rule, read from the same record.
    bool held = true;
    for (const auto& p : j["protocols"]) held = held && p["outcome"] == "held";
    if (j["presets"]["graspcheck"]["verdict"] != "excluded") EXPECT_EQ(j["presets"]["graspcheck"]["held"], held);
  }
}

TEST(ValidateCli, BadPresetsAreNamedErrors) {
  const std::string out = TempDir("bad_presets");
  CliRun r = Tool("validate " + BoxPlan() + "/grasps.json --preset graspgen,nope --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown preset 'nope'"), std::string::npos) << r.out;
  {
    std::ofstream f(out + "/mine.json");
    f << R"({"name": "mine", "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0, 0, -1]],
            "wobble": 2}], "success": {"contact": "any"}})";
  }
  r = Tool("validate " + BoxPlan() + "/grasps.json --preset " + out + "/mine.json --out " + out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("invalid_preset"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unknown field 'wobble'"), std::string::npos) << r.out;
}

// Issue 4: validate runs on the planner's output for every bundled object and gripper.
TEST(ValidateCli, RunsOnEveryBundledObjectAndGripper) {
  for (const auto& entry : fs::directory_iterator(kAssets)) {
    if (entry.path().extension() != ".obj") continue;
    for (const char* gripper : {"parallel_jaw", "three_contact"}) {
      const std::string name = entry.path().stem().string() + "_" + gripper;
      const std::string dir = TempDir("all_" + name);
      CliRun p = Tool("plan " + entry.path().string() + " --gripper " + gripper + " --candidates 40 --out " + dir);
      ASSERT_EQ(p.code, 0) << name << ": " << p.out;
      CliRun v = Tool("validate " + dir + "/grasps.json --grasps 2 --all --out " + dir);
      EXPECT_EQ(v.code, 0) << name << ": " << v.out;
      const auto lines = Lines(dir + "/trials.jsonl");
      EXPECT_LE(lines.size(), 2u) << name;
      for (const auto& l : lines) EXPECT_EQ(nlohmann::json::parse(l)["error"], "") << name;
    }
  }
}

TEST(CalibrateCli, PrintsTheTableAndPasses) {
  CliRun r = Tool("calibrate");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("slip threshold"), std::string::npos);
  EXPECT_NE(r.out.find("all checks pass"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace graspcheck
