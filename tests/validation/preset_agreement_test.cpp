// Cross-protocol agreement (validation/preset_agreement.h) on cases with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "validation/preset_agreement.h"
#include "validation/preset_files.h"
#include "validation/suite.h"

namespace graspcheck {
namespace {

TEST(CohensKappa, KnownValues) {
  EXPECT_DOUBLE_EQ(CohensKappa({true, false, true, false}, {true, false, true, false}), 1.0);
  EXPECT_DOUBLE_EQ(CohensKappa({true, false, true, false}, {false, true, false, true}), -1.0);
  // p_o = 0.75, p_e = 0.5 x 0.25 + 0.5 x 0.75 = 0.5: kappa = 0.5.
  EXPECT_DOUBLE_EQ(CohensKappa({true, true, false, false}, {true, false, false, false}), 0.5);
  EXPECT_TRUE(std::isnan(CohensKappa({true, true}, {true, true})));  // p_e = 1: undefined
  EXPECT_TRUE(std::isnan(CohensKappa({}, {})));
}

TrialRecord Trial(int id, double eps, const std::string& a, const std::string& b) {
  TrialRecord t;
  t.object = id % 2 ? "box" : "mug";
  t.gripper = "parallel_jaw";
  t.grasp_id = id;
  t.epsilon = eps;
  t.metrics = {{"epsilon", eps}};
  t.presets = {{"a", {{"verdict", a}}}, {"b", {{"verdict", b}}}, {"c", {{"verdict", a}}}};
  return t;
}

TEST(PresetAgreement, MatrixPrevalenceAndAuc) {
  std::vector<TrialRecord> trials;
  // a (= c) holds exactly when epsilon > 0.5; b disagrees with a on 2 of 10; one trial excluded by b.
  for (int i = 0; i < 10; ++i) {
    const bool held = i >= 5;
    std::string b = (i == 0 || i == 9) ? (held ? "failed" : "held") : (held ? "held" : "failed");
    trials.push_back(Trial(i, 0.1 * i, held ? "held" : "failed", b));
  }
  trials.push_back(Trial(10, 0.95, "held", "excluded"));
  AgreementParams params;
  params.bootstrap_samples = 200;
  const nlohmann::json a = PresetAgreement(trials, params);
  ASSERT_EQ(a["presets"], nlohmann::json({"a", "b", "c"}));
  EXPECT_EQ(a["prevalence"]["a"]["n"], 11);
  EXPECT_EQ(a["prevalence"]["a"]["held"], 6);
  EXPECT_EQ(a["prevalence"]["b"]["n"], 10);  // the excluded trial counts on neither side
  const auto& ab = a["agreement"][0][1];
  EXPECT_EQ(ab["n"], 10);
  EXPECT_DOUBLE_EQ(ab["raw"]["value"].get<double>(), 0.8);
  // 5 held each, 4 agree held and 4 agree failed: p_o 0.8, p_e 0.5, kappa 0.6.
  EXPECT_NEAR(ab["kappa"]["value"].get<double>(), 0.6, 1e-12);
  EXPECT_EQ(a["agreement"][1][0].dump(), ab.dump());  // symmetric bit for bit
  const auto& ac = a["agreement"][0][2];
  EXPECT_DOUBLE_EQ(ac["kappa"]["value"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ac["kappa"]["ci95"][0].get<double>(), 1.0);  // every resample agrees fully
  EXPECT_DOUBLE_EQ(a["metrics"]["a"]["epsilon"]["roc_auc"]["value"].get<double>(), 1.0);
  EXPECT_LT(a["metrics"]["b"]["epsilon"]["roc_auc"]["value"].get<double>(), 1.0);
  EXPECT_EQ(a["best_preset"]["epsilon"], "a");
  EXPECT_NEAR(a["kappa_range"][0].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(a["kappa_range"][1].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(PresetAgreement(trials, params).dump(), a.dump());  // seeded: same intervals
  EXPECT_FALSE(PresetAgreementHtml(a).empty());
  std::vector<TrialRecord> none = {TrialRecord{}};
  EXPECT_TRUE(PresetAgreement(none, params).empty());
}

TEST(PresetFiles, NamesPathsAndSuites) {
  const std::string assets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets";
  const auto bundled = BundledPresetNames(assets);
  EXPECT_EQ(bundled.size(), 9u);
  auto ok = ResolvePresets(SplitPresetList("graspgen,dexgraspbench"), assets);
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_EQ((*ok)[1].name, "dexgraspbench");
  auto unknown = ResolvePreset("graspgenn", assets);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("unknown preset 'graspgenn'"), std::string::npos);
  EXPECT_FALSE(ResolvePresets({"graspgen", "graspgen"}, assets).ok());
  auto field = LoadSuite(assets + "/suites/field.json", assets);
  ASSERT_TRUE(field.ok()) << field.error().ToString();
  EXPECT_EQ(field->presets.size(), 9u);
  auto bad = SuiteFromJson(nlohmann::json::parse(R"({"presets": ["nope"]})"), assets, assets);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("unknown preset 'nope'"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace graspcheck
