#include "validation/trials_csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <sstream>

#include "sim/sim_params.h"
#include "validation/trial_verdict.h"

namespace graspcheck {

namespace {

// Shortest text that reads back to the same double (17 significant digits at most).
std::string Number(double v) {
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

std::string Flag(bool b) { return b ? "1" : "0"; }
// The records' "-1: never / not run" values.
std::string NonNegative(double v) { return v >= 0 ? Number(v) : ""; }

// The protocol ran (it has measurements): not on a trial's protocol-less row, not "not-run".
bool Ran(const TrialsCsvRow& r) { return r.protocol && r.protocol->outcome != Outcome::kNotRun; }
std::string Measured(const TrialsCsvRow& r, double ProtocolResult::*field) {
  return Ran(r) ? Number(r.protocol->*field) : "";
}
bool IsClose(const TrialsCsvRow& r) { return Ran(r) && r.protocol->protocol == "close"; }

// A field of the record's dataset block ({"format", "label_name", "label", ...}).
std::string DatasetText(const TrialsCsvRow& r, const char* key) {
  const auto& d = r.trial.dataset;
  return d.is_object() && d.contains(key) && d.at(key).is_string() ? d.at(key).get<std::string>() : "";
}
std::string DatasetNumber(const TrialsCsvRow& r, const char* key) {
  const auto& d = r.trial.dataset;
  if (!d.is_object() || !d.contains(key)) return "";
  const auto& v = d.at(key);
  if (v.is_boolean()) return Flag(v.get<bool>());
  return v.is_number() ? Number(v.get<double>()) : "";
}

std::string Pose(const TrialsCsvRow& r, int i) { return r.trial.X_OG ? Number((*r.trial.X_OG)[i]) : ""; }

std::string Gravity6Outcome(const TrialsCsvRow& r, const std::string& direction) {
  if (!Ran(r) || r.protocol->protocol != "gravity6") return "";
  const std::string prefix = direction + ":";
  for (const auto& s : r.protocol->sub_outcomes)
    if (s.compare(0, prefix.size(), prefix) == 0) return s.substr(prefix.size());
  return "";
}

}  // namespace

std::string Gravity6Column(const std::string& direction) {
  std::string name = "gravity6_";
  for (char c : direction) name += c == '+' ? std::string("plus_") : c == '-' ? std::string("minus_") : std::string(1, c);
  return name;
}

std::vector<TrialsCsvColumn> TrialsCsvColumns(const std::vector<std::string>& metric_names) {
  using Row = const TrialsCsvRow&;
  std::vector<TrialsCsvColumn> c = {
      {"object", "text", "object name (the suite's or validate's)", [](Row r) { return r.trial.object; }},
      {"gripper", "text", "gripper name", [](Row r) { return r.trial.gripper; }},
      {"grasp_id", "", "the grasp's id in its plan or grasp file",
       [](Row r) { return std::to_string(r.trial.grasp_id); }},
      {"component", "",
       "decomposition piece the grasp was planned on; empty when planned on the whole object",
       [](Row r) { return r.trial.component >= 0 ? std::to_string(r.trial.component) : ""; }},
      {"protocol", "text", "this row's protocol (close, gravity6, shake, wrench, lift); empty when the trial ran none",
       [](Row r) { return r.protocol ? r.protocol->protocol : ""; }},
      {"outcome", "text", "this protocol's outcome (Outcomes, above); empty when the trial ran none",
       [](Row r) { return r.protocol ? std::string(OutcomeName(r.protocol->outcome)) : ""; }},
      {"held_all", "0/1", "held in every protocol that ran (the trial's label)",
       [](Row r) { return Flag(r.trial.held_all); }},
      {"counts", "0/1", "the trial's verdict enters the statistics (TrialCounts)",
       [](Row r) { return Flag(TrialCounts(r.trial)); }},
      {"predicted_force_closure", "0/1", "the plan predicts force closure",
       [](Row r) { return Flag(r.trial.predicted_force_closure); }},
  };
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    c.push_back({std::string("p_OG_") + axes[i], "m",
                 std::string("planned palm position in the object frame O, ") + axes[i] + " (X_OG's translation)",
                 [i](Row r) { return Pose(r, i); }});
  const char* quat[4] = {"w", "x", "y", "z"};
  for (int i = 0; i < 4; ++i)
    c.push_back({std::string("q_OG_") + quat[i], "",
                 std::string("planned palm orientation in O, unit quaternion ") + quat[i] + " (the first nonzero of w, x, y, z positive)",
                 [i](Row r) { return Pose(r, 3 + i); }});
  for (const auto& m : metric_names)
    c.push_back({m, "docs/metrics.md", "the plan's analytic metric; empty when not scored (metrics_reason)",
                 [m](Row r) {
                   double v;
                   return TrialMetric(r.trial, m, &v) ? Number(v) : std::string();
                 }});
  std::vector<TrialsCsvColumn> rest = {
      {"metrics_reason", "text", "why the metrics are empty (an imported grasp closing did not touch)",
       [](Row r) { return r.trial.metrics_reason; }},
      {"dataset_format", "text", "imported grasps: the dataset format (docs/datasets.md); else empty",
       [](Row r) { return DatasetText(r, "format"); }},
      {"dataset_label_name", "text", "the dataset's label (object_in_gripper, confidence, score, result)",
       [](Row r) { return DatasetText(r, "label_name"); }},
      {"dataset_label", "the dataset's", "the dataset's own label of this grasp; empty where it gives none",
       [](Row r) { return DatasetNumber(r, "label"); }},
      {"dataset_graded_name", "text", "a graded quantity the dataset also gives (result_time)",
       [](Row r) { return DatasetText(r, "graded_name"); }},
      {"dataset_graded", "the dataset's", "its value for this grasp", [](Row r) { return DatasetNumber(r, "graded"); }},
      {"dataset_grasp_name", "text", "the grasp's name in the dataset file (isaac_grasp)",
       [](Row r) { return DatasetText(r, "name"); }},
      {"empirical_epsilon", "", "min breaking wrench / grip force (wrench protocol); empty when wrench did not run",
       [](Row r) { return NonNegative(r.trial.empirical_epsilon); }},
      {"max_translation_m", "m", "largest object motion relative to the palm from the protocol's reference",
       [](Row r) { return Measured(r, &ProtocolResult::max_translation); }},
      {"max_rotation_rad", "rad", "largest object rotation relative to the palm from the protocol's reference",
       [](Row r) { return Measured(r, &ProtocolResult::max_rotation); }},
      {"time_to_slip_s", "s", "time from the protocol's start to the first slip; empty when it never slipped",
       [](Row r) { return Ran(r) ? NonNegative(r.protocol->time_to_slip) : std::string(); }},
      {"sim_time_s", "s", "simulated time the protocol spent", [](Row r) { return Measured(r, &ProtocolResult::sim_time); }},
      {"steps", "", "simulation steps the protocol took",
       [](Row r) { return Ran(r) ? std::to_string(r.protocol->steps) : std::string(); }},
      {"min_breaking_wrench", "N (torque scaled like epsilon)",
       "wrench: the smallest breaking magnitude over the directions; empty when none broke",
       [](Row r) {
         double lo = -1;
         if (r.protocol)
           for (double b : r.protocol->breaking_wrench)
             if (b >= 0 && (lo < 0 || b < lo)) lo = b;
         return NonNegative(lo);
       }},
      {"final_contacts", "", "finger-object contact points at the protocol's last sample",
       [](Row r) {
         return r.protocol && !r.protocol->contact_count.empty() ? std::to_string(r.protocol->contact_count.back())
                                                                  : std::string();
       }},
      {"closing_translation_m", "m",
       "close: object motion relative to the palm from the planned pose to the settled grasp; empty if not settled",
       [](Row r) { return IsClose(r) ? NonNegative(r.protocol->closing_translation) : std::string(); }},
      {"closing_rotation_rad", "rad", "close: the same rotation; empty if not settled",
       [](Row r) { return IsClose(r) ? NonNegative(r.protocol->closing_rotation) : std::string(); }},
  };
  c.insert(c.end(), std::make_move_iterator(rest.begin()), std::make_move_iterator(rest.end()));
  for (const char* d : kGravity6Directions) {
    const std::string direction = d;
    c.push_back({Gravity6Column(direction), "text",
                 "gravity6: the outcome with gravity along " + direction + " (world frame); empty on other rows",
                 [direction](Row r) { return Gravity6Outcome(r, direction); }});
  }
  c.push_back({"detail", "text", "the protocol's note (why unstable, ...)",
               [](Row r) { return r.protocol ? r.protocol->detail : std::string(); }});
  c.push_back({"error", "text", "why the trial could not run; empty when it ran", [](Row r) { return r.trial.error; }});
  return c;
}

std::string TrialsCsv(const std::vector<TrialRecord>& trials, const std::vector<std::string>& metric_names) {
  const std::vector<TrialsCsvColumn> columns = TrialsCsvColumns(metric_names);
  std::ostringstream out;
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << CsvField(columns[i].name);
  out << "\n";
  auto row = [&](const TrialsCsvRow& r) {
    for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << CsvField(columns[i].cell(r));
    out << "\n";
  };
  for (const auto& t : trials) {
    if (t.protocols.empty()) row({t, nullptr});
    for (const auto& p : t.protocols) row({t, &p});
  }
  return out.str();
}

}  // namespace graspcheck
