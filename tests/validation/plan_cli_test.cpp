// `graspcheck plan` as a user runs it: output file, summary line, units, exit codes.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/mesh_io.h"
#include "planner/primitives.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;

CliRun Plan(const std::string& args) { return testing::RunGraspcheck("plan " + args); }

Eigen::Isometry3d ParsePoseForTest(const nlohmann::json& j) {
  const auto& p = j["position"];
  const auto& q = j["quaternion_wxyz"];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  X.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()).normalized().toRotationMatrix();
  return X;
}

std::string Asset(const std::string& rel) { return std::string(GRASPCHECK_SOURCE_DIR) + "/assets/" + rel; }

TEST(PlanCliTest, WritesGraspsJsonAndSummary) {
  const std::string dir = ::testing::TempDir() + "/plan_cli_box";
  fs::remove_all(dir);
  const CliRun r = Plan(Asset("objects/box.obj") + " --candidates 150 --seed 3 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("plan: box with parallel_jaw: 150 candidates"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reachability skipped"), std::string::npos) << r.out;
  auto file = ReadGraspFile(dir + "/grasps.json");
  ASSERT_TRUE(file.ok()) << file.error().ToString();
  EXPECT_EQ(static_cast<int>(file->candidates.size()), 150 - file->info.counts.duplicates);  // duplicates removed
  EXPECT_EQ(file->info.seed, 3u);
  EXPECT_EQ(file->info.gripper_name, "parallel_jaw");
  EXPECT_FALSE(file->info.object.mesh_hash.empty());
  EXPECT_GT(file->info.counts.feasible, 0);
  EXPECT_EQ(file->info.params.value("contact_model", ""), "soft");
  // Round trip: the file re-serialises to the same candidates.
  auto text = ReadFile(dir + "/grasps.json");
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(*text);
  // Poses go through a quaternion: compare matrices; everything else must match exactly.
  for (size_t i = 0; i < file->candidates.size(); ++i) {
    nlohmann::json again = CandidateToJson(file->candidates[i]), orig = j["candidates"][i];
    auto pose = ParsePoseForTest(orig["X_OG"]);
    EXPECT_LT((pose.matrix() - file->candidates[i].X_OG.matrix()).norm(), 1e-15) << i;
    again.erase("X_OG");
    orig.erase("X_OG");
    EXPECT_EQ(again, orig) << i;
  }
  // Other planners' format: the same poses as CSV.
  std::string csv = "x,y,z,qw,qx,qy,qz,opening\n";
  for (const auto& c : file->candidates) {
    const Eigen::Quaterniond q(c.X_OG.linear());
    char line[256];
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", c.X_OG.translation().x(),
                  c.X_OG.translation().y(), c.X_OG.translation().z(), q.w(), q.x(), q.y(), q.z(), c.opening);
    csv += line;
  }
  ASSERT_TRUE(WriteFileAtomic(dir + "/other.csv", csv).ok());
  auto ext = ReadExternalGrasps(dir + "/other.csv");
  ASSERT_TRUE(ext.ok()) << ext.error().ToString();
  ASSERT_EQ(ext->size(), file->candidates.size());
  EXPECT_LT(((*ext)[5].X_OG.matrix() - file->candidates[5].X_OG.matrix()).norm(), 1e-12);
}

TEST(PlanCliTest, UnitsAndSameSeedSameFile) {
  // The box written in millimetres, planned with --units mm, equals the metre box.
  auto box = LoadMesh(Asset("objects/box.obj"));
  ASSERT_TRUE(box.ok());
  TriangleMesh mm = box->mesh;
  for (auto& v : mm.vertices) v *= 1000.0;
  const std::string mm_path = ::testing::TempDir() + "/box_mm.obj";
  ASSERT_TRUE(SaveMeshObj(mm, mm_path).ok());
  const std::string a = ::testing::TempDir() + "/plan_cli_mm", b = ::testing::TempDir() + "/plan_cli_m";
  ASSERT_EQ(Plan(mm_path + " --units mm --candidates 60 --out " + a).code, 0);
  ASSERT_EQ(Plan(Asset("objects/box.obj") + " --candidates 60 --threads 2 --out " + b).code, 0);
  auto fa = ReadGraspFile(a + "/grasps.json"), fb = ReadGraspFile(b + "/grasps.json");
  ASSERT_TRUE(fa.ok() && fb.ok());
  EXPECT_EQ(fa->info.counts.feasible, fb->info.counts.feasible);
  ASSERT_EQ(fa->candidates.size(), fb->candidates.size());
  for (size_t i = 0; i < fa->candidates.size(); ++i) {
    EXPECT_EQ(fa->candidates[i].id, fb->candidates[i].id);
    // Scaling by 1/1000 after parsing rounds differently from parsing metres: 1e-12 m.
    EXPECT_LT((fa->candidates[i].X_OG.translation() - fb->candidates[i].X_OG.translation()).norm(), 1e-9);
  }
}

// Issue 12 item 6: the object's units travel in grasps.json. `plan --units mm` then `validate`
// then `render grasp`, with no unit flags, give the metre box's verdicts; a grasps.json whose
// recorded scale does not fit its mesh is a named error.
TEST(PlanCliTest, UnitsTravelFromPlanToValidateAndRender) {
  auto box = LoadMesh(Asset("objects/box.obj"));
  ASSERT_TRUE(box.ok());
  TriangleMesh mm = box->mesh;
  for (auto& v : mm.vertices) v *= 1000.0;
  const std::string root = ::testing::TempDir() + "/plan_cli_units";
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string mm_path = root + "/box_mm.obj";
  ASSERT_TRUE(SaveMeshObj(mm, mm_path).ok());
  const std::string a = root + "/mm", b = root + "/m";
  ASSERT_EQ(Plan(mm_path + " --units mm -n 60 -o " + a).code, 0);
  ASSERT_EQ(Plan(Asset("objects/box.obj") + " -n 60 -o " + b).code, 0);
  auto fa = ReadGraspFile(a + "/grasps.json");
  ASSERT_TRUE(fa.ok()) << fa.error().ToString();
  EXPECT_DOUBLE_EQ(fa->info.object.scale, 0.001);
  EXPECT_EQ(fa->info.object.units, "mm");
  EXPECT_FALSE(fa->info.object.mass.has_value());  // not given: the simulator's density decides
  // validate with no unit flag: the same verdicts, grasp by grasp, as the metre box.
  std::vector<nlohmann::json> trials[2];
  for (int k = 0; k < 2; ++k) {
    const std::string dir = (k == 0 ? a : b);
    const CliRun v = testing::RunGraspcheck("validate " + dir + "/grasps.json -n 4 -p close,gravity6 -o " + dir + "/v");
    ASSERT_EQ(v.code, 0) << v.out;
    auto text = ReadFile(dir + "/v/trials.jsonl");
    ASSERT_TRUE(text.ok());
    std::istringstream lines(*text);
    for (std::string l; std::getline(lines, l);)
      if (!l.empty()) trials[k].push_back(nlohmann::json::parse(l));
  }
  ASSERT_EQ(trials[0].size(), 4u);
  ASSERT_EQ(trials[0].size(), trials[1].size());
  int held = 0;
  for (size_t i = 0; i < trials[0].size(); ++i) {
    EXPECT_EQ(trials[0][i]["grasp_id"], trials[1][i]["grasp_id"]);
    EXPECT_EQ(trials[0][i]["held_all"], trials[1][i]["held_all"]) << i;
    for (size_t p = 0; p < trials[0][i]["protocols"].size(); ++p)
      EXPECT_EQ(trials[0][i]["protocols"][p]["outcome"], trials[1][i]["protocols"][p]["outcome"]) << i << " " << p;
    held += trials[0][i]["held_all"].get<bool>();
  }
  EXPECT_GT(held, 0);  // the bug this guards against: every trial "dropped" on a 1000x object
  auto summary = nlohmann::json::parse(*ReadFile(a + "/v/validate.json"));
  EXPECT_EQ(summary["object_description"]["units"], "mm");
  EXPECT_DOUBLE_EQ(summary["object_description"]["scale"].get<double>(), 0.001);
  // render grasp: the object at its recorded scale, no flags.
  CliRun r = testing::RunGraspcheck("render grasp " + a + "/grasps.json -W 160 -H 120 -o " + root + "/grasp.png");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(root + "/grasp.png"));
  // A grasps.json that says the millimetre mesh is in metres: a named error, not 12 drops.
  auto doc = nlohmann::json::parse(*ReadFile(a + "/grasps.json"));
  doc["object"]["scale"] = 1.0;
  ASSERT_TRUE(WriteFileAtomic(a + "/grasps.json", doc.dump()).ok());
  r = testing::RunGraspcheck("validate " + a + "/grasps.json -n 2 -o " + a + "/v2");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("object_mismatch"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("render grasp " + a + "/grasps.json -W 160 -H 120 -o " + root + "/bad.png");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("object_mismatch"), std::string::npos) << r.out;
}

TEST(PlanCliTest, BadInputsExitNonZeroWithClearMessages) {
  const std::string dir = ::testing::TempDir() + "/plan_cli_bad";
  CliRun r = Plan("/nonexistent/thing.obj --out " + dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("file_not_found"), std::string::npos) << r.out;
  r = Plan(Asset("objects/box.obj"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  r = Plan(Asset("objects/box.obj") + " --candidates abc --out " + dir);
  EXPECT_EQ(r.code, 2);
  r = Plan(Asset("objects/box.obj") + " --contact-model wobbly --out " + dir);
  EXPECT_EQ(r.code, 2);
  r = Plan(Asset("objects/box.obj") + " --units furlongs --out " + dir);
  EXPECT_EQ(r.code, 2);
  r = Plan(Asset("objects/box.obj") + " --frobnicate 1 --out " + dir);
  EXPECT_EQ(r.code, 2);
  r = Plan(Asset("objects/box.obj") + " --gripper /nonexistent/profile.json --out " + dir);
  EXPECT_EQ(r.code, 3);
  const std::string empty = ::testing::TempDir() + "/empty.obj";
  ASSERT_TRUE(WriteFileAtomic(empty, "").ok());
  r = Plan(empty + " --out " + dir);
  EXPECT_EQ(r.code, 3) << r.out;
  const std::string scene = ::testing::TempDir() + "/bad.scene.json";
  ASSERT_TRUE(WriteFileAtomic(scene, "{\"object\": {\"mesh\": 3}}").ok());
  r = Plan(scene + " --out " + dir);
  EXPECT_EQ(r.code, 2);  // issue 18: a wrong type in a scene is a schema error, exit 2
  EXPECT_NE(r.out.find("schema_violation"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/object/mesh"), std::string::npos) << r.out;
}

TEST(PlanCliTest, GripperTooSmallSaysSo) {
  const std::string ball = ::testing::TempDir() + "/ball_200mm.obj";
  ASSERT_TRUE(SaveMeshObj(MakeSphereMesh(0.1, 12, 24), ball).ok());
  const std::string dir = ::testing::TempDir() + "/plan_cli_ball";
  const CliRun r = Plan(ball + " --candidates 50 --out " + dir);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("gripper_too_small"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/grasps.json"));
}

TEST(PlanCliTest, Fig1Scene) {
  const std::string dir = ::testing::TempDir() + "/plan_cli_scene";
  const CliRun r = Plan(Asset("scenes/bottle_cylinders.scene.json") + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  auto file = ReadGraspFile(dir + "/grasps.json");
  ASSERT_TRUE(file.ok());
  EXPECT_GT(file->info.counts.feasible, 0);
  EXPECT_GT(file->info.counts.collision_failed, 0);
  EXPECT_FALSE(file->info.scene_path.empty());
}

// --decompose runs the seed's loop from the command line: exhaustive mode decomposes the
// U bracket and plans on its parts, and every grasp names the target it was planned on.
TEST(PlanCliTest, DecomposeLoopRecordsStepsAndComponents) {
  const fs::path out = fs::temp_directory_path() / "graspcheck_plan_cli_decompose";
  fs::remove_all(out);
  const std::string mesh = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/u_bracket.obj";
  const CliRun run = Plan(mesh + " --decompose --strategy exhaustive --candidates 60 --out " + out.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("decomposition loop"), std::string::npos) << run.out;
  auto text = ReadFile((out / "grasps.json").string());
  ASSERT_TRUE(text.ok());
  const nlohmann::json doc = nlohmann::json::parse(*text);
  ASSERT_TRUE(doc.contains("decomposition_loop"));
  const auto& steps = doc["decomposition_loop"]["steps"];
  // Whole object first, then at least the two children of the first cut.
  ASSERT_GE(steps.size(), 3u);
  EXPECT_EQ(steps[0]["node"].get<int>(), -1);
  bool on_component = false;
  for (const auto& c : doc["candidates"]) on_component = on_component || c["component"].get<int>() >= 0;
  EXPECT_TRUE(on_component);
  EXPECT_EQ(Plan(mesh + " --decompose --strategy sideways --out " + out.string()).code, 2);
}

}  // namespace
}  // namespace graspcheck
