#include "validation/report_html.h"
#include "validation/preset_agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "validation/trial_verdict.h"
#include "planner/version.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

std::string Fmt(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string FmtG(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string FmtInterval(const Interval& i, int digits = 3) {
  std::string s = Fmt(i.value, digits);
  if (std::isfinite(i.lo) && std::isfinite(i.hi)) s += " [" + Fmt(i.lo, digits) + ", " + Fmt(i.hi, digits) + "]";
  return s;
}


bool Exists(const std::string& dir, const std::string& rel) {
  std::error_code ec;
  return !rel.empty() && fs::is_regular_file(fs::path(dir) / rel, ec);
}

// A plot frame: maps data to SVG pixels and draws axes with ticks.
struct Plot {
  double x0, x1, y0, y1;
  int w = 360, h = 280, left = 52, right = 12, top = 14, bottom = 42;
  bool x_ticks = true;
  double X(double x) const { return left + (x - x0) / (x1 - x0) * (w - left - right); }
  double Y(double y) const { return h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom); }
  std::string Open(const std::string& title, const std::string& xlabel, const std::string& ylabel) const {
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w
      << " " << h << "\" role=\"img\" aria-label=\"" << HtmlEscape(title) << "\">";
    s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << (w - left - right) << "\" height=\""
      << (h - top - bottom) << "\" fill=\"#fafafa\" stroke=\"#999\"/>";
    for (int k = 0; k <= 4; ++k) {
      const double fx = x0 + (x1 - x0) * k / 4, fy = y0 + (y1 - y0) * k / 4;
      if (x_ticks)
        s << "<text x=\"" << Fmt(X(fx), 1) << "\" y=\"" << (h - bottom + 14) << "\" font-size=\"10\" text-anchor=\"middle\">"
          << FmtG(fx) << "</text>";
      s << "<text x=\"" << (left - 4) << "\" y=\"" << Fmt(Y(fy) + 3, 1) << "\" font-size=\"10\" text-anchor=\"end\">"
        << FmtG(fy) << "</text>";
      s << "<line x1=\"" << left << "\" x2=\"" << (w - right) << "\" y1=\"" << Fmt(Y(fy), 1) << "\" y2=\""
        << Fmt(Y(fy), 1) << "\" stroke=\"#e4e4e4\"/>";
    }
    s << "<text x=\"" << (left + (w - left - right) / 2) << "\" y=\"" << (h - 8)
      << "\" font-size=\"11\" text-anchor=\"middle\">" << HtmlEscape(xlabel) << "</text>";
    s << "<text transform=\"translate(13," << (top + (h - top - bottom) / 2)
      << ") rotate(-90)\" font-size=\"11\" text-anchor=\"middle\">" << HtmlEscape(ylabel) << "</text>";
    return s.str();
  }
};

std::string RocSvg(const AgreementGroup& g) {
  Plot p{0, 1, 0, 1};
  std::ostringstream s;
  s << p.Open("ROC curves", "false positive rate", "true positive rate (held in all protocols)");
  s << "<line x1=\"" << p.X(0) << "\" y1=\"" << p.Y(0) << "\" x2=\"" << p.X(1) << "\" y2=\"" << p.Y(1)
    << "\" stroke=\"#bbb\" stroke-dasharray=\"4 3\"/>";
  int k = 0;
  for (const auto& m : g.metrics) {
    const char* color = kPalette[k % 8];
    if (m.roc.size() >= 2) {
      s << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.8\" points=\"";
      for (const auto& pt : m.roc) s << Fmt(p.X(pt.fpr), 1) << "," << Fmt(p.Y(pt.tpr), 1) << " ";
      s << "\"/>";
    }
    s << "<rect x=\"" << (p.X(0.52)) << "\" y=\"" << (p.Y(0.36) + 13 * k - 7) << "\" width=\"10\" height=\"3\" fill=\""
      << color << "\"/><text x=\"" << (p.X(0.52) + 14) << "\" y=\"" << (p.Y(0.36) + 13 * k) << "\" font-size=\"10\">"
      << HtmlEscape(m.metric) << " " << Fmt(m.roc_auc.value) << "</text>";
    ++k;
  }
  s << "</svg>";
  return s.str();
}

std::string ScatterSvg(const RunResults& r) {
  std::vector<std::pair<double, double>> pts;
  std::vector<bool> held;
  double xmax = 0, ymax = 0;
  for (const auto& t : r.trials) {
    double eps;
    if (!TrialCounts(t) || t.empirical_epsilon < 0 || !TrialMetric(t, "epsilon", &eps) || !std::isfinite(eps)) continue;
    pts.push_back({eps, t.empirical_epsilon});
    held.push_back(t.held_all);
    xmax = std::max(xmax, eps);
    ymax = std::max(ymax, t.empirical_epsilon);
  }
  if (pts.empty()) return "<p class=\"note\">No trial ran the wrench protocol, so there is no empirical &epsilon;.</p>";
  Plot p{0, xmax > 0 ? xmax * 1.05 : 1, 0, ymax > 0 ? ymax * 1.05 : 1};
  std::ostringstream s;
  s << p.Open("epsilon against empirical epsilon", "analytic \xCE\xB5 (Ferrari-Canny L1)", "empirical \xCE\xB5 (wrench protocol)");
  for (size_t i = 0; i < pts.size(); ++i)
    s << "<circle cx=\"" << Fmt(p.X(pts[i].first), 1) << "\" cy=\"" << Fmt(p.Y(pts[i].second), 1)
      << "\" r=\"3\" fill=\"" << (held[i] ? "#2ca02c" : "#d62728") << "\" fill-opacity=\"0.7\"/>";
  s << "<text x=\"" << (p.left + 6) << "\" y=\"" << (p.top + 12) << "\" font-size=\"10\" fill=\"#2ca02c\">held all</text>";
  s << "<text x=\"" << (p.left + 56) << "\" y=\"" << (p.top + 12) << "\" font-size=\"10\" fill=\"#d62728\">failed</text>";
  s << "</svg>";
  return s.str();
}

std::string ReliabilitySvg(const MetricAgreement& m) {
  if (m.reliability.empty()) return "<p class=\"note\">No trials.</p>";
  Plot p{0, double(m.reliability.size()), 0, 1};
  p.x_ticks = false;
  std::ostringstream s;
  s << p.Open("success rate by " + m.metric + " bin", m.metric + " range of each bin (equal counts)", "held in all protocols");
  for (size_t b = 0; b < m.reliability.size(); ++b) {
    const auto& rb = m.reliability[b];
    const double rate = std::isfinite(rb.success_rate.value) ? rb.success_rate.value : 0;
    const double xa = p.X(b + 0.15), xb = p.X(b + 0.85);
    s << "<rect x=\"" << Fmt(xa, 1) << "\" y=\"" << Fmt(p.Y(rate), 1) << "\" width=\"" << Fmt(xb - xa, 1)
      << "\" height=\"" << Fmt(p.Y(0) - p.Y(rate), 1) << "\" fill=\"#1f77b4\" fill-opacity=\"0.75\"/>";
    if (std::isfinite(rb.success_rate.lo) && std::isfinite(rb.success_rate.hi)) {
      const double xm = p.X(b + 0.5);
      s << "<line x1=\"" << Fmt(xm, 1) << "\" x2=\"" << Fmt(xm, 1) << "\" y1=\"" << Fmt(p.Y(rb.success_rate.lo), 1)
        << "\" y2=\"" << Fmt(p.Y(rb.success_rate.hi), 1) << "\" stroke=\"#333\" stroke-width=\"1.5\"/>";
    }
    s << "<text x=\"" << Fmt(p.X(b + 0.5), 1) << "\" y=\"" << Fmt(std::max(p.Y(rate) - 4, double(p.top + 10)), 1)
      << "\" font-size=\"9\" text-anchor=\"middle\">n=" << rb.n << "</text>";
    s << "<text x=\"" << Fmt(p.X(b + 0.5), 1) << "\" y=\"" << (p.h - p.bottom + 12)
      << "\" font-size=\"8\" text-anchor=\"middle\">" << FmtG(rb.metric_lo) << "</text>";
    s << "<text x=\"" << Fmt(p.X(b + 0.5), 1) << "\" y=\"" << (p.h - p.bottom + 21)
      << "\" font-size=\"8\" text-anchor=\"middle\">&#8211;" << FmtG(rb.metric_hi) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

std::string MetricTable(const AgreementGroup& g) {
  std::ostringstream s;
  s << "<table><tr><th>metric</th><th>n</th><th>ROC-AUC [95% CI]</th><th>Spearman vs empirical &epsilon; [95% CI]</th>"
       "<th>threshold</th><th>pred+ held</th><th>pred+ failed</th><th>pred&minus; held</th><th>pred&minus; failed</th>"
       "<th>accuracy [95% CI]</th></tr>";
  for (const auto& m : g.metrics) {
    s << "<tr><td>" << HtmlEscape(m.metric) << "</td><td>" << m.n << "</td><td>" << FmtInterval(m.roc_auc) << "</td><td>"
      << FmtInterval(m.spearman) << " (n=" << m.spearman_n << ")</td><td>" << FmtG(m.table.threshold) << "</td><td>"
      << m.table.predicted_held << "</td><td>" << m.table.predicted_not_held << "</td><td>" << m.table.rejected_held
      << "</td><td>" << m.table.rejected_not_held << "</td><td>" << FmtInterval(m.table.accuracy) << "</td></tr>";
  }
  s << "</table>";
  return s.str();
}

}  // namespace

std::string HtmlEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReportHtml(const RunResults& r, const AgreementReport& a, const std::string& dir) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
       "<link rel=\"icon\" href=\"data:,\">"
    << "<title>graspcheck: " << HtmlEscape(r.suite.name) << "</title><style>"
    << "body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;color:#222;padding:0 1em}"
       "table{border-collapse:collapse;margin:.6em 0;font-size:13px}td,th{border:1px solid #ccc;padding:3px 7px;"
       "text-align:right}th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}"
       ".verdict{font-size:1.15em;background:#eef6ee;border-left:5px solid #2ca02c;padding:.6em 1em}"
       ".fail{color:#b00}.note{color:#666;font-size:13px}.plots{display:flex;flex-wrap:wrap;gap:14px}"
       "figure{margin:0}figcaption{font-size:12px;color:#555}img.snap{width:160px;border:1px solid #ccc}"
       "img.fig{max-width:380px;border:1px solid #ccc}details{margin:.4em 0}"
    << "</style></head><body>\n";
  h << "<h1>graspcheck report: " << HtmlEscape(r.suite.name) << "</h1>\n";
  int counted = 0, held = 0, excluded = 0, failed_units = 0;
  for (const auto& t : r.trials) {
    if (TrialCounts(t)) {
      ++counted;
      held += t.held_all;
    } else {
      ++excluded;
    }
  }
  for (const auto& u : r.units) failed_units += u.ok ? 0 : 1;
  h << "<p>" << r.units.size() << " object &times; gripper units (" << failed_units << " failed), " << r.trials.size()
    << " trials: " << counted << " counted, " << held << " held in every protocol (" << r.suite.protocols.size()
    << " protocols: " << HtmlEscape([&] {
         std::string s;
         for (const auto& p : r.suite.protocols) s += (s.empty() ? "" : ", ") + p;
         return s;
       }()) << "), " << excluded << " excluded (unstable, invalid start or crashed).</p>\n";

  // The headline.
  h << "<div class=\"verdict\">";
  if (!a.winner.empty()) {
    const MetricAgreement* w = nullptr;
    for (const auto& m : a.overall.metrics)
      if (m.metric == a.winner) w = &m;
    h << "<b>" << HtmlEscape(a.winner) << "</b> predicts \"held in all protocols\" best on this suite: ROC-AUC "
      << FmtInterval(w->roc_auc) << ".";
    if (!a.runner_up.empty()) {
      h << " It beats <b>" << HtmlEscape(a.runner_up) << "</b> by " << FmtInterval(a.auc_margin)
        << " (paired bootstrap, 95% CI)";
      if (std::isfinite(a.auc_margin.lo))
        h << (a.auc_margin.lo > 0 ? ": the lead is significant." : ": the interval includes 0, so the lead is not significant.");
      else
        h << ".";
    }
    h << " 0.5 is chance; one DexGraspBench run gave &epsilon; 0.556.";
  } else {
    h << "No metric could be scored: the counted trials do not include both grasps that held and grasps that failed.";
  }
  h << "</div>\n";

  const auto& fc = a.force_closure;
  h << "<h2>Force closure predicted vs simulated</h2><table><tr><th></th><th>held in all protocols</th><th>failed</th></tr>"
    << "<tr><td>predicted force closure</td><td>" << fc.predicted_held << "</td><td>" << fc.predicted_not_held
    << "</td></tr><tr><td>not force closure</td><td>" << fc.rejected_held << "</td><td>" << fc.rejected_not_held
    << "</td></tr></table><p>accuracy " << FmtInterval(fc.accuracy) << "; P(held | force closure) "
    << FmtInterval(fc.precision) << "; P(failed | not force closure) " << FmtInterval(fc.negative_predictive) << ".</p>\n";

  h << "<h2>Metric agreement (all objects)</h2>" << MetricTable(a.overall);
  h << "<p class=\"note\">Intervals: " << r.suite.bootstrap_samples
    << " seeded bootstrap resamples of the trials, percentile 95%. Thresholds: &gt; 0 for epsilon, epsilon_inf "
       "and volume (force closure); the median for the other metrics.</p>\n";
  h << "<div class=\"plots\"><figure>" << RocSvg(a.overall) << "<figcaption>ROC curves against held in all protocols"
    << "</figcaption></figure><figure>" << ScatterSvg(r) << "<figcaption>analytic &epsilon; against empirical &epsilon;"
    << "</figcaption></figure>";
  for (const auto& m : a.overall.metrics)
    if (m.metric == "epsilon")
      h << "<figure>" << ReliabilitySvg(m) << "<figcaption>success rate by &epsilon; bin, 95% bootstrap bars</figcaption></figure>";
  h << "</div>\n";

  h << PresetAgreementHtml(PresetAgreement(r.trials, PresetAgreementParams(r.suite)));

  // Per object.
  h << "<h2>Per object</h2>\n";
  std::map<std::string, const AgreementGroup*> groups;
  for (const auto& g : a.per_object) groups[g.group] = &g;
  std::vector<std::string> objects;
  for (const auto& u : r.units)
    if (std::find(objects.begin(), objects.end(), u.object) == objects.end()) objects.push_back(u.object);
  for (const auto& obj : objects) {
    h << "<h3>" << HtmlEscape(obj) << "</h3>\n<table><tr><th>gripper</th><th>status</th><th>trials</th><th>held all</th>"
         "<th>force closure predicted</th>";
    for (const auto& p : r.suite.protocols) h << "<th>" << HtmlEscape(p) << " held</th>";
    h << "<th>plan s</th><th>sim s</th></tr>";
    for (const auto& u : r.units) {
      if (u.object != obj) continue;
      int n = 0, hh = 0, fcn = 0;
      std::map<std::string, int> proto_held;
      for (const auto& t : r.trials) {
        if (t.object != u.object || GripperStem(t.gripper) != GripperStem(u.gripper)) continue;
        ++n;
        hh += TrialCounts(t) && t.held_all;
        fcn += t.predicted_force_closure;
        for (const auto& p : t.protocols) proto_held[p.protocol] += p.outcome == Outcome::kHeld;
      }
      h << "<tr><td>" << HtmlEscape(GripperStem(u.gripper)) << "</td><td"
        << (u.ok ? ">ok" : " class=\"fail\">" + HtmlEscape(u.error_code + ": " + u.error)) << "</td><td>" << n
        << "</td><td>" << hh << "</td><td>" << fcn << "</td>";
      for (const auto& p : r.suite.protocols) h << "<td>" << proto_held[p] << "</td>";
      h << "<td>" << Fmt(u.plan_seconds, 2) << "</td><td>" << Fmt(u.sim_seconds, 2) << "</td></tr>";
    }
    h << "</table>\n";
    if (groups.count(obj)) h << MetricTable(*groups[obj]);
    // Figures and contact sheets that exist.
    std::ostringstream imgs;
    for (const auto& u : r.units) {
      if (u.object != obj) continue;
      for (const auto& f : u.figures)
        if (Exists(dir, f))
          imgs << "<figure><img class=\"fig\" src=\"" << HtmlEscape(f) << "\" alt=\"" << HtmlEscape(fs::path(f).stem().string())
               << "\"><figcaption>" << HtmlEscape(GripperStem(u.gripper) + ": " + fs::path(f).stem().string())
               << "</figcaption></figure>";
      if (Exists(dir, u.contact_sheet))
        imgs << "<figure><img class=\"fig\" src=\"" << HtmlEscape(u.contact_sheet) << "\" alt=\"contact sheet\"><figcaption>"
             << HtmlEscape(GripperStem(u.gripper)) << ": contact sheet, ordered by predicted &epsilon;</figcaption></figure>";
    }
    if (!imgs.str().empty()) h << "<div class=\"plots\">" << imgs.str() << "</div>\n";
    std::ostringstream snaps;
    int snap_count = 0;
    for (const auto& t : r.trials) {
      if (t.object != obj) continue;
      for (const auto& sp : t.snapshots)
        if (Exists(dir, sp)) {
          ++snap_count;
          snaps << "<img class=\"snap\" loading=\"lazy\" src=\"" << HtmlEscape(sp) << "\" alt=\""
                << HtmlEscape(GripperStem(t.gripper) + " grasp " + std::to_string(t.grasp_id)) << "\" title=\""
                << HtmlEscape(GripperStem(t.gripper) + " grasp " + std::to_string(t.grasp_id) + ", eps " + FmtG(t.epsilon) +
                              (t.held_all ? ", held" : ", failed"))
                << "\">";
        }
    }
    if (snap_count)
      h << "<details><summary>" << snap_count << " snapshots</summary>" << snaps.str() << "</details>\n";
  }

  // Throughput and reproduction.
  const RunTiming& tm = r.timing;
  const double busy = tm.plan_seconds + tm.sim_seconds + tm.render_seconds;
  h << "<h2>Throughput</h2><p>" << Fmt(tm.wall_seconds, 1) << " s end to end with " << tm.jobs << " job(s): "
    << Fmt(tm.wall_seconds > 0 ? r.trials.size() / tm.wall_seconds : 0, 2) << " trials/s. Time shares: planning "
    << Fmt(busy > 0 ? 100 * tm.plan_seconds / busy : 0, 1) << " %, simulation "
    << Fmt(busy > 0 ? 100 * tm.sim_seconds / busy : 0, 1) << " %, rendering "
    << Fmt(busy > 0 ? 100 * tm.render_seconds / busy : 0, 1) << " %.</p>\n";
  h << "<h2>Reproduce</h2><p>graspcheck " << Version() << ", suite seed " << r.suite.seed
    << ". summary.json records the suite, parameters and input hashes; trials.csv holds every trial.</p>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace graspcheck
