#include "sim/sim_params.h"

#include <cmath>
#include <iterator>

#include "planner/json_util.h"
#include "planner/settings.h"
#include "sim/protocol_registry.h"

namespace graspcheck {
namespace {
nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

nlohmann::json WorldParams::ToJson() const {
  return {{"engine", "bullet-float64"},
          {"time_step", time_step},
          {"solver", "btMultiBodyConstraintSolver (sequential impulse)"},
          {"solver_iterations", solver_iterations},
          {"residual_threshold", residual_threshold},
          {"erp", erp},
          {"erp2", erp2},
          {"split_impulse", split_impulse},
          {"split_impulse_penetration_threshold", split_impulse_penetration_threshold},
          {"linear_slop", linear_slop},
          {"warmstarting_factor", warmstarting_factor},
          {"articulated_warmstarting", articulated_warmstarting},
          {"contact_generation", prune_edge_pairs
                                     ? "polyhedral SAT (initializePolyhedralFeatures, m_enableSatConvex), edge pairs pruned on the Gauss map"
                                     : "polyhedral SAT (initializePolyhedralFeatures, m_enableSatConvex)"},
          {"collision_margin", collision_margin},
          {"restitution", restitution},
          {"contact_stiffness", contact_stiffness},
          {"contact_damping", contact_damping},
          {"cone_friction", cone_friction},
          {"sleeping", false},
          {"ccd", false},
          {"damping", 0.0},
          {"palm_mass", palm_mass},
          {"min_link_mass", min_link_mass},
          {"gear_erp", gear_erp},
          {"max_link_speed", max_link_speed},
          {"hand_gravity", false}};
}

nlohmann::json MaterialParams::ToJson() const {
  return {{"density", density}, {"mass_override", mass_override}, {"friction", friction}, {"grip_force", grip_force}};
}

nlohmann::json OutcomeParams::ToJson() const {
  return {{"slip_translation", slip_translation},
          {"slip_rotation", slip_rotation},
          {"contact_distance", contact_distance},
          {"drop_time", drop_time},
          {"after_slip_time", after_slip_time},
          {"max_speed", max_speed},
          {"max_angular_speed", max_angular_speed},
          {"max_penetration", max_penetration},
          {"sample_period", sample_period},
          {"stationary_speed", stationary_speed},
          {"stationary_angular_speed", stationary_angular_speed},
          {"stationary_time", stationary_time},
          {"creep_margin", creep_margin},
          {"early_stop", early_stop}};
}

nlohmann::json CloseParams::ToJson() const {
  return {{"approach_speed", approach_speed}, {"fast_close_speed", fast_close_speed},
          {"slow_close_speed", slow_close_speed}, {"slow_zone", slow_zone},
          {"max_close_time", max_close_time}, {"force_ramp_time", force_ramp_time}, {"stall_speed", stall_speed},
          {"stall_time", stall_time}, {"settle_time", settle_time}, {"max_settle_time", max_settle_time},
          {"start_penetration_tolerance", start_penetration_tolerance}, {"rule", rule}, {"gravity", 0.0}};
}

nlohmann::json Gravity6Params::ToJson() const {
  return {{"gravity", gravity}, {"hold_time", hold_time}, {"min_time", min_time},
          {"directions", std::vector<std::string>(std::begin(kGravity6Directions), std::end(kGravity6Directions))},
          {"frame", "world"}};
}

nlohmann::json ShakeParams::ToJson() const {
  return {{"gravity", gravity},
          {"translation_amplitude", Vec(translation_amplitude)},
          {"translation_frequency", Vec(translation_frequency)},
          {"rotation_amplitude", Vec(rotation_amplitude)},
          {"rotation_frequency", Vec(rotation_frequency)},
          {"duration", duration},
          {"profile", "A (1 - cos 2 pi f t) along / about the palm axes"}};
}

nlohmann::json WrenchParams::ToJson() const {
  return {{"directions", directions}, {"seed", seed}, {"rho", rho}, {"ramp_rate", ramp_rate},
          {"max_magnitude", max_magnitude}, {"slip_translation", slip_translation},
          {"slip_rotation", slip_rotation}, {"gravity", 0.0}};
}

nlohmann::json LiftParams::ToJson() const {
  return {{"gravity", gravity}, {"height", height}, {"lift_time", lift_time}, {"hold_time", hold_time},
          {"profile", "minimum jerk"}};
}

nlohmann::json SimParams::ToJson() const {
  nlohmann::json j = {{"world", world.ToJson()}, {"material", material.ToJson()}, {"outcome", outcome.ToJson()}};
  for (const ProtocolInfo& p : Protocols()) j[p.name] = p.params(*this);
  return j;
}

Status ValidateSimParams(const SimParams& p) {
  const double dt = p.world.time_step;
  auto bad = [](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "sim parameter " + what); };
  // The ranges of planner/settings.h's rows (the flags' and the suite's).
  if (Status st = CheckSetting(settings::kTimeStep, dt, "sim parameter world.time_step"); !st.ok()) return st;
  if (Status st = CheckSetting(settings::kSolverIterations, p.world.solver_iterations, "sim parameter world.solver_iterations"); !st.ok())
    return st;
  if (!(p.material.density > 0) && !(p.material.mass_override > 0))
    return bad("material.density must be > 0 kg/m^3 (or mass_override > 0)");
  if (p.wrench.directions < 1) return bad("wrench.directions must be >= 1");
  if (!(p.wrench.ramp_rate > 0) || !(p.wrench.max_magnitude > 0))
    return bad("wrench.ramp_rate and wrench.max_magnitude must be > 0");
  const struct { const char* name; double seconds; } durations[] = {
      {"close.max_close_time", p.close.max_close_time}, {"gravity6.hold_time", p.gravity6.hold_time},
      {"shake.duration", p.shake.duration},             {"lift.lift_time", p.lift.lift_time},
      {"lift.hold_time", p.lift.hold_time},
      {"wrench (max_magnitude / ramp_rate)", p.wrench.max_magnitude / p.wrench.ramp_rate}};
  for (const auto& d : durations) {
    if (!(d.seconds > 0) || !(d.seconds / dt <= kMaxProtocolSteps))
      return bad(std::string(d.name) + " must be > 0 s and at most " + std::to_string(static_cast<long>(kMaxProtocolSteps)) +
                 " time steps, got " + std::to_string(d.seconds) + " s");
  }
  return Ok{};
}

Status ApplySimOverrides(const nlohmann::json& j, const std::string& file, const std::string& pointer, SimParams* p) {
  JsonFields f(j, file, pointer);
  // Keys and ranges are planner/settings.h's rows (docs/cli.md), shared with the flags.
  f.Setting(settings::kTimeStep, &p->world.time_step).Setting(settings::kSolverIterations, &p->world.solver_iterations);
  f.Setting(settings::kDensity, &p->material.density).Setting(settings::kFriction, &p->material.friction);
  f.Setting(settings::kGripForce, &p->material.grip_force);
  // Every protocol's own keys, from the registry (sim/protocol_registry.h; docs/protocols.md).
  for (const ProtocolInfo& protocol : Protocols())
    for (const ProtocolParameter& q : protocol.suite_parameters) q.read(f, p);
  if (Status st = f.Finish(); !st.ok()) return st;
  // The ranges above keep every protocol at least one step long only together with time_step.
  if (Status st = ValidateSimParams(*p); !st.ok()) return SchemaError(file, pointer, st.error().message);
  return Ok{};
}

}  // namespace graspcheck
