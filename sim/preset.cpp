// Presets: the strict loader and the runner (close once per close group, then every preset's
// disturbances from the settled grasp, judged by the preset's own rule).
#include "sim/preset.h"

#include <algorithm>
#include <fstream>
#include <mutex>
#include <sstream>

#include "planner/json_util.h"
#include "sim/close_phase_internal.h"
#include "sim/strict_json_internal.h"

namespace graspcheck {
namespace {

using namespace strict_json;

bool ValidName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

void ReadSources(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw StrictJsonError(where + " must be an array");
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    Known(j[i], w, {"field", "value", "source"});
    for (const char* k : {"field", "source"})
      if (!j[i].contains(k) || !j[i].at(k).is_string()) throw StrictJsonError(w + "." + k + " must be a string");
  }
}

// A preset's verdict from its branches (`close` ran and held).
nlohmann::json PresetVerdict(const ProtocolResult& close, const std::vector<BranchResult>& branches, const SuccessRule& rule) {
  nlohmann::json v;
  v["close"] = OutcomeName(close.outcome);
  v["closing_translation"] = close.closing_translation;
  v["closing_rotation"] = close.closing_rotation;
  nlohmann::json jb = nlohmann::json::array();
  int passed = 0;
  bool unstable = false;
  double fall = -1, max_t = 0, max_r = 0, sim_time = close.sim_time;
  for (const BranchResult& b : branches) {
    jb.push_back(ToJson(b));
    passed += b.passed ? 1 : 0;
    unstable = unstable || b.unstable;
    if (!b.passed && b.time_to_fail >= 0 && (fall < 0 || b.time_to_fail < fall)) fall = b.time_to_fail;
    max_t = std::max(max_t, b.max_translation);
    max_r = std::max(max_r, b.max_rotation);
    sim_time += b.sim_time;
  }
  const double fraction = branches.empty() ? 1.0 : static_cast<double>(passed) / branches.size();
  const bool held = close.outcome == Outcome::kHeld && !unstable && fraction >= rule.min_pass_fraction - 1e-12;
  const bool excluded = close.outcome == Outcome::kInvalidStart || close.outcome == Outcome::kUnstable || unstable;
  v["verdict"] = excluded ? "excluded" : held ? "held" : "failed";
  v["held"] = held && !excluded;
  v["pass_fraction"] = close.outcome == Outcome::kHeld ? fraction : 0.0;
  v["fall_time"] = fall;
  v["max_translation"] = max_t;
  v["max_rotation"] = max_r;
  v["sim_time"] = sim_time;
  v["branches"] = jb;
  if (close.outcome != Outcome::kHeld) v["detail"] = "close: " + close.detail;
  return v;
}

}  // namespace

nlohmann::json StandardPresetVerdict(const StandardProtocol& p, const TrialRecord& rec) {
  nlohmann::json v;
  bool held = rec.error.empty(), excluded = !rec.error.empty();
  double fall = -1, max_t = 0, max_r = 0, sim_time = 0;
  for (const std::string& name : p.protocols) {
    auto it = std::find_if(rec.protocols.begin(), rec.protocols.end(),
                           [&](const ProtocolResult& r) { return r.protocol == name; });
    if (it == rec.protocols.end()) {
      excluded = true;
      v["detail"] = "protocol " + name + " was not run";
      continue;
    }
    if (it->outcome == Outcome::kUnstable || it->outcome == Outcome::kInvalidStart) excluded = true;
    if (it->outcome != Outcome::kHeld) held = false;
    if (name == "close") {
      v["close"] = OutcomeName(it->outcome);
      v["closing_translation"] = it->closing_translation;
      v["closing_rotation"] = it->closing_rotation;
    } else {
      max_t = std::max(max_t, it->max_translation);
      max_r = std::max(max_r, it->max_rotation);
    }
    if (it->time_to_slip >= 0 && (fall < 0 || it->time_to_slip < fall)) fall = it->time_to_slip;
    sim_time += it->sim_time;
  }
  v["verdict"] = excluded ? "excluded" : held ? "held" : "failed";
  v["held"] = held && !excluded;
  v["fall_time"] = fall;
  v["max_translation"] = max_t;
  v["max_rotation"] = max_r;
  v["sim_time"] = sim_time;
  v["protocols"] = p.protocols;
  return v;
}

namespace {

nlohmann::json ExcludedPresetVerdict(const std::string& why) {
  return {{"verdict", "excluded"}, {"held", false}, {"detail", why}};
}

}  // namespace

bool Preset::Standard() const {
  return std::any_of(disturbances.begin(), disturbances.end(), [](const Disturbance& d) { return d.kind == "standard"; });
}

Expected<Preset> PresetFromJson(const nlohmann::json& j, const std::string& origin) {
  try {
    const std::string where = "preset " + origin;
    Known(j, where, {"name", "description", "engine", "sources", "world", "material", "disturbances", "success"});
    Preset p;
    p.name = StringOr(j, where, "name", {}, "");
    if (!ValidName(p.name)) throw StrictJsonError(where + ".name must be 1-64 of [a-z0-9_] (got \"" + p.name + "\")");
    p.description = StringOr(j, where, "description", {}, "");
    p.engine = StringOr(j, where, "engine", {}, "");
    if (j.contains("sources")) {
      ReadSources(j.at("sources"), where + ".sources");
      p.sources = j.at("sources");
    } else {
      p.sources = nlohmann::json::array();
    }
    if (j.contains("world")) {
      const auto& w = j.at("world");
      Known(w, where + ".world", {"time_step"});
      // Bullet's world is built for fixed steps up to 20 ms (MakeSimContext).
      p.time_step = NumberOr(w, where + ".world", "time_step", 1e-5, 0.02, -1);
    }
    if (j.contains("material")) {
      const auto& m = j.at("material");
      Known(m, where + ".material", {"friction", "mass", "density"});
      p.friction = NumberOr(m, where + ".material", "friction", 0.0, 100.0, -1);
      p.mass = NumberOr(m, where + ".material", "mass", 1e-6, 1e4, -1);
      p.density = NumberOr(m, where + ".material", "density", 1e-3, 1e5, -1);
      if (p.mass > 0 && p.density > 0)
        throw StrictJsonError(where + ".material: give mass or density, not both");
    }
    const auto& ds = RequiredArray(j, where, "disturbances");
    for (size_t i = 0; i < ds.size(); ++i) {
      auto d = DisturbanceFromJson(ds[i], where + ".disturbances[" + std::to_string(i) + "]");
      if (!d) return d.error();
      p.disturbances.push_back(*d);
    }
    const bool standard = p.Standard();
    if (standard && p.disturbances.size() != 1)
      throw StrictJsonError(where + ".disturbances: a 'standard' disturbance must be the only one");
    if (standard && (p.time_step > 0 || p.friction >= 0 || p.mass > 0 || p.density > 0))
      throw StrictJsonError(where + ": a 'standard' preset reads the run's own record; it takes no world or material");
    if (j.contains("success")) {
      auto r = SuccessRuleFromJson(j.at("success"), where + ".success");
      if (!r) return r.error();
      p.success = *r;
    } else if (!standard) {
      throw StrictJsonError(where + ": missing field 'success'");
    }
    return p;
  } catch (const StrictJsonError& e) {
    return MakeError(ErrorCode::kInvalidPreset, e.what());
  }
}

Expected<Preset> LoadPresetFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return MakeError(ErrorCode::kFileNotFound, "cannot open preset file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  // The one safe parser (planner/json_util.h): nesting bounded (a deep "sources" was copied,
  // recursively), duplicate keys refused.
  auto j = ParseJsonText(ss.str(), "preset " + path, ErrorCode::kInvalidPreset);
  if (!j) return j.error();
  return PresetFromJson(*j, path);
}

nlohmann::json ToJson(const Preset& p) {
  nlohmann::json ds = nlohmann::json::array();
  for (const auto& d : p.disturbances) ds.push_back(ToJson(d));
  return {{"name", p.name},       {"description", p.description}, {"engine", p.engine},
          {"time_step", p.time_step}, {"friction", p.friction}, {"mass", p.mass},
          {"density", p.density}, {"disturbances", ds},           {"success", ToJson(p.success)}};
}

SimParams PresetSimParams(const Preset& p, const SimParams& base) {
  SimParams s = base;
  if (p.time_step > 0) s.world.time_step = p.time_step;
  if (p.friction >= 0) s.material.friction = p.friction;
  if (p.mass > 0) {
    s.material.mass_override = p.mass;
  } else if (p.density > 0) {
    s.material.density = p.density;
    s.material.mass_override = 0;
  }
  s.record_states = false;
  return s;
}

struct PresetRunner::Group {
  SimParams params;
  std::string key;
  std::mutex mutex;
  std::vector<std::shared_ptr<SimContext>> pool;
};

PresetRunner::~PresetRunner() = default;

Expected<std::shared_ptr<PresetRunner>> PresetRunner::Make(std::shared_ptr<const GripperModel> gripper,
                                                           SimObject object, const SimParams& base,
                                                           std::vector<Preset> presets) {
  std::shared_ptr<PresetRunner> r(new PresetRunner());
  r->gripper_ = std::move(gripper);
  r->object_ = std::move(object);
  for (size_t i = 0; i < presets.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (presets[i].name == presets[k].name)
        return MakeError(ErrorCode::kInvalidArgument, "preset '" + presets[i].name + "' is given twice");
  r->presets_ = std::move(presets);
  for (const Preset& p : r->presets_) {
    if (p.Standard()) {
      r->group_of_.push_back(-1);
      continue;
    }
    const SimParams sp = PresetSimParams(p, base);
    const nlohmann::json key_json = {sp.world.ToJson(), sp.material.ToJson(), sp.outcome.ToJson(), sp.close.ToJson()};
    const std::string key = key_json.dump();
    int g = -1;
    for (size_t k = 0; k < r->groups_.size(); ++k)
      if (r->groups_[k]->key == key) g = static_cast<int>(k);
    if (g < 0) {
      auto group = std::make_unique<Group>();
      group->params = sp;
      group->key = key;
      // One context up front: a bad parameter set is an error now, not in every trial.
      auto ctx = MakeSimContext(r->gripper_, r->object_, sp);
      if (!ctx) return MakeError(ctx.error().code, "preset '" + p.name + "': " + ctx.error().message);
      group->pool.push_back(*ctx);
      r->groups_.push_back(std::move(group));
      g = static_cast<int>(r->groups_.size()) - 1;
    }
    r->group_of_.push_back(g);
  }
  return r;
}

nlohmann::json PresetRunner::Run(const GraspCandidate& grasp, const TrialRecord& standard) const {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < presets_.size(); ++i)
    if (group_of_[i] < 0) out[presets_[i].name] = StandardPresetVerdict(std::get<StandardProtocol>(presets_[i].disturbances[0].params), standard);
  for (size_t g = 0; g < groups_.size(); ++g) {
    Group& group = *groups_[g];
    std::shared_ptr<SimContext> ctx;
    {
      std::lock_guard<std::mutex> lock(group.mutex);
      if (!group.pool.empty()) {
        ctx = group.pool.back();
        group.pool.pop_back();
      }
    }
    if (!ctx) {
      auto made = MakeSimContext(gripper_, object_, group.params);
      if (!made) {
        for (size_t i = 0; i < presets_.size(); ++i)
          if (group_of_[i] == static_cast<int>(g)) out[presets_[i].name] = ExcludedPresetVerdict(made.error().ToString());
        continue;
      }
      ctx = *made;
    }
    const GripperModel& gm = *ctx->gripper;
    if (!standard.error.empty() || (grasp.q_open.size() != 0 && grasp.q_open.size() != gm.num_joints())) {
      for (size_t i = 0; i < presets_.size(); ++i)
        if (group_of_[i] == static_cast<int>(g))
          out[presets_[i].name] = ExcludedPresetVerdict(standard.error.empty() ? "q_open does not fit the gripper" : standard.error);
    } else {
      SettledGrasp settled;
      const ProtocolResult close = CloseAndSettle(*ctx, grasp, &settled, nullptr);
      // The rule's references: the settled grasp, or the planned pose relative to the palm.
      Eigen::Vector3d p_settled = Eigen::Vector3d::Zero();
      Eigen::Matrix3d R_settled = Eigen::Matrix3d::Identity();
      if (settled.held) {
        BulletWorld w(*ctx);
        w.Restore(settled.state);
        const Eigen::Isometry3d X_GO = w.X_WG().inverse() * w.X_WO();
        p_settled = X_GO * ctx->object.mass.p_OScm_O;
        R_settled = X_GO.linear();
      }
      const Eigen::Isometry3d& X_WG_grasp = grasp.X_OG;  // W = O at the start
      const Eigen::Vector3d p_planned = X_WG_grasp.inverse() * ctx->object.mass.p_OScm_O;
      const Eigen::Matrix3d R_planned = X_WG_grasp.linear().transpose();
      for (size_t i = 0; i < presets_.size(); ++i) {
        if (group_of_[i] != static_cast<int>(g)) continue;
        const Preset& p = presets_[i];
        std::vector<BranchResult> branches;
        if (settled.held) {
          for (const Disturbance& d : p.disturbances) {
            const SuccessRule& rule = d.success ? *d.success : p.success;
            const bool planned = rule.reference == "planned";
            BranchEnv env{*ctx, settled, planned ? p_planned : p_settled, planned ? R_planned : R_settled, rule};
            auto b = RunDisturbance(env, d);
            branches.insert(branches.end(), b.begin(), b.end());
          }
        }
        nlohmann::json v = PresetVerdict(close, branches, p.success);
        v["time_step"] = ctx->params.world.time_step;
        v["friction"] = ctx->friction;
        v["mass"] = ctx->object_mass;
        out[p.name] = std::move(v);
      }
    }
    std::lock_guard<std::mutex> lock(group.mutex);
    group.pool.push_back(ctx);
  }
  return out;
}

}  // namespace graspcheck
