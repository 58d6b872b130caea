// Parameters of the Bullet validation world and of every protocol. Every value is explicit
// here (no Bullet default is relied on) and every one is written to the trial records.
// Units: SI (m, s, kg, N, rad). Protocols are documented in docs/protocols.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planner/error.h"

namespace graspcheck {

struct WorldParams {
  double time_step = 1.0 / 240.0;   // s, fixed; each stepSimulation call advances exactly one step
  // Sequential-impulse iterations per step (at most). 90, not 100: against a converged reference
  // world (dt/4, 200 iterations) 90 and 100 agree equally often, on the default suite's 240 grasps
  // (94.7 % of per-protocol verdicts both; 80: 94.3 %, 70: 93.8 %) and on the bundled verdict set
  // (tests/bench/sim_settings_bench: 270 and 271 of 283); 90 keeps 96.8 % at dt/2, like 100.
  int solver_iterations = 90;
  double residual_threshold = 1e-12;  // (N s)^2, iterations stop once the squared impulse change is below
  double erp = 0.2;                 // penetration correction per step (non-split and deep contacts)
  double erp2 = 0.2;                // split-impulse penetration correction
  bool split_impulse = true;        // position correction that adds no momentum
  double split_impulse_penetration_threshold = -0.02;  // m (Bullet's sign: negative = penetration)
  // m: resting contacts keep this much penetration. Bullet's SAT (findSeparatingAxis) makes no
  // points for exactly touching hulls, so a world rebuilt from a saved state would lose them.
  double linear_slop = 1e-4;
  double warmstarting_factor = 0.85;
  // Warm-start the hand's (multibody) contacts too: without it Bullet starts every step of the
  // finger-object contacts from zero impulse, 100 iterations do not converge, and held grasps
  // creep (measured on the mug: creep that never met the early-stop speed in 4 of 6 held grasps).
  bool articulated_warmstarting = true;
  double collision_margin = 0.0005;  // m, convex hull margin of every shape (Bullet's own is 0.04)
  double restitution = 0.0;          // every body
  // Compliant contacts in physical units (Bullet turns k and c into per-step ERP/CFM): rigid
  // contacts corrected by ERP act as a spring of stiffness ~ ERP m / dt^2, so the grasp's
  // compliance changed with the time step and only 88.5 % of verdicts survived halving it
  // (96.0 % with these). 3e4 N/m: ~0.6 mm at 70 N over 4 points (a rubber pad); 100 N s/m:
  // about critical damping of a 0.3 kg object on 4 points.
  double contact_stiffness = 3e4;    // N/m per contact point; 0 = rigid (ERP-corrected) contacts
  double contact_damping = 100.0;    // N s/m per contact point (with stiffness)
  bool cone_friction = false;        // true: friction cone per point, false: 2-direction pyramid
  double palm_mass = 1000.0;         // kg, the floating hand's base: an arm-held, stiff hand
  double min_link_mass = 0.05;       // kg, finger links lighter than this are raised to it
  double gear_erp = 0.2;             // mimic (gear) constraint position correction
  // Hull-hull contacts: Bullet's polyhedral SAT and clipping, with the separating-axis search
  // testing only the edge pairs that span a face of the Minkowski difference (sim/hull_sat.h):
  // the same axis, ~10x faster on scanned hulls. false: Bullet's own search over every pair.
  bool prune_edge_pairs = true;
  double max_link_speed = 100.0;     // m/s or rad/s, Bullet's joint-coordinate velocity cap (plus, each step, the squeeze's own increment: BulletWorld::Step)
  nlohmann::json ToJson() const;
};

// Object and contact material.
struct MaterialParams {
  double density = 1000.0;           // kg/m^3 (water): mass = density * exact mesh volume
  double mass_override = 0.0;        // kg; > 0 replaces density * volume (inertia scaled alike)
  double friction = -1.0;            // Coulomb mu pad-object; < 0: the gripper profile's friction
  double grip_force = -1.0;          // N per finger at stall; < 0: the profile's max_grip_force
  nlohmann::json ToJson() const;
};

// Verdict thresholds shared by every protocol.
struct OutcomeParams {
  double slip_translation = 0.01;    // m, object relative to palm beyond this = slipped
  double slip_rotation = 10.0 * 3.14159265358979323846 / 180.0;  // rad
  double contact_distance = 0.001;   // m, a manifold point closer than this is a contact
  double drop_time = 0.05;           // s without any finger contact = dropped
  double after_slip_time = 0.15;     // s watched after a slip to tell slipped from dropped
  double max_speed = 20.0;           // m/s, object speed beyond this = unstable (explosive)
  double max_angular_speed = 300.0;  // rad/s
  double max_penetration = 0.01;     // m, deeper contact = unstable
  double sample_period = 1.0 / 60.0; // s, contact count sampling
  // Early "held" stop: relative speeds below these for stationary_time, after min_time.
  // Certain: a constant load that leaves the object below 1 mm/s after min_time (0.1 s) means an
  // acceleration below 0.01 m/s^2, so at most ~1.2 mm more over a 0.5 s hold (threshold 1 cm).
  double stationary_speed = 1e-3;    // m/s
  double stationary_angular_speed = 0.02;  // rad/s (likewise <= 0.6 deg of the 10 deg threshold)
  double stationary_time = 0.05;     // s
  // Early "held" stop for a creeping object: over two consecutive stationary_time windows the
  // relative speeds did not rise, and the current motion plus the last window's speed times the
  // remaining time stays below creep_margin x the slip thresholds (a creep that does not
  // accelerate cannot reach them; one that accelerates fails the first condition).
  double creep_margin = 0.5;
  bool early_stop = true;
  nlohmann::json ToJson() const;
};

struct CloseParams {
  // m/s, palm from pregrasp to grasp pose through free space (0.5 and 2 m/s gave the same
  // verdicts on the bundled verdict set; 1 m/s takes 12 steps for the 5 cm pregrasp distance).
  double approach_speed = 1.0;
  double fast_close_speed = 0.3;      // m/s (rad/s), finger speed until near the planned touch
  double slow_close_speed = 0.05;     // m/s (rad/s), finger speed for the last `slow_zone`
  double slow_zone = 0.006;           // m (rad), distance before the planned first touch
  double max_close_time = 1.0;        // s, closing gives up after this
  double force_ramp_time = 0.05;      // s, grip force ramp once every finger touches
  double stall_speed = 2e-3;          // m/s (rad/s), fingers whose mean speed over stall_time is below this are stalled
  double stall_time = 0.02;           // s, stalled this long (with contact) ends closing
  double settle_time = 0.05;          // s, held after stall at least this long (0.1: same verdicts)
  // s: the settle goes on until the object rests relative to the palm (the early-stop speeds),
  // at most this long; a grasp still moving is not saved as settled before then (a grasp being
  // squeezed out moved a few cm/s after 0.1 s and dropped in every branch).
  double max_settle_time = 0.5;
  double start_penetration_tolerance = 0.002;  // m, deeper initial contact = invalid-start
  // How close is judged (docs/protocols.md, "close"):
  //  "settled" (default): the start is judged on the exact meshes (an overlap only the convex
  //    shapes have is resolved), the object may move while the fingers close (measured), and close
  //    fails only when the object is not held at the end of settling (lost, or still moving);
  //  "strict": the rule before issue 13, to compare with old baselines: the start judged on the
  //    convex shapes at the pregrasp and grasp poses, more than slip_translation / slip_rotation
  //    of motion while settling is slipped, a finger without contact or fingers that never
  //    stalled end close.
  std::string rule = "settled";
  nlohmann::json ToJson() const;
};

// gravity6's directions (world frame), in the order it runs them: the names of its sub_outcomes
// ("+x:held") and of trials.csv's per-direction columns.
inline constexpr const char* kGravity6Directions[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

struct Gravity6Params {
  double gravity = 9.81;              // m/s^2
  double hold_time = 0.5;             // s per direction (early stop when certain)
  // s before an early "held" stop is allowed. Certain at 0.05 s too: an object below 1 mm/s and
  // 20 mrad/s 0.05 s after the load was applied accelerates below 0.02 m/s^2 and 0.4 rad/s^2, so
  // the rest of the 0.5 s hold adds at most ~2.5 mm and ~2.8 deg (thresholds 1 cm, 10 deg).
  // 0.1 s gave the same verdicts on the bundled verdict set.
  double min_time = 0.05;
  nlohmann::json ToJson() const;
};

// Palm motion in its own frame G: p_i(t) = A_i (1 - cos 2 pi f_i t), rotation vector
// theta_i(t) = B_i (1 - cos 2 pi g_i t) (zero position and velocity at t = 0).
struct ShakeParams {
  double gravity = 9.81;              // along -z of the world during the shake
  Eigen::Vector3d translation_amplitude = Eigen::Vector3d(0.01, 0.01, 0.01);  // A, m
  Eigen::Vector3d translation_frequency = Eigen::Vector3d(2.0, 2.5, 3.0);     // f, Hz
  Eigen::Vector3d rotation_amplitude = Eigen::Vector3d(0.1, 0.1, 0.1);        // B, rad
  Eigen::Vector3d rotation_frequency = Eigen::Vector3d(1.5, 2.0, 2.5);        // g, Hz
  double duration = 0.5;              // s
  nlohmann::json ToJson() const;
};

struct WrenchParams {
  int directions = 24;                // K unit directions in the 6-D wrench space
  uint64_t seed = 7;                  // for the directions beyond the 12 axis directions
  double rho = -1.0;                  // m, torque scale; < 0: the plan's rho
  double ramp_rate = 4.0;             // magnitude rises by ramp_rate * grip_force per second
  double max_magnitude = 3.0;         // cap, in units of grip_force; -1 recorded when never broke
  double slip_translation = 0.003;    // m, break detection (finer than the verdict thresholds)
  double slip_rotation = 3.0 * 3.14159265358979323846 / 180.0;  // rad
  nlohmann::json ToJson() const;
};

struct LiftParams {
  double gravity = 9.81;
  double height = 0.1;                // m, along +z of the world
  double lift_time = 0.5;             // s, minimum-jerk profile
  double hold_time = 0.25;            // s at the top
  nlohmann::json ToJson() const;
};

struct SimParams {
  WorldParams world;
  MaterialParams material;
  OutcomeParams outcome;
  CloseParams close;
  Gravity6Params gravity6;
  ShakeParams shake;
  WrenchParams wrench;
  LiftParams lift;
  bool record_states = true;          // SimState at the end of close and of each protocol
  nlohmann::json ToJson() const;      // everything, for TrialRecord::sim_params (a section per protocol)
};

// Every parameter inside the range its protocol needs: a positive time step, at least one
// solver iteration and wrench direction, protocols of positive length that fit in
// kMaxProtocolSteps steps (a protocol is never held in zero steps). Errors: kInvalidArgument
// naming the parameter and its range.
constexpr double kMaxProtocolSteps = 1e7;
Status ValidateSimParams(const SimParams& p);

// The overrides a suite's "sim" object may give (docs/suite.md), by name, each checked for its
// exact type and documented range: kSchemaViolation naming `file`, the JSON pointer (`pointer`
// is the object's own) and the range. Unknown names are errors too.
Status ApplySimOverrides(const nlohmann::json& j, const std::string& file, const std::string& pointer, SimParams* p);

// Protocol names in their canonical order (the registry's, sim/protocol_registry.h).
const std::vector<std::string>& AllProtocols();
// The standard set (the registry's rows marked standard): close, gravity6, shake.
const std::vector<std::string>& StandardProtocols();

}  // namespace graspcheck
