#include "validation/report_html.h"
#include "validation/perturb_labels.h"
#include "validation/preset_agreement.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "validation/report_plots.h"
#include "validation/trial_verdict.h"
#include "planner/metrics.h"
#include "planner/strings.h"
#include "planner/version.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

// "epsilon, epsilon_inf and volume": the metrics whose 2x2 table splits at > 0.
std::string PositiveMetricsText() {
  std::vector<std::string> names;
  for (const MetricInfo& m : Metrics())
    if (m.threshold == MetricThreshold::kPositive) names.push_back(m.name);
  std::string text;
  for (size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return text;
}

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

std::string MetricTable(const AgreementGroup& g) {
  std::ostringstream s;
  s << "<table><tr><th>metric</th><th>n</th><th>ROC-AUC [95% CI]</th><th>Spearman vs empirical &epsilon; [95% CI]</th>"
       "<th>threshold</th><th>pred+ held</th><th>pred+ failed</th><th>pred&minus; held</th><th>pred&minus; failed</th>"
       "<th>accuracy [95% CI]</th></tr>";
  for (const auto& m : g.metrics) {
    s << "<tr><td>" << HtmlEscape(m.metric) << "</td><td>" << m.n << "</td><td>" << FmtInterval(m.roc_auc) << "</td><td>"
      << FmtInterval(m.spearman) << " (n=" << m.spearman_n << ")</td><td>" << FmtG(m.table.threshold) << "</td><td>"
      << m.table.predicted_held << "</td><td>" << m.table.predicted_not_held << "</td><td>" << m.table.rejected_held
      << "</td><td>" << m.table.rejected_not_held << "</td>";
    if (m.degenerate)
      s << "<td class=\"note\" title=\"at its threshold the metric predicts the same class for every trial\">"
        << "degenerate: predicts " << (m.table.predicted_held + m.table.predicted_not_held > 0 ? "held" : "failed")
        << " for every trial, not scored</td>";
    else
      s << "<td>" << FmtInterval(m.table.accuracy) << "</td>";
    s << "</tr>";
  }
  s << "</table>";
  return s.str();
}

// A name as an HTML id: lower-case letters, digits, '-' and '_' only.
std::string Anchor(const std::string& name) {
  std::string out;
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : (c == '_' ? '_' : '-');
  }
  return out;
}

std::string TrialAnchor(const TrialRecord& t) {
  return "trial-" + Anchor(t.object) + "-" + Anchor(GripperStem(t.gripper)) + "-" + std::to_string(t.grasp_id);
}

// A plot of ReportPlots, as the page shows it: the double-column SVG, which opens full size
// when clicked, and links to the paper versions and the data.
std::string PlotFigure(const ReportPlot& p, const std::string& dir) {
  const std::string svg = ReportPlotPath(p.stem, kDoubleColumn.suffix, "svg");
  if (!Exists(dir, svg)) return "";
  std::ostringstream s;
  s << "<figure id=\"fig-" << Anchor(p.stem) << "\"><a href=\"" << HtmlEscape(svg) << "\"><img class=\"plot\" src=\""
    << HtmlEscape(svg) << "\" alt=\"" << HtmlEscape(p.plot.title) << "\"></a><figcaption>" << HtmlEscape(p.caption)
    << ". Paper sizes:";
  for (const PlotSize& size : PaperSizes())
    for (const char* ext : {"pdf", "svg"}) {
      const std::string f = ReportPlotPath(p.stem, size.suffix, ext);
      if (Exists(dir, f)) s << " <a href=\"" << HtmlEscape(f) << "\">" << size.suffix << " " << ext << "</a>";
    }
  const std::string csv = std::string(kPlotFolder) + "/" + p.stem + ".csv";
  if (Exists(dir, csv)) s << "; data: <a href=\"" << HtmlEscape(csv) << "\">csv</a>";
  s << ".</figcaption></figure>";
  return s.str();
}

std::string PlotsOfSection(const std::vector<ReportPlot>& plots, const std::string& section, const std::string& dir) {
  std::string figures;
  for (const auto& p : plots)
    if (p.section == section) figures += PlotFigure(p, dir);
  return figures.empty() ? "" : "<div class=\"plots\">" + figures + "</div>\n";
}

// The disagreements a researcher wants to see: predicted force closure but failed, and
// rejected by the planner but held. At most kGalleryPerClass of each, the most confident
// predictions first; each links to its record, shown below it.
std::string FailureGallery(const RunResults& r, const std::string& dir) {
  constexpr size_t kGalleryPerClass = 12;
  const std::vector<std::string> metrics = MetricNames(r.trials);
  struct Class {
    const char* title;
    bool predicted, held;
  };
  std::ostringstream h;
  for (const Class c : {Class{"Predicted force closure, failed in physics", true, false},
                        Class{"Not force closure, held in physics", false, true}}) {
    std::vector<const TrialRecord*> members;
    for (const auto& t : r.trials)
      if (TrialCounts(t) && t.predicted_force_closure == c.predicted && t.held_all == c.held) members.push_back(&t);
    std::stable_sort(members.begin(), members.end(), [&](const TrialRecord* a, const TrialRecord* b) {
      return c.predicted ? a->epsilon > b->epsilon : a->epsilon < b->epsilon;
    });
    h << "<h3>" << c.title << " (" << members.size() << ")</h3>\n";
    if (members.empty()) {
      h << "<p class=\"note\">None.</p>\n";
      continue;
    }
    if (members.size() > kGalleryPerClass)
      h << "<p class=\"note\">The " << kGalleryPerClass << " with the " << (c.predicted ? "highest" : "lowest")
        << " analytic &epsilon; of " << members.size() << ".</p>\n";
    members.resize(std::min(members.size(), kGalleryPerClass));
    h << "<div class=\"plots\">";
    for (const TrialRecord* t : members) {
      const std::string id = TrialAnchor(*t);
      h << "<figure class=\"gallery\"><a href=\"#" << id << "\">";
      const int k = DecidingSnapshot(*t);
      const std::string snap = k >= 0 ? t->snapshots[k] : "";
      if (Exists(dir, snap))
        h << "<img class=\"snap\" loading=\"lazy\" src=\"" << HtmlEscape(snap) << "\" alt=\"" << HtmlEscape(id) << "\">";
      else
        h << "<span class=\"note\">no snapshot</span>";
      h << "</a><figcaption>" << HtmlEscape(t->object) << " / " << HtmlEscape(GripperStem(t->gripper)) << " grasp "
        << t->grasp_id << "<br>";
      for (const auto& m : metrics) {
        double v;
        if (TrialMetric(*t, m, &v)) h << HtmlEscape(m) << " " << FmtG(v) << "; ";
      }
      const ProtocolResult* d = DecidingProtocol(*t);
      h << "<br>decided by " << HtmlEscape(d ? d->protocol + " (" + OutcomeName(d->outcome) + ")" : std::string("none"))
        << "</figcaption></figure>";
    }
    h << "</div>\n";
    for (const TrialRecord* t : members) {
      nlohmann::json j = ToJson(*t);
      j.erase("states");
      h << "<details id=\"" << TrialAnchor(*t) << "\"><summary>record of " << HtmlEscape(t->object) << " / "
        << HtmlEscape(GripperStem(t->gripper)) << " grasp " << t->grasp_id << "</summary><pre>"
        << HtmlEscape(j.dump(1)) << "</pre></details>\n";
    }
  }
  return h.str();
}

}  // namespace

std::string HtmlEscape(const std::string& in) { return MarkupEscape(in); }

std::string ReportHtml(const RunResults& r, const AgreementReport& a, const std::string& dir) {
  const std::vector<ReportPlot> plots = ReportPlots(r, a);
  // Sections in page order; the table of contents lists each, and each has its anchor.
  const nlohmann::json presets = PresetAgreement(r.trials, PresetAgreementParams(r.suite));
  std::vector<std::pair<const char*, const char*>> sections = {
      {"summary", "Summary"},
      {"force-closure", "Force closure predicted vs simulated"},
      {"metrics", "Metric agreement"},
      {"reliability", "Reliability per metric"},
      {"per-gripper", "Per gripper"},
      {"per-object", "Per object"},
      {"gallery", "Disagreements"},
      {"throughput", "Throughput"},
      {"reproduce", "Reproduce"}};
  // The presets' section (PresetAgreementHtml, id "presets") only when trials carry presets.
  if (!presets.empty()) sections.insert(sections.begin() + 5, {"presets", "Protocol presets"});
  // The dataset labels' section (DatasetAgreementHtml, id "dataset") only for imported grasps.
  const nlohmann::json dataset = DatasetAgreement(r.trials, PresetAgreementParams(r.suite));
  if (!dataset.empty())
    sections.insert(sections.begin() + 5 + (presets.empty() ? 0 : 1), {"dataset", "Dataset labels against graspcheck"});
  // The soft labels' section (SoftLabelHtml, id "soft-labels") only when trials carry perturbed samples.
  const nlohmann::json soft = SoftLabelAnalysis(r.trials, PresetAgreementParams(r.suite));
  if (!soft.empty())
    sections.insert(sections.begin() + 5 + (presets.empty() ? 0 : 1) + (dataset.empty() ? 0 : 1),
                    {"soft-labels", "Soft labels: P(held) under perturbation"});
  auto heading = [&](const std::string& id) {
    for (const auto& [sid, title] : sections)
      if (id == sid)
        return std::string("<h2 id=\"") + sid + "\">" + title + " <a class=\"top\" href=\"#contents\">&uarr;</a></h2>\n";
    return std::string();
  };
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
       "figure{margin:0}figcaption{font-size:12px;color:#555;max-width:520px}img.snap{width:160px;border:1px solid #ccc}"
       "img.fig{max-width:380px;border:1px solid #ccc}img.plot{width:520px;max-width:100%}details{margin:.4em 0}"
       "figure.gallery{width:170px}figure.gallery figcaption{font-size:11px}a.top{font-size:.6em;text-decoration:none}"
       "nav.toc{background:#f6f6f6;padding:.3em 1em;display:inline-block}pre{font-size:11px;overflow-x:auto}"
    << "</style></head><body>\n";
  h << "<h1>graspcheck report: " << HtmlEscape(r.suite.name) << "</h1>\n";
  h << "<nav class=\"toc\" id=\"contents\"><b>Contents</b><ol>";
  for (const auto& [id, title] : sections) h << "<li><a href=\"#" << id << "\">" << title << "</a></li>";
  h << "</ol></nav>\n";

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
  h << heading("summary");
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
    h << " An ROC-AUC of 0.5 is chance.";
  } else {
    h << "No metric could be scored: the counted trials do not include both grasps that held and grasps that failed.";
  }
  h << "</div>\n";

  h << heading("force-closure");
  const auto& fc = a.force_closure;
  h << "<table><tr><th></th><th>held in all protocols</th><th>failed</th></tr>"
    << "<tr><td>predicted force closure</td><td>" << fc.predicted_held << "</td><td>" << fc.predicted_not_held
    << "</td></tr><tr><td>not force closure</td><td>" << fc.rejected_held << "</td><td>" << fc.rejected_not_held
    << "</td></tr></table><p>accuracy " << FmtInterval(fc.accuracy) << "; P(held | force closure) "
    << FmtInterval(fc.precision) << "; P(failed | not force closure) " << FmtInterval(fc.negative_predictive) << ".</p>\n";
  h << "<h3>Metrics on the trials predicted force closure only</h3>\n<p>" << a.force_closure_only.n
    << " trials, " << a.force_closure_only.held
    << " held. Does a metric still rank the grasps that the planner accepts? (Wrench-space metrics are &gt; 0 on all "
       "of them, so their 2&times;2 tables are degenerate here; their ROC-AUC still ranks.)</p>"
    << MetricTable(a.force_closure_only) << PlotsOfSection(plots, "force-closure", dir);

  h << heading("metrics") << MetricTable(a.overall);
  h << "<p class=\"note\">Intervals: " << r.suite.bootstrap_samples
    << " seeded bootstrap resamples of the trials, percentile 95%. Thresholds: &gt; 0 for " << PositiveMetricsText()
    << " (force closure); the median for the other metrics. A metric that predicts the same class for "
       "every trial at its threshold is marked degenerate and its accuracy is not scored.</p>\n";
  h << PlotsOfSection(plots, "metrics", dir);

  h << heading("reliability") << PlotsOfSection(plots, "reliability", dir);

  h << heading("per-gripper");
  for (const auto& g : a.per_gripper)
    h << "<h3 id=\"gripper-" << Anchor(g.group) << "\">" << HtmlEscape(g.group) << "</h3><p>" << g.n << " trials, "
      << g.held << " held.</p>" << MetricTable(g);
  if (a.per_gripper.empty()) h << "<p class=\"note\">No counted trials.</p>\n";

  h << PresetAgreementHtml(presets);
  h << DatasetAgreementHtml(dataset);
  h << SoftLabelHtml(soft);

  // Per object.
  h << heading("per-object");
  std::map<std::string, const AgreementGroup*> groups;
  for (const auto& g : a.per_object) groups[g.group] = &g;
  std::vector<std::string> objects;
  for (const auto& u : r.units)
    if (std::find(objects.begin(), objects.end(), u.object) == objects.end()) objects.push_back(u.object);
  h << "<p>";
  for (const auto& obj : objects) h << "<a href=\"#object-" << Anchor(obj) << "\">" << HtmlEscape(obj) << "</a> ";
  h << "</p>\n";
  for (const auto& obj : objects) {
    h << "<h3 id=\"object-" << Anchor(obj) << "\">" << HtmlEscape(obj)
      << "</h3>\n<table><tr><th>gripper</th><th>status</th><th>trials</th><th>held all</th>"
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
    // Figures and contact sheets that exist; each opens full size.
    std::ostringstream imgs;
    for (const auto& u : r.units) {
      if (u.object != obj) continue;
      for (const auto& f : u.figures)
        if (Exists(dir, f))
          imgs << "<figure><a href=\"" << HtmlEscape(f) << "\"><img class=\"fig\" src=\"" << HtmlEscape(f) << "\" alt=\""
               << HtmlEscape(fs::path(f).stem().string()) << "\"></a><figcaption>"
               << HtmlEscape(GripperStem(u.gripper) + ": " + fs::path(f).stem().string()) << "</figcaption></figure>";
      if (Exists(dir, u.contact_sheet))
        imgs << "<figure><a href=\"" << HtmlEscape(u.contact_sheet) << "\"><img class=\"fig\" src=\""
             << HtmlEscape(u.contact_sheet) << "\" alt=\"contact sheet\"></a><figcaption>"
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
          snaps << "<a href=\"" << HtmlEscape(sp) << "\"><img class=\"snap\" loading=\"lazy\" src=\"" << HtmlEscape(sp)
                << "\" alt=\"" << HtmlEscape(GripperStem(t.gripper) + " grasp " + std::to_string(t.grasp_id))
                << "\" title=\""
                << HtmlEscape(GripperStem(t.gripper) + " grasp " + std::to_string(t.grasp_id) + ", eps " + FmtG(t.epsilon) +
                              (t.held_all ? ", held" : ", failed"))
                << "\"></a>";
        }
    }
    if (snap_count)
      h << "<details><summary>" << snap_count << " snapshots</summary>" << snaps.str() << "</details>\n";
  }

  h << heading("gallery") << FailureGallery(r, dir);

  // Throughput and reproduction.
  const RunTiming& tm = r.timing;
  const double busy = tm.plan_seconds + tm.sim_seconds + tm.render_seconds;
  h << heading("throughput") << "<p>" << Fmt(tm.wall_seconds, 1) << " s end to end with " << tm.jobs << " job(s): "
    << Fmt(tm.wall_seconds > 0 ? r.trials.size() / tm.wall_seconds : 0, 2) << " trials/s. Time shares: planning "
    << Fmt(busy > 0 ? 100 * tm.plan_seconds / busy : 0, 1) << " %, simulation "
    << Fmt(busy > 0 ? 100 * tm.sim_seconds / busy : 0, 1) << " %, rendering "
    << Fmt(busy > 0 ? 100 * tm.render_seconds / busy : 0, 1) << " %.</p>\n";
  h << heading("reproduce") << "<p>graspcheck " << Version() << ", suite seed " << r.suite.seed
    << ". summary.json (validate: validate.json) records the suite, parameters and input hashes; trials.csv holds "
       "every trial; plots/ (run) holds every plot as SVG and PDF at single- and double-column width, with its data "
       "as CSV.</p>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace graspcheck
