#include "planner/grasp_io.h"
#include "planner/json_util.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "planner/file_io.h"
#include "planner/metrics.h"
#include "planner/scene_io.h"
#include "planner/strings.h"
#include "planner/version.h"

namespace graspcheck {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json VecX(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Error Bad(const std::string& msg) { return MakeError(ErrorCode::kUnreadableFormat, msg); }

Expected<Eigen::Vector3d> ReadVec(const json& j, const std::string& where) {
  return ReadJsonVector3(j, where, ErrorCode::kUnreadableFormat);
}

Eigen::VectorXd ReadVecX(const json& j) {
  Eigen::VectorXd v(j.is_array() ? static_cast<int>(j.size()) : 0);
  for (int i = 0; i < v.size(); ++i) v[i] = j[i].is_number() ? j[i].get<double>() : 0.0;
  return v;
}


FilterCounts CountsFromJson(const json& j) {
  FilterCounts c;
  c.generated = IntFieldOr(j, "generated", 0);
  c.contacts_failed = IntFieldOr(j, "contacts_failed", 0);
  c.collision_failed = IntFieldOr(j, "collision_failed", 0);
  c.reachability_failed = IntFieldOr(j, "reachability_failed", 0);
  c.reachability_skipped = IntFieldOr(j, "reachability_skipped", 0);
  c.force_closure_failed = IntFieldOr(j, "force_closure_failed", 0);
  c.duplicates = IntFieldOr(j, "duplicates", 0);
  c.feasible = IntFieldOr(j, "feasible", 0);
  return c;
}

GraspCandidate ExternalCandidate(int id, const Eigen::Isometry3d& X_OG, double opening) {
  GraspCandidate c;
  c.id = id;
  c.X_OG = X_OG;
  c.opening = opening;
  return c;
}

}  // namespace

json CountsToJson(const FilterCounts& c) {
  return json{{"generated", c.generated},
              {"contacts_failed", c.contacts_failed},
              {"collision_failed", c.collision_failed},
              {"reachability_failed", c.reachability_failed},
              {"reachability_skipped", c.reachability_skipped},
              {"force_closure_failed", c.force_closure_failed},
              {"duplicates", c.duplicates},
              {"feasible", c.feasible}};
}

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "fail";
    case Verdict::kSkipped: return "skipped";
    case Verdict::kNotEvaluated: return "not-evaluated";
  }
  return "not-evaluated";
}

Verdict ParseVerdict(const std::string& name) {
  if (name == "pass") return Verdict::kPass;
  if (name == "fail") return Verdict::kFail;
  if (name == "skipped") return Verdict::kSkipped;
  return Verdict::kNotEvaluated;
}

json CandidateToJson(const GraspCandidate& c) {
  json contacts = json::array();
  for (const auto& k : c.contacts) {
    contacts.push_back(json{{"position", Vec(k.p_OC_O)},
                            {"normal", Vec(k.nhat_C_O)},
                            {"finger", k.finger},
                            {"triangle", k.triangle},
                            {"weight", k.weight}});
  }
  const auto& f = c.filters;
  const auto& q = c.quality;
  json metrics = MetricsToJson(q);
  metrics["force_closure"] = q.force_closure;
  metrics["facet_contacts"] = q.facet_contacts;
  metrics["wrench_count"] = q.wrench_count;
  return json{{"id", c.id},
              {"rank", c.rank},
              {"component", c.component},
              {"feasible", f.feasible()},
              {"geometric_ok", f.geometric_ok()},
              {"score", c.score},
              {"X_OG", PoseToJson(c.X_OG)},
              {"q_open", VecX(c.q_open)},
              {"q_grasp", VecX(c.q_grasp)},
              {"opening", c.opening},
              {"contacts", contacts},
              {"filters",
               {{"contacts", VerdictName(f.contacts)},
                {"collision", VerdictName(f.collision)},
                {"reachability", VerdictName(f.reachability)},
                {"force_closure", VerdictName(f.force_closure)},
                {"reason", f.reason}}},
              {"metrics", metrics}};
}

Expected<GraspCandidate> CandidateFromJson(const json& j) {
  if (!j.is_object()) return Bad("candidate must be an object");
  GraspCandidate c;
  try {
    c.id = IntFieldOr(j, "id", 0);
    c.rank = IntFieldOr(j, "rank", -1);
    c.component = IntFieldOr(j, "component", -1);
    c.score = j.value("score", 0.0);
    auto X = ParsePose(j.value("X_OG", json()), "X_OG");
    if (!X) return Bad(X.error().message);
    c.X_OG = *X;
    c.q_open = ReadVecX(j.value("q_open", json::array()));
    c.q_grasp = ReadVecX(j.value("q_grasp", json::array()));
    c.opening = j.value("opening", 0.0);
    for (const auto& k : j.value("contacts", json::array())) {
      Contact contact;
      auto p = ReadVec(k.value("position", json()), "contact position");
      if (!p) return p.error();
      auto n = ReadVec(k.value("normal", json()), "contact normal");
      if (!n) return n.error();
      contact.p_OC_O = *p;
      contact.nhat_C_O = *n;
      contact.finger = IntFieldOr(k, "finger", 0);
      contact.triangle = IntFieldOr(k, "triangle", -1);
      contact.weight = k.value("weight", 1.0);
      c.contacts.push_back(contact);
    }
    const json f = j.value("filters", json::object());
    c.filters.contacts = ParseVerdict(f.value("contacts", ""));
    c.filters.collision = ParseVerdict(f.value("collision", ""));
    c.filters.reachability = ParseVerdict(f.value("reachability", ""));
    c.filters.force_closure = ParseVerdict(f.value("force_closure", ""));
    c.filters.reason = f.value("reason", "");
    const json m = j.value("metrics", json::object());
    c.quality.force_closure = m.value("force_closure", false);
    MetricsFromJson(m, &c.quality);
    c.quality.facet_contacts = IntFieldOr(m, "facet_contacts", 0);
    c.quality.wrench_count = IntFieldOr(m, "wrench_count", 0);
  } catch (const std::exception& e) {
    return Bad(std::string("candidate: ") + e.what());
  }
  return c;
}

GraspFile MakeGraspFile(const PlanningProblem& problem, const PlanResult& result, const std::string& gripper_arg,
                        const std::string& scene_path) {
  GraspFile file;
  auto& info = file.info;
  info.object = DescribeObject(problem);
  info.scene_path = scene_path;
  info.gripper_name = problem.gripper->profile.name;
  info.gripper_profile = gripper_arg.empty() ? std::string("parallel_jaw") : gripper_arg;
  for (const auto& jn : problem.gripper->joints) info.joint_names.push_back(jn.name);
  info.seed = result.params.value("seed", uint64_t{0});
  info.params = result.params;
  info.counts = result.counts;
  info.seconds = result.seconds;
  info.warnings = problem.warnings;
  info.notes = result.notes;
  info.version = Version();
  info.p_OScm_O = problem.object_mass.p_OScm_O;
  info.volume = problem.object_mass.volume;
  info.rho = problem.rho;
  file.candidates = result.candidates;
  return file;
}

json ObjectDescriptionToJson(const ObjectDescription& d) {
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return json{{"name", d.name},
              {"path", d.mesh_path},
              {"mesh_hash", d.mesh_hash},
              {"scale", d.scale},
              {"units", d.units},
              {"mass", optional(d.mass)},
              {"density", optional(d.density)},
              {"friction", optional(d.friction)},
              {"given_center_of_mass", d.p_OScm_O ? Vec(*d.p_OScm_O) : json(nullptr)}};
}

Expected<ObjectDescription> ObjectDescriptionFromJson(const json& o) {
  if (!o.is_object()) return Bad("object must be a JSON object");
  ObjectDescription d;
  auto text = [&](const char* key, std::string* out) -> Status {
    if (!o.contains(key) || o[key].is_null()) return Ok{};
    if (!o[key].is_string()) return Bad(std::string("object.") + key + " must be a string");
    *out = o[key].get<std::string>();
    return Ok{};
  };
  auto number = [&](const char* key, std::optional<double>* out) -> Status {
    if (!o.contains(key) || o[key].is_null()) return Ok{};
    if (!o[key].is_number() || !std::isfinite(o[key].get<double>()) || !(o[key].get<double>() > 0))
      return Bad(std::string("object.") + key + " must be a positive number or null");
    *out = o[key].get<double>();
    return Ok{};
  };
  for (auto st : {text("name", &d.name), text("path", &d.mesh_path), text("mesh_hash", &d.mesh_hash),
                  text("units", &d.units), number("mass", &d.mass), number("density", &d.density),
                  number("friction", &d.friction)})
    if (!st) return st.error();
  std::optional<double> scale;
  if (auto st = number("scale", &scale); !st) return st.error();
  d.scale = scale.value_or(1.0);
  if (o.contains("given_center_of_mass") && !o["given_center_of_mass"].is_null()) {
    auto com = ReadVec(o["given_center_of_mass"], "object.given_center_of_mass");
    if (!com) return com.error();
    d.p_OScm_O = *com;
  }
  return d;
}

ObjectDescription DescribeObject(const PlanningProblem& problem) {
  ObjectDescription d;
  d.name = problem.object_name;
  d.mesh_path = problem.scene.object_path;
  d.mesh_hash = problem.mesh_hash;
  d.scale = problem.scene.object_scale;
  d.units = d.scale == 0.01 ? "cm" : d.scale == 0.001 ? "mm" : "m";
  return d;
}

Status CheckObjectHash(const ObjectDescription& d, const std::string& loaded_hash, const std::string& loaded_from) {
  if (d.mesh_hash.empty() || d.mesh_hash == loaded_hash) return Ok{};
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.9g", d.scale);
  return MakeError(ErrorCode::kUnreadableFormat,
                   "object_mismatch: " + loaded_from + " at scale " + scale + " (units " + d.units + ") hashes to " + loaded_hash +
                       ", but the grasps were planned on a mesh hashing to " + d.mesh_hash +
                       ": another file, or a recorded scale that does not fit the mesh");
}

namespace {
json ObjectJson(const GraspFileInfo& i) {
  json o = ObjectDescriptionToJson(i.object);
  o["scene"] = i.scene_path;
  o["center_of_mass"] = Vec(i.p_OScm_O);
  o["volume"] = i.volume;
  o["rho"] = i.rho;
  return o;
}
}  // namespace

json GraspFileToJson(const GraspFile& file) {
  const auto& i = file.info;
  json candidates = json::array();
  for (const auto& c : file.candidates) candidates.push_back(CandidateToJson(c));
  return json{
      {"format", "graspcheck.grasps"},
      {"format_version", kGraspsFormatVersion},
      {"version", i.version},
      {"conventions",
       {{"X_OG", "pose of the palm frame G in the object frame O: position in m, quaternion_wxyz = [w, x, y, z]"},
        {"contacts", "object-frame positions (m); normals are unit and point INTO the object"},
        {"q", "joint values in the order of gripper.joints (m or rad); q_open = pregrasp, q_grasp = first touch"},
        {"opening", "m, pad-to-pad distance along the gripper's closing line at q_grasp"},
        {"verdicts", "pass | fail | skipped | not-evaluated"},
        {"ranking", "feasible candidates first by score (rank 0 = best), then the others; rank -1 = infeasible"}}},
      {"object", ObjectJson(i)},
      {"gripper", {{"name", i.gripper_name}, {"profile", i.gripper_profile}, {"joints", i.joint_names}}},
      {"seed", i.seed},
      {"params", i.params},
      {"counts", CountsToJson(i.counts)},
      {"time_seconds", i.seconds},
      {"warnings", i.warnings},
      {"notes", i.notes},
      {"candidates", candidates},
  };
}

Status WriteGraspFile(const GraspFile& file, const std::string& path) {
  return WriteFileAtomic(path, GraspFileToJson(file).dump(1) + "\n");
}

// A graspcheck grasps.json names its format as a string. Other files may carry a "format" of
// another type (a run's units/<key>/planned.json has a number there): not ours, and no throw.
namespace {
bool IsGraspsFile(const json& j) {
  if (!j.is_object()) return false;
  const auto f = j.find("format");
  return f != j.end() && f->is_string() && f->get<std::string>() == "graspcheck.grasps";
}
}  // namespace

Expected<GraspFile> ReadGraspFile(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  // The one safe parser: a bounded depth (a deep "object" used to overflow the stack when
  // copied), duplicate keys refused.
  auto parsed = ParseJsonText(*text, path);
  if (!parsed) return parsed.error();
  const json& j = *parsed;
  if (!IsGraspsFile(j)) return Bad(path + ": not a graspcheck grasps.json");
  GraspFile file;
  auto& i = file.info;
  try {
    const json o = j.value("object", json::object());
    auto object = ObjectDescriptionFromJson(o);
    if (!object) return Bad(path + ": " + object.error().message);
    i.object = std::move(*object);
    i.scene_path = o.value("scene", "");
    i.volume = o.value("volume", 0.0);
    i.rho = o.value("rho", 0.0);
    if (o.contains("center_of_mass")) {
      auto com = ReadVec(o["center_of_mass"], "object.center_of_mass");
      if (!com) return com.error();
      i.p_OScm_O = *com;
    }
    const json g = j.value("gripper", json::object());
    i.gripper_name = g.value("name", "");
    i.gripper_profile = g.value("profile", "");
    i.joint_names = g.value("joints", std::vector<std::string>{});
    i.seed = j.value("seed", uint64_t{0});
    i.params = j.value("params", json::object());
    i.counts = CountsFromJson(j.value("counts", json::object()));
    i.seconds = j.value("time_seconds", 0.0);
    i.warnings = j.value("warnings", std::vector<std::string>{});
    i.notes = j.value("notes", std::vector<std::string>{});
    i.version = j.value("version", "");
  } catch (const std::exception& e) {
    return Bad(path + ": " + e.what());
  }
  int index = 0;
  for (const auto& cj : j.value("candidates", json::array())) {
    auto c = CandidateFromJson(cj);
    if (!c) return Bad(path + ": candidates[" + std::to_string(index) + "]: " + c.error().message);
    file.candidates.push_back(std::move(c).value());
    index++;
  }
  return file;
}

Expected<std::vector<GraspCandidate>> ReadExternalGrasps(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  std::vector<GraspCandidate> out;
  const std::string ext = std::filesystem::path(path).extension().string();
  const std::string trimmed = Trim(*text);
  if (ext == ".json" || (!trimmed.empty() && (trimmed[0] == '[' || trimmed[0] == '{'))) {
    auto parsed = ParseJsonText(*text, path);
    if (!parsed) return parsed.error();
    const json& j = *parsed;
    if (IsGraspsFile(j)) {
      auto file = ReadGraspFile(path);
      if (!file) return file.error();
      return file->candidates;
    }
    const json list = j.is_object() ? j.value("grasps", json()) : j;
    if (!list.is_array()) return Bad(path + ": expected a list of grasps or {\"grasps\": [...]}");
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string where = path + ": grasps[" + std::to_string(k) + "]";
      if (!list[k].is_object() || !list[k].contains("position")) return Bad(where + " needs \"position\"");
      auto X = ParsePose(list[k], where);
      if (!X) return Bad(X.error().message);
      const double opening = list[k].contains("opening") && list[k]["opening"].is_number() ? list[k]["opening"].get<double>() : -1.0;
      if (!X->matrix().allFinite() || !std::isfinite(opening)) return MakeError(ErrorCode::kNonFiniteValue, where + " is not finite");
      out.push_back(ExternalCandidate(static_cast<int>(k), *X, opening));
    }
    return out;
  }
  // CSV.
  std::stringstream ss(*text);
  std::string line;
  std::map<std::string, int> col;
  int line_no = 0;
  while (std::getline(ss, line)) {
    line_no++;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = SplitCsv(line);
    if (col.empty()) {
      for (size_t k = 0; k < cells.size(); ++k) {
        std::string name = cells[k];
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return std::tolower(ch); });
        col[name] = static_cast<int>(k);
      }
      for (const char* need : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
        if (!col.count(need)) return Bad(path + ": CSV header must name x,y,z,qw,qx,qy,qz (missing " + need + ")");
      }
      continue;
    }
    auto get = [&](const std::string& name, double* v) -> bool {
      const int k = col[name];
      if (k >= static_cast<int>(cells.size())) return false;
      try {
        size_t used = 0;
        *v = std::stod(cells[k], &used);
        return used == cells[k].size();
      } catch (...) {
        return false;
      }
    };
    double x, y, z, qw, qx, qy, qz, opening = -1;
    if (!get("x", &x) || !get("y", &y) || !get("z", &z) || !get("qw", &qw) || !get("qx", &qx) || !get("qy", &qy) ||
        !get("qz", &qz)) {
      return Bad(path + ":" + std::to_string(line_no) + ": expected numbers in x,y,z,qw,qx,qy,qz");
    }
    if (col.count("opening") && !get("opening", &opening)) return Bad(path + ":" + std::to_string(line_no) + ": bad opening");
    Eigen::Quaterniond q(qw, qx, qy, qz);
    if (!(q.norm() > 1e-9) || !std::isfinite(x + y + z + opening))
      return Bad(path + ":" + std::to_string(line_no) + ": zero or non-finite quaternion or position");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    X.linear() = q.normalized().toRotationMatrix();
    out.push_back(ExternalCandidate(static_cast<int>(out.size()), X, opening));
  }
  if (col.empty()) return Bad(path + ": empty grasp file");
  return out;
}

}  // namespace graspcheck
