// The disturbance kinds of the presets: one table row per kind (name, reader, writer, runner).
#include "sim/protocol_registry.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "sim/close_phase_internal.h"
#include "sim/strict_json_internal.h"

namespace graspcheck {
namespace {

using namespace strict_json;

constexpr double kStandardGravity = 9.81;  // m/s^2, the unit of a force segment's factor
constexpr double kMaxDuration = 60.0;      // s, per segment / direction / waypoint
constexpr double kMaxOffset = 10.0;        // m, palm waypoint offsets
constexpr double kMaxAcceleration = 1e3;   // m/s^2, gravity vectors and magnitudes

double RotationAngle(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)); }

// ---- readers and writers ----------------------------------------------------------------

Disturbance ReadForce(const nlohmann::json& j, const std::string& where) {
  Known(j, where, {"kind", "segments", "sequential", "gravity", "frame"});
  ForceProtocol p;
  p.frame = StringOr(j, where, "frame", {"world", "palm"}, p.frame);
  p.sequential = BoolOr(j, where, "sequential", false);
  if (j.contains("gravity")) p.gravity_W = Vector3(j.at("gravity"), Field(where, "gravity"), kMaxAcceleration);
  const auto& segs = RequiredArray(j, where, "segments");
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string w = where + ".segments[" + std::to_string(i) + "]";
    Known(segs[i], w, {"duration", "direction", "factor"});
    ForceSegment s;
    s.duration = RequiredNumber(segs[i], w, "duration", 1e-3, kMaxDuration);
    if (!segs[i].contains("direction")) throw StrictJsonError(w + ": missing field 'direction'");
    s.direction = Direction(segs[i].at("direction"), Field(w, "direction"));
    s.factor = RequiredNumber(segs[i], w, "factor", 0.0, 1e3);
    p.segments.push_back(s);
  }
  return {"force", p, nullptr};
}

nlohmann::json WriteForce(const DisturbanceParams& v) {
  const auto& p = std::get<ForceProtocol>(v);
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : p.segments)
    segs.push_back({{"duration", s.duration}, {"direction", Vec(s.direction)}, {"factor", s.factor}});
  return {{"kind", "force"}, {"segments", segs}, {"sequential", p.sequential}, {"gravity", Vec(p.gravity_W)},
          {"frame", p.frame}};
}

Disturbance ReadGravity(const nlohmann::json& j, const std::string& where) {
  Known(j, where, {"kind", "directions", "gravity", "duration"});
  GravityProtocol p;
  p.gravity = NumberOr(j, where, "gravity", 0.0, kMaxAcceleration, p.gravity);
  p.duration = RequiredNumber(j, where, "duration", 1e-3, kMaxDuration);
  const auto& dirs = RequiredArray(j, where, "directions");
  for (size_t i = 0; i < dirs.size(); ++i)
    p.directions_W.push_back(Direction(dirs[i], where + ".directions[" + std::to_string(i) + "]"));
  return {"gravity", p, nullptr};
}

nlohmann::json WriteGravity(const DisturbanceParams& v) {
  const auto& p = std::get<GravityProtocol>(v);
  nlohmann::json dirs = nlohmann::json::array();
  for (const auto& d : p.directions_W) dirs.push_back(Vec(d));
  return {{"kind", "gravity"}, {"directions", dirs}, {"gravity", p.gravity}, {"duration", p.duration}};
}

Disturbance ReadPalmPath(const nlohmann::json& j, const std::string& where) {
  Known(j, where, {"kind", "waypoints", "gravity"});
  PalmPathProtocol p;
  if (j.contains("gravity")) p.gravity_W = Vector3(j.at("gravity"), Field(where, "gravity"), kMaxAcceleration);
  const auto& wps = RequiredArray(j, where, "waypoints");
  for (size_t i = 0; i < wps.size(); ++i) {
    const std::string w = where + ".waypoints[" + std::to_string(i) + "]";
    Known(wps[i], w, {"duration", "offset"});
    PalmWaypoint wp;
    wp.duration = RequiredNumber(wps[i], w, "duration", 1e-3, kMaxDuration);
    if (!wps[i].contains("offset")) throw StrictJsonError(w + ": missing field 'offset'");
    wp.offset_W = Vector3(wps[i].at("offset"), Field(w, "offset"), kMaxOffset);
    p.waypoints.push_back(wp);
  }
  return {"palm_path", p, nullptr};
}

nlohmann::json WritePalmPath(const DisturbanceParams& v) {
  const auto& p = std::get<PalmPathProtocol>(v);
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : p.waypoints) wps.push_back({{"duration", w.duration}, {"offset", Vec(w.offset_W)}});
  return {{"kind", "palm_path"}, {"waypoints", wps}, {"gravity", Vec(p.gravity_W)}, {"profile", "minimum jerk per waypoint"}};
}

Disturbance ReadStandard(const nlohmann::json& j, const std::string& where) {
  Known(j, where, {"kind", "protocols"});
  StandardProtocol p;
  if (j.contains("protocols")) {
    const auto& v = RequiredArray(j, where, "protocols");
    p.protocols.clear();
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string name = where + ".protocols[" + std::to_string(i) + "]";
      if (!v[i].is_string()) throw StrictJsonError(name + " must be a string");
      const std::string s = v[i].get<std::string>();
      if (!FindProtocol(s)) throw StrictJsonError(name + " must be one of " + Join(AllProtocols()) + " (got \"" + s + "\")");
      p.protocols.push_back(s);
    }
  }
  return {"standard", p, nullptr};
}

nlohmann::json WriteStandard(const DisturbanceParams& v) {
  return {{"kind", "standard"}, {"protocols", std::get<StandardProtocol>(v).protocols}};
}

// ---- running ------------------------------------------------------------------------------

// One branch: a duration, what to command before each step (phase time at the END of the step),
// the object's gravity, and whether its load is constant (then an object at rest may stop early).
struct BranchSpec {
  std::string name;
  double duration = 0;
  Eigen::Vector3d gravity_W = Eigen::Vector3d::Zero();
  bool constant_load = false;
  std::function<void(BulletWorld&, double)> command;
};

struct RelativePose {
  Eigen::Vector3d p;   // COM in G
  Eigen::Matrix3d R;   // R_GO
};
RelativePose Relative(const BulletWorld& w, const SimContext& ctx) {
  const Eigen::Isometry3d X_GO = w.X_WG().inverse() * w.X_WO();
  return {X_GO * ctx.object.mass.p_OScm_O, X_GO.linear()};
}

bool ThresholdsHold(const SuccessRule& rule, double trans, double rot) {
  return (rule.max_translation < 0 || trans <= rule.max_translation) && (rule.max_rotation < 0 || rot <= rule.max_rotation);
}

// Steps `w` (already set up) through `spec`, judging it by env.rule.
BranchResult RunBranch(const BranchEnv& env, BulletWorld& w, const BranchSpec& spec) {
  const SimContext& ctx = env.ctx;
  const OutcomeParams& op = ctx.params.outcome;
  const SuccessRule& rule = env.rule;
  const double dt = ctx.params.world.time_step;
  BranchResult r;
  r.name = spec.name;
  const int total = static_cast<int>(std::ceil(spec.duration / dt - 1e-9));
  const int drop_steps = std::max(1, static_cast<int>(std::ceil(op.drop_time / dt)));
  const int stationary_steps = std::max(1, static_cast<int>(std::ceil(op.stationary_time / dt)));
  const double z0 = (w.X_WO() * ctx.object.mass.p_OScm_O).z();
  RelativePose prev = Relative(w, ctx);
  int no_contact = 0, stationary = 0;
  const int fingers = static_cast<int>(ctx.gripper->profile.fingers.size());
  for (int k = 1; k <= total; ++k) {
    const double t = k * dt;
    spec.command(w, t);
    if (auto st = w.Step(); !st.ok() || !w.Finite()) {
      r.unstable = true;
      r.detail = st.ok() ? "non-finite state" : st.error().message;
      break;
    }
    r.steps = k;
    r.sim_time = t;
    const double speed = w.object_velocity().norm(), spin = w.object_angular_velocity().norm();
    const ContactSummary c = w.Contacts();
    if (speed > op.max_speed || spin > op.max_angular_speed || c.min_distance < -op.max_penetration) {
      r.unstable = true;
      r.detail = "diverged (speed " + std::to_string(speed) + " m/s, penetration " + std::to_string(-c.min_distance) + " m)";
      break;
    }
    const RelativePose now = Relative(w, ctx);
    r.end_translation = (now.p - env.p_GScm_G_ref).norm();
    r.end_rotation = RotationAngle(env.R_GO_ref.transpose() * now.R);
    r.max_translation = std::max(r.max_translation, r.end_translation);
    r.max_rotation = std::max(r.max_rotation, r.end_rotation);
    r.rise = (w.X_WO() * ctx.object.mass.p_OScm_O).z() - z0;
    r.contact_end = c.points > 0;
    r.all_fingers_end = true;
    for (int f = 0; f < fingers; ++f)
      if (c.finger_points[f] == 0) r.all_fingers_end = false;
    if (rule.throughout && !ThresholdsHold(rule, r.end_translation, r.end_rotation)) {
      r.time_to_fail = t;
      r.detail = "beyond the thresholds at " + std::to_string(t) + " s";
      break;
    }
    // It left the hand: no contact for drop_time and beyond the slip distance from the settled
    // grasp (the object is free: nothing brings it back into the hand).
    no_contact = c.points == 0 ? no_contact + 1 : 0;
    if (no_contact >= drop_steps && r.end_translation > op.slip_translation) {
      r.time_to_fail = t;
      r.detail = "the object left the hand at " + std::to_string(t) + " s";
      break;
    }
    const double rel_speed = (now.p - prev.p).norm() / dt;
    const double rel_spin = RotationAngle(prev.R.transpose() * now.R) / dt;
    prev = now;
    stationary = (rel_speed < op.stationary_speed && rel_spin < op.stationary_angular_speed) ? stationary + 1 : 0;
    if (spec.constant_load && op.early_stop && t >= 0.05 && stationary >= stationary_steps && c.points > 0) {
      r.early_stop = true;
      break;
    }
  }
  if (r.unstable) return r;
  const bool thresholds = rule.throughout ? ThresholdsHold(rule, r.max_translation, r.max_rotation)
                                          : ThresholdsHold(rule, r.end_translation, r.end_rotation);
  const bool contact = rule.contact == "none" || (rule.contact == "any" ? r.contact_end : r.all_fingers_end);
  const bool rise = rule.min_rise < 0 || r.rise >= rule.min_rise;
  r.passed = r.time_to_fail < 0 && thresholds && contact && rise;
  if (!r.passed && r.time_to_fail < 0) {
    r.time_to_fail = r.sim_time;
    r.detail = std::string(!thresholds ? "beyond the thresholds" : !contact ? "contact rule not met" : "did not rise enough") +
               " at the end";
  }
  return r;
}

// A fresh world from the settled grasp, the palm held at its settled pose.
std::vector<BranchResult> RunForce(const BranchEnv& env, const Disturbance& d) {
  const auto& p = std::get<ForceProtocol>(d.params);
  const double weight = env.ctx.object_mass * kStandardGravity;
  std::vector<BranchResult> out;
  const Eigen::Matrix3d R_WF = p.frame == "palm" ? Eigen::Matrix3d(env.settled.X_WG.linear()) : Eigen::Matrix3d::Identity();
  auto force_at = [&](const ForceSegment& s) -> Eigen::Vector3d { return s.factor * weight * (R_WF * s.direction); };
  if (p.sequential) {
    BranchSpec spec;
    spec.name = "sequence";
    for (const auto& s : p.segments) spec.duration += s.duration;
    spec.gravity_W = p.gravity_W;
    spec.command = [&](BulletWorld& w, double t) {
      double t0 = 0;
      const ForceSegment* seg = &p.segments.back();
      for (const auto& s : p.segments) {
        if (t <= t0 + s.duration + 1e-12) {
          seg = &s;
          break;
        }
        t0 += s.duration;
      }
      w.SetObjectWrench(force_at(*seg), Eigen::Vector3d::Zero());
      w.CommandPalm(env.settled.X_WG);
    };
    BulletWorld w(env.ctx);
    StartSettledBranch(w, env.ctx, env.settled, p.gravity_W);
    out.push_back(RunBranch(env, w, spec));
    return out;
  }
  for (size_t i = 0; i < p.segments.size(); ++i) {
    const ForceSegment& s = p.segments[i];
    BranchSpec spec;
    spec.name = "force " + std::to_string(i + 1);
    spec.duration = s.duration;
    spec.gravity_W = p.gravity_W;
    spec.constant_load = true;
    spec.command = [&](BulletWorld& w, double) {
      w.SetObjectWrench(force_at(s), Eigen::Vector3d::Zero());
      w.CommandPalm(env.settled.X_WG);
    };
    BulletWorld w(env.ctx);
    StartSettledBranch(w, env.ctx, env.settled, p.gravity_W);
    out.push_back(RunBranch(env, w, spec));
  }
  return out;
}

std::string AxisName(const Eigen::Vector3d& d) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(std::abs(d[i]) - 1.0) < 1e-12) return std::string(d[i] > 0 ? "+" : "-") + "xyz"[i];
  return nlohmann::json(Vec(d)).dump();
}

std::vector<BranchResult> RunGravity(const BranchEnv& env, const Disturbance& d) {
  const auto& p = std::get<GravityProtocol>(d.params);
  std::vector<BranchResult> out;
  for (const Eigen::Vector3d& dir : p.directions_W) {
    BranchSpec spec;
    spec.name = AxisName(dir);
    spec.duration = p.duration;
    spec.gravity_W = p.gravity * dir;
    spec.constant_load = true;
    spec.command = [&](BulletWorld& w, double) { w.CommandPalm(env.settled.X_WG); };
    BulletWorld w(env.ctx);
    StartSettledBranch(w, env.ctx, env.settled, spec.gravity_W);
    out.push_back(RunBranch(env, w, spec));
  }
  return out;
}

std::vector<BranchResult> RunPalmPath(const BranchEnv& env, const Disturbance& d) {
  const auto& p = std::get<PalmPathProtocol>(d.params);
  BranchSpec spec;
  spec.name = "path";
  for (const auto& wp : p.waypoints) spec.duration += wp.duration;
  spec.gravity_W = p.gravity_W;
  spec.command = [&](BulletWorld& w, double t) {
    Eigen::Vector3d from = Eigen::Vector3d::Zero(), offset = p.waypoints.back().offset_W;
    double t0 = 0;
    for (const auto& wp : p.waypoints) {
      if (t <= t0 + wp.duration + 1e-12) {
        const double tau = std::clamp((t - t0) / wp.duration, 0.0, 1.0);
        const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);  // minimum jerk
        offset = from + s * (wp.offset_W - from);
        break;
      }
      t0 += wp.duration;
      from = wp.offset_W;
    }
    Eigen::Isometry3d X = env.settled.X_WG;
    X.translation() += offset;
    w.CommandPalm(X);
  };
  BulletWorld w(env.ctx);
  StartSettledBranch(w, env.ctx, env.settled, p.gravity_W);
  return {RunBranch(env, w, spec)};
}

struct Kind {
  const char* name;
  Disturbance (*read)(const nlohmann::json&, const std::string&);
  nlohmann::json (*write)(const DisturbanceParams&);
  std::vector<BranchResult> (*run)(const BranchEnv&, const Disturbance&);  // null: not simulated
};

// The registry: every disturbance kind, listed once.
const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> kinds = {
      {"force", ReadForce, WriteForce, RunForce},
      {"gravity", ReadGravity, WriteGravity, RunGravity},
      {"palm_path", ReadPalmPath, WritePalmPath, RunPalmPath},
      {"standard", ReadStandard, WriteStandard, nullptr},
  };
  return kinds;
}

const Kind* FindKind(const std::string& name) {
  for (const Kind& k : Kinds())
    if (name == k.name) return &k;
  return nullptr;
}

}  // namespace

const std::vector<std::string>& ProtocolKindNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Kind& k : Kinds()) v.push_back(k.name);
    return v;
  }();
  return names;
}

Expected<Disturbance> DisturbanceFromJson(const nlohmann::json& j, const std::string& where) {
  try {
    if (!j.is_object()) throw StrictJsonError(where + " must be an object");
    const std::string kind = StringOr(j, where, "kind", ProtocolKindNames(), "");
    if (kind.empty()) throw StrictJsonError(where + ": missing field 'kind' (one of " + Join(ProtocolKindNames()) + ")");
    nlohmann::json fields = j;
    fields.erase("success");
    Disturbance d = FindKind(kind)->read(fields, where);
    if (j.contains("success")) {
      auto rule = SuccessRuleFromJson(j.at("success"), where + ".success");
      if (!rule) return rule.error();
      d.success = std::make_shared<const SuccessRule>(*rule);
    }
    return d;
  } catch (const StrictJsonError& e) {
    return MakeError(ErrorCode::kInvalidPreset, e.what());
  }
}

nlohmann::json ToJson(const Disturbance& d) {
  nlohmann::json j = FindKind(d.kind)->write(d.params);
  if (d.success) j["success"] = ToJson(*d.success);
  return j;
}

std::vector<BranchResult> RunDisturbance(const BranchEnv& env, const Disturbance& d) {
  const Kind* k = FindKind(d.kind);
  return k && k->run ? k->run(env, d) : std::vector<BranchResult>{};
}

Expected<SuccessRule> SuccessRuleFromJson(const nlohmann::json& j, const std::string& where) {
  try {
    Known(j, where, {"reference", "max_translation", "max_rotation_deg", "throughout", "contact", "min_rise",
                     "min_pass_fraction"});
    SuccessRule r;
    r.reference = StringOr(j, where, "reference", {"settled", "planned"}, r.reference);
    r.max_translation = NumberOr(j, where, "max_translation", 0.0, 100.0, -1);
    const double deg = NumberOr(j, where, "max_rotation_deg", 0.0, 360.0, -1);
    r.max_rotation = deg < 0 ? -1 : deg * 3.14159265358979323846 / 180.0;
    r.throughout = BoolOr(j, where, "throughout", false);
    r.contact = StringOr(j, where, "contact", {"none", "any", "all_fingers"}, r.contact);
    r.min_rise = NumberOr(j, where, "min_rise", 0.0, 100.0, -1);
    r.min_pass_fraction = NumberOr(j, where, "min_pass_fraction", 1e-9, 1.0, 1.0);
    return r;
  } catch (const StrictJsonError& e) {
    return MakeError(ErrorCode::kInvalidPreset, e.what());
  }
}

nlohmann::json ToJson(const SuccessRule& r) {
  return {{"reference", r.reference},   {"max_translation", r.max_translation}, {"max_rotation", r.max_rotation},
          {"throughout", r.throughout}, {"contact", r.contact},                 {"min_rise", r.min_rise},
          {"min_pass_fraction", r.min_pass_fraction}};
}

nlohmann::json ToJson(const BranchResult& b) {
  return {{"name", b.name},
          {"passed", b.passed},
          {"unstable", b.unstable},
          {"max_translation", b.max_translation},
          {"max_rotation", b.max_rotation},
          {"end_translation", b.end_translation},
          {"end_rotation", b.end_rotation},
          {"rise", b.rise},
          {"contact_end", b.contact_end},
          {"all_fingers_end", b.all_fingers_end},
          {"time_to_fail", b.time_to_fail},
          {"sim_time", b.sim_time},
          {"steps", b.steps},
          {"early_stop", b.early_stop},
          {"detail", b.detail}};
}

}  // namespace graspcheck
