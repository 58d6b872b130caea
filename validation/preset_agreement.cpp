// Cross-protocol agreement between presets (issue 15): which grasps each preset holds, how often
// two presets agree beyond chance, and which metric predicts each preset best.
#include "validation/preset_agreement.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "planner/metrics.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double Raw(const std::vector<bool>& a, const std::vector<bool>& b) {
  if (a.empty()) return kNaN;
  int same = 0;
  for (size_t i = 0; i < a.size(); ++i) same += a[i] == b[i] ? 1 : 0;
  return static_cast<double>(same) / a.size();
}

std::string Fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string FmtInterval(const nlohmann::json& j, int digits = 2) {
  if (!j.is_object() || j.at("value").is_null()) return "-";
  std::string s = Fmt(j.at("value").get<double>(), digits);
  const auto& ci = j.at("ci95");
  if (!ci[0].is_null() && !ci[1].is_null())
    s += " [" + Fmt(ci[0].get<double>(), digits) + ", " + Fmt(ci[1].get<double>(), digits) + "]";
  return s;
}

}  // namespace

PresetVerdicts VerdictsOf(const TrialRecord& t, const std::vector<std::string>& metric_names) {
  PresetVerdicts v;
  v.object = t.object;
  v.gripper = t.gripper;
  v.empirical_epsilon = t.empirical_epsilon;
  if (t.presets.is_object())
    for (const auto& [name, p] : t.presets.items()) {
      const std::string verdict = p.is_object() ? p.value("verdict", "") : "";
      if (verdict == "held" || verdict == "failed") v.held[name] = verdict == "held";
    }
  for (const auto& m : metric_names) {
    double x;
    if (TrialMetric(t, m, &x)) v.metrics[m] = x;
  }
  return v;
}

double CohensKappa(const std::vector<bool>& a, const std::vector<bool>& b) {
  const size_t n = a.size();
  if (n == 0 || b.size() != n) return kNaN;
  double a1 = 0, b1 = 0, same = 0;
  for (size_t i = 0; i < n; ++i) {
    a1 += a[i];
    b1 += b[i];
    same += a[i] == b[i];
  }
  const double po = same / n, pa = a1 / n, pb = b1 / n;
  const double pe = pa * pb + (1 - pa) * (1 - pb);
  if (!(1 - pe > 1e-15)) return kNaN;
  return (po - pe) / (1 - pe);
}

nlohmann::json PairAgreement(const std::vector<bool>& a, const std::vector<bool>& b, const AgreementParams& params,
                             uint64_t seed) {
  const size_t n = std::min(a.size(), b.size());
  std::mt19937_64 rng(seed);
  std::vector<double> raw_r, kappa_r;
  std::vector<bool> ra(n), rb(n);
  for (int r = 0; r < params.bootstrap_samples && n > 0; ++r) {
    for (size_t k = 0; k < n; ++k) {
      const size_t s = UniformIndex(rng(), n);
      ra[k] = a[s];
      rb[k] = b[s];
    }
    raw_r.push_back(Raw(ra, rb));
    kappa_r.push_back(CohensKappa(ra, rb));
  }
  return {{"n", n},
          {"raw", ToJson(BootstrapInterval(Raw(a, b), raw_r, params.confidence))},
          {"kappa", ToJson(BootstrapInterval(CohensKappa(a, b), kappa_r, params.confidence))}};
}

nlohmann::json DatasetAgreement(const std::vector<TrialRecord>& trials, const AgreementParams& params, double threshold) {
  std::vector<bool> label, held;
  std::string name;
  for (const auto& t : trials) {
    if (!TrialCounts(t) || !t.dataset.is_object() || !t.dataset.contains("label") || !t.dataset["label"].is_number()) continue;
    if (name.empty() && t.dataset.contains("label_name") && t.dataset["label_name"].is_string())
      name = t.dataset["label_name"].get<std::string>();
    label.push_back(t.dataset["label"].get<double>() >= threshold);
    held.push_back(t.held_all);
  }
  if (label.empty()) return nlohmann::json::object();
  int c[2][2] = {{0, 0}, {0, 0}};  // [label][held]
  for (size_t k = 0; k < label.size(); ++k) ++c[label[k]][held[k]];
  nlohmann::json out = PairAgreement(label, held, params, params.seed + 104729ull);
  out["label_name"] = name;
  out["threshold"] = threshold;
  out["confusion"] = {{"label_success_held", c[1][1]}, {"label_success_failed", c[1][0]},
                      {"label_failure_held", c[0][1]}, {"label_failure_failed", c[0][0]}};
  return out;
}

nlohmann::json PresetAgreement(const std::vector<TrialRecord>& trials, const AgreementParams& params) {
  const std::vector<std::string> metric_names = MetricNames(trials);
  std::vector<PresetVerdicts> all;
  std::set<std::string> names_set;
  for (const auto& t : trials) {
    if (!t.error.empty()) continue;
    PresetVerdicts v = VerdictsOf(t, metric_names);
    for (const auto& [name, held] : v.held) names_set.insert(name);
    all.push_back(std::move(v));
  }
  if (names_set.empty()) return nlohmann::json::object();
  const std::vector<std::string> names(names_set.begin(), names_set.end());
  const size_t P = names.size();
  nlohmann::json out;
  out["presets"] = names;

  // Prevalence: share held, overall (bootstrap interval), per object and per gripper.
  nlohmann::json prevalence = nlohmann::json::object();
  for (size_t p = 0; p < P; ++p) {
    std::vector<bool> labels;
    std::map<std::string, std::pair<int, int>> per_object, per_gripper;  // held, n
    for (const auto& v : all) {
      auto it = v.held.find(names[p]);
      if (it == v.held.end()) continue;
      labels.push_back(it->second);
      per_object[v.object].first += it->second;
      ++per_object[v.object].second;
      per_gripper[v.gripper].first += it->second;
      ++per_gripper[v.gripper].second;
    }
    const int n = static_cast<int>(labels.size());
    const int held = static_cast<int>(std::count(labels.begin(), labels.end(), true));
    std::mt19937_64 rng(params.seed + 1000003ull * (p + 1));
    std::vector<double> reps;
    for (int r = 0; r < params.bootstrap_samples && n > 0; ++r) {
      int h = 0;
      for (int k = 0; k < n; ++k) h += labels[UniformIndex(rng(), n)];
      reps.push_back(static_cast<double>(h) / n);
    }
    const Interval share = BootstrapInterval(n ? static_cast<double>(held) / n : kNaN, reps, params.confidence);
    nlohmann::json po = nlohmann::json::object(), pg = nlohmann::json::object();
    for (const auto& [k, c] : per_object) po[k] = {{"n", c.second}, {"held", c.first}, {"share", double(c.first) / c.second}};
    for (const auto& [k, c] : per_gripper) pg[k] = {{"n", c.second}, {"held", c.first}, {"share", double(c.first) / c.second}};
    prevalence[names[p]] = {{"n", n}, {"held", held}, {"share", ToJson(share)}, {"per_object", po}, {"per_gripper", pg}};
  }
  out["prevalence"] = prevalence;

  // Pairwise raw agreement and Cohen's kappa on the trials both presets judged.
  nlohmann::json matrix = nlohmann::json::array();
  double kappa_min = kNaN, kappa_max = kNaN;
  for (size_t i = 0; i < P; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (size_t j = 0; j < P; ++j) {
      std::vector<bool> a, b;
      for (const auto& v : all) {
        auto ia = v.held.find(names[i]), ib = v.held.find(names[j]);
        if (ia == v.held.end() || ib == v.held.end()) continue;
        a.push_back(ia->second);
        b.push_back(ib->second);
      }
      // Symmetric and seeded by the unordered pair, so M[i][j] = M[j][i] bit for bit.
      const size_t lo = std::min(i, j), hi = std::max(i, j);
      nlohmann::json cell = PairAgreement(a, b, params, params.seed + 7919ull * (lo * P + hi + 1));
      const double kappa = CohensKappa(a, b);
      if (i < j && std::isfinite(kappa)) {
        kappa_min = std::isfinite(kappa_min) ? std::min(kappa_min, kappa) : kappa;
        kappa_max = std::isfinite(kappa_max) ? std::max(kappa_max, kappa) : kappa;
      }
      row.push_back(cell);
    }
    matrix.push_back(row);
  }
  out["agreement"] = matrix;
  out["kappa_range"] = {Num(kappa_min), Num(kappa_max)};

  // Every metric under every preset: the standard agreement analysis with the preset's label.
  nlohmann::json metrics = nlohmann::json::object(), winners = nlohmann::json::object();
  std::map<std::string, std::pair<double, std::string>> best;  // metric -> (auc, preset)
  std::set<std::string> winner_set;
  for (const auto& name : names) {
    std::vector<AgreementSample> samples;
    for (const auto& v : all) {
      auto it = v.held.find(name);
      if (it == v.held.end()) continue;
      AgreementSample s;
      s.group = v.object;
      s.metrics = v.metrics;
      s.held_all = it->second;
      s.empirical_epsilon = v.empirical_epsilon;
      samples.push_back(std::move(s));
    }
    const AgreementReport rep = ComputeAgreement(samples, metric_names, params);
    nlohmann::json pm = nlohmann::json::object();
    for (const MetricAgreement& m : rep.overall.metrics) {
      pm[m.metric] = {{"n", m.n}, {"held", m.held}, {"roc_auc", ToJson(m.roc_auc)}, {"spearman", ToJson(m.spearman)}};
      if (std::isfinite(m.roc_auc.value) && (!best.count(m.metric) || m.roc_auc.value > best[m.metric].first))
        best[m.metric] = {m.roc_auc.value, name};
    }
    metrics[name] = pm;
    winners[name] = {{"metric", rep.winner}, {"runner_up", rep.runner_up}, {"auc_margin", ToJson(rep.auc_margin)}};
    if (!rep.winner.empty()) winner_set.insert(rep.winner);
  }
  out["metrics"] = metrics;
  out["winner"] = winners;
  nlohmann::json best_preset = nlohmann::json::object();
  for (const auto& [m, b] : best) best_preset[m] = b.second;
  out["best_preset"] = best_preset;
  out["ranking_changes"] = winner_set.size() > 1;
  return out;
}

AgreementParams PresetAgreementParams(const Suite& suite) {
  AgreementParams p;
  p.bootstrap_samples = suite.bootstrap_samples;
  p.reliability_bins = suite.reliability_bins;
  p.seed = suite.seed;
  return p;
}

std::string PresetAgreementHtml(const nlohmann::json& a) {
  if (!a.is_object() || !a.contains("presets")) return "";
  const auto names = a.at("presets").get<std::vector<std::string>>();
  std::ostringstream h;
  h << "<h2 id=\"presets\">Protocol presets: agreement between the field's success rules <a class=\"top\" "
       "href=\"#contents\">&uarr;</a></h2>\n"
    << "<p>The same grasps judged by each preset's own rule (docs/protocols.md; every preset runs on Bullet, not on "
       "its original engine). Cells: raw agreement / Cohen's &kappa; with 95 % bootstrap intervals, on the trials "
       "both presets judged. &kappa; range: "
    << Fmt(a["kappa_range"][0].is_null() ? kNaN : a["kappa_range"][0].get<double>()) << " to "
    << Fmt(a["kappa_range"][1].is_null() ? kNaN : a["kappa_range"][1].get<double>()) << ".</p>\n<table><tr><th></th>";
  for (const auto& n : names) h << "<th>" << n << "</th>";
  h << "</tr>\n";
  for (size_t i = 0; i < names.size(); ++i) {
    h << "<tr><th>" << names[i] << "</th>";
    for (size_t j = 0; j < names.size(); ++j) {
      const auto& c = a["agreement"][i][j];
      h << "<td>" << FmtInterval(c["raw"]) << "<br>&kappa; " << FmtInterval(c["kappa"]) << "<br>n " << c["n"].get<int>()
        << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<h3>Prevalence (share held)</h3><table><tr><th>preset</th><th>n</th><th>held</th><th>share</th>"
       "<th>per gripper</th></tr>\n";
  for (const auto& n : names) {
    const auto& p = a["prevalence"][n];
    h << "<tr><td>" << n << "</td><td>" << p["n"].get<int>() << "</td><td>" << p["held"].get<int>() << "</td><td>"
      << FmtInterval(p["share"]) << "</td><td>";
    for (const auto& [g, c] : p["per_gripper"].items())
      h << g << " " << Fmt(c["share"].get<double>()) << " (" << c["n"].get<int>() << ") ";
    h << "</td></tr>\n";
  }
  h << "</table>\n<h3>ROC-AUC of each metric under each preset</h3><table><tr><th>metric</th>";
  for (const auto& n : names) h << "<th>" << n << "</th>";
  h << "<th>best preset</th></tr>\n";
  std::set<std::string> present;
  for (const auto& n : names)
    for (const auto& [m, v] : a["metrics"][n].items()) present.insert(m);
  std::vector<std::string> metric_names;  // the registry's order (planner/metrics.h), then any other
  for (const MetricInfo& m : Metrics())
    if (present.erase(m.name)) metric_names.push_back(m.name);
  metric_names.insert(metric_names.end(), present.begin(), present.end());
  for (const auto& m : metric_names) {
    h << "<tr><td>" << m << "</td>";
    for (const auto& n : names)
      h << "<td>" << (a["metrics"][n].contains(m) ? FmtInterval(a["metrics"][n][m]["roc_auc"]) : "-") << "</td>";
    h << "<td>" << a["best_preset"].value(m, "-") << "</td></tr>\n";
  }
  h << "<tr><td>best metric (margin)</td>";
  for (const auto& n : names)
    h << "<td>" << a["winner"][n].value("metric", "-") << " (" << FmtInterval(a["winner"][n]["auc_margin"]) << ")</td>";
  h << "<td>" << (a.value("ranking_changes", false) ? "the best metric changes between presets" : "same best metric")
    << "</td></tr>\n</table>\n";
  return h.str();
}

std::string DatasetAgreementHtml(const nlohmann::json& a) {
  if (!a.is_object() || !a.contains("confusion")) return "";
  const auto& c = a.at("confusion");
  const std::string label = a.value("label_name", "");
  const std::string name = label.empty() ? std::string("label") : label;
  std::ostringstream h;
  h << "<h2 id=\"dataset\">Dataset labels against graspcheck <a class=\"top\" href=\"#contents\">&uarr;</a></h2>\n"
    << "<p>The imported grasps' own label (<code>" << name << "</code> &ge; " << Fmt(a.value("threshold", 0.5))
    << " is the dataset's success; docs/datasets.md) against graspcheck's held in every protocol, on the "
    << a.value("n", 0) << " trials that count.</p>\n"
    << "<table><tr><th></th><th>held</th><th>failed</th></tr>\n"
    << "<tr><td>dataset: success</td><td>" << c.value("label_success_held", 0) << "</td><td>"
    << c.value("label_success_failed", 0) << "</td></tr>\n"
    << "<tr><td>dataset: failure</td><td>" << c.value("label_failure_held", 0) << "</td><td>"
    << c.value("label_failure_failed", 0) << "</td></tr></table>\n"
    << "<p>Raw agreement " << FmtInterval(a.value("raw", nlohmann::json())) << "; Cohen's &kappa; "
    << FmtInterval(a.value("kappa", nlohmann::json()))
    << " (95 % bootstrap intervals). &kappa; 0 is chance agreement, 1 perfect.</p>\n";
  return h.str();
}

}  // namespace graspcheck
