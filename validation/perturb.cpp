// Soft labels: seeded perturbations of a grasp and its world, run on the one trial runner's
// simulator (RunTrial, PresetRunner), and P(held) per label with its Wilson interval.
#include "validation/perturb.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "planner/sampling.h"
#include "planner/settings.h"
#include "sim/protocol_registry.h"
#include "validation/statistics.h"
#include "validation/suite.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {

// A perturbed mass never falls below this share of the nominal one (a 5-sigma draw at sigma 0.2).
constexpr double kMinMassScale = 0.1;

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The standard protocols the trial ran, in the registry's order (close at least).
std::vector<std::string> SampleProtocols(const std::vector<std::string>& trial_protocols) {
  std::vector<std::string> out;
  for (const std::string& p : StandardProtocols())
    if (std::find(trial_protocols.begin(), trial_protocols.end(), p) != trial_protocols.end()) out.push_back(p);
  if (out.empty()) out.push_back("close");
  return out;
}

std::string VerdictOf(const nlohmann::json& v) { return v.is_object() ? v.value("verdict", "excluded") : "excluded"; }

}  // namespace

nlohmann::json PerturbParams::ToJson() const {
  return {{"samples", samples},           {"sigma_translation", sigma_translation}, {"sigma_rotation", sigma_rotation},
          {"sigma_friction", sigma_friction}, {"sigma_mass", sigma_mass},       {"sigma_com", sigma_com},
          {"seed", seed}};
}

PerturbParams DefaultPerturbParams(int samples) {
  PerturbParams p;
  p.samples = samples;
  p.sigma_translation = settings::kPerturbSigmaTranslation.default_value;
  p.sigma_rotation = settings::kPerturbSigmaRotation.default_value;
  p.sigma_friction = settings::kPerturbSigmaFriction.default_value;
  p.sigma_mass = settings::kPerturbSigmaMass.default_value;
  p.sigma_com = settings::kPerturbSigmaCom.default_value;
  p.seed = static_cast<uint64_t>(settings::kSeed.default_value);
  return p;
}

Perturbation DrawPerturbation(const PerturbParams& params, const std::string& object, const std::string& gripper,
                              int grasp_id, int sample) {
  std::mt19937_64 rng(params.seed ^
                      HashString64(object + "/" + gripper + "/" + std::to_string(grasp_id) + "/" + std::to_string(sample)));
  double z[11];
  for (double& v : z) v = Gaussian(&rng);
  Perturbation d;
  d.p_GGp_G = params.sigma_translation * Eigen::Vector3d(z[0], z[1], z[2]);
  d.theta_GGp = params.sigma_rotation * Eigen::Vector3d(z[3], z[4], z[5]);
  d.friction_scale = std::max(0.0, 1.0 + params.sigma_friction * z[6]);
  d.mass_scale = std::max(kMinMassScale, 1.0 + params.sigma_mass * z[7]);
  d.p_ScmScmp_O = params.sigma_com * Eigen::Vector3d(z[8], z[9], z[10]);
  return d;
}

GraspCandidate PerturbGrasp(const GraspCandidate& grasp, const Perturbation& d) {
  GraspCandidate g = grasp;
  Eigen::Isometry3d X_GGp = Eigen::Isometry3d::Identity();
  const double angle = d.theta_GGp.norm();
  if (angle > 0) X_GGp.linear() = Eigen::AngleAxisd(angle, d.theta_GGp / angle).toRotationMatrix();
  X_GGp.translation() = d.p_GGp_G;
  g.X_OG = grasp.X_OG * X_GGp;
  return g;
}

SimObject PerturbObject(const SimObject& object, const Perturbation& d) {
  SimObject o = object;
  o.mass.p_OScm_O += d.p_ScmScmp_O;
  return o;
}

SimParams PerturbSimParams(const SimParams& params, const GripperModel& gripper, const Perturbation& d) {
  SimParams p = params;
  MaterialParams& m = p.material;
  m.friction = (m.friction >= 0 ? m.friction : gripper.profile.friction) * d.friction_scale;
  if (m.mass_override > 0) m.mass_override *= d.mass_scale;
  else m.density *= d.mass_scale;
  p.record_states = false;
  return p;
}

Preset PerturbPreset(const Preset& preset, const Perturbation& d) {
  Preset p = preset;
  if (p.Standard()) return p;
  if (p.friction >= 0) p.friction *= d.friction_scale;  // else the run's, scaled by PerturbSimParams
  if (p.mass > 0) p.mass *= d.mass_scale;
  if (p.density > 0) p.density *= d.mass_scale;
  return p;
}

std::vector<std::string> SoftLabelNames(const PerturbSetup& setup) {
  std::vector<std::string> names = {"standard"};
  for (const Preset& p : setup.presets) names.push_back(p.name);
  return names;
}

nlohmann::json RunPerturbedSamples(const PerturbSetup& setup, const GraspCandidate& grasp, const TrialRecord& rec) {
  const std::vector<std::string> labels = SoftLabelNames(setup);
  StandardProtocol standard;
  standard.protocols = SampleProtocols(setup.protocols);
  std::map<std::string, int> held, judged;
  nlohmann::json samples = nlohmann::json::array();
  // Counts one sample's verdicts ("held" / "failed" count, "excluded" does not).
  auto count = [&](const std::string& label, const std::string& verdict) {
    if (verdict == "held") ++held[label];
    if (verdict == "held" || verdict == "failed") ++judged[label];
  };
  {
    nlohmann::json s0 = {{"sample", 0}};
    s0["standard"] = VerdictOf(StandardPresetVerdict(standard, rec));
    nlohmann::json pv = nlohmann::json::object();
    for (const Preset& p : setup.presets)
      pv[p.name] = VerdictOf(rec.presets.is_object() && rec.presets.contains(p.name) ? rec.presets.at(p.name) : nlohmann::json());
    if (!setup.presets.empty()) s0["presets"] = pv;
    count("standard", s0["standard"]);
    for (const auto& [name, v] : pv.items()) count(name, v.get<std::string>());
    samples.push_back(s0);
  }
  for (int k = 1; k <= setup.perturb.samples; ++k) {
    const Perturbation d = DrawPerturbation(setup.perturb, rec.object, setup.gripper_name, grasp.id, k);
    nlohmann::json s = {{"sample", k},
                        {"draws",
                         {{"p_GGp_G", Vec(d.p_GGp_G)},
                          {"theta_GGp", Vec(d.theta_GGp)},
                          {"friction_scale", d.friction_scale},
                          {"mass_scale", d.mass_scale},
                          {"p_ScmScmp_O", Vec(d.p_ScmScmp_O)}}}};
    const GraspCandidate g = PerturbGrasp(grasp, d);
    const SimObject object = PerturbObject(setup.object, d);
    const SimParams params = PerturbSimParams(setup.params, *setup.gripper, d);
    TrialRecord sample;
    try {
      auto ctx = MakeSimContext(setup.gripper, object, params);
      if (!ctx) {
        sample.error = ctx.error().ToString();
      } else {
        sample = RunTrial(**ctx, g, standard.protocols);
      }
      s["standard"] = VerdictOf(StandardPresetVerdict(standard, sample));
      s["outcome"] = TrialOutcome(sample);
      if (!setup.presets.empty()) {
        std::vector<Preset> presets;
        for (const Preset& p : setup.presets) presets.push_back(PerturbPreset(p, d));
        nlohmann::json pv = nlohmann::json::object();
        auto runner = PresetRunner::Make(setup.gripper, object, params, presets);
        if (runner) {
          const nlohmann::json verdicts = (*runner)->Run(g, sample);
          for (const Preset& p : setup.presets) pv[p.name] = VerdictOf(verdicts.contains(p.name) ? verdicts.at(p.name) : nlohmann::json());
        } else {
          for (const Preset& p : setup.presets) pv[p.name] = "excluded";
          s["detail"] = runner.error().ToString();
        }
        s["presets"] = pv;
      }
    } catch (const std::exception& e) {
      s["standard"] = "excluded";
      s["detail"] = std::string("sample threw: ") + e.what();
      if (!setup.presets.empty()) {
        nlohmann::json pv = nlohmann::json::object();
        for (const Preset& p : setup.presets) pv[p.name] = "excluded";
        s["presets"] = pv;
      }
    }
    if (!sample.error.empty()) s["detail"] = sample.error;
    count("standard", s["standard"]);
    if (s.contains("presets"))
      for (const auto& [name, v] : s["presets"].items()) count(name, v.get<std::string>());
    samples.push_back(std::move(s));
  }
  nlohmann::json p_held = nlohmann::json::object();
  for (const std::string& label : labels) {
    const Interval w = WilsonInterval(held[label], judged[label]);
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    p_held[label] = {{"held", held[label]},
                     {"n", judged[label]},
                     {"excluded", setup.perturb.samples + 1 - judged[label]},
                     {"p", num(w.value)},
                     {"lo", num(w.lo)},
                     {"hi", num(w.hi)}};
  }
  return {{"params", setup.perturb.ToJson()},
          {"protocols", standard.protocols},
          {"samples", samples},
          {"p_held", p_held}};
}

}  // namespace graspcheck
