#include "validation/perturb_labels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "planner/strings.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {

// "0.62 [0.41, 0.80]" from ToJson(Interval) ({"value", "ci95"}); "-" when undefined.
std::string Cell(const nlohmann::json& i) {
  auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  const double v = num(i.value("value", nlohmann::json())), lo = num(i["ci95"][0]), hi = num(i["ci95"][1]);
  char buf[96];
  if (!std::isfinite(v)) return "-";
  if (std::isfinite(lo) && std::isfinite(hi)) std::snprintf(buf, sizeof buf, "%.2f [%.2f, %.2f]", v, lo, hi);
  else std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

nlohmann::json SoftLabelAnalysis(const std::vector<TrialRecord>& trials, const AgreementParams& params) {
  std::vector<const TrialRecord*> labelled;
  for (const auto& t : trials)
    if (t.error.empty() && t.perturb.is_object() && t.perturb.contains("p_held")) labelled.push_back(&t);
  if (labelled.empty()) return nlohmann::json::object();
  std::vector<TrialRecord> with_labels;
  for (const TrialRecord* t : labelled) with_labels.push_back(*t);
  const std::vector<std::string> metric_names = MetricNames(with_labels);
  std::vector<std::string> labels = {"standard"};
  for (const auto& [name, v] : labelled.front()->perturb["p_held"].items())
    if (name != "standard") labels.push_back(name);
  nlohmann::json out;
  out["params"] = labelled.front()->perturb.value("params", nlohmann::json::object());
  out["labels"] = labels;
  nlohmann::json grasps = nlohmann::json::array();
  for (const TrialRecord* t : labelled)
    grasps.push_back({{"object", t->object}, {"gripper", t->gripper}, {"grasp_id", t->grasp_id}, {"p_held", t->perturb["p_held"]}});
  out["grasps"] = grasps;
  for (const std::string& label : labels) {
    std::vector<std::map<std::string, double>> metrics;
    std::vector<double> p;
    for (const TrialRecord* t : labelled) {
      const nlohmann::json& ph = t->perturb["p_held"];
      if (!ph.contains(label) || ph[label].value("n", 0) <= 0) continue;
      std::map<std::string, double> m;
      for (const std::string& name : metric_names)
        if (double v = 0; TrialMetric(*t, name, &v)) m[name] = v;
      metrics.push_back(std::move(m));
      p.push_back(ph[label]["p"].get<double>());
    }
    double mean = 0;
    for (double v : p) mean += v;
    mean /= std::max<size_t>(1, p.size());
    out["p_held"][label] = {{"grasps", static_cast<int>(p.size())}, {"mean", p.empty() ? nlohmann::json(nullptr) : nlohmann::json(mean)}};
    nlohmann::json per_metric = nlohmann::json::array();
    for (const auto& a : ComputeSoftLabelAgreement(metrics, p, metric_names, params, label)) per_metric.push_back(ToJson(a));
    out["metrics"][label] = per_metric;
  }
  return out;
}

std::string SoftLabelHtml(const nlohmann::json& a) {
  if (!a.is_object() || !a.contains("labels")) return "";
  const nlohmann::json& pp = a["params"];
  std::ostringstream h;
  h << "<h2 id=\"soft-labels\">Soft labels: P(held) under perturbation <a class=\"top\" href=\"#contents\">&uarr;</a></h2>\n"
    << "<p>Each grasp was simulated once as planned and " << pp.value("samples", 0)
    << " times more under seeded perturbations (docs/protocols.md, \"Soft labels\"): palm position &sigma; "
    << pp.value("sigma_translation", 0.0) * 1e3 << " mm and rotation &sigma; " << pp.value("sigma_rotation", 0.0) * 180 / M_PI
    << " deg per axis, friction &sigma; " << pp.value("sigma_friction", 0.0) * 100 << " % of &mu;, mass &sigma; "
    << pp.value("sigma_mass", 0.0) * 100 << " %, centre of mass &sigma; " << pp.value("sigma_com", 0.0) * 1e3
    << " mm per axis. P(held) is the share of the judged samples that held (each grasp's Wilson 95 % interval is in "
       "summary.json and its trial record); <i>standard</i> is held in every standard protocol the trial ran. "
       "Spearman of each metric against P(held) and the mean P(held) in equal-count bins of the metric (the "
       "reliability curve), with 95 % bootstrap intervals over the grasps.</p>\n";
  const auto labels = a["labels"].get<std::vector<std::string>>();
  std::vector<std::string> metric_names;
  for (const auto& m : a["metrics"][labels.front()]) metric_names.push_back(m["metric"].get<std::string>());
  h << "<h3>Spearman of each metric against P(held)</h3>\n<table><tr><th>label</th><th>grasps</th><th>mean P(held)</th>";
  for (const auto& m : metric_names) h << "<th>" << MarkupEscape(m) << "</th>";
  h << "</tr>\n";
  for (const auto& label : labels) {
    const auto& ph = a["p_held"][label];
    char mean[32] = "-";
    if (ph["mean"].is_number()) std::snprintf(mean, sizeof mean, "%.2f", ph["mean"].get<double>());
    h << "<tr><td>" << MarkupEscape(label) << "</td><td>" << ph["grasps"].get<int>() << "</td><td>" << mean << "</td>";
    for (const auto& m : a["metrics"][label]) h << "<td>" << Cell(m["spearman_p_held"]) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n<h3>Reliability: mean P(held) in equal-count bins of each metric</h3>\n";
  for (const auto& label : labels) {
    h << "<h4>" << MarkupEscape(label) << "</h4><table><tr><th>metric</th><th colspan=\"8\">bins: metric range (n): mean "
                                           "P(held) [95 %]</th></tr>\n";
    for (const auto& m : a["metrics"][label]) {
      h << "<tr><td>" << MarkupEscape(m["metric"].get<std::string>()) << "</td>";
      for (const auto& b : m["reliability"]) {
        char range[96];
        std::snprintf(range, sizeof range, "%.3g&ndash;%.3g (%d)", b["metric_lo"].is_number() ? b["metric_lo"].get<double>() : NAN,
                      b["metric_hi"].is_number() ? b["metric_hi"].get<double>() : NAN, b["n"].get<int>());
        h << "<td>" << range << "<br>" << Cell(b["mean_p_held"]) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  return h.str();
}

}  // namespace graspcheck
