// The registry of a trial's protocols (sim/protocol_registry.h): its order and standard set, the
// parameters every record gives, the suite "sim" keys, the names every check and reader takes,
// the documentation of every row, and verdicts that do not depend on which protocols run with it.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "sim/calibration.h"
#include "sim/protocol_registry.h"
#include "sim/simulate.h"

namespace graspcheck {
namespace {

using Names = std::vector<std::string>;

std::string ReadSource(const std::string& rel) {
  std::ifstream in(std::string(GRASPCHECK_SOURCE_DIR) + "/" + rel);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The order is every record's (trials.jsonl, trials.csv, the regression baseline).
TEST(ProtocolRegistry, OrderStandardSetAndRunners) {
  EXPECT_EQ(AllProtocols(), (Names{"close", "gravity6", "shake", "wrench", "lift"}));
  EXPECT_EQ(StandardProtocols(), (Names{"close", "gravity6", "shake"}));
  ASSERT_EQ(Protocols().size(), AllProtocols().size());
  EXPECT_EQ(Protocols()[0].run, nullptr);  // close: RunTrial always runs it first
  std::set<std::string> names;
  for (const ProtocolInfo& p : Protocols()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_GT(std::string(p.doc).size(), 20u) << p.name;
    if (std::string(p.name) != "close") EXPECT_NE(p.run, nullptr) << p.name;
    EXPECT_EQ(FindProtocol(p.name), &p);
  }
  EXPECT_EQ(FindProtocol("gravity"), nullptr);
  EXPECT_EQ(FindProtocol(""), nullptr);
}

TEST(ProtocolRegistry, EveryRecordGivesEveryProtocolsParameters) {
  SimParams params;
  params.gravity6.hold_time = 0.3;
  params.lift.height = 0.2;
  const nlohmann::json j = params.ToJson();
  Names keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  Names expected = {"world", "material", "outcome"};
  expected.insert(expected.end(), AllProtocols().begin(), AllProtocols().end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(keys, expected);  // nlohmann::json objects are sorted by key
  for (const ProtocolInfo& p : Protocols()) EXPECT_EQ(j[p.name], p.params(params)) << p.name;
  EXPECT_EQ(j["gravity6"]["hold_time"].get<double>(), 0.3);
  EXPECT_EQ(j["lift"]["height"].get<double>(), 0.2);
}

// Each suite key sets its own protocol's parameters and nothing else, read by the one reader of
// a suite's "sim" block (ApplySimOverrides) through the registry; a value of the wrong type is
// the schema error naming the key's JSON pointer.
TEST(ProtocolRegistry, SuiteParametersSetTheirProtocolOnly) {
  int count = 0;
  for (const ProtocolInfo& p : Protocols())
    for (const ProtocolParameter& q : p.suite_parameters) {
      ++count;
      const bool text = std::string(q.key) == "close_rule";
      SimParams params;
      const nlohmann::json before = params.ToJson();
      const nlohmann::json good = {{q.key, text ? nlohmann::json("strict") : nlohmann::json(3.0)}};
      ASSERT_TRUE(ApplySimOverrides(good, "suite", "/sim", &params).ok()) << q.key;
      const nlohmann::json after = params.ToJson();
      for (const auto& [section, v] : before.items())
        if (section == p.name) EXPECT_NE(after[section], v) << q.key;
        else EXPECT_EQ(after[section], v) << q.key << " changed " << section;
      const nlohmann::json wrong = {{q.key, text ? nlohmann::json(3.0) : nlohmann::json("3")}};
      auto bad = ApplySimOverrides(wrong, "suite", "/sim", &params);
      ASSERT_FALSE(bad.ok()) << q.key;
      EXPECT_EQ(bad.error().code, ErrorCode::kSchemaViolation);
      EXPECT_NE(bad.error().message.find(std::string("/sim/") + q.key), std::string::npos) << bad.error().message;
    }
  EXPECT_EQ(count, 4);  // close_rule, gravity6_hold_time, shake_duration, wrench_directions
  SimParams params;
  ASSERT_TRUE(ApplySimOverrides({{"gravity6_hold_time", 0.25}}, "suite", "/sim", &params).ok());
  EXPECT_EQ(params.gravity6.hold_time, 0.25);
}

// The names the checks and the presets' "standard" kind take are the registry's.
TEST(ProtocolRegistry, ChecksAndPresetsTakeTheRegistrysNames) {
  EXPECT_TRUE(CheckProtocols(AllProtocols()).ok());
  auto bad = CheckProtocols({"close", "gravity"});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
  for (const auto& name : AllProtocols()) EXPECT_NE(bad.error().message.find(name), std::string::npos) << name;
  EXPECT_EQ(StandardProtocol().protocols, StandardProtocols());
  auto every = DisturbanceFromJson({{"kind", "standard"}, {"protocols", AllProtocols()}}, "d");
  ASSERT_TRUE(every.ok()) << every.error().ToString();
  EXPECT_EQ(std::get<StandardProtocol>(every->params).protocols, AllProtocols());
  auto unknown = DisturbanceFromJson({{"kind", "standard"}, {"protocols", {"gravity"}}}, "d");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kInvalidPreset);
  for (const auto& name : AllProtocols()) EXPECT_NE(unknown.error().message.find(name), std::string::npos) << name;
}

// Every row is documented: docs/protocols.md has its entry, docs/suite.md its suite keys.
TEST(ProtocolRegistry, EveryProtocolAndSuiteKeyIsDocumented) {
  const std::string protocols = ReadSource("docs/protocols.md"), suite = ReadSource("docs/suite.md");
  ASSERT_FALSE(protocols.empty());
  ASSERT_FALSE(suite.empty());
  for (const ProtocolInfo& p : Protocols()) {
    EXPECT_NE(protocols.find(std::string("**") + p.name + "**"), std::string::npos) << p.name;
    for (const ProtocolParameter& q : p.suite_parameters)
      EXPECT_NE(suite.find(std::string("`") + q.key + "`"), std::string::npos) << q.key;
  }
}

// Every disturbance branches from the settled grasp in a fresh world: its record is the same
// run alone after close as run with all the others (the pinched box of simulate_test).
TEST(ProtocolRegistry, AProtocolsVerdictDoesNotDependOnTheOthers) {
  const Eigen::Vector3d box(0.04, 0.05, 0.04);
  auto ctx = MakeSimContext(MakeCalibrationJaw(20.0, 0.5), MakeBoxObject(box), SimParams{});
  ASSERT_TRUE(ctx.ok()) << ctx.error().ToString();
  const GraspCandidate grasp = PinchAt(Eigen::Vector3d::Zero(), 0.5 * box.y());
  const TrialRecord all = RunTrial(**ctx, grasp, AllProtocols());
  ASSERT_TRUE(all.error.empty()) << all.error;
  ASSERT_EQ(all.protocols.size(), Protocols().size());
  for (size_t i = 0; i < Protocols().size(); ++i) {
    const ProtocolResult& a = all.protocols[i];
    EXPECT_EQ(a.protocol, Protocols()[i].name);
    EXPECT_EQ(all.sim_params[a.protocol], Protocols()[i].params(SimParams{})) << a.protocol;
    if (i == 0) continue;
    const TrialRecord alone = RunTrial(**ctx, grasp, {"close", Protocols()[i].name});
    ASSERT_EQ(alone.protocols.size(), 2u);
    const ProtocolResult& b = alone.protocols[1];
    EXPECT_EQ(b.protocol, a.protocol);
    EXPECT_EQ(b.outcome, a.outcome) << a.protocol;
    EXPECT_EQ(b.steps, a.steps) << a.protocol;
    EXPECT_EQ(b.max_translation, a.max_translation) << a.protocol;
    EXPECT_EQ(b.max_rotation, a.max_rotation) << a.protocol;
    EXPECT_EQ(b.sub_outcomes, a.sub_outcomes) << a.protocol;
    EXPECT_EQ(b.breaking_wrench, a.breaking_wrench) << a.protocol;
  }
  // The wrench protocol's run function writes the trial's empirical epsilon.
  EXPECT_GT(all.empirical_epsilon, 0);
  EXPECT_EQ(RunTrial(**ctx, grasp, StandardProtocols()).empirical_epsilon, -1);
}

}  // namespace
}  // namespace graspcheck
