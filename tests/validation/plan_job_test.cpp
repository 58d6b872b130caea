// Library logic that used to live in the command line (issue 12 item 5), tested without the
// binary: the scene's planning block, loop merging, compare-orders, validate.json counts, the
// object description, the contacts reader and the gripper opening.
#include "validation/plan_job.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/gripper_opening.h"
#include "planner/quality_input.h"
#include "validation/bundled_objects.h"
#include "validation/validate_summary.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

ProtocolResult Result(const std::string& protocol, Outcome outcome) {
  ProtocolResult r;
  r.protocol = protocol;
  r.outcome = outcome;
  return r;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/plan_job_test_" + name;
  EXPECT_TRUE(WriteFileAtomic(path, text).ok());
  return path;
}

TEST(PlanJobTest, PlanningBlockFillsWhatFlagsLeaveOut) {
  const std::string scene = Write("a.scene.json", R"({"object": {"mesh": "box.obj"},
      "planning": {"sampling": "seed", "decompose": true, "strategy": "exhaustive", "order": "com"}})");
  auto block = ReadPlanningBlock(scene);
  ASSERT_TRUE(block.ok()) << block.error().ToString();
  EXPECT_EQ(block->sampling, "seed");
  EXPECT_EQ(block->decompose, std::optional<bool>(true));
  PlanRequest r;
  r.order = "tree";                // a flag: wins over the block's "com"
  r.position_sigma_rel = 0.2;      // a flag: wins over --sampling seed's 0.03
  ASSERT_TRUE(ApplyPlanningBlock(*block, &r).ok());
  EXPECT_TRUE(r.decompose);
  EXPECT_EQ(r.loop.strategy, LoopStrategy::kExhaustive);
  EXPECT_EQ(r.loop.order, ComponentOrder::kTreeOrder);
  EXPECT_DOUBLE_EQ(r.params.position_sigma_rel, 0.2);
  EXPECT_DOUBLE_EQ(r.params.max_stop_short, SeedFramePlanParams().max_stop_short);
  // A mesh has no block; wrong types are scene errors; unknown names are argument errors.
  EXPECT_FALSE(ReadPlanningBlock("box.obj")->decompose.has_value());
  auto bad = ReadPlanningBlock(Write("b.scene.json", R"({"planning": {"decompose": "yes"}})"));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidScene);
  PlanningBlock sideways;
  sideways.strategy = "sideways";
  PlanRequest r2;
  EXPECT_EQ(ApplyPlanningBlock(sideways, &r2).error().code, ErrorCode::kInvalidArgument);
}

TEST(PlanJobTest, MergeLoopResultSumsCountsAndKeepsTheRanking) {
  PlanLoopResult loop;
  loop.results.resize(2);
  loop.results[0].counts.generated = 10;
  loop.results[0].counts.feasible = 0;
  loop.results[0].gripper_too_small = true;
  loop.results[0].params = {{"seed", 5}};
  loop.results[1].counts.generated = 7;
  loop.results[1].counts.feasible = 2;
  loop.results[1].counts.collision_failed = 3;
  loop.ranked.resize(17);
  loop.seconds = 1.5;
  loop.found_feasible = true;
  PlanResult merged = MergeLoopResult(loop);
  EXPECT_EQ(merged.counts.generated, 17);
  EXPECT_EQ(merged.counts.feasible, 2);
  EXPECT_EQ(merged.counts.collision_failed, 3);
  EXPECT_EQ(merged.candidates.size(), 17u);
  EXPECT_EQ(merged.params["seed"], 5);
  EXPECT_DOUBLE_EQ(merged.seconds, 1.5);
  EXPECT_FALSE(merged.gripper_too_small);  // a component had a feasible grasp
  loop.found_feasible = false;
  EXPECT_TRUE(MergeLoopResult(loop).gripper_too_small);
}

TEST(PlanJobTest, RunPlanRecordsTheObjectAtItsScale) {
  const std::string out = ::testing::TempDir() + "/plan_job_run";
  fs::remove_all(out);
  PlanRequest r;
  r.input = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";
  r.params.candidates = 20;
  r.scale = 2.0;
  r.out_dir = out;
  auto o = RunPlan(r);
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  auto back = ReadGraspFile(out + "/grasps.json");
  ASSERT_TRUE(back.ok());
  EXPECT_DOUBLE_EQ(back->info.object.scale, 2.0);
  EXPECT_EQ(back->info.object.mesh_hash, o->file.info.object.mesh_hash);
  EXPECT_EQ(back->candidates.size(), 20u);
  r.input = "/nonexistent/box.obj";
  EXPECT_EQ(RunPlan(r).error().code, ErrorCode::kFileNotFound);
}

TEST(PlanJobTest, CompareOrdersHasARowPerOrderAndSeed) {
  PlanRequest r;
  r.input = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/u_bracket.obj";
  r.params.candidates = 30;
  auto report = CompareOrders(r, 2);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  EXPECT_EQ(report->rows.size(), 6u);  // 3 orderings x 2 seeds x 1 gripper
  ASSERT_EQ(report->totals.size(), 3u);
  EXPECT_EQ(report->totals[0].order, "volume");
  const nlohmann::json j = report->ToJson(r.params, 2);
  EXPECT_EQ(j["format"], "graspcheck-compare-orders");
  EXPECT_EQ(j["rows"].size(), 6u);
  EXPECT_EQ(j["rows"][1]["seed"], j["rows"][0]["seed"]);
  EXPECT_EQ(j["rows"][3]["seed"].get<uint64_t>(), j["rows"][0]["seed"].get<uint64_t>() + 1);
}

TEST(PlanJobTest, BundledObjectsAreTheIndexInOrder) {
  auto objects = ReadBundledObjects(AssetDirectory());
  ASSERT_TRUE(objects.ok()) << objects.error().ToString();
  ASSERT_FALSE(objects->empty());
  for (const auto& o : *objects) EXPECT_TRUE(fs::exists(o.mesh_path)) << o.mesh_path;
  EXPECT_EQ(ReadBundledObjects("/nonexistent").error().code, ErrorCode::kFileNotFound);
}

TEST(ValidateSummaryTest, CountsOutcomesAgainstThePrediction) {
  std::vector<TrialRecord> records(4);
  records[0].predicted_force_closure = true;
  records[0].held_all = true;
  records[0].protocols = {Result("close", Outcome::kHeld), Result("shake", Outcome::kHeld)};
  records[1].predicted_force_closure = true;
  records[1].protocols = {Result("close", Outcome::kHeld), Result("shake", Outcome::kDropped)};
  records[2].held_all = true;
  records[2].protocols = {Result("close", Outcome::kHeld)};
  records[3].error = "could not run";  // counted nowhere in the 2x2
  const OutcomeCounts c = CountOutcomes(records);
  EXPECT_EQ(c.fc_held, 1);
  EXPECT_EQ(c.fc_failed, 1);
  EXPECT_EQ(c.not_fc_held, 1);
  EXPECT_EQ(c.not_fc_failed, 0);
  EXPECT_EQ(c.per_protocol.at("close").at("held"), 3);
  EXPECT_EQ(c.per_protocol.at("shake").at("dropped"), 1);
  ValidationInputs in;
  in.grasps_path = "g.json";
  ValidationJob job;
  job.object.name = "box";
  job.description.units = "mm";
  ValidateSummary sum;
  sum.records = records;
  sum.ran = 4;
  const nlohmann::json j = ValidateSummaryJson(in, job, sum, c, 2, {"a note"});
  EXPECT_EQ(j["trials"], 4);
  EXPECT_EQ(j["jobs"], 2);
  EXPECT_EQ(j["force_closure_vs_held"]["fc_failed"], 1);
  EXPECT_EQ(j["object_description"]["units"], "mm");
  EXPECT_EQ(j["notes"][0], "a note");
}

TEST(ObjectDescriptionTest, RoundTripsWithOptionalPhysics) {
  ObjectDescription d;
  d.name = "box";
  d.mesh_path = "box_mm.obj";
  d.mesh_hash = "abc";
  d.scale = 0.001;
  d.units = "mm";
  nlohmann::json j = ObjectDescriptionToJson(d);
  EXPECT_TRUE(j["mass"].is_null());
  EXPECT_TRUE(j["given_center_of_mass"].is_null());
  auto back = ObjectDescriptionFromJson(j);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->units, "mm");
  EXPECT_DOUBLE_EQ(back->scale, 0.001);
  EXPECT_FALSE(back->density.has_value());
  d.mass = 0.2;
  d.density = 800;
  d.friction = 0.7;
  d.p_OScm_O = Eigen::Vector3d(0, 0, 0.01);
  back = ObjectDescriptionFromJson(ObjectDescriptionToJson(d));
  ASSERT_TRUE(back.ok());
  EXPECT_DOUBLE_EQ(*back->mass, 0.2);
  EXPECT_DOUBLE_EQ(*back->density, 800);
  EXPECT_DOUBLE_EQ(*back->friction, 0.7);
  EXPECT_DOUBLE_EQ(back->p_OScm_O->z(), 0.01);
  j["scale"] = -1;
  EXPECT_FALSE(ObjectDescriptionFromJson(j).ok());
  j["scale"] = "1";
  EXPECT_FALSE(ObjectDescriptionFromJson(j).ok());
  // The hash check names the mismatch; an unrecorded hash (other planners) is not checked.
  EXPECT_TRUE(CheckObjectHash(d, "abc", "box_mm.obj").ok());
  auto mismatch = CheckObjectHash(d, "def", "box_mm.obj");
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.error().message.find("object_mismatch"), std::string::npos);
  d.mesh_hash.clear();
  EXPECT_TRUE(CheckObjectHash(d, "def", "x").ok());
}

TEST(QualityInputTest, DefaultsFollowTheTableAndFieldsAreNamed) {
  auto in = QualityInputFromJson(nlohmann::json::parse(
      R"({"mu": 0.5, "com": [0,0,0], "rho": 0.05, "contacts": [{"position": [0.03,0,0], "normal": [-1,0,0]}]})"));
  ASSERT_TRUE(in.ok()) << in.error().ToString();
  EXPECT_EQ(std::string(ContactModelName(in->params.model)), settings::kContactModel.default_value);
  EXPECT_EQ(in->params.edges, 8);
  EXPECT_EQ(in->contacts[0].finger, 0);
  auto bad = QualityInputFromJson(nlohmann::json::parse(R"({"mu": 0.5, "com": [0,0], "rho": 0.05, "contacts": []})"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("com"), std::string::npos);
}

// The bundled parallel jaw opens to a positive gap that closing shrinks; a hand with three
// fingers has no pad-to-pad opening.
TEST(GripperOpeningTest, ParallelJawOpensAndCloses) {
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  const double open = PadOpening(*model, OpenConfiguration(*model));
  EXPECT_GT(open, 0.0);
  EXPECT_LE(open, model->profile.max_opening + 1e-6);
  EXPECT_LT(PadOpening(*model, ClosedConfiguration(*model)), open);
  GripperModel three = *model;
  three.profile.fingers.push_back(three.profile.fingers[0]);
  EXPECT_TRUE(std::isnan(PadOpening(three, OpenConfiguration(three))));
}

}  // namespace
}  // namespace graspcheck
