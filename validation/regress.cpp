#include "validation/regress.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "validation/report_html.h"
#include "validation/trial_verdict.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

std::string Stem(const std::string& g) { return fs::path(g).stem().string(); }

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool Drifted(double a, double b, double rel, double abs_tol) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) != std::isnan(b);
  return std::fabs(a - b) > abs_tol + rel * std::max(std::fabs(a), std::fabs(b));
}

using Key = std::tuple<std::string, std::string, int>;

std::string KeyName(const Key& k) {
  return std::get<0>(k) + "/" + std::get<1>(k) + "#" + std::to_string(std::get<2>(k));
}

}  // namespace

RegressReport CompareRuns(const RunResults& base, const RunResults& cur, const RegressTolerances& tol) {
  RegressReport rep;
  rep.suite_differs = ToJson(base.suite).dump() != ToJson(cur.suite).dump();
  std::map<Key, const TrialRecord*> b, c;
  for (const auto& t : base.trials) b[{t.object, Stem(t.gripper), t.grasp_id}] = &t;
  for (const auto& t : cur.trials) c[{t.object, Stem(t.gripper), t.grasp_id}] = &t;
  const std::vector<std::string> metrics = MetricNames(base.trials);

  for (const auto& [key, bt] : b) {
    auto it = c.find(key);
    if (it == c.end()) {
      rep.missing.push_back(KeyName(key));
      continue;
    }
    const TrialRecord* ct = it->second;
    ++rep.compared_trials;
    const auto& [obj, grip, gid] = key;
    const bool bc = TrialCounts(*bt), cc = TrialCounts(*ct);
    auto verdict = [](const TrialRecord& t, bool counts) {
      return !counts ? std::string(t.error.empty() ? "excluded" : "error") : t.held_all ? "held" : "failed";
    };
    if (verdict(*bt, bc) != verdict(*ct, cc))
      rep.flips.push_back({obj, grip, "all", gid, verdict(*bt, bc), verdict(*ct, cc)});
    for (const auto& bp : bt->protocols)
      for (const auto& cp : ct->protocols)
        if (bp.protocol == cp.protocol && bp.outcome != cp.outcome)
          rep.flips.push_back({obj, grip, bp.protocol, gid, OutcomeName(bp.outcome), OutcomeName(cp.outcome)});
    // Per preset (sim/preset.h): its verdict, where both runs ran the preset ("preset:NAME").
    if (bt->presets.is_object() && ct->presets.is_object())
      for (const auto& [name, bv] : bt->presets.items()) {
        if (!ct->presets.contains(name)) continue;
        const std::string b = bv.value("verdict", ""), c = ct->presets.at(name).value("verdict", "");
        if (b != c) rep.flips.push_back({obj, grip, "preset:" + name, gid, b, c});
      }
    if (bt->predicted_force_closure != ct->predicted_force_closure)
      rep.flips.push_back({obj, grip, "predicted_force_closure", gid, bt->predicted_force_closure ? "yes" : "no",
                           ct->predicted_force_closure ? "yes" : "no"});
    for (const auto& m : metrics) {
      double vb, vc;
      const bool hb = TrialMetric(*bt, m, &vb), hc = TrialMetric(*ct, m, &vc);
      if (hb && hc && Drifted(vb, vc, tol.metric_relative, tol.metric_absolute))
        rep.drifts.push_back({obj, grip, m, gid, vb, vc});
      else if (hb && !hc)
        rep.drifts.push_back({obj, grip, m, gid, vb, std::nan("")});
    }
    if ((bt->empirical_epsilon >= 0) != (ct->empirical_epsilon >= 0) ||
        (bt->empirical_epsilon >= 0 &&
         Drifted(bt->empirical_epsilon, ct->empirical_epsilon, tol.empirical_relative, tol.empirical_absolute)))
      rep.drifts.push_back({obj, grip, "empirical_epsilon", gid, bt->empirical_epsilon, ct->empirical_epsilon});
  }
  for (const auto& [key, ct] : c)
    if (!b.count(key)) rep.added.push_back(KeyName(key));

  // Units.
  std::map<std::string, const UnitResult*> cu;
  for (const auto& u : cur.units) cu[u.key] = &u;
  for (const auto& u : base.units) {
    auto it = cu.find(u.key);
    if (it == cu.end()) rep.missing.push_back("unit " + u.key);
    else if (u.ok && !it->second->ok)
      rep.newly_failed.push_back(u.key + " (" + it->second->error_code + ": " + it->second->error + ")");
  }

  // Success rate per object.
  std::map<std::string, RateChange> rates;
  for (const auto& t : base.trials)
    if (TrialCounts(t)) {
      auto& r = rates[t.object];
      r.object = t.object;
      ++r.baseline_n;
      r.baseline_held += t.held_all;
    }
  for (const auto& t : cur.trials)
    if (TrialCounts(t)) {
      auto& r = rates[t.object];
      r.object = t.object;
      ++r.current_n;
      r.current_held += t.held_all;
    }
  for (auto& [name, r] : rates) {
    r.p_value = FisherExactTwoSided(r.baseline_held, r.baseline_n - r.baseline_held, r.current_held,
                                    r.current_n - r.current_held);
    const double rb = r.baseline_n ? double(r.baseline_held) / r.baseline_n : 0;
    const double rc = r.current_n ? double(r.current_held) / r.current_n : 0;
    r.regression = rc < rb && r.p_value < tol.alpha;
    rep.rates.push_back(r);
  }

  // Timing.
  auto add_timing = [&](const std::string& what, double vb, double vc, bool higher_is_worse) {
    if (vb <= 0 || vc <= 0) return;
    TimingChange t{what, vb, vc, higher_is_worse ? vc / vb : vb / vc, false};
    t.flagged = t.ratio > tol.timing_ratio;
    rep.timing.push_back(t);
  };
  add_timing("wall seconds", base.timing.wall_seconds, cur.timing.wall_seconds, true);
  add_timing("planning seconds", base.timing.plan_seconds, cur.timing.plan_seconds, true);
  add_timing("simulation seconds", base.timing.sim_seconds, cur.timing.sim_seconds, true);
  add_timing("rendering seconds", base.timing.render_seconds, cur.timing.render_seconds, true);
  if (base.timing.wall_seconds > 0 && cur.timing.wall_seconds > 0)
    add_timing("trials/s", base.trials.size() / base.timing.wall_seconds, cur.trials.size() / cur.timing.wall_seconds,
               false);

  if (!rep.flips.empty()) rep.reasons.push_back(std::to_string(rep.flips.size()) + " verdict flip(s)");
  if (!rep.drifts.empty()) rep.reasons.push_back(std::to_string(rep.drifts.size()) + " metric drift(s) beyond tolerance");
  if (!rep.missing.empty()) rep.reasons.push_back(std::to_string(rep.missing.size()) + " grasp(s) or unit(s) missing");
  if (!rep.newly_failed.empty()) rep.reasons.push_back(std::to_string(rep.newly_failed.size()) + " unit(s) now failing");
  for (const auto& r : rep.rates)
    if (r.regression) rep.reasons.push_back("success rate of " + r.object + " fell (Fisher p = " + Num(r.p_value) + ")");
  if (tol.fail_on_timing)
    for (const auto& t : rep.timing)
      if (t.flagged) rep.reasons.push_back(t.what + " " + Num(t.ratio) + "x slower");
  rep.regression = !rep.reasons.empty();
  return rep;
}

std::string RegressMarkdown(const RegressReport& r, const std::string& bdir, const std::string& cdir) {
  std::ostringstream m;
  m << "# graspcheck regress\n\nBaseline `" << bdir << "`, current `" << cdir << "`: " << r.compared_trials
    << " grasps compared.\n\n";
  m << "**" << (r.regression ? "REGRESSION" : "No regression") << "**";
  for (size_t i = 0; i < r.reasons.size(); ++i) m << (i ? "; " : ": ") << r.reasons[i];
  m << "\n\n";
  if (r.suite_differs) m << "Note: the two runs used different suites.\n\n";
  if (!r.flips.empty()) {
    m << "## Verdict flips\n\n| object | gripper | grasp | protocol | baseline | current |\n|---|---|---|---|---|---|\n";
    for (const auto& f : r.flips)
      m << "| " << f.object << " | " << f.gripper << " | " << f.grasp_id << " | " << f.protocol << " | " << f.baseline
        << " | " << f.current << " |\n";
    m << "\n";
  }
  if (!r.drifts.empty()) {
    m << "## Metric drifts\n\n| object | gripper | grasp | metric | baseline | current |\n|---|---|---|---|---|---|\n";
    for (const auto& d : r.drifts)
      m << "| " << d.object << " | " << d.gripper << " | " << d.grasp_id << " | " << d.metric << " | " << Num(d.baseline)
        << " | " << Num(d.current) << " |\n";
    m << "\n";
  }
  if (!r.missing.empty()) {
    m << "## Missing\n\n";
    for (const auto& s : r.missing) m << "- " << s << "\n";
    m << "\n";
  }
  if (!r.newly_failed.empty()) {
    m << "## Units now failing\n\n";
    for (const auto& s : r.newly_failed) m << "- " << s << "\n";
    m << "\n";
  }
  m << "## Success rate per object\n\n| object | baseline | current | Fisher p | regression |\n|---|---|---|---|---|\n";
  for (const auto& x : r.rates)
    m << "| " << x.object << " | " << x.baseline_held << "/" << x.baseline_n << " | " << x.current_held << "/"
      << x.current_n << " | " << Num(x.p_value) << " | " << (x.regression ? "yes" : "no") << " |\n";
  m << "\n## Timing\n\n| what | baseline | current | ratio |\n|---|---|---|---|\n";
  for (const auto& t : r.timing)
    m << "| " << t.what << " | " << Num(t.baseline) << " | " << Num(t.current) << " | " << Num(t.ratio)
      << (t.flagged ? " (slower)" : "") << " |\n";
  if (!r.added.empty()) m << "\n" << r.added.size() << " grasp(s) are new in the current run.\n";
  return m.str();
}

std::string RegressHtml(const RegressReport& r, const std::string& bdir, const std::string& cdir) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><link rel=\"icon\" href=\"data:,\">"
       "<title>graspcheck regress</title><style>body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1000px}"
       "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 7px}th{background:#f0f0f0}"
       ".bad{color:#b00;font-weight:bold}.good{color:#070;font-weight:bold}</style></head><body>\n";
  h << "<h1>graspcheck regress</h1><p>Baseline <code>" << HtmlEscape(bdir) << "</code>, current <code>" << HtmlEscape(cdir)
    << "</code>: " << r.compared_trials << " grasps compared.</p>";
  h << "<p class=\"" << (r.regression ? "bad\">REGRESSION" : "good\">No regression");
  for (size_t i = 0; i < r.reasons.size(); ++i) h << (i ? "; " : ": ") << HtmlEscape(r.reasons[i]);
  h << "</p>\n";
  auto table = [&](const std::string& title, const std::vector<std::string>& head,
                   const std::vector<std::vector<std::string>>& rows) {
    if (rows.empty()) return;
    h << "<h2>" << HtmlEscape(title) << "</h2><table><tr>";
    for (const auto& c : head) h << "<th>" << HtmlEscape(c) << "</th>";
    h << "</tr>";
    for (const auto& row : rows) {
      h << "<tr>";
      for (const auto& c : row) h << "<td>" << HtmlEscape(c) << "</td>";
      h << "</tr>";
    }
    h << "</table>\n";
  };
  std::vector<std::vector<std::string>> rows;
  for (const auto& f : r.flips)
    rows.push_back({f.object, f.gripper, std::to_string(f.grasp_id), f.protocol, f.baseline, f.current});
  table("Verdict flips", {"object", "gripper", "grasp", "protocol", "baseline", "current"}, rows);
  rows.clear();
  for (const auto& d : r.drifts)
    rows.push_back({d.object, d.gripper, std::to_string(d.grasp_id), d.metric, Num(d.baseline), Num(d.current)});
  table("Metric drifts", {"object", "gripper", "grasp", "metric", "baseline", "current"}, rows);
  rows.clear();
  for (const auto& s : r.missing) rows.push_back({s});
  table("Missing", {"grasp or unit"}, rows);
  rows.clear();
  for (const auto& s : r.newly_failed) rows.push_back({s});
  table("Units now failing", {"unit"}, rows);
  rows.clear();
  for (const auto& x : r.rates)
    rows.push_back({x.object, std::to_string(x.baseline_held) + "/" + std::to_string(x.baseline_n),
                    std::to_string(x.current_held) + "/" + std::to_string(x.current_n), Num(x.p_value),
                    x.regression ? "yes" : "no"});
  table("Success rate per object", {"object", "baseline", "current", "Fisher p", "regression"}, rows);
  rows.clear();
  for (const auto& t : r.timing)
    rows.push_back({t.what, Num(t.baseline), Num(t.current), Num(t.ratio) + (t.flagged ? " (slower)" : "")});
  table("Timing", {"what", "baseline", "current", "ratio"}, rows);
  h << "</body></html>\n";
  return h.str();
}

}  // namespace graspcheck
