#include "validation/results.h"

#include <algorithm>
#include <filesystem>
#include <map>

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

// Reads the optional fields of a results file by their exact JSON type: a field that is present
// with another type is the first problem `bad` records ("name: expected T").
class TypedReader {
 public:
  explicit TypedReader(const nlohmann::json& j) : j_(j) {}
  void Get(const char* key, std::string* out) { Read(key, out, "a string", [](const auto& v) { return v.is_string(); }); }
  void Get(const char* key, bool* out) { Read(key, out, "true or false", [](const auto& v) { return v.is_boolean(); }); }
  void Get(const char* key, int* out) {
    Read(key, out, "an integer", [](const auto& v) {
      return v.is_number_integer() && v.template get<long long>() >= INT32_MIN && v.template get<long long>() <= INT32_MAX;
    });
  }
  void Get(const char* key, double* out) { Read(key, out, "a number", [](const auto& v) { return v.is_number(); }); }
  void Get(const char* key, nlohmann::json* out) { Read(key, out, "an object", [](const auto& v) { return v.is_object(); }); }
  void Get(const char* key, std::vector<std::string>* out) {
    Read(key, out, "an array of strings", [](const auto& v) {
      return v.is_array() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_string(); });
    });
  }
  const std::string& problem() const { return problem_; }

 private:
  template <class T, class Check>
  void Read(const char* key, T* out, const char* expected, Check check) {
    if (!problem_.empty() || !j_.contains(key)) return;
    const nlohmann::json& v = j_[key];
    if (!check(v)) {
      problem_ = std::string("\"") + key + "\" must be " + expected + ", not " + v.type_name();
      return;
    }
    *out = v.get<T>();
  }
  const nlohmann::json& j_;
  std::string problem_;
};

Error WrongType(const std::string& where, const std::string& problem) {
  return MakeError(ErrorCode::kUnreadableFormat, where + ": " + problem);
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

Expected<UnitResult> UnitResultFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return WrongType(where, std::string("must be a JSON object, not ") + j.type_name());
  UnitResult u;
  TypedReader r(j);
  r.Get("index", &u.index);
  r.Get("key", &u.key);
  r.Get("object", &u.object);
  r.Get("gripper", &u.gripper);
  r.Get("ok", &u.ok);
  r.Get("error_code", &u.error_code);
  r.Get("error", &u.error);
  r.Get("plan", &u.plan);
  r.Get("planned_trials", &u.planned_trials);
  r.Get("figures", &u.figures);
  r.Get("contact_sheet", &u.contact_sheet);
  r.Get("warnings", &u.warnings);
  r.Get("plan_seconds", &u.plan_seconds);
  r.Get("sim_seconds", &u.sim_seconds);
  r.Get("render_seconds", &u.render_seconds);
  if (!r.problem().empty()) return WrongType(where, r.problem());
  return u;
}

nlohmann::json ToJson(const RunTiming& t) {
  return {{"wall_seconds", t.wall_seconds},     {"plan_seconds", t.plan_seconds},
          {"sim_seconds", t.sim_seconds},       {"render_seconds", t.render_seconds},
          {"report_seconds", t.report_seconds}, {"calibration_gate_seconds", t.calibration_gate_seconds},
          {"jobs", t.jobs}};
}

Expected<RunTiming> RunTimingFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return WrongType(where, std::string("must be a JSON object, not ") + j.type_name());
  RunTiming t;
  TypedReader r(j);
  r.Get("wall_seconds", &t.wall_seconds);
  r.Get("plan_seconds", &t.plan_seconds);
  r.Get("sim_seconds", &t.sim_seconds);
  r.Get("render_seconds", &t.render_seconds);
  r.Get("report_seconds", &t.report_seconds);
  r.Get("calibration_gate_seconds", &t.calibration_gate_seconds);
  r.Get("jobs", &t.jobs);
  if (!r.problem().empty()) return WrongType(where, r.problem());
  return t;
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

}  // namespace graspcheck
