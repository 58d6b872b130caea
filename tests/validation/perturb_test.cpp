// Soft labels (validation/perturb.h, perturb_labels.h): Wilson intervals, seeded draws, the
// perturbed samples on real Bullet trials (sigma = 0 gives the unperturbed verdict in every sample),
// P(held) bit-identical for 1 and 2 jobs, and the report's Spearman and reliability.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/settings.h"
#include "sim/calibration.h"
#include "validation/perturb.h"
#include "validation/perturb_labels.h"
#include "validation/suite.h"
#include "validation/validate_run.h"

namespace graspcheck {
namespace {

// Published Wilson 95 % intervals are given to 4 decimals.
constexpr double kPublishedDigits = 1e-4;

TEST(WilsonInterval, KnownValues) {
  struct Case {
    int k, n;
    double lo, hi;
  };
  for (const Case& c : {Case{5, 10, 0.2366, 0.7634}, Case{0, 10, 0.0, 0.2775}, Case{10, 10, 0.7225, 1.0},
                        Case{8, 10, 0.4902, 0.9433}, Case{1, 9, 0.0199, 0.4350}}) {
    const Interval w = WilsonInterval(c.k, c.n);
    EXPECT_DOUBLE_EQ(w.value, double(c.k) / c.n);
    EXPECT_NEAR(w.lo, c.lo, kPublishedDigits) << c.k << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, kPublishedDigits) << c.k << "/" << c.n;
  }
  EXPECT_TRUE(std::isnan(WilsonInterval(0, 0).value));
  // Wider at 99 % than at 95 %.
  EXPECT_LT(WilsonInterval(3, 9, 2.5758).lo, WilsonInterval(3, 9).lo);
}

TEST(Perturbation, DrawsDependOnGraspAndSampleOnly) {
  const PerturbParams p = DefaultPerturbParams(4);
  const Perturbation a = DrawPerturbation(p, "box", "jaw", 7, 2), b = DrawPerturbation(p, "box", "jaw", 7, 2);
  EXPECT_EQ(a.p_GGp_G, b.p_GGp_G);
  EXPECT_EQ(a.theta_GGp, b.theta_GGp);
  EXPECT_EQ(a.friction_scale, b.friction_scale);
  EXPECT_EQ(a.mass_scale, b.mass_scale);
  EXPECT_EQ(a.p_ScmScmp_O, b.p_ScmScmp_O);
  EXPECT_NE(a.p_GGp_G, DrawPerturbation(p, "box", "jaw", 7, 3).p_GGp_G);
  EXPECT_NE(a.p_GGp_G, DrawPerturbation(p, "box", "jaw", 8, 2).p_GGp_G);
  EXPECT_NE(a.p_GGp_G, DrawPerturbation(p, "mug", "jaw", 7, 2).p_GGp_G);
  // One sigma changes only its own perturbation: the draws are the same normals.
  PerturbParams q = p;
  q.sigma_friction = 0;
  const Perturbation c = DrawPerturbation(q, "box", "jaw", 7, 2);
  EXPECT_EQ(c.friction_scale, 1.0);
  EXPECT_EQ(c.p_GGp_G, a.p_GGp_G);
  EXPECT_EQ(c.mass_scale, a.mass_scale);
  // Over many draws the spread is the sigma (a loose check of the units: 400 draws, ~4 % error).
  double sum2 = 0;
  for (int k = 1; k <= 400; ++k) sum2 += DrawPerturbation(p, "box", "jaw", 1, k).p_GGp_G.squaredNorm();
  EXPECT_NEAR(std::sqrt(sum2 / (3 * 400)), p.sigma_translation, 0.15 * p.sigma_translation);
}

TEST(Perturbation, AppliesToPoseWorldAndPresets) {
  Perturbation d;
  d.p_GGp_G = Eigen::Vector3d(0.001, 0, 0);
  d.theta_GGp = Eigen::Vector3d(0, 0, 0.1);
  d.friction_scale = 0.5;
  d.mass_scale = 2.0;
  d.p_ScmScmp_O = Eigen::Vector3d(0, 0.002, 0);
  GraspCandidate g = PinchAt(Eigen::Vector3d::Zero(), 0.025);
  const GraspCandidate gp = PerturbGrasp(g, d);
  // The offset is in the planned palm frame G: X_OGp = X_OG X_GGp.
  EXPECT_TRUE(gp.X_OG.translation().isApprox(g.X_OG * Eigen::Vector3d(0.001, 0, 0)));
  EXPECT_NEAR(Eigen::AngleAxisd(g.X_OG.linear().transpose() * gp.X_OG.linear()).angle(), 0.1, 1e-12);
  auto jaw = MakeCalibrationJaw(10, 0.8);
  SimParams base;  // friction < 0: the profile's 0.8
  SimParams sp = PerturbSimParams(base, *jaw, d);
  EXPECT_DOUBLE_EQ(sp.material.friction, 0.4);
  EXPECT_DOUBLE_EQ(sp.material.density, 2000.0);
  base.material.mass_override = 0.3;
  EXPECT_DOUBLE_EQ(PerturbSimParams(base, *jaw, d).material.mass_override, 0.6);
  const SimObject box = MakeBoxObject(Eigen::Vector3d(0.04, 0.05, 0.04));
  EXPECT_TRUE(PerturbObject(box, d).mass.p_OScm_O.isApprox(box.mass.p_OScm_O + d.p_ScmScmp_O));
  Preset fixed;
  fixed.friction = 1.0;
  fixed.mass = 0.1;
  const Preset fp = PerturbPreset(fixed, d);
  EXPECT_DOUBLE_EQ(fp.friction, 0.5);
  EXPECT_DOUBLE_EQ(fp.mass, 0.2);
  Preset inherits;  // the run's friction and density: PerturbSimParams scales them
  EXPECT_LT(PerturbPreset(inherits, d).friction, 0);
  EXPECT_LT(PerturbPreset(inherits, d).density, 0);
}

Preset Bundled(const std::string& name) {
  auto p = LoadPresetFile(std::string(GRASPCHECK_SOURCE_DIR) + "/assets/protocols/" + name + ".json");
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().ToString());
  return p.ok() ? *p : Preset{};
}

// sigma = 0: every perturbed sample is the planned grasp in the planned world, so each of its
// verdicts equals the unperturbed trial's (a held box, a box too heavy for its grip, a frictionless
// sphere), for the standard protocols and for simulated presets, in a fresh world of its own.
TEST(PerturbedSamples, ZeroSigmaGivesTheUnperturbedVerdict) {
  const double F = 10;
  struct Case {
    const char* what;
    SimObject object;
    double mu, mass;
    GraspCandidate grasp;
  };
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  std::vector<Case> cases = {
      {"held box", MakeBoxObject(size), 1.0, 0.2, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y())},
      {"heavy box", MakeBoxObject(size), 0.3, 3.0, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y())},
      {"frictionless sphere", MakeSphereObject(0.03), 1e-4, 0.0, PinchAt(Eigen::Vector3d::Zero(), 0.03)}};
  std::set<std::string> seen;
  for (const Case& c : cases) {
    PerturbSetup setup;
    setup.gripper = MakeCalibrationJaw(F, c.mu);
    setup.object = c.object;
    setup.params.material.friction = c.mu;
    setup.params.material.mass_override = c.mass;
    setup.params.record_states = false;
    setup.protocols = StandardProtocols();
    setup.presets = {Bundled("graspcheck"), Bundled("dexgraspnet2")};
    setup.presets[1].friction = c.mu;
    setup.perturb = DefaultPerturbParams(2);
    setup.perturb.sigma_translation = setup.perturb.sigma_rotation = setup.perturb.sigma_friction = 0;
    setup.perturb.sigma_mass = setup.perturb.sigma_com = 0;
    setup.gripper_name = "calibration_jaw";
    auto ctx = MakeSimContext(setup.gripper, setup.object, setup.params);
    ASSERT_TRUE(ctx.ok()) << ctx.error().ToString();
    TrialRecord rec = RunTrial(**ctx, c.grasp, StandardProtocols());
    auto runner = PresetRunner::Make(setup.gripper, setup.object, setup.params, setup.presets);
    ASSERT_TRUE(runner.ok()) << runner.error().ToString();
    rec.presets = (*runner)->Run(c.grasp, rec);
    const nlohmann::json soft = RunPerturbedSamples(setup, c.grasp, rec);
    const nlohmann::json& samples = soft.at("samples");
    ASSERT_EQ(samples.size(), 3u);
    for (const std::string label : {"standard", "graspcheck", "dexgraspnet2"}) {
      const nlohmann::json& first = label == "standard" ? samples[0]["standard"] : samples[0]["presets"][label];
      for (size_t k = 1; k < samples.size(); ++k) {
        const nlohmann::json& v = label == "standard" ? samples[k]["standard"] : samples[k]["presets"][label];
        EXPECT_EQ(v, first) << c.what << ", " << label << ", sample " << k << ": " << samples[k].dump();
      }
      seen.insert(first.get<std::string>());
      const nlohmann::json& p = soft["p_held"][label];
      EXPECT_EQ(p["n"].get<int>(), 3) << c.what << " " << label;
      EXPECT_DOUBLE_EQ(p["p"].get<double>(), first == "held" ? 1.0 : 0.0) << c.what << " " << label;
    }
    std::printf("%-20s standard %s, dexgraspnet2 %s\n", c.what, samples[0]["standard"].get<std::string>().c_str(),
                samples[0]["presets"]["dexgraspnet2"].get<std::string>().c_str());
  }
  // The cases must hold and fail, or the test could not tell a sample that ignores its grasp.
  EXPECT_TRUE(seen.count("held"));
  EXPECT_TRUE(seen.count("failed"));
}

// A job of pinches at offsets along the box: a validate run with 1 and with 2 jobs gives the same
// perturbed samples and P(held) bit for bit (the draws depend on the grasp and sample only).
TEST(PerturbedSamples, PHeldIsBitIdenticalWithOneAndTwoJobs) {
  ValidationJob job;
  job.gripper = MakeCalibrationJaw(10, 0.5);
  job.object = MakeBoxObject(Eigen::Vector3d(0.04, 0.05, 0.04));
  job.params.material.mass_override = 0.5;
  job.protocols = StandardProtocols();
  for (int i = 0; i < 4; ++i) {
    GraspCandidate g = PinchAt(Eigen::Vector3d(0, 0, -0.004 * i), 0.025);
    g.id = i;
    job.grasps.push_back(g);
  }
  job.perturb = DefaultPerturbParams(3);
  std::string dumps[2];
  for (int jobs : {1, 2}) {
    ValidateOptions opt;
    opt.jobs = jobs;
    opt.keep_states = false;
    auto sum = RunValidation(job, opt);
    ASSERT_TRUE(sum.ok()) << sum.error().ToString();
    for (const auto& r : sum->records) {
      ASSERT_TRUE(r.perturb.contains("p_held")) << r.grasp_id;
      dumps[jobs - 1] += r.perturb.dump() + "\n";
    }
  }
  EXPECT_EQ(dumps[0], dumps[1]);
  // The draws are recorded and not zero (the samples were perturbed).
  EXPECT_NE(dumps[0].find("\"p_GGp_G\""), std::string::npos);
  std::printf("%s", dumps[0].substr(0, 600).c_str());
}

// A metric that orders the grasps exactly as P(held) does: Spearman 1 and a rising reliability curve.
TEST(SoftLabelAnalysis, SpearmanAndReliabilityOnKnownLabels) {
  std::vector<TrialRecord> trials;
  for (int i = 0; i < 20; ++i) {
    TrialRecord t;
    t.object = "box";
    t.gripper = "jaw";
    t.grasp_id = i;
    t.epsilon = 0.01 * i;
    t.metrics = {{"epsilon", 0.01 * i}, {"volume", 1.0 - 0.01 * i}};
    const int held = i;  // of 19 judged samples: P(held) = i / 19, no ties
    const Interval w = WilsonInterval(held, 19);
    t.perturb = {{"params", DefaultPerturbParams(18).ToJson()},
                 {"p_held", {{"standard", {{"held", held}, {"n", 19}, {"p", w.value}, {"lo", w.lo}, {"hi", w.hi}}}}}};
    trials.push_back(t);
  }
  AgreementParams params;
  params.bootstrap_samples = 200;
  params.reliability_bins = 4;
  const nlohmann::json a = SoftLabelAnalysis(trials, params);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a["p_held"]["standard"]["grasps"].get<int>(), 20);
  EXPECT_NEAR(a["p_held"]["standard"]["mean"].get<double>(), 9.5 / 19, 1e-12);
  for (const auto& m : a["metrics"]["standard"]) {
    const double rho = m["spearman_p_held"]["value"].get<double>();
    EXPECT_NEAR(rho, m["metric"] == "epsilon" ? 1.0 : -1.0, 1e-12) << m.dump();
    ASSERT_EQ(m["reliability"].size(), 4u);
    if (m["metric"] == "epsilon") {
      double last = -1;
      for (const auto& b : m["reliability"]) {
        EXPECT_GT(b["mean_p_held"]["value"].get<double>(), last);
        last = b["mean_p_held"]["value"].get<double>();
      }
      EXPECT_NEAR(m["reliability"][0]["mean_p_held"]["value"].get<double>(), 2.0 / 19, 1e-12);  // p = 0..4 / 19
    }
  }
  const std::string html = SoftLabelHtml(a);
  EXPECT_NE(html.find("id=\"soft-labels\""), std::string::npos);
  EXPECT_NE(html.find("1.00"), std::string::npos);
  EXPECT_TRUE(SoftLabelAnalysis({TrialRecord{}}, params).empty());
  EXPECT_EQ(SoftLabelHtml(nlohmann::json::object()), "");
}

TEST(SoftLabelSuite, PerturbKeysAreReadCheckedAndRecordedOnlyWhenOn) {
  const std::string assets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets";
  auto base = SuiteFromJson(nlohmann::json::parse(R"({"objects": "bundled"})"), ".", assets);
  ASSERT_TRUE(base.ok()) << base.error().ToString();
  EXPECT_EQ(base->perturb.samples, 0);
  EXPECT_FALSE(ToJson(*base).contains("perturb"));  // run.json and the suite hash as before
  auto on = SuiteFromJson(nlohmann::json::parse(R"({"objects": "bundled", "perturb": 8, "perturb_sigma_com": 0.001})"),
                          ".", assets);
  ASSERT_TRUE(on.ok()) << on.error().ToString();
  EXPECT_EQ(on->perturb.samples, 8);
  EXPECT_DOUBLE_EQ(on->perturb.sigma_com, 0.001);
  EXPECT_DOUBLE_EQ(on->perturb.sigma_translation, settings::kPerturbSigmaTranslation.default_value);
  EXPECT_EQ(ToJson(*on)["perturb"], 8);
  EXPECT_DOUBLE_EQ(ToJson(*on)["perturb_sigma_com"].get<double>(), 0.001);
  auto bad = SuiteFromJson(nlohmann::json::parse(R"({"objects": "bundled", "perturb": 1.5})"), ".", assets);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kSchemaViolation);
  bad = SuiteFromJson(nlohmann::json::parse(R"({"objects": "bundled", "perturb_sigma_mass": 0.9})"), ".", assets);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("/perturb_sigma_mass"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace graspcheck
