#include "planner/quality_input.h"

#include <cmath>
#include <string>

#include "planner/metrics.h"
#include "planner/settings.h"

namespace graspcheck {
namespace {

// Reads a finite number; `what` names the field in the error.
Expected<double> Number(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) return MakeError(ErrorCode::kInvalidArgument, what + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) return MakeError(ErrorCode::kNonFiniteValue, what + " is not finite");
  return v;
}

Expected<Eigen::Vector3d> Vector3(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) return MakeError(ErrorCode::kInvalidArgument, what + " must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    Expected<double> x = Number(j[i], what + "[" + std::to_string(i) + "]");
    if (!x) return x.error();
    v(i) = *x;
  }
  return v;
}

}  // namespace

Expected<QualityInput> QualityInputFromJson(const nlohmann::json& j) {
  auto missing = [](const std::string& f) { return MakeError(ErrorCode::kInvalidArgument, "missing field \"" + f + "\""); };
  if (!j.is_object()) return MakeError(ErrorCode::kInvalidArgument, "top level must be a JSON object");
  for (const char* f : {"mu", "com", "rho", "contacts"})
    if (!j.contains(f)) return missing(f);
  QualityInput in;
  in.params.model = *ParseContactModel(settings::kContactModel.default_value);
  Expected<double> mu = Number(j["mu"], "mu");
  if (!mu) return mu.error();
  in.params.mu = *mu;
  Expected<double> rho = Number(j["rho"], "rho");
  if (!rho) return rho.error();
  in.params.rho = *rho;
  Expected<Eigen::Vector3d> com = Vector3(j["com"], "com");
  if (!com) return com.error();
  in.params.p_OScm_O = *com;
  if (j.contains("edges")) {
    if (!j["edges"].is_number_integer()) return MakeError(ErrorCode::kInvalidArgument, "edges must be an integer");
    in.params.edges = j["edges"].get<int>();
  }
  if (j.contains("model")) {
    if (!j["model"].is_string()) return MakeError(ErrorCode::kInvalidArgument, "model must be a string");
    Expected<ContactModel> model = ParseContactModel(j["model"].get<std::string>());
    if (!model) return model.error();
    in.params.model = *model;
  }
  if (j.contains("torsional")) {
    Expected<double> t = Number(j["torsional"], "torsional");
    if (!t) return t.error();
    in.params.torsional_coefficient = *t;
  }
  const nlohmann::json& cs = j["contacts"];
  if (!cs.is_array() || cs.empty()) return MakeError(ErrorCode::kInvalidArgument, "contacts must be a non-empty array");
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string which = "contacts[" + std::to_string(i) + "]";
    const nlohmann::json& c = cs[i];
    if (!c.is_object()) return MakeError(ErrorCode::kInvalidArgument, which + " must be an object");
    if (!c.contains("position")) return missing(which + ".position");
    if (!c.contains("normal")) return missing(which + ".normal");
    Contact contact;
    Expected<Eigen::Vector3d> p = Vector3(c["position"], which + ".position");
    if (!p) return p.error();
    Expected<Eigen::Vector3d> n = Vector3(c["normal"], which + ".normal");
    if (!n) return n.error();
    contact.p_OC_O = *p;
    contact.nhat_C_O = *n;
    contact.finger = static_cast<int>(i);
    if (c.contains("finger")) {
      if (!c["finger"].is_number_integer()) return MakeError(ErrorCode::kInvalidArgument, which + ".finger must be an integer");
      contact.finger = c["finger"].get<int>();
    }
    if (c.contains("weight")) {
      Expected<double> w = Number(c["weight"], which + ".weight");
      if (!w) return w.error();
      contact.weight = *w;
    }
    in.contacts.push_back(contact);
  }
  return in;
}

nlohmann::ordered_json QualityReportJson(const QualityInput& in, const GraspQuality& q) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::ordered_json{v.x(), v.y(), v.z()}; };
  nlohmann::ordered_json out;
  const QualityParams& p = in.params;
  out["force_closure"] = q.force_closure;
  // Every metric; null where it was not computed (switched off, or it needs the mesh the
  // contacts lie on, which is not part of this input).
  for (const MetricInfo& m : Metrics()) {
    // The volume and epsilon_inf also only within their limits (kMaxVolumeWrenches,
    // kMaxEpsilonInfGroups: volume_computed, epsilon_inf_computed).
    const bool within = m.id == Metric::kVolume ? q.volume_computed : m.id == Metric::kEpsilonInf ? q.epsilon_inf_computed : true;
    const bool computed = !m.needs_mesh && (!m.enabled || p.*m.enabled) && within;
    out[m.name] = computed ? nlohmann::ordered_json(q.*m.value) : nlohmann::ordered_json(nullptr);
  }
  out["wrench_count"] = q.wrench_count;
  out["epsilon_method"] = p.use_reference_epsilon ? "qhull" : "fast";
  out["parameters"] = {{"mu", p.mu},
                       {"edges", p.edges},
                       {"model", ContactModelName(p.model)},
                       {"torsional", p.torsional_coefficient},
                       {"rho", p.rho},
                       {"com", vec(p.p_OScm_O)}};
  out["contacts"] = in.contacts.size();
  out["conventions"] = "docs/metrics.md";
  return out;
}

}  // namespace graspcheck
