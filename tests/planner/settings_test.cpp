// planner/settings.h: the one table of defaults and ranges. Parsing rejects what used to be
// truncated, wrapped or clamped; the table agrees with the structs it documents and with
// docs/cli.md.
#include "planner/settings.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <climits>
#include <cmath>

#include "planner/file_io.h"
#include "planner/json_util.h"
#include "planner/plan.h"
#include "sim/sim_params.h"
#include "validation/suite.h"

namespace graspcheck {
namespace {

TEST(SettingsTest, IntegersMustBeWrittenAsIntegersInRange) {
  using settings::kCandidates;
  EXPECT_EQ(*ParseSetting(kCandidates, "150", "--candidates"), 150);
  for (const char* bad : {"1e8", "1.5", "abc", "", "100001", "0", "-3", "4294967297", "150 ", "0x10"}) {
    auto v = ParseSetting(kCandidates, bad, "--candidates");
    ASSERT_FALSE(v.ok()) << bad;
    EXPECT_EQ(v.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(v.error().message.find("--candidates must be an integer in 1..100000"), std::string::npos)
        << v.error().message;
  }
  // Beyond 64 bits: an error, not a clamp.
  auto seed = ParseSetting(settings::kSeed, "99999999999999999999", "--seed");
  ASSERT_FALSE(seed.ok());
  EXPECT_NE(seed.error().message.find("beyond 64 bits"), std::string::npos) << seed.error().message;
  EXPECT_EQ(*ParseSetting(settings::kSeed, "9223372036854775807", "--seed"), INT64_MAX);
  // 2^32 + 3 used to wrap to 3.
  EXPECT_FALSE(ParseSetting(settings::kEdges, "4294967299", "--edges").ok());
}

TEST(SettingsTest, RealsAreFiniteAndInRange) {
  using settings::kTimeStep;
  EXPECT_DOUBLE_EQ(*ParseSetting(kTimeStep, "0.001", "--time-step"), 0.001);
  EXPECT_DOUBLE_EQ(*ParseSetting(kTimeStep, "1e-3", "--time-step"), 0.001);
  for (const char* bad : {"0", "-1", "nan", "inf", "0.2", "fast", ""})
    EXPECT_FALSE(ParseSetting(kTimeStep, bad, "--time-step").ok()) << bad;
  auto e = ParseSetting(kTimeStep, "0", "--time-step");
  EXPECT_NE(e.error().message.find("(0, 0.1] s"), std::string::npos) << e.error().message;
  // A closed lower end includes it.
  EXPECT_TRUE(ParseSetting(settings::kPositionSigma, "0", "--position-sigma").ok());
}

TEST(SettingsTest, ChoicesAndJsonValues) {
  EXPECT_EQ(*ParseSetting(settings::kContactModel, "patch", "--contact-model"), "patch");
  auto bad = ParseSetting(settings::kContactModel, "wobbly", "--contact-model");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("point|soft|patch"), std::string::npos);
  // JSON values go through the strict reader with the same rows (JsonFields::Setting).
  using J = nlohmann::json;
  auto int_of = [](const IntSetting& s, const J& v) -> Expected<int> {
    const J j = {{s.key, v}};
    int out = -7;
    JsonFields f(j, "s.json", "");
    if (Status st = f.Setting(s, &out).Finish(); !st.ok()) return st.error();
    return out;
  };
  auto real_of = [](const RealSetting& s, const J& v) -> Expected<double> {
    const J j = {{s.key, v}};
    double out = -7;
    JsonFields f(j, "s.json", "/sim");
    if (Status st = f.Setting(s, &out).Finish(); !st.ok()) return st.error();
    return out;
  };
  auto seed_of = [](const J& v) {
    const J j = {{"seed", v}};
    uint64_t out = 0;
    JsonFields f(j, "s.json", "");
    return f.Setting(settings::kSeed, &out).Finish();
  };
  EXPECT_EQ(*int_of(settings::kCandidates, J(150)), 150);
  EXPECT_FALSE(int_of(settings::kCandidates, J(1.9)).ok());
  EXPECT_FALSE(int_of(settings::kCandidates, J(4294967297ull)).ok());
  EXPECT_FALSE(seed_of(J(-1)).ok());
  EXPECT_FALSE(seed_of(J(18446744073709551615ull)).ok());
  EXPECT_FALSE(seed_of(J("1")).ok());
  EXPECT_FALSE(real_of(settings::kTimeStep, J(0)).ok());
  EXPECT_EQ(real_of(settings::kTimeStep, J(0)).error().code, ErrorCode::kSchemaViolation);
  EXPECT_NE(real_of(settings::kTimeStep, J(0)).error().message.find("s.json: /sim/time_step: must be a number in (0, 0.1] s"),
            std::string::npos)
      << real_of(settings::kTimeStep, J(0)).error().message;
  EXPECT_DOUBLE_EQ(*real_of(settings::kTimeStep, J(0.002)), 0.002);
}

// Every row read from JSON: each end of its range is accepted, one step beyond each end refused.
TEST(SettingsTest, JsonReaderTakesEveryRowsRangeExactly) {
  using J = nlohmann::json;
  for (const auto& s : AllIntSettings()) {
    auto read = [&](int64_t v) {
      const J j = {{s.key, v}};
      JsonFields f(j, "s.json", "");
      int out = 0;
      uint64_t wide = 0;  // the seed's row does not fit an int
      if (s.max > INT_MAX) return f.Setting(s, &wide).Finish().ok() && wide == static_cast<uint64_t>(v);
      return f.Setting(s, &out).Finish().ok() && out == v;
    };
    EXPECT_TRUE(read(s.min)) << s.key;
    EXPECT_TRUE(read(s.max)) << s.key;
    EXPECT_FALSE(read(s.min - 1)) << s.key;
    if (s.max < INT64_MAX) EXPECT_FALSE(read(s.max + 1)) << s.key;
  }
  for (const auto& s : AllRealSettings()) {
    auto read = [&](double v) {
      const J j = {{s.key, v}};
      double out = 0;
      JsonFields f(j, "s.json", "");
      return f.Setting(s, &out).Finish().ok();
    };
    EXPECT_EQ(read(s.min), !s.min_open) << s.key;
    EXPECT_TRUE(read(s.max)) << s.key;
    EXPECT_FALSE(read(s.min - 1e-9 * (1 + std::fabs(s.min)))) << s.key;
    EXPECT_FALSE(read(s.max * (1 + 1e-9))) << s.key;
  }
}

// The table is the documentation of these structs' defaults: they must agree.
TEST(SettingsTest, DefaultsAgreeWithTheStructsTheyDocument) {
  const PlanParams plan;
  EXPECT_EQ(plan.candidates, settings::kCandidates.default_value);
  EXPECT_EQ(static_cast<int64_t>(plan.seed), settings::kSeed.default_value);
  EXPECT_EQ(plan.quality.edges, settings::kEdges.default_value);
  EXPECT_EQ(ContactModelName(plan.quality.model), std::string(settings::kContactModel.default_value));
  const SimParams sim;
  EXPECT_DOUBLE_EQ(sim.world.time_step, settings::kTimeStep.default_value);
  EXPECT_EQ(sim.world.solver_iterations, settings::kSolverIterations.default_value);
  EXPECT_DOUBLE_EQ(sim.material.density, settings::kDensity.default_value);
  EXPECT_DOUBLE_EQ(sim.material.friction, settings::kFriction.default_value);  // < 0: the profile's
  EXPECT_EQ(sim.wrench.directions, settings::kWrenchDirections.default_value);
  EXPECT_DOUBLE_EQ(sim.gravity6.hold_time, settings::kGravity6HoldTime.default_value);
  EXPECT_DOUBLE_EQ(sim.shake.duration, settings::kShakeDuration.default_value);
  std::string all;
  for (const auto& p : AllProtocols()) all += (all.empty() ? "" : ",") + p;
  EXPECT_EQ(all, settings::kProtocols.default_value);
  EXPECT_EQ(all, settings::kProtocols.choices);
  const Suite suite;
  EXPECT_EQ(suite.candidates, settings::kCandidates.default_value);
  EXPECT_EQ(suite.grasps_per_object, settings::kGraspsPerObject.default_value);
  EXPECT_EQ(static_cast<int64_t>(suite.seed), settings::kSeed.default_value);
  std::string suite_protocols;
  for (const auto& p : suite.protocols) suite_protocols += (suite_protocols.empty() ? "" : ",") + p;
  EXPECT_EQ(suite_protocols, settings::kProtocols.default_value);
  EXPECT_EQ(suite.image_width, settings::kImageWidth.default_value);
  EXPECT_EQ(suite.image_height, settings::kImageHeight.default_value);
  EXPECT_EQ(suite.bootstrap_samples, settings::kBootstrapSamples.default_value);
  EXPECT_EQ(suite.reliability_bins, settings::kReliabilityBins.default_value);
  for (const auto& s : AllIntSettings()) {
    if (s.default_value >= s.min) {
      EXPECT_TRUE(CheckSetting(s, s.default_value, s.key).ok()) << s.key;
    }
  }
}

// docs/cli.md is the table's documentation: every row, with its range.
TEST(SettingsTest, EveryRowIsDocumented) {
  auto doc = ReadFile(std::string(GRASPCHECK_SOURCE_DIR) + "/docs/cli.md");
  ASSERT_TRUE(doc.ok());
  auto has_row = [&](const std::string& key, const std::string& range) {
    const size_t at = doc->find("| `" + key + "` ");
    if (at == std::string::npos) return false;
    const std::string line = doc->substr(at, doc->find('\n', at) - at);
    return line.find("| " + range + " |") != std::string::npos;
  };
  for (const auto& s : AllIntSettings()) EXPECT_TRUE(has_row(s.key, RangeText(s))) << s.key;
  for (const auto& s : AllRealSettings()) EXPECT_TRUE(has_row(s.key, RangeText(s))) << s.key;
  for (const auto& s : AllChoiceSettings()) EXPECT_TRUE(has_row(s.key, s.choices)) << s.key;
}

}  // namespace
}  // namespace graspcheck
