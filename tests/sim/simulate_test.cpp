// The trial pipeline on analytic fixtures: close + every protocol on a pinched box, the
// squeezed-object drift check, invalid starts, records and recorded states.
#include <gtest/gtest.h>

#include "sim/calibration.h"
#include "sim/simulate.h"

namespace graspcheck {
namespace {

const Eigen::Vector3d kBox(0.04, 0.05, 0.04);  // m; 50 mm across the pads

std::shared_ptr<SimContext> BoxContext(double grip_force, double mu, const SimParams& params = {}) {
  auto ctx = MakeSimContext(MakeCalibrationJaw(grip_force, mu), MakeBoxObject(kBox), params);
  EXPECT_TRUE(ctx.ok()) << ctx.error().ToString();
  return ctx.ok() ? *ctx : nullptr;
}

TEST(Simulate, PinchedBoxHoldsEveryProtocol) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  std::vector<SimState> states;
  TrialRecord rec = RunTrial(*ctx, PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y()), AllProtocols(), &states);
  ASSERT_TRUE(rec.error.empty()) << rec.error;
  ASSERT_EQ(rec.protocols.size(), 5u);
  for (const auto& p : rec.protocols) EXPECT_EQ(p.outcome, Outcome::kHeld) << p.protocol << ": " << p.detail;
  EXPECT_TRUE(rec.held_all);
  // 0.064 kg box, 2 mu F = 20 N of friction: nothing may move by more than 1 mm.
  // (wrench excluded: it breaks the grasp on purpose)
  for (const auto& p : rec.protocols)
    if (p.protocol != "wrench") EXPECT_LT(p.max_translation, 1e-3) << p.protocol;
  // Wrench: every direction broke below the cap or stayed (-1); empirical epsilon > 0.
  const auto& wrench = rec.protocols[3];
  EXPECT_EQ(wrench.protocol, "wrench");
  EXPECT_EQ(wrench.breaking_wrench.size(), 24u);
  EXPECT_GT(rec.empirical_epsilon, 0.0);
  // A pure force along the pads (+x) breaks at the friction limit 2 mu F = 20 N (+-15 %:
  // the break is detected at 3 mm of slip while the ramp keeps rising).
  EXPECT_NEAR(wrench.breaking_wrench[0], 20.0, 3.0);
  // States: close, gravity6, shake, wrench, lift; gripper link poses for every link.
  ASSERT_EQ(states.size(), 5u);
  EXPECT_EQ(states[0].label, "close");
  for (const auto& s : states) EXPECT_EQ(s.X_WL.size(), 3u);
  // Sim parameters recorded.
  EXPECT_DOUBLE_EQ(rec.sim_params["world"]["time_step"].get<double>(), 1.0 / 240.0);
  EXPECT_EQ(rec.protocols[2].params["duration"].get<double>(), 0.5);
}

// Issue 4: two opposing velocity motors let a squeezed object drift at ~1 cm/s. Here the
// mimic joint is a gear constraint and the grip is an exact joint force: over 1 s of pure
// squeezing (no gravity) the object may drift at most kMaxDrift: 20x below that failure mode
// and 5 % of the 1 cm slip threshold. What is left is the solver's unconverged residual, not
// monotonic in the iteration count: 0.19, 0.70, 0.68, 0.44, 0.28 mm at 60, 70, 80, 90 (the
// default), 100 iterations (largest of the six 1 s branches; measured 2026-12-14).
constexpr double kMaxDrift = 5e-4;  // m over 1 s
TEST(Simulate, SqueezedObjectDoesNotDrift) {
  SimParams p;
  p.gravity6.gravity = 0.0;          // "gravity6" with zero gravity: squeezing only
  p.gravity6.hold_time = 1.0;
  p.outcome.early_stop = false;
  auto ctx = BoxContext(70.0, 0.5, p);
  ASSERT_TRUE(ctx);
  TrialRecord rec = RunTrial(*ctx, PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y()), {"close", "gravity6"});
  ASSERT_EQ(rec.protocols.size(), 2u);
  EXPECT_EQ(rec.protocols[1].outcome, Outcome::kHeld);
  EXPECT_EQ(rec.protocols[1].steps, 6 * 240);
  EXPECT_LT(rec.protocols[1].max_translation, kMaxDrift);
}

TEST(Simulate, PenetratingStartIsInvalid) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  GraspCandidate g = PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y());
  g.X_OG.translation().z() += 0.03;  // palm inside the box
  TrialRecord rec = RunTrial(*ctx, g, StandardProtocols());
  ASSERT_EQ(rec.protocols.size(), 3u);
  EXPECT_EQ(rec.protocols[0].outcome, Outcome::kInvalidStart);
  EXPECT_EQ(rec.protocols[1].outcome, Outcome::kNotRun);
  EXPECT_FALSE(rec.held_all);
}

TEST(Simulate, MissedGraspIsNotHeld) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  GraspCandidate g = PinchAt(Eigen::Vector3d(0.2, 0, 0), 0.5 * kBox.y());  // 20 cm beside the box
  TrialRecord rec = RunTrial(*ctx, g, StandardProtocols());
  EXPECT_NE(rec.protocols[0].outcome, Outcome::kHeld);
}

TEST(Simulate, UnknownProtocolIsAnError) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  TrialRecord rec = RunTrial(*ctx, PinchAt(Eigen::Vector3d::Zero(), 0.025), {"close", "juggle"});
  EXPECT_FALSE(rec.error.empty());
}

TEST(Simulate, RecordRoundTripsThroughJson) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  std::vector<SimState> states;
  TrialRecord rec = RunTrial(*ctx, PinchAt(Eigen::Vector3d::Zero(), 0.025), StandardProtocols(), &states);
  rec.states = states;
  nlohmann::json a = ToJson(rec);
  nlohmann::json b = ToJson(TrialRecordFromJson(nlohmann::json::parse(a.dump())));
  // Poses go through quaternions: equal to rounding (1e-12), everything else exactly.
  constexpr double kPoseRoundTrip = 1e-12;
  ASSERT_EQ(a["states"].size(), b["states"].size());
  for (size_t i = 0; i < a["states"].size(); ++i)
    for (int k = 0; k < 7; ++k)
      EXPECT_NEAR(a["states"][i]["X_WO"][k].get<double>(), b["states"][i]["X_WO"][k].get<double>(), kPoseRoundTrip);
  a.erase("states");
  b.erase("states");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST(Simulate, BadContextInputsAreErrors) {
  SimObject empty;
  EXPECT_FALSE(MakeSimContext(MakeCalibrationJaw(20, 0.5), empty, SimParams{}).ok());
  SimParams bad;
  bad.world.time_step = 0;
  EXPECT_FALSE(MakeSimContext(MakeCalibrationJaw(20, 0.5), MakeBoxObject(kBox), bad).ok());
  EXPECT_FALSE(MakeSimContext(nullptr, MakeBoxObject(kBox), SimParams{}).ok());
}

}  // namespace
}  // namespace graspcheck
