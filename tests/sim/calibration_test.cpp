// The simulation against analytic physics (issue 4, "The simulation must prove itself").
#include <gtest/gtest.h>

#include <cstdio>

#include <filesystem>

#include "planner/acd.h"
#include "planner/contacts.h"
#include "planner/primitives.h"
#include "planner/collision_shape.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"
#include "sim/calibration.h"
#include "validation/validate_run.h"
#include "validation/verdict_set.h"

namespace graspcheck {
namespace {

// Issue 4: the bisected threshold mass must be within +-10 % of 2 mu F / g.
constexpr double kSlipThresholdTolerance = 0.10;

class SlipThreshold : public ::testing::TestWithParam<double> {};

// The bisected threshold within tolerance of the prediction, and the bracket itself straddling
// the prediction closely (both ends within tolerance).
void ExpectThresholdMatches(const char* jaw, const SlipThresholdResult& r) {
  std::printf("%s mu %.1f F %.0f N: predicted %.4f kg, sim %.4f kg [%.4f, %.4f], error %+.1f %%\n", jaw, r.mu,
              r.grip_force, r.predicted_mass, r.sim_mass, r.bracket_low, r.bracket_high, 100 * r.relative_error);
  EXPECT_LT(std::abs(r.relative_error), kSlipThresholdTolerance)
      << jaw << " mu " << r.mu << ": sim threshold " << r.sim_mass << " kg, predicted " << r.predicted_mass << " kg";
  EXPECT_GT(r.bracket_high, r.predicted_mass * (1 - kSlipThresholdTolerance));
  EXPECT_LT(r.bracket_low, r.predicted_mass * (1 + kSlipThresholdTolerance));
}

TEST_P(SlipThreshold, MatchesTwoMuF) {
  const double mu = GetParam();
  const double F = 10.0;  // N per finger
  SlipThresholdResult r = CalibrateSlipThreshold(mu, F, SimParams{});
  EXPECT_NEAR(r.predicted_mass, 2 * mu * F / 9.81, 1e-12);
  ExpectThresholdMatches("prismatic", r);
}

INSTANTIATE_TEST_SUITE_P(Mu, SlipThreshold, ::testing::Values(0.3, 0.5, 1.0));

// Issue 14: a revolute pinch of the box holds iff 2 mu F >= m g within +-10 %, F the pad force
// (the joint torque is F times the pad's lever arm).
class RevoluteSlipThreshold : public ::testing::TestWithParam<double> {};

TEST_P(RevoluteSlipThreshold, MatchesTwoMuPadForce) {
  const double mu = GetParam();
  const double F = 10.0;  // N per pad
  SlipThresholdResult r = CalibrateRevoluteSlipThreshold(mu, F, SimParams{});
  EXPECT_NEAR(r.predicted_mass, 2 * mu * F / 9.81, 1e-12);
  ExpectThresholdMatches("revolute", r);
}

INSTANTIATE_TEST_SUITE_P(Mu, RevoluteSlipThreshold, ::testing::Values(0.3, 0.5, 1.0));

TEST(Calibration, RevoluteDriveRecordsTorqueFromTheLeverArm) {
  const RevoluteJawGeometry jaw;
  const double F = 10.0, lever = jaw.pad_z0 + 0.5 * jaw.pad_length;
  SimParams p;
  p.material.grip_force = F;
  auto ctx = MakeSimContext(MakeRevoluteCalibrationJaw(F, 0.5), MakeBoxObject(Eigen::Vector3d(0.04, 0.05, 0.04)), p);
  ASSERT_TRUE(ctx.ok()) << ctx.error().ToString();
  TrialRecord rec = RunTrial(**ctx, RevolutePinchAt(Eigen::Vector3d::Zero()), {"close"});
  ASSERT_TRUE(rec.sim_params.contains("finger_drive"));
  ASSERT_EQ(rec.sim_params["finger_drive"].size(), 2u);
  constexpr double kLeverTol = 1e-6;  // m: central difference of an exact rotation
  for (const auto& d : rec.sim_params["finger_drive"]) {
    EXPECT_NEAR(d["lever_arm"].get<double>(), lever, kLeverTol);
    EXPECT_NEAR(d["torque"].get<double>(), F * lever, F * kLeverTol);
  }
  EXPECT_EQ(rec.protocols[0].outcome, Outcome::kHeld) << rec.protocols[0].detail;
}

// The corpus Robotiq 2F-85 closing on a box between its pads: both fingertips stay parallel
// (the four-bar and the mimic chain, not the shipped inner-finger limits, decide) and each pad
// touches.
TEST(Calibration, RobotiqFingertipsCloseParallelWithAContactOnEachPad) {
  const std::string corpus = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus/grippers/robotiq_2f85";
  if (!std::filesystem::exists(corpus)) GTEST_SKIP() << "corpus absent: " << corpus << " (see /work/shared/corpus/README.md)";
  auto model = LoadGripper("robotiq_2f85");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  auto gripper = std::make_shared<GripperModel>(std::move(*model));
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  SimObject box = MakeBoxObject(size);
  // Palm placed so that the open pads' centres straddle the box centre.
  GraspCandidate grasp;
  grasp.q_open = OpenConfiguration(*gripper);
  ApplyMimic(*gripper, &grasp.q_open);
  const auto X_GL = ComputeLinkPoses(*gripper, grasp.q_open);
  const int lpad = gripper->FindLink("left_inner_finger_pad"), rpad = gripper->FindLink("right_inner_finger_pad");
  const Eigen::Vector3d mid_G = 0.5 * (X_GL[lpad].translation() + X_GL[rpad].translation());
  grasp.X_OG.setIdentity();
  grasp.X_OG.translation() = -mid_G;
  const GripperCollision gc = BuildGripperCollision(*gripper);
  const ClosureResult closure = CloseFingers(*gripper, gc, BuildBvh(MakeBoxMesh(size)), grasp.X_OG, grasp.q_open);
  ASSERT_TRUE(closure.all_touched) << closure.reason;
  grasp.q_grasp = closure.q_grasp;
  grasp.contacts = closure.point_contacts;
  SimParams p;
  p.record_states = true;
  auto ctx = MakeSimContext(gripper, box, p);
  ASSERT_TRUE(ctx.ok()) << ctx.error().ToString();
  std::vector<SimState> states;
  TrialRecord rec = RunTrial(**ctx, grasp, {"close", "gravity6"}, &states);
  ASSERT_FALSE(rec.protocols.empty());
  EXPECT_EQ(rec.protocols[0].outcome, Outcome::kHeld) << rec.protocols[0].detail;
  ASSERT_FALSE(states.empty());
  const SimState& closed = states.front();  // the end of close
  ASSERT_EQ(closed.X_WL.size(), gripper->links.size());
  const Eigen::Isometry3d X_GW = closed.X_WG.inverse();
  constexpr double kParallelTol = 0.02;  // rad (~1 deg): what the pinned four-bar keeps under 70 N
  for (int pad : {lpad, rpad}) {
    const Eigen::Matrix3d R_open = X_GL[pad].linear(), R_now = (X_GW * closed.X_WL[pad]).linear();
    const double tilt = Eigen::AngleAxisd(R_open.transpose() * R_now).angle();
    std::printf("%s tilt after close: %.4f rad\n", gripper->links[pad].name.c_str(), tilt);
    EXPECT_LT(tilt, kParallelTol) << gripper->links[pad].name;
  }
  // The fingers really closed: the driver turned well past zero, and onto the box's faces.
  const int drv = gripper->FindJoint("finger_joint");
  EXPECT_GT(closed.q[drv], 0.1);
  std::printf("finger_joint %.4f rad after close (planned %.4f); close %s, gravity6 %s\n", closed.q[drv],
              grasp.q_grasp[drv], OutcomeName(rec.protocols[0].outcome), rec.protocols.size() > 1 ? OutcomeName(rec.protocols[1].outcome) : "-");
  // A contact on each pad: its collision box ends at the box's side face (within the contact
  // distance, not deeper than the allowed penetration) and overlaps the face in x and z.
  const Eigen::Isometry3d X_OW = closed.X_WO.inverse();
  for (int pad : {lpad, rpad}) {
    double gap = 1e300;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const LinkGeometry& geo : gripper->links[pad].collisions)
      for (const auto& v : geo.mesh_Geo.vertices) {
        const Eigen::Vector3d p_O = X_OW * (closed.X_WL[pad] * (geo.X_LGeo * v));
        gap = std::min(gap, std::abs(p_O.y()) - 0.5 * size.y());
        lo = lo.cwiseMin(p_O);
        hi = hi.cwiseMax(p_O);
      }
    std::printf("%s gap to the box face %.5f m\n", gripper->links[pad].name.c_str(), gap);
    EXPECT_LT(gap, p.outcome.contact_distance) << gripper->links[pad].name;
    EXPECT_GT(gap, -p.outcome.max_penetration) << gripper->links[pad].name;
    EXPECT_TRUE(lo.x() < 0.5 * size.x() && hi.x() > -0.5 * size.x() && lo.z() < 0.5 * size.z() && hi.z() > -0.5 * size.z());
  }
}

TEST(Calibration, FrictionlessSphereDrops) {
  ProtocolCheck c = CheckFrictionlessSphereDrops(SimParams{});
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, BoxWithMuOneHoldsGravity6) {
  ProtocolCheck c = CheckBoxHoldsGravity6(SimParams{});
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, LongBarRotatesOutAtLowForceHoldsAtHigh) {
  ProtocolCheck c = CheckBarTorque(SimParams{}, 5.0, 150.0);
  std::printf("%s: expected %s, observed %s\n", c.name.c_str(), c.expected.c_str(), c.observed.c_str());
  EXPECT_TRUE(c.passed) << c.observed;
}

TEST(Calibration, FreeFall) {
  ProtocolCheck c = CheckFreeFall(SimParams{});
  EXPECT_TRUE(c.passed) << c.expected << " vs " << c.observed;
}

// Issue 4: halving the time step leaves >= 95 % of verdicts unchanged on the bundled objects.
// The set (docs/protocols.md): every bundled object (assets/objects) x the bundled parallel jaw
// and three-finger grippers, the first kGraspsPerPair candidates in the planner's ranked order
// that pass the geometric filters (what `validate` runs; not chosen by outcome), standard
// protocols (close, gravity6, shake), 1/240 s against 1/480 s.
constexpr double kMinVerdictAgreement = 0.95;
constexpr int kGraspsPerPair = 6;

TEST(Calibration, HalvingTheTimeStepKeepsVerdicts) {
  auto cases = BundledVerdictSet(GRASPCHECK_SOURCE_DIR, kGraspsPerPair);
  ASSERT_TRUE(cases.ok()) << cases.error().ToString();
  VerdictAgreement all;
  for (VerdictSetCase& c : *cases) {
    std::vector<std::vector<TrialRecord>> runs;
    const double base_dt = SimParams{}.world.time_step;
    for (double dt : {base_dt, 0.5 * base_dt}) {
      c.job.params = SimParams{};
      c.job.params.world.time_step = dt;
      ValidateOptions opt;
      opt.jobs = 2;
      opt.keep_states = false;
      auto sum = RunValidation(c.job, opt);
      ASSERT_TRUE(sum.ok()) << sum.error().ToString();
      runs.push_back(sum->records);
    }
    const VerdictAgreement v = CompareVerdicts(runs[0], runs[1]);
    for (const std::string& change : v.changes) std::printf("  %s %s %s\n", c.gripper.c_str(), c.object.c_str(), change.c_str());
    std::printf("%-13s %-10s %d of %d verdicts unchanged at dt/2\n", c.gripper.c_str(), c.object.c_str(), v.same, v.total);
    all.Add(v);
  }
  ASSERT_GT(all.total, 0);
  std::printf("time step halving: %d of %d verdicts unchanged (%.1f %%); raw, counting not-run and unstable: %d of %d "
              "(%d unstable in either run)\n",
              all.same, all.total, 100.0 * all.fraction(), all.raw_same, all.raw_total, all.unstable);
  EXPECT_GE(all.fraction(), kMinVerdictAgreement);
}

}  // namespace
}  // namespace graspcheck
