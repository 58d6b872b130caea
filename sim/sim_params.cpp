#include "sim/sim_params.h"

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
          {"directions", {"+x", "-x", "+y", "-y", "+z", "-z"}}, {"frame", "world"}};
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

}  // namespace graspcheck
