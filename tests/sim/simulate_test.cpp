// The trial pipeline on analytic fixtures: close + every protocol on a pinched box, the
// squeezed-object drift check, invalid starts, records and recorded states.
#include <gtest/gtest.h>

#include "planner/collision.h"
#include "planner/mass_properties.h"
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

// docs/errors.md's simulation_failed: the bare-stepping benchmark needs a grasp that closes; a
// grasp beside the box closes on nothing, and Bullet's world says so as a named error.
TEST(Simulate, BareSteppingOfAGraspThatDoesNotCloseIsSimulationFailed) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  auto t = TimeBareStepping(*ctx, PinchAt(Eigen::Vector3d(0.2, 0, 0), 0.5 * kBox.y()), 10);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, ErrorCode::kSimulationFailed);
  EXPECT_EQ(t.error().message, "grasp did not close: missed");
  EXPECT_EQ(ExitCodeFor(t.error().code), 3);
  // The same context steps a grasp that closes.
  auto ok = TimeBareStepping(*ctx, PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y()), 10);
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_GT(*ok, 0.0);
}

TEST(Simulate, MissedGraspIsMissed) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  GraspCandidate g = PinchAt(Eigen::Vector3d(0.2, 0, 0), 0.5 * kBox.y());  // 20 cm beside the box
  TrialRecord rec = RunTrial(*ctx, g, StandardProtocols());
  ASSERT_EQ(rec.protocols.size(), 3u);
  EXPECT_EQ(rec.protocols[0].outcome, Outcome::kMissed) << rec.protocols[0].detail;
  EXPECT_EQ(rec.protocols[1].outcome, Outcome::kNotRun);
  EXPECT_FALSE(rec.held_all);
  // The object was never touched: it did not move.
  EXPECT_LT(rec.protocols[0].closing_translation, 1e-9);
}

// A closed, outward box "cup" turned upside down (its cavity opens at z = -h, so the calibration
// jaw, which approaches along +z, reaches into it): outer half extents (a, a, h), walls and top
// plate of thickness t.
TriangleMesh InvertedBoxCup(double a, double h, double t) {
  TriangleMesh m;
  auto v = [&](double x, double y, double z) {
    m.vertices.push_back(Eigen::Vector3d(x, y, z));
    return static_cast<int>(m.vertices.size()) - 1;
  };
  auto quad = [&](int p, int q, int r, int s, const Eigen::Vector3d& out) {  // oriented along `out`
    const Eigen::Vector3d n = (m.vertices[q] - m.vertices[p]).cross(m.vertices[r] - m.vertices[p]);
    if (n.dot(out) > 0) {
      m.triangles.push_back(Eigen::Vector3i(p, q, r));
      m.triangles.push_back(Eigen::Vector3i(p, r, s));
    } else {
      m.triangles.push_back(Eigen::Vector3i(p, r, q));
      m.triangles.push_back(Eigen::Vector3i(p, s, r));
    }
  };
  const double b = a - t;
  // Corners counter-clockwise seen from +z: outer top, outer bottom, inner bottom (rim), inner top (ceiling).
  const double cx[4] = {1, -1, -1, 1}, cy[4] = {1, 1, -1, -1};
  int ot[4], ob[4], ib[4], it[4];
  for (int i = 0; i < 4; ++i) {
    ot[i] = v(a * cx[i], a * cy[i], h);
    ob[i] = v(a * cx[i], a * cy[i], -h);
    ib[i] = v(b * cx[i], b * cy[i], -h);
    it[i] = v(b * cx[i], b * cy[i], h - t);
  }
  quad(ot[0], ot[1], ot[2], ot[3], Eigen::Vector3d::UnitZ());  // top
  quad(it[0], it[1], it[2], it[3], -Eigen::Vector3d::UnitZ());  // ceiling of the cavity
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const Eigen::Vector3d out = Eigen::Vector3d(cx[i] + cx[j], cy[i] + cy[j], 0).normalized();
    quad(ot[i], ot[j], ob[j], ob[i], out);             // outer wall
    quad(it[i], it[j], ib[j], ib[i], -out);            // inner wall, facing the cavity
    quad(ob[i], ob[j], ib[j], ib[i], -Eigen::Vector3d::UnitZ());  // rim
  }
  return m;
}

// The cup simulated as one convex hull (its outer box), the exact mesh given or not.
std::shared_ptr<SimContext> CupContext(bool exact_mesh, const SimParams& params = {}) {
  const TriangleMesh cup = InvertedBoxCup(0.04, 0.03, 0.005);
  auto mp = ComputeMassProperties(cup);
  EXPECT_TRUE(mp.ok());
  if (!mp.ok()) return nullptr;
  SimObject o;
  o.name = "cup";
  o.mass = *mp;
  o.shape = SingleHullShape(cup, mp->volume);
  o.rho = 0.05;
  if (exact_mesh) o.mesh_O = cup;
  auto ctx = MakeSimContext(MakeCalibrationJaw(20.0, 0.5), o, params);
  EXPECT_TRUE(ctx.ok()) << ctx.error().ToString();
  return ctx.ok() ? *ctx : nullptr;
}

// Pinches the cup's +y wall (y in [35, 40] mm) at mid-height; the jaw opened to q_open (m): at
// 2.5 mm the inner pad touches the inner wall and the outer pad the outer wall, exactly.
GraspCandidate CupWallPinch(double q_open) {
  GraspCandidate g = PinchAt(Eigen::Vector3d(0, 0.0375, 0), 0.0025);
  g.q_open = Eigen::Vector2d(q_open, q_open);
  return g;
}

// Issue 13: a finger touching, not penetrating, a concave region (inside the cup, at its wall)
// sits deep inside the cup's convex hull; the exact meshes only touch, so the start is valid and
// the hull overlap is recorded as resolved. With no exact mesh, or under the strict rule, the
// hull overlap alone makes it invalid-start (what the test guards against).
TEST(Simulate, FingerTouchingTheInsideOfACupIsNotInvalidStart) {
  auto ctx = CupContext(true);
  ASSERT_TRUE(ctx);
  TrialRecord rec = RunTrial(*ctx, CupWallPinch(0.0025), StandardProtocols());
  ASSERT_TRUE(rec.error.empty()) << rec.error;
  const ProtocolResult& close = rec.protocols.at(0);
  EXPECT_NE(close.outcome, Outcome::kInvalidStart) << close.detail;
  EXPECT_NE(close.outcome, Outcome::kUnstable) << close.detail;
  // The inner finger lies inside the hull: Bullet's contact points there are deeper than the
  // 2 mm tolerance (2.5 mm, measured), and that pair is exempt.
  EXPECT_GT(close.start_overlap, SimParams{}.close.start_penetration_tolerance);
  EXPECT_GE(close.start_overlap_pairs, 1);
  EXPECT_GE(close.closing_translation, 0.0);  // close got past the start

  auto approximate = CupContext(false);
  ASSERT_TRUE(approximate);
  EXPECT_EQ(RunTrial(*approximate, CupWallPinch(0.0025), StandardProtocols()).protocols.at(0).outcome,
            Outcome::kInvalidStart);
  SimParams strict;
  strict.close.rule = "strict";
  auto old_rule = CupContext(true, strict);
  ASSERT_TRUE(old_rule);
  EXPECT_EQ(RunTrial(*old_rule, CupWallPinch(0.0025), StandardProtocols()).protocols.at(0).outcome,
            Outcome::kInvalidStart);
}

// The same pinch with the pads 2.5 mm inside the wall (q = 0): the exact meshes overlap beyond
// the 2 mm tolerance, a real invalid start.
TEST(Simulate, FingerInsideTheCupWallIsInvalidStart) {
  auto ctx = CupContext(true);
  ASSERT_TRUE(ctx);
  TrialRecord rec = RunTrial(*ctx, CupWallPinch(0.0), StandardProtocols());
  EXPECT_EQ(rec.protocols.at(0).outcome, Outcome::kInvalidStart) << rec.protocols.at(0).detail;
  EXPECT_NE(rec.protocols.at(0).detail.find("exact meshes overlap by 2."), std::string::npos)
      << rec.protocols.at(0).detail;
}

// The exact depth the start is judged on: a 10 mm cube against the cup's 5 mm wall.
TEST(Simulate, ExactPenetrationDepthOfACubeInTheCupWall) {
  const MeshBvh cup = BuildBvh(InvertedBoxCup(0.04, 0.03, 0.005));
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i)
    cube.vertices.push_back(0.005 * Eigen::Vector3d((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1));
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    cube.triangles.push_back(Eigen::Vector3i(f[0], f[1], f[2]));
    cube.triangles.push_back(Eigen::Vector3i(f[0], f[2], f[3]));
  }
  const MeshBvh b = BuildBvh(cube);
  auto at = [](double y) { return Eigen::Isometry3d(Eigen::Translation3d(0, y, 0)); };
  EXPECT_EQ(MeshPenetrationDepth(cup, b, at(0.0)), 0.0);                   // in the cavity, apart
  EXPECT_LT(MeshPenetrationDepth(cup, b, at(0.035 - 0.005)), 1e-9);       // touching the inner wall
  EXPECT_LT(MeshPenetrationDepth(cup, b, at(0.040 + 0.005)), 1e-9);       // touching the outer wall
  const double d = MeshPenetrationDepth(cup, b, at(0.040 + 0.005 - 0.0025));  // 2.5 mm into the wall
  EXPECT_GT(d, 0.0025 - 2.5e-4);
  EXPECT_LE(d, 0.0025 + 1e-9);
  const double d_ba = MeshPenetrationDepth(b, cup, at(0.040 + 0.005 - 0.0025).inverse());  // either way round
  EXPECT_GT(d_ba, 0.0025 - 2.5e-4);
  EXPECT_LE(d_ba, 0.0025 + 1e-9);
}

// Issue 13: close judges the grasp, not the approach. Fingers that never meet the stall rule
// (a stall speed of 0: no finger is ever slower than that) on a good pinch: the strict rule
// calls it slipped and runs nothing else; the settled rule settles the grasp, finds it at rest
// and runs gravity6. (A stall_time longer than max_close_time no longer does it: the close time
// limit grows to fit the planned closing, its force ramp and one stall_time, issue 14.)
TEST(Simulate, SettledRuleJudgesTheGraspAtTheEndOfSettling) {
  SimParams p;
  p.close.stall_speed = 0.0;
  auto settled = BoxContext(20.0, 0.5, p);
  p.close.rule = "strict";
  auto strict = BoxContext(20.0, 0.5, p);
  ASSERT_TRUE(settled && strict);
  const GraspCandidate g = PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y());
  TrialRecord a = RunTrial(*settled, g, StandardProtocols());
  TrialRecord b = RunTrial(*strict, g, StandardProtocols());
  EXPECT_EQ(a.protocols.at(0).outcome, Outcome::kHeld) << a.protocols.at(0).detail;
  EXPECT_EQ(a.protocols.at(1).outcome, Outcome::kHeld) << a.protocols.at(1).detail;
  EXPECT_EQ(b.protocols.at(0).outcome, Outcome::kSlipped) << b.protocols.at(0).detail;
  EXPECT_EQ(b.protocols.at(1).outcome, Outcome::kNotRun);
  // The centred pinch barely moves the box while closing (measured, not judged).
  EXPECT_LT(a.protocols.at(0).closing_translation, 1e-3);
  EXPECT_LT(a.protocols.at(0).closing_rotation, 0.02);
}

// A box turned 20 deg about the approach axis is squared up by the pads as they close: the
// rotation is recorded, and the grasp it settles into holds (the strict rule agrees here: the
// turn happens before the fingers stall).
TEST(Simulate, MotionWhileClosingIsMeasured) {
  auto ctx = BoxContext(20.0, 0.5);
  ASSERT_TRUE(ctx);
  GraspCandidate g = PinchAt(Eigen::Vector3d::Zero(), 0.5 * kBox.y());
  const Eigen::Isometry3d X_GG(Eigen::AngleAxisd(20.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitZ()));
  g.X_OG = g.X_OG * X_GG;
  TrialRecord rec = RunTrial(*ctx, g, StandardProtocols());
  const ProtocolResult& close = rec.protocols.at(0);
  EXPECT_EQ(close.outcome, Outcome::kHeld) << close.detail;
  EXPECT_GT(close.closing_rotation, 0.1) << close.detail;  // most of the 0.35 rad
  EXPECT_LT(close.closing_rotation, 0.4);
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
