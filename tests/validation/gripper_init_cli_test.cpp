// graspcheck gripper init URDF (planner/gripper_init.h): the guessed profile of each bundled and
// corpus gripper matches the profile written by hand; a guessed profile plans and validates;
// URDFs that cannot make a gripper get named errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/gripper_init.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using testing::CliRun;

const std::string kSource = GRASPCHECK_SOURCE_DIR;
const std::string kCorpus = kSource + "/../shared/corpus/grippers";

std::string FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("graspcheck_gripper_init_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(*ReadFile(path)); }

// The guess for `urdf` against the hand-written profile `bundled`: palm, finger joints, close
// directions, pads and approach equal; the closing line equal up to its sign; the guess loads.
void ExpectGuessMatches(const std::string& urdf, const std::string& bundled) {
  const std::string dir = FreshDir(fs::path(bundled).stem().string());
  auto guess = GuessGripperProfile(urdf, dir);
  ASSERT_TRUE(guess.ok()) << guess.error().ToString();
  const nlohmann::json g = guess->profile;
  const nlohmann::json b = ReadJson(kSource + "/assets/grippers/" + bundled);
  EXPECT_EQ(g["palm_link"], b["palm_link"]);
  ASSERT_EQ(g["fingers"].size(), b["fingers"].size()) << g.dump(2);
  for (size_t f = 0; f < b["fingers"].size(); ++f) {
    EXPECT_EQ(g["fingers"][f]["joint"], b["fingers"][f]["joint"]) << f;
    EXPECT_EQ(g["fingers"][f]["close_direction"].get<double>(), b["fingers"][f]["close_direction"].get<double>()) << f;
    EXPECT_EQ(g["fingers"][f]["pad_links"], b["fingers"][f]["pad_links"]) << f;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(g["approach_axis"][k].get<double>(), b["approach_axis"][k].get<double>(), 1e-9) << k;
    EXPECT_NEAR(std::abs(g["closing_axis"][k].get<double>()), std::abs(b["closing_axis"][k].get<double>()), 1e-9) << k;
  }
  EXPECT_NEAR(g["max_opening"].get<double>(), b["max_opening"].get<double>(), 0.002);
  EXPECT_FALSE(guess->notes.empty());
  // Written where it was guessed for, it loads (its relative paths resolve).
  const std::string path = dir + "/guess.profile.json";
  ASSERT_TRUE(WriteFileAtomic(path, g.dump(2)).ok());
  auto model = LoadGripper(path);
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  fs::remove_all(dir);
}

TEST(GripperInit, BundledGrippersAreGuessedAsWrittenByHand) {
  ExpectGuessMatches(kSource + "/assets/grippers/parallel_jaw.urdf", "parallel_jaw.profile.json");
  ExpectGuessMatches(kSource + "/assets/grippers/three_contact.urdf", "three_contact.profile.json");
}

TEST(GripperInit, CorpusGrippersAreGuessedAsWrittenByHand) {
  const std::string franka = kCorpus + "/franka_hand/franka_description/robots/hand.urdf";
  const std::string robotiq = kCorpus + "/robotiq_2f85/robotiq_2f_85_gripper_visualization/urdf/robotiq_arg2f_85_model.urdf";
  if (!fs::exists(franka) || !fs::exists(robotiq)) GTEST_SKIP() << "corpus absent: " << kCorpus;
  ExpectGuessMatches(franka, "franka_hand.profile.json");
  // The Robotiq's inner knuckles (a four-bar cut open) are not fingers.
  ExpectGuessMatches(robotiq, "robotiq_2f85.profile.json");
}

// Written by the tool, the profile plans and validates (the Franka hand and the Robotiq on the
// bundled box): at least one grasp is planned and every trial runs.
TEST(GripperInit, AGuessedProfilePlansAndValidates) {
  const std::string franka = kCorpus + "/franka_hand/franka_description/robots/hand.urdf";
  const std::string robotiq = kCorpus + "/robotiq_2f85/robotiq_2f_85_gripper_visualization/urdf/robotiq_arg2f_85_model.urdf";
  if (!fs::exists(franka) || !fs::exists(robotiq)) GTEST_SKIP() << "corpus absent: " << kCorpus;
  for (const auto& [name, urdf] : {std::pair<std::string, std::string>{"franka", franka}, {"robotiq", robotiq}}) {
    const std::string dir = FreshDir("plan_" + name);
    const std::string profile = dir + "/" + name + ".profile.json";
    CliRun init = testing::RunGraspcheck("gripper init " + urdf + " --yes --name " + name + " --out " + profile);
    ASSERT_EQ(init.code, 0) << init.out;
    EXPECT_NE(init.out.find("wrote " + profile), std::string::npos) << init.out;
    CliRun plan = testing::RunGraspcheck("plan " + kSource + "/assets/objects/box.obj --gripper " + profile +
                                         " --candidates 120 --out " + dir + "/plan");
    ASSERT_EQ(plan.code, 0) << plan.out;
    const nlohmann::json grasps = ReadJson(dir + "/plan/grasps.json");
    ASSERT_FALSE(grasps["candidates"].empty()) << name;
    CliRun validate = testing::RunGraspcheck("validate " + dir + "/plan/grasps.json --grasps 3 --protocols close,gravity6 --out " +
                                             dir + "/validate");
    ASSERT_EQ(validate.code, 0) << validate.out;
    int trials = 0;
    std::ifstream in(dir + "/validate/trials.jsonl");
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) {
        const auto t = nlohmann::json::parse(line);
        EXPECT_TRUE(t.value("error", std::string()).empty()) << name << ": " << line;
        ++trials;
      }
    EXPECT_GE(trials, 1) << name;
    fs::remove_all(dir);
  }
}

// render gripper --axes adds the profile's marks (palm frame, approach, pads) to the picture.
TEST(GripperInit, RenderGripperAxesMarksTheProfile) {
  const std::string dir = FreshDir("render");
  const std::string size = " --width 240 --height 180 --supersample 1";
  ASSERT_EQ(testing::RunGraspcheck("render gripper parallel_jaw --out " + dir + "/plain.png" + size).code, 0);
  CliRun marked = testing::RunGraspcheck("render gripper parallel_jaw --axes --out " + dir + "/axes.png" + size);
  ASSERT_EQ(marked.code, 0) << marked.out;
  const auto plain = ReadFile(dir + "/plain.png"), axes = ReadFile(dir + "/axes.png");
  ASSERT_TRUE(plain.ok() && axes.ok());
  EXPECT_NE(*plain, *axes);
  fs::remove_all(dir);
}

void WriteText(const std::string& path, const std::string& text) { ASSERT_TRUE(WriteFileAtomic(path, text).ok()); }

std::string Box(const std::string& link, double x, double y, double z) {
  return "<link name=\"" + link + "\"><collision><geometry><box size=\"" + std::to_string(x) + " " + std::to_string(y) + " " +
         std::to_string(z) + "\"/></geometry></collision></link>\n";
}

std::string Slider(const std::string& name, const std::string& child, double y, const std::string& axis) {
  return "<joint name=\"" + name + "\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 " + std::to_string(y) + " 0.08\"/><axis xyz=\"" + axis +
         "\"/><limit lower=\"0\" upper=\"0.04\" effort=\"50\" velocity=\"0.1\"/></joint>\n";
}

TEST(GripperInit, UrdfsThatMakeNoGripperGetNamedErrors) {
  const std::string dir = FreshDir("errors");
  // Nothing moves.
  WriteText(dir + "/rigid.urdf", "<robot name=\"rigid\">" + Box("palm", 0.1, 0.1, 0.02) + "</robot>");
  auto rigid = GuessGripperProfile(dir + "/rigid.urdf", dir);
  ASSERT_FALSE(rigid.ok());
  EXPECT_EQ(rigid.error().code, ErrorCode::kInvalidUrdf);
  EXPECT_NE(rigid.error().message.find("nothing can close"), std::string::npos) << rigid.error().message;
  // Two jaws that slide along the approach together: their pads never come closer.
  WriteText(dir + "/lift.urdf", "<robot name=\"lift\">" + Box("palm", 0.1, 0.1, 0.02) + Box("a", 0.01, 0.01, 0.04) +
                                    Box("b", 0.01, 0.01, 0.04) + Slider("ja", "a", 0.03, "0 0 1") +
                                    Slider("jb", "b", -0.03, "0 0 1") + "</robot>");
  auto lift = GuessGripperProfile(dir + "/lift.urdf", dir);
  ASSERT_FALSE(lift.ok());
  EXPECT_EQ(lift.error().code, ErrorCode::kInvalidUrdf);
  EXPECT_NE(lift.error().message.find("cannot close"), std::string::npos) << lift.error().message;
  // The same jaws sliding across: a gripper, whose jaws close towards their lower limits.
  WriteText(dir + "/jaws.urdf", "<robot name=\"jaws\">" + Box("palm", 0.1, 0.1, 0.02) + Box("a", 0.01, 0.01, 0.04) +
                                    Box("b", 0.01, 0.01, 0.04) + Slider("ja", "a", 0.01, "0 1 0") +
                                    Slider("jb", "b", -0.01, "0 -1 0") + "</robot>");
  auto jaws = GuessGripperProfile(dir + "/jaws.urdf", dir);
  ASSERT_TRUE(jaws.ok()) << jaws.error().ToString();
  EXPECT_EQ(jaws->profile["fingers"][0]["close_direction"].get<double>(), -1.0);
  EXPECT_EQ(jaws->profile["fingers"][1]["close_direction"].get<double>(), -1.0);
  EXPECT_EQ(jaws->profile["max_grip_force"].get<double>(), 50.0);  // the joints' effort, under the default
  // Not a file.
  auto missing = GuessGripperProfile(dir + "/none.urdf", dir);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kFileNotFound);
  // The command: a usage error for an existing profile without --force, exit 3 for a bad URDF.
  WriteText(dir + "/jaws.profile.json", "{}");
  EXPECT_EQ(testing::RunGraspcheck("gripper init " + dir + "/jaws.urdf --out " + dir + "/jaws.profile.json").code, 2);
  EXPECT_EQ(testing::RunGraspcheck("gripper init " + dir + "/lift.urdf --out " + dir + "/lift.profile.json").code, 3);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcheck
