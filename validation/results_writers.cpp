#include "validation/results_writers.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "planner/file_io.h"
#include "planner/version.h"
#include "render/gl_info.h"
#include "sim/bullet_version.h"
#include "validation/perturb_labels.h"
#include "validation/preset_agreement.h"
#include "validation/report_html.h"
#include "validation/report_plots.h"
#include "validation/trial_verdict.h"
#include "validation/trials_csv.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters even when escaped.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t' && c != '\r') out += ' ';
        else out += c;
    }
  }
  return out;
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

bool ProtocolCounts(const TrialRecord& t, const ProtocolResult& p) {
  return t.error.empty() && p.outcome != Outcome::kUnstable;
}

}  // namespace

std::string JunitXml(const RunResults& r) {
  struct Case {
    std::string classname, name;
    double time = 0;
    std::string error, failure, out;
  };
  std::vector<Case> cases;
  int failures = 0, errors = 0;
  double total_time = 0;
  for (const auto& u : r.units) {
    std::vector<const TrialRecord*> trials;
    for (const auto& t : r.trials)
      if (t.object == u.object && GripperStem(t.gripper) == GripperStem(u.gripper)) trials.push_back(&t);
    for (const auto& protocol : r.suite.protocols) {
      Case c;
      c.classname = "graspcheck." + r.suite.name + "." + u.object;
      c.name = GripperStem(u.gripper) + "." + protocol;
      if (!u.ok) {
        c.error = u.error_code + ": " + u.error;
        ++errors;
        cases.push_back(c);
        continue;
      }
      std::map<std::string, int> outcome_counts;
      std::vector<std::string> bad;
      for (const auto* t : trials) {
        c.time += t->wall_time / std::max<size_t>(1, r.suite.protocols.size());
        if (!t->error.empty()) {
          bad.push_back("grasp " + std::to_string(t->grasp_id) + ": " + t->error);
          continue;
        }
        for (const auto& p : t->protocols) {
          if (p.protocol != protocol) continue;
          ++outcome_counts[OutcomeName(p.outcome)];
          if (!ProtocolCounts(*t, p))
            bad.push_back("grasp " + std::to_string(t->grasp_id) + " unstable" + (p.detail.empty() ? "" : ": " + p.detail));
        }
      }
      std::string counts;
      for (const auto& [k, v] : outcome_counts) counts += (counts.empty() ? "" : ", ") + k + " " + std::to_string(v);
      c.out = std::to_string(trials.size()) + " trials: " + (counts.empty() ? "none ran" : counts);
      if (!bad.empty()) {
        c.failure = Join(bad, "\n");
        ++failures;
      }
      total_time += c.time;
      cases.push_back(c);
    }
  }
  std::ostringstream x;
  char tbuf[32];
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  std::snprintf(tbuf, sizeof tbuf, "%.3f", total_time);
  x << "<testsuites name=\"graspcheck\" tests=\"" << cases.size() << "\" failures=\"" << failures << "\" errors=\""
    << errors << "\" time=\"" << tbuf << "\">\n";
  x << "  <testsuite name=\"" << XmlEscape(r.suite.name) << "\" tests=\"" << cases.size() << "\" failures=\""
    << failures << "\" errors=\"" << errors << "\" time=\"" << tbuf << "\">\n";
  for (const auto& c : cases) {
    std::snprintf(tbuf, sizeof tbuf, "%.3f", c.time);
    x << "    <testcase classname=\"" << XmlEscape(c.classname) << "\" name=\"" << XmlEscape(c.name) << "\" time=\""
      << tbuf << "\">\n";
    if (!c.error.empty())
      x << "      <error type=\"unit-failed\" message=\"" << XmlEscape(c.error) << "\">" << XmlEscape(c.error)
        << "</error>\n";
    if (!c.failure.empty())
      x << "      <failure type=\"trial-failed\" message=\"unstable or crashed trials\">" << XmlEscape(c.failure)
        << "</failure>\n";
    if (!c.out.empty()) x << "      <system-out>" << XmlEscape(c.out) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

nlohmann::json SummaryJson(const RunResults& r, const AgreementReport& agreement) {
  nlohmann::json j;
  j["graspcheck_version"] = Version();
  j["suite"] = ToJson(r.suite);
  // Input hashes (mesh, gripper files) as each unit's plan stage recorded them.
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& u : r.units) inputs[u.key] = u.plan.value("inputs", nlohmann::json::object());
  j["inputs"] = inputs;
  // Each unit's seed (suite seed XOR FNV-1a of its key, validation/suite.h), spelled out.
  nlohmann::json unit_seeds = nlohmann::json::object();
  for (const auto& u : r.units) unit_seeds[u.key] = r.suite.seed ^ HashString64(u.key);
  j["seeds"] = {{"suite", r.suite.seed}, {"bootstrap", r.suite.seed}, {"units", unit_seeds}};
  j["build"] = {{"graspcheck_version", Version()}, {"compiler", __VERSION__}, {"cplusplus", __cplusplus},
                {"bullet", BulletVersionString()}};
  // The renderer that drew the snapshots: Mesa's version is in GL_VERSION.
  if (auto gl = OffscreenGlInfo()) {
    j["build"]["gl_version"] = gl->version;
    j["build"]["gl_renderer"] = gl->renderer;
  } else {
    j["build"]["gl_version"] = "unavailable: " + gl.error().message;
  }
  j["units"] = nlohmann::json::array();
  int trials_counted = 0, held = 0, excluded = 0, failed_units = 0;
  for (const auto& t : r.trials) {
    if (TrialCounts(t)) {
      ++trials_counted;
      held += t.held_all ? 1 : 0;
    } else {
      ++excluded;
    }
  }
  for (const auto& u : r.units) {
    nlohmann::json uj = {{"key", u.key}, {"object", u.object}, {"gripper", u.gripper}, {"ok", u.ok},
                         {"error_code", u.error_code}, {"error", u.error}, {"planned_trials", u.planned_trials},
                         {"plan", u.plan}, {"warnings", u.warnings}};
    int n = 0, h = 0, fc = 0, bad = 0;
    for (const auto& t : r.trials) {
      if (t.object != u.object || GripperStem(t.gripper) != GripperStem(u.gripper)) continue;
      if (!TrialCounts(t)) {
        ++bad;
        continue;
      }
      ++n;
      h += t.held_all ? 1 : 0;
      fc += t.predicted_force_closure ? 1 : 0;
    }
    uj["trials"] = n;
    uj["held_all"] = h;
    uj["predicted_force_closure"] = fc;
    uj["excluded_trials"] = bad;
    if (!u.ok) ++failed_units;
    j["units"].push_back(uj);
  }
  j["verdict"] = {{"trials", r.trials.size()},
                  {"trials_counted", trials_counted},
                  {"trials_excluded", excluded},
                  {"held_all", held},
                  {"units", r.units.size()},
                  {"failed_units", failed_units},
                  {"best_metric", agreement.winner},
                  {"runner_up", agreement.runner_up},
                  {"auc_margin", ToJson(agreement.auc_margin)}};
  j["agreement"] = ToJson(agreement);
  // Protocol presets (only when the trials carry preset verdicts: other summaries are unchanged).
  if (auto presets = PresetAgreement(r.trials, PresetAgreementParams(r.suite)); !presets.empty()) j["presets"] = presets;
  // Soft labels (only with perturbed samples): P(held) per grasp, Spearman and reliability per metric.
  if (auto soft = SoftLabelAnalysis(r.trials, PresetAgreementParams(r.suite)); !soft.empty()) j["soft_labels"] = soft;
  // run's calibration gate: its figures, and whether the labels are released (absent without a gate).
  if (!r.calibration_gate.empty()) {
    j["calibration_gate"] = r.calibration_gate;
    j["labels_released"] = r.calibration_gate.value("labels_released", true);
  }
  const RunTiming& tm = r.timing;
  const double busy = tm.plan_seconds + tm.sim_seconds + tm.render_seconds;
  auto share = [&](double s) { return busy > 0 ? s / busy : 0.0; };
  j["timing"] = {{"wall_seconds", tm.wall_seconds},
                 {"jobs", tm.jobs},
                 {"trials_per_second", tm.wall_seconds > 0 ? double(r.trials.size()) / tm.wall_seconds : 0.0},
                 {"plan_seconds", tm.plan_seconds},
                 {"sim_seconds", tm.sim_seconds},
                 {"render_seconds", tm.render_seconds},
                 {"report_seconds", tm.report_seconds},
                 {"calibration_gate_seconds", tm.calibration_gate_seconds},
                 // Busy stage time over wall time x jobs: how well the workers were kept busy.
                 {"worker_utilisation", tm.wall_seconds > 0 ? busy / (tm.wall_seconds * std::max(1, tm.jobs)) : 0.0},
                 {"share", {{"planning", share(tm.plan_seconds)}, {"simulation", share(tm.sim_seconds)},
                            {"rendering", share(tm.render_seconds)}}}};
  return j;
}

const std::vector<std::string>& ResultsFolderOutputFolders() {
  static const std::vector<std::string> kFolders = {kPlotFolder};
  return kFolders;
}

const std::vector<std::string>& ResultsFolderOutputs() {
  static const std::vector<std::string> kOutputs = {"trials.jsonl", "trials.csv", "junit.xml", "report.html",
                                                    "summary.json"};
  return kOutputs;
}

Status WriteResultsFolder(const RunResults& r, const std::string& dir) {
  return WriteResultsFolder(r, AnalyzeRun(r), dir);
}

Status WriteResultsFolder(const RunResults& r, const AgreementReport& agreement, const std::string& dir) {
  if (auto s = MakeDirectories(dir); !s) return s;
  // trials.jsonl is the run's journal: lines are appended as trials finish, so their order
  // depends on scheduling. Once the results are complete it is rewritten in their canonical
  // order (unit, then grasp), the same for any --jobs; only wall_time differs between runs.
  if (auto s = WriteTrials((fs::path(dir) / "trials.jsonl").string(), r.trials); !s) return s;
  const std::vector<std::string> metrics = MetricNames(r.trials);
  if (auto s = WriteFileAtomic((fs::path(dir) / "trials.csv").string(), TrialsCsv(r.trials, metrics)); !s) return s;
  if (auto s = WriteFileAtomic((fs::path(dir) / "junit.xml").string(), JunitXml(r)); !s) return s;
  // The plots before the page, which shows only the plot files that exist.
  if (auto s = WriteReportPlots(ReportPlots(r, agreement), dir); !s) return s.error();
  if (auto s = WriteFileAtomic((fs::path(dir) / "report.html").string(), ReportHtml(r, agreement, dir)); !s) return s;
  // Last: a summary.json means the folder is complete.
  const nlohmann::json summary = SummaryJson(r, agreement);
  if (auto s = WriteFileAtomic((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n"); !s) return s;
  return Ok{};
}

}  // namespace graspcheck
