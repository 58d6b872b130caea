#include "validation/results_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "render/gl_info.h"
#include "sim/bullet_version.h"
#include "validation/report_html.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kPreferredMetrics = {"epsilon", "epsilon_inf", "volume", "sigma_min",
                                                    "facet_centrality"};

// Shortest text that reads back to the same double (17 significant digits at most).
std::string FormatDouble(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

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

std::string GripperStem(const std::string& g) { return fs::path(g).stem().string(); }

bool ProtocolCounts(const TrialRecord& t, const ProtocolResult& p) {
  return t.error.empty() && p.outcome != Outcome::kUnstable;
}

}  // namespace

nlohmann::json ToJson(const UnitResult& u) {
  return {{"index", u.index},
          {"key", u.key},
          {"object", u.object},
          {"gripper", u.gripper},
          {"ok", u.ok},
          {"error_code", u.error_code},
          {"error", u.error},
          {"plan", u.plan},
          {"planned_trials", u.planned_trials},
          {"figures", u.figures},
          {"contact_sheet", u.contact_sheet},
          {"warnings", u.warnings},
          {"plan_seconds", u.plan_seconds},
          {"sim_seconds", u.sim_seconds},
          {"render_seconds", u.render_seconds}};
}

UnitResult UnitResultFromJson(const nlohmann::json& j) {
  UnitResult u;
  u.index = j.value("index", 0);
  u.key = j.value("key", "");
  u.object = j.value("object", "");
  u.gripper = j.value("gripper", "");
  u.ok = j.value("ok", true);
  u.error_code = j.value("error_code", "");
  u.error = j.value("error", "");
  u.plan = j.value("plan", nlohmann::json::object());
  u.planned_trials = j.value("planned_trials", 0);
  u.figures = j.value("figures", std::vector<std::string>{});
  u.contact_sheet = j.value("contact_sheet", "");
  u.warnings = j.value("warnings", std::vector<std::string>{});
  u.plan_seconds = j.value("plan_seconds", 0.0);
  u.sim_seconds = j.value("sim_seconds", 0.0);
  u.render_seconds = j.value("render_seconds", 0.0);
  return u;
}

const ProtocolResult* DecidingProtocol(const TrialRecord& t) {
  if (!t.error.empty() || t.held_all) return nullptr;
  for (const auto& p : t.protocols)
    if (p.outcome != Outcome::kHeld && p.outcome != Outcome::kNotRun) return &p;
  return nullptr;
}

std::string TrialOutcome(const TrialRecord& t) {
  if (!t.error.empty()) return "error";
  if (t.held_all) return "held";
  const ProtocolResult* p = DecidingProtocol(t);
  return p ? OutcomeName(p->outcome) : "not-run";
}

int DecidingSnapshot(const TrialRecord& t) {
  if (t.snapshots.empty()) return -1;
  if (const ProtocolResult* p = DecidingProtocol(t)) {
    const std::string suffix = "_" + p->protocol + ".png";
    for (size_t i = 0; i < t.snapshots.size(); ++i) {
      const std::string& s = t.snapshots[i];
      if (s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0)
        return static_cast<int>(i);
    }
  }
  return static_cast<int>(t.snapshots.size()) - 1;  // held, or the deciding protocol has no picture
}

bool TrialCounts(const TrialRecord& t) {
  if (!t.error.empty() || t.protocols.empty()) return false;
  for (const auto& p : t.protocols) {
    if (p.outcome == Outcome::kUnstable) return false;
    if (p.protocol == "close" && p.outcome == Outcome::kInvalidStart) return false;
  }
  return true;
}

bool TrialMetric(const TrialRecord& t, const std::string& name, double* value) {
  if (t.metrics.is_object() && t.metrics.contains(name) && t.metrics[name].is_number()) {
    *value = t.metrics[name].get<double>();
    return true;
  }
  if (name == "epsilon") {
    *value = t.epsilon;
    return true;
  }
  return false;
}

std::vector<std::string> MetricNames(const std::vector<TrialRecord>& trials) {
  std::set<std::string> present;
  for (const auto& t : trials) {
    present.insert("epsilon");
    if (t.metrics.is_object())
      for (const auto& [k, v] : t.metrics.items())
        if (v.is_number() && !v.is_boolean() && k != "score") present.insert(k);  // score = the ranking key, a copy
  }
  std::vector<std::string> names;
  for (const auto& m : kPreferredMetrics)
    if (present.count(m)) names.push_back(m);
  for (const auto& m : present)
    if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
  return names;
}

AgreementReport AnalyzeRun(const RunResults& results, int threads) {
  std::vector<AgreementSample> samples;
  const std::vector<std::string> names = MetricNames(results.trials);
  for (const auto& t : results.trials) {
    if (!TrialCounts(t)) continue;
    AgreementSample s;
    s.group = t.object;
    for (const auto& m : names) {
      double v;
      if (TrialMetric(t, m, &v)) s.metrics[m] = v;
    }
    s.held_all = t.held_all;
    s.empirical_epsilon = t.empirical_epsilon;
    s.predicted_force_closure = t.predicted_force_closure;
    samples.push_back(s);
  }
  AgreementParams params;
  params.bootstrap_samples = results.suite.bootstrap_samples;
  params.reliability_bins = results.suite.reliability_bins;
  params.seed = results.suite.seed;
  params.threads = threads;
  return ComputeAgreement(samples, names, params);
}

void NormalizeResults(RunResults* r) {
  std::sort(r->units.begin(), r->units.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  std::map<std::pair<std::string, std::string>, int> order;
  for (const auto& u : r->units) order[{u.object, GripperStem(u.gripper)}] = u.index;
  auto unit_of = [&](const TrialRecord& t) {
    auto it = order.find({t.object, GripperStem(t.gripper)});
    return it == order.end() ? 1 << 30 : it->second;
  };
  std::stable_sort(r->trials.begin(), r->trials.end(), [&](const TrialRecord& a, const TrialRecord& b) {
    const int ua = unit_of(a), ub = unit_of(b);
    if (ua != ub) return ua < ub;
    if (a.object != b.object) return a.object < b.object;
    if (a.gripper != b.gripper) return a.gripper < b.gripper;
    return a.grasp_id < b.grasp_id;
  });
  std::vector<TrialRecord> unique;
  for (auto& t : r->trials) {
    if (!unique.empty() && unique.back().object == t.object && unique.back().gripper == t.gripper &&
        unique.back().grasp_id == t.grasp_id)
      continue;
    unique.push_back(std::move(t));
  }
  r->trials = std::move(unique);
}

Expected<std::vector<TrialRecord>> ReadTrialsJsonl(const std::string& path) {
  std::vector<TrialRecord> trials;
  std::error_code ec;
  if (!fs::exists(path, ec)) return trials;
  auto text = ReadFile(path);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::string line;
  int line_no = 0;
  const bool ends_with_newline = !text->empty() && text->back() == '\n';
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      // Only the unterminated last line of a killed run may be incomplete.
      if (in.peek() == EOF && !ends_with_newline) break;
      return MakeError(ErrorCode::kUnreadableFormat, path + ":" + std::to_string(line_no) + ": not valid JSON");
    }
    trials.push_back(TrialRecordFromJson(j));
  }
  return trials;
}

std::string TrialsCsv(const std::vector<TrialRecord>& trials, const std::vector<std::string>& metric_names) {
  std::ostringstream out;
  out << "object,gripper,grasp_id,component,protocol,outcome,held_all,counts,predicted_force_closure";
  for (const auto& m : metric_names) out << "," << m;
  out << ",empirical_epsilon,max_translation_m,max_rotation_rad,time_to_slip_s,sim_time_s,steps,"
         "min_breaking_wrench,final_contacts,sub_outcomes,detail,error\n";
  for (const auto& t : trials) {
    std::vector<ProtocolResult> rows = t.protocols;
    if (rows.empty()) rows.push_back(ProtocolResult{});
    for (const auto& p : rows) {
      out << CsvField(t.object) << "," << CsvField(t.gripper) << "," << t.grasp_id << "," << t.component << ","
          << CsvField(p.protocol) << "," << (t.protocols.empty() ? "" : OutcomeName(p.outcome)) << ","
          << (t.held_all ? 1 : 0) << "," << (TrialCounts(t) ? 1 : 0) << "," << (t.predicted_force_closure ? 1 : 0);
      for (const auto& m : metric_names) {
        double v;
        out << "," << (TrialMetric(t, m, &v) ? FormatDouble(v) : "");
      }
      double min_break = -1;
      for (double b : p.breaking_wrench)
        if (b >= 0 && (min_break < 0 || b < min_break)) min_break = b;
      out << "," << (t.empirical_epsilon >= 0 ? FormatDouble(t.empirical_epsilon) : "") << ","
          << FormatDouble(p.max_translation) << "," << FormatDouble(p.max_rotation) << ","
          << FormatDouble(p.time_to_slip) << "," << FormatDouble(p.sim_time) << "," << p.steps << ","
          << (min_break >= 0 ? FormatDouble(min_break) : "") << ","
          << (p.contact_count.empty() ? "" : std::to_string(p.contact_count.back())) << ","
          << CsvField(Join(p.sub_outcomes, ";")) << "," << CsvField(p.detail) << "," << CsvField(t.error) << "\n";
    }
  }
  return out.str();
}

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
  j["graspcheck_version"] = GRASPCHECK_VERSION;
  j["suite"] = ToJson(r.suite);
  // Input hashes (mesh, gripper files) as each unit's plan stage recorded them.
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& u : r.units) inputs[u.key] = u.plan.value("inputs", nlohmann::json::object());
  j["inputs"] = inputs;
  // Each unit's seed (suite seed XOR FNV-1a of its key, validation/suite.h), spelled out.
  nlohmann::json unit_seeds = nlohmann::json::object();
  for (const auto& u : r.units) unit_seeds[u.key] = r.suite.seed ^ HashString64(u.key);
  j["seeds"] = {{"suite", r.suite.seed}, {"bootstrap", r.suite.seed}, {"units", unit_seeds}};
  j["build"] = {{"graspcheck_version", GRASPCHECK_VERSION}, {"compiler", __VERSION__}, {"cplusplus", __cplusplus},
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
                 // Busy stage time over wall time x jobs: how well the workers were kept busy.
                 {"worker_utilisation", tm.wall_seconds > 0 ? busy / (tm.wall_seconds * std::max(1, tm.jobs)) : 0.0},
                 {"share", {{"planning", share(tm.plan_seconds)}, {"simulation", share(tm.sim_seconds)},
                            {"rendering", share(tm.render_seconds)}}}};
  return j;
}

Status WriteResultsFolder(const RunResults& r, const std::string& dir) {
  return WriteResultsFolder(r, AnalyzeRun(r), dir);
}

Status WriteResultsFolder(const RunResults& r, const AgreementReport& agreement, const std::string& dir) {
  if (auto s = MakeDirectories(dir); !s) return s;
  // trials.jsonl is the run's journal: lines are appended as trials finish, so their order
  // depends on scheduling. Once the results are complete it is rewritten in their canonical
  // order (unit, then grasp), the same for any --jobs; only wall_time differs between runs.
  std::string journal;
  for (const TrialRecord& t : r.trials) journal += ToJson(t).dump() + "\n";
  if (auto s = WriteFileAtomic((fs::path(dir) / "trials.jsonl").string(), journal); !s) return s;
  const std::vector<std::string> metrics = MetricNames(r.trials);
  if (auto s = WriteFileAtomic((fs::path(dir) / "trials.csv").string(), TrialsCsv(r.trials, metrics)); !s) return s;
  if (auto s = WriteFileAtomic((fs::path(dir) / "junit.xml").string(), JunitXml(r)); !s) return s;
  const nlohmann::json summary = SummaryJson(r, agreement);
  if (auto s = WriteFileAtomic((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n"); !s) return s;
  if (auto s = WriteFileAtomic((fs::path(dir) / "report.html").string(), ReportHtml(r, agreement, dir)); !s) return s;
  return Ok{};
}

nlohmann::json RunManifest(const Suite& suite, const Shard& shard) {
  return {{"graspcheck_version", GRASPCHECK_VERSION},
          {"suite", ToJson(suite)},
          {"suite_hash", HashStringHex(ToJson(suite).dump())},
          {"shard", {{"index", shard.index}, {"count", shard.count}}}};
}

Expected<RunResults> LoadResultsFolder(const std::string& dir) {
  RunResults r;
  const std::string manifest_path = (fs::path(dir) / "run.json").string();
  auto text = ReadFile(manifest_path);
  if (!text) return MakeError(ErrorCode::kFileNotFound, dir + " is not a results folder (no run.json)");
  nlohmann::json m = nlohmann::json::parse(*text, nullptr, false);
  if (m.is_discarded() || !m.contains("suite"))
    return MakeError(ErrorCode::kUnreadableFormat, manifest_path + ": not a run manifest");
  // Recorded paths resolve against this clone's assets and the suite file's folder.
  const std::string asset_dir = AssetDirectory();
  const std::string suite_dir = RecordedSuiteFolder(m["suite"], asset_dir);
  auto suite = SuiteFromJson(m["suite"], suite_dir, asset_dir);
  if (!suite) return MakeError(suite.error().code, manifest_path + ": " + suite.error().message);
  r.suite = *suite;
  const std::string source = m["suite"].value("source", "");
  r.suite.source = m["suite"].value("source_root", "") == "assets" ? (fs::path(asset_dir) / source).string() : source;
  r.shard.index = m.value("/shard/index"_json_pointer, 0);
  r.shard.count = m.value("/shard/count"_json_pointer, 1);
  std::error_code ec;
  const fs::path units_dir = fs::path(dir) / "units";
  if (fs::is_directory(units_dir, ec)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(units_dir, ec))
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      auto t = ReadFile(f.string());
      if (!t) return t.error();
      nlohmann::json j = nlohmann::json::parse(*t, nullptr, false);
      if (j.is_discarded()) return MakeError(ErrorCode::kUnreadableFormat, f.string() + ": not valid JSON");
      r.units.push_back(UnitResultFromJson(j));
    }
  }
  auto trials = ReadTrialsJsonl((fs::path(dir) / "trials.jsonl").string());
  if (!trials) return trials.error();
  r.trials = std::move(*trials);
  if (auto t = ReadFile((fs::path(dir) / "timing.json").string())) {
    nlohmann::json j = nlohmann::json::parse(*t, nullptr, false);
    if (!j.is_discarded()) {
      r.timing.wall_seconds = j.value("wall_seconds", 0.0);
      r.timing.plan_seconds = j.value("plan_seconds", 0.0);
      r.timing.sim_seconds = j.value("sim_seconds", 0.0);
      r.timing.render_seconds = j.value("render_seconds", 0.0);
      r.timing.report_seconds = j.value("report_seconds", 0.0);
      r.timing.jobs = j.value("jobs", 1);
    }
  }
  NormalizeResults(&r);
  return r;
}

}  // namespace graspcheck
