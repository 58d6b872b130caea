// Protocol presets (issue 15): the strict loader, and each preset's success rule on analytic cases.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/calibration.h"
#include "sim/preset.h"

namespace graspcheck {
namespace {

// Issue 15: the pinched box holds the graspgen tug iff 2 mu F >= m g (its factor 1), within +-10 %.
constexpr double kThresholdTolerance = 0.10;

const std::vector<std::string> kBundled = {"acronym",           "dexgraspbench", "dexgraspnet", "dexgraspnet2", "getagrip",
                                           "graspcheck",        "graspgen",      "graspqp",     "multigrippergrasp"};

std::string PresetPath(const std::string& name) {
  return std::string(GRASPCHECK_SOURCE_DIR) + "/assets/protocols/" + name + ".json";
}

Preset Bundled(const std::string& name) {
  auto p = LoadPresetFile(PresetPath(name));
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().ToString());
  return p.ok() ? *p : Preset{};
}

nlohmann::json RunOne(const Preset& preset, const SimObject& object, double grip_force, double mu_profile,
                      const GraspCandidate& grasp) {
  auto runner = PresetRunner::Make(MakeCalibrationJaw(grip_force, mu_profile), object, SimParams{}, {preset});
  EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : runner.error().ToString());
  if (!runner.ok()) return {};
  TrialRecord none;  // kind "standard" presets read it; simulated presets ignore it
  return (*runner)->Run(grasp, none).at(preset.name);
}

// A pinch through p_O with the approach horizontal (palm +z along world +x) and the pads' tangent
// x_G pointing up: world gravity -z pulls along the pads, resisted by friction alone.
GraspCandidate HorizontalPinchAt(const Eigen::Vector3d& p_O, double half_width) {
  const JawGeometry jaw;
  GraspCandidate c = PinchAt(Eigen::Vector3d::Zero(), half_width);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, 1);
  R.col(1) = Eigen::Vector3d(0, -1, 0);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  c.X_OG.linear() = R;
  c.X_OG.translation() = p_O - R * Eigen::Vector3d(0, 0, jaw.pad_z0 + 0.5 * jaw.pad_length);
  return c;
}

TEST(PresetLoader, EveryBundledPresetLoads) {
  for (const auto& name : kBundled) {
    auto p = LoadPresetFile(PresetPath(name));
    ASSERT_TRUE(p.ok()) << name << ": " << p.error().ToString();
    EXPECT_EQ(p->name, name);
    EXPECT_FALSE(p->disturbances.empty());
    EXPECT_TRUE(p->sources.is_array() && !p->sources.empty()) << name << " names no source";
  }
}

TEST(PresetLoader, UnknownFieldIsANamedError) {
  nlohmann::json j = nlohmann::json::parse(R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": 1,
      "directions": [[0, 0, -1]]}], "success": {"contact": "any", "max_rotaton_deg": 3}})");
  auto p = PresetFromJson(j, "x.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidPreset);
  EXPECT_NE(p.error().message.find("unknown field 'max_rotaton_deg'"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("success"), std::string::npos) << p.error().message;

  j = nlohmann::json::parse(R"({"name": "x", "frobnicate": 1, "disturbances": [], "success": {}})");
  p = PresetFromJson(j, "x.json");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("unknown field 'frobnicate'"), std::string::npos) << p.error().message;

  j = nlohmann::json::parse(R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": 1, "dirs": []}],
      "success": {}})");
  p = PresetFromJson(j, "x.json");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("disturbances[0]: unknown field 'dirs'"), std::string::npos) << p.error().message;
}

// A preset file is read by the one safe parser (planner/json_util.h), as every JSON input:
// nesting bounded, duplicate keys named, not JSON stays invalid_preset.
TEST(PresetLoader, DeepDuplicateAndBrokenFilesAreNamed) {
  const std::string dir = ::testing::TempDir();
  auto load = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    EXPECT_NE(f, nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    auto p = LoadPresetFile(path);
    std::remove(path.c_str());
    return p;
  };
  const auto deep = load("deep.json", "{\"name\": \"x\", \"sources\": " + std::string(200000, '[') +
                                          std::string(200000, ']') + ", \"disturbances\": [], \"success\": {}}");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().code, ErrorCode::kLimitExceeded) << deep.error().ToString();
  EXPECT_NE(deep.error().message.find("deep.json: JSON nested deeper than"), std::string::npos) << deep.error().message;
  const auto dup = load("dup.json", R"({"name": "x", "name": "y", "disturbances": [], "success": {}})");
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.error().code, ErrorCode::kSchemaViolation) << dup.error().ToString();
  EXPECT_NE(dup.error().message.find("/name: duplicate key"), std::string::npos) << dup.error().message;
  const auto broken = load("broken.json", "{\"name\": ");
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, ErrorCode::kInvalidPreset);
  EXPECT_NE(broken.error().message.find("not valid JSON"), std::string::npos) << broken.error().message;
}

TEST(PresetLoader, TypesAndRangesAreExact) {
  const char* bad[] = {
      // a string where a number belongs
      R"({"name": "x", "material": {"friction": "1"}, "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {}})",
      // a boolean is not a number
      R"({"name": "x", "world": {"time_step": true}, "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {}})",
      // a time step Bullet's world does not take
      R"({"name": "x", "world": {"time_step": 0.05}, "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {}})",
      // negative duration
      R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": -1, "directions": [[0,0,1]]}], "success": {}})",
      // zero direction
      R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,0]]}], "success": {}})",
      // unknown kind
      R"({"name": "x", "disturbances": [{"kind": "wobble"}], "success": {}})",
      // unknown contact rule
      R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {"contact": "some"}})",
      // mass and density both
      R"({"name": "x", "material": {"mass": 1, "density": 100}, "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {}})",
      // a name that cannot key a record
      R"({"name": "Bad Name", "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}], "success": {}})",
      // no success rule
      R"({"name": "x", "disturbances": [{"kind": "gravity", "duration": 1, "directions": [[0,0,1]]}]})",
  };
  for (const char* text : bad) {
    auto p = PresetFromJson(nlohmann::json::parse(text), "x.json");
    EXPECT_FALSE(p.ok()) << text;
    if (!p.ok()) {
      EXPECT_EQ(p.error().code, ErrorCode::kInvalidPreset) << p.error().message;
    }
  }
  auto good = PresetFromJson(nlohmann::json::parse(R"({"name": "x", "disturbances": [{"kind": "gravity",
      "duration": 1, "directions": [[0, 0, -2]]}], "success": {"max_rotation_deg": 90}})"),
                             "x.json");
  ASSERT_TRUE(good.ok()) << good.error().ToString();
  EXPECT_NEAR(good->success.max_rotation, 3.14159265358979323846 / 2, 1e-15);
  EXPECT_NEAR(std::get<GravityProtocol>(good->disturbances[0].params).directions_W[0].z(), -1.0, 1e-15);
}

// Held under the graspgen tugs with the box's mass set to `mass`.
bool GraspgenHolds(double mass, double mu, double F) {
  Preset p = Bundled("graspgen");
  p.mass = mass;
  p.friction = mu;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  nlohmann::json v = RunOne(p, MakeBoxObject(size), F, mu, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y()));
  return v.value("held", false);
}

TEST(PresetRules, GraspgenTugHoldsIffTwoMuFAboveWeight) {
  const double mu = 1.0, F = 10.0;
  const double predicted = 2 * mu * F / 9.81;  // the +z tug (factor 1) is resisted by friction alone
  double lo = 0.5 * predicted, hi = 1.5 * predicted;
  ASSERT_TRUE(GraspgenHolds(lo, mu, F));
  ASSERT_FALSE(GraspgenHolds(hi, mu, F));
  for (int i = 0; i < 6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (GraspgenHolds(mid, mu, F) ? lo : hi) = mid;
  }
  const double sim = 0.5 * (lo + hi);
  std::printf("graspgen tug threshold: predicted %.4f kg, sim %.4f kg [%.4f, %.4f], error %+.1f %%\n", predicted, sim,
              lo, hi, 100 * (sim / predicted - 1));
  EXPECT_LT(std::abs(sim / predicted - 1), kThresholdTolerance);
}

TEST(PresetRules, FrictionlessSphereFailsEveryPreset) {
  const double r = 0.03;
  const GraspCandidate grasp = HorizontalPinchAt(Eigen::Vector3d::Zero(), r);
  // The standard preset reads today's protocols from the trial's own record.
  SimParams frictionless;
  frictionless.material.friction = 1e-4;
  auto ctx = MakeSimContext(MakeCalibrationJaw(20, 1e-4), MakeSphereObject(r), frictionless);
  ASSERT_TRUE(ctx.ok());
  const TrialRecord rec = RunTrial(**ctx, grasp, StandardProtocols());
  ASSERT_EQ(rec.protocols.at(0).outcome, Outcome::kHeld) << "close must hold (weightless) for the test to mean anything";
  for (const auto& name : kBundled) {
    Preset p = Bundled(name);
    std::vector<Preset> presets = {p};
    if (!p.Standard()) presets[0].friction = 1e-4;
    auto runner = PresetRunner::Make(MakeCalibrationJaw(20, 1e-4), MakeSphereObject(r), frictionless, presets);
    ASSERT_TRUE(runner.ok()) << runner.error().ToString();
    const nlohmann::json v = (*runner)->Run(grasp, rec).at(name);
    std::printf("%-18s %s (close %s, fall time %.3f s)\n", name.c_str(), v.value("verdict", "?").c_str(),
                v.value("close", "?").c_str(), v.value("fall_time", -2.0));
    EXPECT_EQ(v.value("verdict", ""), "failed") << name << ": " << v.dump();
  }
}

// The other side of the sphere: a box pinched through its COM whose friction force 2 mu F is at
// least twice the largest load any preset puts on it (graspgen's 1 kg at 1 g is the largest:
// 2 x 1.0 x 20 N = 40 N against 9.81 N; graspqp's 3 N on 0.2 kg; the shakes' peak accelerations
// stay below 1 g) holds under every preset's own rule, with gravity along the pads.
TEST(PresetRules, BoxWellWithinFrictionHoldsEveryPreset) {
  const double F = 20.0, mu_profile = 1.0;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  const GraspCandidate grasp = HorizontalPinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y());
  SimParams world;
  world.material.mass_override = 0.1;  // the presets without a mass of their own: 0.1 kg
  auto ctx = MakeSimContext(MakeCalibrationJaw(F, mu_profile), MakeBoxObject(size), world);
  ASSERT_TRUE(ctx.ok());
  const TrialRecord rec = RunTrial(**ctx, grasp, StandardProtocols());  // read by the standard preset
  for (const auto& name : kBundled) {
    Preset p = Bundled(name);
    double m = p.mass > 0 ? p.mass : p.density > 0 ? p.density * size.prod() : 0.1;
    const double mu = p.friction >= 0 ? p.friction : mu_profile;
    ASSERT_GE(2 * mu * F, 2 * 9.81 * m) << name << ": the case must leave a factor 2 of friction";
    auto runner = PresetRunner::Make(MakeCalibrationJaw(F, mu_profile), MakeBoxObject(size), world, {p});
    ASSERT_TRUE(runner.ok()) << runner.error().ToString();
    const nlohmann::json v = (*runner)->Run(grasp, rec).at(name);
    std::printf("%-18s %s (mass %.3f kg, mu %.2f, max translation %.4f m)\n", name.c_str(), v.value("verdict", "?").c_str(),
                m, mu, v.value("max_translation", -1.0));
    EXPECT_EQ(v.value("verdict", ""), "held") << name << ": " << v.dump();
  }
}

// dexgraspnet2: the lift's rule is the object's rise.
nlohmann::json Dexgraspnet2Lift(double mass) {
  Preset p = Bundled("dexgraspnet2");
  p.mass = mass;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  return RunOne(p, MakeBoxObject(size), 10.0, 1.0, HorizontalPinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y()));
}

TEST(PresetRules, Dexgraspnet2LiftOfAnUnheldObjectFails) {
  const double threshold = 2 * 1.0 * 10.0 / 9.81;  // kg, 2 mu F / g
  const nlohmann::json heavy = Dexgraspnet2Lift(3 * threshold);
  EXPECT_EQ(heavy.value("verdict", ""), "failed") << heavy.dump();
  EXPECT_LT(heavy["branches"][0].value("rise", 1.0), 0.03) << heavy.dump();
  const nlohmann::json light = Dexgraspnet2Lift(0.3 * threshold);
  EXPECT_EQ(light.value("verdict", ""), "held") << light.dump();
  EXPECT_GT(light["branches"][0].value("rise", 0.0), 0.15) << "a held object rises with the 20 cm lift";
}

TEST(PresetRunner, SharedCloseGroupsCloseOnceAndVerdictsAreDeterministic) {
  // Two presets with the same world and material share one close; the verdicts repeat bit for bit.
  Preset a = Bundled("dexgraspnet");
  Preset b = a;
  b.name = "dexgraspnet_copy";
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  auto runner = PresetRunner::Make(MakeCalibrationJaw(10, 1.0), MakeBoxObject(size), SimParams{}, {a, b});
  ASSERT_TRUE(runner.ok());
  const GraspCandidate g = PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y());
  const nlohmann::json first = (*runner)->Run(g, TrialRecord{});
  const nlohmann::json second = (*runner)->Run(g, TrialRecord{});
  EXPECT_EQ(first.dump(), second.dump());
  EXPECT_EQ(first.at("dexgraspnet").dump(), first.at("dexgraspnet_copy").dump());
  auto dup = PresetRunner::Make(MakeCalibrationJaw(10, 1.0), MakeBoxObject(size), SimParams{}, {a, a});
  EXPECT_FALSE(dup.ok());
}

}  // namespace
}  // namespace graspcheck
