// Issue 14 item 3: independent jaws coupled by the profile (`coupled_fingers`), as a WSG-50's
// controller synchronises its two jaws. A synthetic URDF with two independent prismatic jaws.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "planner/gripper.h"
#include "planner/primitives.h"
#include "sim/calibration.h"
#include "sim/simulate.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

// Palm with two jaws on independent prismatic joints (no <mimic>): jaw A slides along +y, jaw B
// along -y; each jaw's pad (20 x 10 x 20 mm) has its inner face at y = +q_a and y = -q_b, its
// centre 45 mm above the palm face. Jaw B's range is [0, b_upper].
std::string TwoJawUrdf(double b_upper) {
  auto jaw = [](const char* name, double y) {
    char buf[600];
    std::snprintf(buf, sizeof buf,
                  "  <link name=\"%s\"><inertial><origin xyz=\"0 %g 0.045\"/><mass value=\"0.05\"/>"
                  "<inertia ixx=\"2e-6\" ixy=\"0\" ixz=\"0\" iyy=\"3e-6\" iyz=\"0\" izz=\"2e-6\"/></inertial>"
                  "<collision><origin xyz=\"0 %g 0.045\"/><geometry><box size=\"0.02 0.01 0.02\"/></geometry></collision></link>\n",
                  name, y, y);
    return std::string(buf);
  };
  char joints[1200];
  std::snprintf(joints, sizeof joints,
                "  <joint name=\"jaw_a_joint\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"jaw_a\"/>"
                "<axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"0.04\" effort=\"70\" velocity=\"0.2\"/></joint>\n"
                "  <joint name=\"jaw_b_joint\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"jaw_b\"/>"
                "<axis xyz=\"0 -1 0\"/><limit lower=\"0\" upper=\"%g\" effort=\"70\" velocity=\"0.2\"/></joint>\n",
                b_upper);
  return std::string("<?xml version=\"1.0\"?>\n<robot name=\"two_jaws\">\n") +
         "  <link name=\"palm\"><inertial><origin xyz=\"0 0 -0.02\"/><mass value=\"0.5\"/>"
         "<inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/></inertial>"
         "<collision><origin xyz=\"0 0 -0.02\"/><geometry><box size=\"0.06 0.2 0.04\"/></geometry></collision></link>\n" +
         jaw("jaw_a", 0.005) + jaw("jaw_b", -0.005) + joints + "</robot>\n";
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/coupled_jaws_test_XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::string path_;
};

Expected<GripperModel> LoadTwoJaws(const TempDir& dir, bool coupled, double b_upper = 0.04) {
  dir.Write("two_jaws.urdf", TwoJawUrdf(b_upper));
  const std::string profile =
      std::string("{\"urdf\": \"two_jaws.urdf\", \"palm_link\": \"palm\", \"fingers\": [") +
      "{\"joint\": \"jaw_a_joint\", \"close_direction\": -1, \"pad_links\": [\"jaw_a\"]}," +
      "{\"joint\": \"jaw_b_joint\", \"close_direction\": -1, \"pad_links\": [\"jaw_b\"]}]," +
      "\"friction\": 0.5, \"max_grip_force\": 20" + (coupled ? ", \"coupled_fingers\": true" : "") + "}";
  return LoadGripper(dir.Write(coupled ? "coupled.profile.json" : "free.profile.json", profile));
}

TEST(CoupledJaws, ProfileMakesTheSecondJawFollowTheFirstOpenToOpenClosedToClosed) {
  TempDir dir;
  auto free_jaws = LoadTwoJaws(dir, false);
  ASSERT_TRUE(free_jaws.ok()) << free_jaws.error().ToString();
  EXPECT_EQ(free_jaws->joints[free_jaws->FindJoint("jaw_b_joint")].mimic_of, -1);
  // Jaw B ranges over [0, 0.02]: q_b = 0.5 q_a (open 0.04 -> 0.02, closed 0 -> 0).
  auto coupled = LoadTwoJaws(dir, true, 0.02);
  ASSERT_TRUE(coupled.ok()) << coupled.error().ToString();
  const GripperJoint& b = coupled->joints[coupled->FindJoint("jaw_b_joint")];
  EXPECT_EQ(b.mimic_of, coupled->FindJoint("jaw_a_joint"));
  EXPECT_FALSE(b.limits_ignored);
  constexpr double kMapTol = 1e-12;  // two divisions of URDF decimals
  EXPECT_NEAR(b.mimic_multiplier, 0.5, kMapTol);
  EXPECT_NEAR(b.mimic_offset, 0.0, kMapTol);
  // The planner moves the driver only: setting jaw B closes jaw A by the mapped amount.
  GripperConfiguration q = OpenConfiguration(*coupled);
  EXPECT_NEAR(q[coupled->FindJoint("jaw_a_joint")], 0.04, kMapTol);
  EXPECT_NEAR(q[coupled->FindJoint("jaw_b_joint")], 0.02, kMapTol);
  // A profile that couples a single finger is an error.
  dir.Write("two_jaws.urdf", TwoJawUrdf(0.04));
  auto one = LoadGripper(dir.Write(
      "one.profile.json",
      "{\"urdf\": \"two_jaws.urdf\", \"palm_link\": \"palm\", \"coupled_fingers\": true, \"fingers\": "
      "[{\"joint\": \"jaw_a_joint\", \"close_direction\": -1, \"pad_links\": [\"jaw_a\"]}]}"));
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("coupled_fingers"), std::string::npos) << one.error().message;
}

struct PinchOutcome {
  Outcome close = Outcome::kNotRun;
  std::vector<std::string> gravity6;  // "+x:held", ...
  double jaw_asymmetry = 0;           // m, |q_a - q_b| at the end of close
};

// A 40 x 50 x 40 mm box between the pads, grasp from the planner's closing, close + gravity6.
PinchOutcome PinchBox(bool coupled) {
  TempDir dir;
  PinchOutcome out;
  auto model = LoadTwoJaws(dir, coupled);
  EXPECT_TRUE(model.ok()) << model.error().ToString();
  if (!model.ok()) return out;
  auto gripper = std::make_shared<GripperModel>(std::move(*model));
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  GraspCandidate grasp;
  grasp.q_open = OpenConfiguration(*gripper);
  grasp.X_OG.setIdentity();
  grasp.X_OG.translation() = Eigen::Vector3d(0, 0, -0.045);
  const ClosureResult closure =
      CloseFingers(*gripper, BuildGripperCollision(*gripper), BuildBvh(MakeBoxMesh(size)), grasp.X_OG, grasp.q_open);
  EXPECT_TRUE(closure.all_touched) << closure.reason;
  grasp.q_grasp = closure.q_grasp;
  grasp.contacts = closure.point_contacts;
  SimParams p;
  p.record_states = true;
  auto ctx = MakeSimContext(gripper, MakeBoxObject(size), p);
  EXPECT_TRUE(ctx.ok()) << ctx.error().ToString();
  if (!ctx.ok()) return out;
  std::vector<SimState> states;
  TrialRecord rec = RunTrial(**ctx, grasp, {"close", "gravity6"}, &states);
  out.close = rec.protocols.at(0).outcome;
  if (rec.protocols.size() > 1) out.gravity6 = rec.protocols[1].sub_outcomes;
  if (!states.empty())
    out.jaw_asymmetry = std::abs(states[0].q[gripper->FindJoint("jaw_a_joint")] - states[0].q[gripper->FindJoint("jaw_b_joint")]);
  return out;
}

// Two force-driven independent jaws cannot hold a weight along the closing line: each pushes
// with F, so the box and both jaws fall until a jaw reaches its limit. Coupled, the gear carries
// m g and the box holds in all six directions (2 mu F = 20 N >> m g = 0.8 N).
TEST(CoupledJaws, CoupledJawsHoldAWeightAlongTheClosingLineIndependentOnesDoNot) {
  const PinchOutcome coupled = PinchBox(true), free_jaws = PinchBox(false);
  std::printf("coupled: close %s, |q_a - q_b| %.5f m; gravity6", OutcomeName(coupled.close), coupled.jaw_asymmetry);
  for (const auto& s : coupled.gravity6) std::printf(" %s", s.c_str());
  std::printf("\nindependent: close %s; gravity6", OutcomeName(free_jaws.close));
  for (const auto& s : free_jaws.gravity6) std::printf(" %s", s.c_str());
  std::printf("\n");
  ASSERT_EQ(coupled.close, Outcome::kHeld);
  ASSERT_EQ(coupled.gravity6.size(), 6u);
  for (const auto& s : coupled.gravity6) EXPECT_EQ(s.substr(s.find(':') + 1), "held") << s;
  constexpr double kSyncTol = 1e-3;  // m: the gear's residual at the end of close
  EXPECT_LT(coupled.jaw_asymmetry, kSyncTol);
  // Independent: the close itself may fail (the box is free between the jaws and never settles),
  // or gravity along +-y makes it slip toward one jaw; it never holds along the closing line.
  auto held = [](const std::string& s) { return s.substr(s.find(':') + 1) == "held"; };
  const bool free_holds_closing_line = free_jaws.close == Outcome::kHeld && free_jaws.gravity6.size() == 6 &&
                                       held(free_jaws.gravity6[2]) && held(free_jaws.gravity6[3]);
  EXPECT_FALSE(free_holds_closing_line);
}

}  // namespace
}  // namespace graspcheck
