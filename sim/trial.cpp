#include "sim/trial.h"

#include "planner/json_util.h"

namespace graspcheck {

namespace {
// A pose as [x, y, z, qw, qx, qy, qz].
nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& p = X.translation();
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}
Eigen::Isometry3d PoseFromJson(const nlohmann::json& j) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!j.is_array() || j.size() != 7) return X;
  X.translation() = Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  X.linear() = Eigen::Quaterniond(j[3].get<double>(), j[4].get<double>(), j[5].get<double>(), j[6].get<double>())
                   .normalized()
                   .toRotationMatrix();
  return X;
}
}  // namespace

nlohmann::json ToJson(const SimState& s) {
  nlohmann::json j;
  j["label"] = s.label;
  j["time"] = s.time;
  j["outcome"] = s.outcome;
  j["X_WO"] = PoseJson(s.X_WO);
  j["X_WG"] = PoseJson(s.X_WG);
  j["X_WL"] = nlohmann::json::array();
  for (const auto& X : s.X_WL) j["X_WL"].push_back(PoseJson(X));
  j["q"] = std::vector<double>(s.q.data(), s.q.data() + s.q.size());
  return j;
}

SimState SimStateFromJson(const nlohmann::json& j) {
  SimState s;
  s.label = j.value("label", "");
  s.time = j.value("time", 0.0);
  s.outcome = j.value("outcome", "");
  if (j.contains("X_WO")) s.X_WO = PoseFromJson(j["X_WO"]);
  if (j.contains("X_WG")) s.X_WG = PoseFromJson(j["X_WG"]);
  if (j.contains("X_WL"))
    for (const auto& x : j["X_WL"]) s.X_WL.push_back(PoseFromJson(x));
  const auto q = j.value("q", std::vector<double>{});
  s.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  return s;
}

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kHeld: return "held";
    case Outcome::kSlipped: return "slipped";
    case Outcome::kDropped: return "dropped";
    case Outcome::kMissed: return "missed";
    case Outcome::kInvalidStart: return "invalid-start";
    case Outcome::kUnstable: return "unstable";
    case Outcome::kNotRun: return "not-run";
  }
  return "not-run";
}

Outcome ParseOutcome(const std::string& name) {
  for (Outcome o : {Outcome::kHeld, Outcome::kSlipped, Outcome::kDropped, Outcome::kMissed, Outcome::kInvalidStart,
                    Outcome::kUnstable, Outcome::kNotRun})
    if (name == OutcomeName(o)) return o;
  return Outcome::kNotRun;
}

nlohmann::json ToJson(const ProtocolResult& r) {
  nlohmann::json j;
  j["protocol"] = r.protocol;
  j["outcome"] = OutcomeName(r.outcome);
  j["max_translation"] = r.max_translation;
  j["max_rotation"] = r.max_rotation;
  j["time_to_slip"] = r.time_to_slip;
  j["sim_time"] = r.sim_time;
  j["steps"] = r.steps;
  j["contact_count"] = r.contact_count;
  j["sample_period"] = r.sample_period;
  j["breaking_wrench"] = r.breaking_wrench;
  j["sub_outcomes"] = r.sub_outcomes;
  j["params"] = r.params.is_null() ? nlohmann::json::object() : r.params;
  j["detail"] = r.detail;
  if (r.protocol == "close") {
    j["closing_translation"] = r.closing_translation;
    j["closing_rotation"] = r.closing_rotation;
    j["start_overlap"] = r.start_overlap;
    j["start_overlap_pairs"] = r.start_overlap_pairs;
  }
  return j;
}

nlohmann::json ToJson(const TrialRecord& r) {
  nlohmann::json j;
  j["object"] = r.object;
  j["gripper"] = r.gripper;
  j["grasp_id"] = r.grasp_id;
  j["component"] = r.component;
  j["predicted_force_closure"] = r.predicted_force_closure;
  if (r.X_OG) j["X_OG"] = *r.X_OG;
  j["epsilon"] = r.epsilon;
  j["metrics"] = r.metrics.is_null() ? nlohmann::json::object() : r.metrics;
  j["protocols"] = nlohmann::json::array();
  for (const auto& p : r.protocols) j["protocols"].push_back(ToJson(p));
  j["empirical_epsilon"] = r.empirical_epsilon;
  j["held_all"] = r.held_all;
  j["sim_params"] = r.sim_params.is_null() ? nlohmann::json::object() : r.sim_params;
  j["states"] = nlohmann::json::array();
  for (const auto& st : r.states) j["states"].push_back(ToJson(st));
  j["snapshots"] = r.snapshots;
  j["snapshot_error"] = r.snapshot_error;
  j["error"] = r.error;
  j["wall_time"] = r.wall_time;
  if (r.presets.is_object() && !r.presets.empty()) j["presets"] = r.presets;
  if (r.perturb.is_object() && !r.perturb.empty()) j["perturb"] = r.perturb;
  if (r.dataset.is_object() && !r.dataset.empty()) j["dataset"] = r.dataset;
  if (!r.metrics_reason.empty()) j["metrics_reason"] = r.metrics_reason;
  return j;
}

ProtocolResult ProtocolResultFromJson(const nlohmann::json& j) {
  ProtocolResult r;
  r.protocol = j.value("protocol", "");
  r.outcome = ParseOutcome(j.value("outcome", "not-run"));
  r.max_translation = j.value("max_translation", 0.0);
  r.max_rotation = j.value("max_rotation", 0.0);
  r.time_to_slip = j.value("time_to_slip", -1.0);
  r.sim_time = j.value("sim_time", 0.0);
  r.steps = IntFieldOr(j, "steps", 0, 0);
  r.contact_count = IntArrayFieldOr(j, "contact_count");
  r.sample_period = j.value("sample_period", 0.0);
  r.breaking_wrench = j.value("breaking_wrench", std::vector<double>{});
  r.sub_outcomes = j.value("sub_outcomes", std::vector<std::string>{});
  r.params = j.value("params", nlohmann::json::object());
  r.detail = j.value("detail", "");
  r.closing_translation = j.value("closing_translation", -1.0);
  r.closing_rotation = j.value("closing_rotation", -1.0);
  r.start_overlap = j.value("start_overlap", 0.0);
  r.start_overlap_pairs = IntFieldOr(j, "start_overlap_pairs", 0, 0);
  return r;
}

TrialRecord TrialRecordFromJson(const nlohmann::json& j) {
  TrialRecord r;
  r.object = j.value("object", "");
  r.gripper = j.value("gripper", "");
  r.grasp_id = IntFieldOr(j, "grasp_id", 0);
  r.component = IntFieldOr(j, "component", -1, -1);
  r.predicted_force_closure = j.value("predicted_force_closure", false);
  if (j.contains("X_OG") && j.at("X_OG").is_array() && j.at("X_OG").size() == 7) {
    std::array<double, 7> x{};
    bool numbers = true;
    for (size_t i = 0; i < 7; ++i) {
      numbers = numbers && j.at("X_OG")[i].is_number();
      if (numbers) x[i] = j.at("X_OG")[i].get<double>();
    }
    if (numbers) r.X_OG = x;
  }
  r.epsilon = j.value("epsilon", 0.0);
  r.metrics = j.value("metrics", nlohmann::json::object());
  if (j.contains("protocols"))
    for (const auto& p : j["protocols"]) r.protocols.push_back(ProtocolResultFromJson(p));
  r.empirical_epsilon = j.value("empirical_epsilon", -1.0);
  r.held_all = j.value("held_all", false);
  r.sim_params = j.value("sim_params", nlohmann::json::object());
  if (j.contains("states"))
    for (const auto& st : j["states"]) r.states.push_back(SimStateFromJson(st));
  r.snapshots = j.value("snapshots", std::vector<std::string>{});
  r.snapshot_error = j.value("snapshot_error", "");
  r.error = j.value("error", "");
  r.wall_time = j.value("wall_time", 0.0);
  if (j.contains("presets") && j.at("presets").is_object()) r.presets = j.at("presets");
  if (j.contains("perturb") && j.at("perturb").is_object()) r.perturb = j.at("perturb");
  if (j.contains("dataset") && j.at("dataset").is_object()) r.dataset = j.at("dataset");
  if (j.contains("metrics_reason") && j.at("metrics_reason").is_string()) r.metrics_reason = j.at("metrics_reason").get<std::string>();
  return r;
}

}  // namespace graspcheck
