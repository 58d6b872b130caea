// The protocols: close once, save the settled state, then branch gravity6, shake, wrench and
// lift from it, each in a fresh world restored from that state (no contact cache carries over,
// so every branch starts identically whatever ran before it).
#include "sim/simulate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>
#include <random>
#include <time.h>

#include "planner/json_util.h"
#include "planner/settings.h"
#include "sim/bullet_world.h"
#include "sim/close_phase_internal.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Worse outcome of two (unstable > invalid-start > missed > dropped > slipped > held > not-run).
int Severity(Outcome o) {
  switch (o) {
    case Outcome::kNotRun: return 0;
    case Outcome::kHeld: return 1;
    case Outcome::kSlipped: return 2;
    case Outcome::kDropped: return 3;
    case Outcome::kMissed: return 4;
    case Outcome::kInvalidStart: return 5;
    case Outcome::kUnstable: return 6;
  }
  return 0;
}
Outcome Worse(Outcome a, Outcome b) { return Severity(a) >= Severity(b) ? a : b; }

double RotationAngle(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

// Object COM and orientation relative to the palm.
struct RelativePose {
  Eigen::Vector3d p_GScm_G;
  Eigen::Matrix3d R_GO;
};
RelativePose Relative(const BulletWorld& w, const SimContext& ctx) {
  const Eigen::Isometry3d X_GO = w.X_WG().inverse() * w.X_WO();
  return {X_GO * ctx.object.mass.p_OScm_O, X_GO.linear()};
}

struct PhaseResult {
  Outcome outcome = Outcome::kHeld;
  double max_translation = 0, max_rotation = 0;
  double time_to_slip = -1;
  double time = 0;
  int steps = 0;
  std::vector<int> contact_count;
  std::string detail;
  bool touched = false;         // some gripper-object contact point at some step
  bool resting = false;         // at the last step: at rest relative to the palm (see RunPhase)
  double translation = 0, rotation = 0;  // at the last step, from the reference
};

struct PhaseOptions {
  double duration = 0;
  bool allow_early_held = false;
  double min_time = 0;
  double slip_translation = 0, slip_rotation = 0;
  bool stop_at_slip = false;    // wrench: the break is the measurement
  bool check_contact = true;    // false before the grasp exists (approach): no drop verdict
  // Held only at rest: the phase ends held once the object rests relative to the palm, and
  // slipped ("still moving") when it does not by the end; no creep extrapolation (settling).
  bool require_rest = false;
};

// Steps a world with a per-step command until the verdict is certain or time is up.
// `command(t)` is called before each step with the phase time at the END of that step.
PhaseResult RunPhase(BulletWorld& w, const SimContext& ctx, const RelativePose& ref, const PhaseOptions& opt,
                     const std::function<void(double)>& command) {
  const OutcomeParams& op = ctx.params.outcome;
  const double dt = ctx.params.world.time_step;
  PhaseResult r;
  const int total = static_cast<int>(std::ceil(opt.duration / dt - 1e-9));
  const int sample_every = std::max(1, static_cast<int>(std::lround(op.sample_period / dt)));
  const int stationary_steps = std::max(1, static_cast<int>(std::ceil(op.stationary_time / dt)));
  const int drop_steps = std::max(1, static_cast<int>(std::ceil(op.drop_time / dt)));
  const int after_slip_steps = std::max(drop_steps + 2, static_cast<int>(std::ceil(op.after_slip_time / dt)));
  int no_contact = 0, stationary = 0, since_slip = -1;
  RelativePose prev = Relative(w, ctx);
  // Creep windows (stationary_steps long): motion over the last two windows, for the
  // extrapolated early stop below.
  RelativePose window_start = prev;
  double last_window_speed = -1, last_window_spin = -1;
  bool window_rest = false;  // the last whole window's mean speeds were below the stationary ones
  for (int k = 1; k <= total; ++k) {
    const double t = k * dt;
    command(t);
    if (auto st = w.Step(); !st.ok()) {
      r.outcome = Outcome::kUnstable;
      r.detail = st.error().message;
      break;
    }
    r.steps = k;
    r.time = t;
    if (!w.Finite()) {
      r.outcome = Outcome::kUnstable;
      r.detail = "non-finite state";
      break;
    }
    const double speed = w.object_velocity().norm(), spin = w.object_angular_velocity().norm();
    if (speed > op.max_speed || spin > op.max_angular_speed) {
      r.outcome = Outcome::kUnstable;
      r.detail = "explosive velocity (" + std::to_string(speed) + " m/s, " + std::to_string(spin) + " rad/s)";
      break;
    }
    const ContactSummary c = w.Contacts();
    if (c.min_distance < -op.max_penetration) {
      r.outcome = Outcome::kUnstable;
      r.detail = "penetration " + std::to_string(-c.min_distance) + " m";
      break;
    }
    if (k % sample_every == 0) r.contact_count.push_back(c.points);
    if (c.points > 0) r.touched = true;
    const RelativePose now = Relative(w, ctx);
    const double trans = (now.p_GScm_G - ref.p_GScm_G).norm();
    const double rot = RotationAngle(ref.R_GO.transpose() * now.R_GO);
    r.max_translation = std::max(r.max_translation, trans);
    r.max_rotation = std::max(r.max_rotation, rot);
    r.translation = trans;
    r.rotation = rot;
    // Dropped: the object left the hand, no contact for drop_time and moved beyond the slip
    // distance (a contact that vanishes while the object stays is not a drop).
    no_contact = (c.points == 0 && opt.check_contact) ? no_contact + 1 : 0;
    if (no_contact >= drop_steps && trans > op.slip_translation) {
      r.outcome = Outcome::kDropped;
      if (r.time_to_slip < 0) r.time_to_slip = t;
      r.detail = "contact lost, the object left the hand";
      break;
    }
    if (since_slip < 0 && (trans > opt.slip_translation || rot > opt.slip_rotation)) {
      r.outcome = Outcome::kSlipped;
      r.time_to_slip = t;
      since_slip = 0;
      if (opt.stop_at_slip) break;
    }
    if (since_slip >= 0) {
      // Slipped is certain; watch briefly whether contact is lost (dropped), then stop.
      if (op.early_stop && ++since_slip >= after_slip_steps) break;
      continue;
    }
    const double rel_speed = (now.p_GScm_G - prev.p_GScm_G).norm() / dt;
    const double rel_spin = RotationAngle(prev.R_GO.transpose() * now.R_GO) / dt;
    prev = now;
    stationary = (rel_speed < op.stationary_speed && rel_spin < op.stationary_angular_speed) ? stationary + 1 : 0;
    // At rest: below the stationary speeds at every step of the last stationary_time, or on mean
    // over the last whole window (a squeezed object can keep a small limit cycle).
    r.resting = t >= opt.min_time && (stationary >= stationary_steps || window_rest);
    if (op.early_stop && opt.allow_early_held && t >= opt.min_time && stationary >= stationary_steps) break;
    if (k % stationary_steps == 0) {
      const double window = stationary_steps * dt;
      const double v = (now.p_GScm_G - window_start.p_GScm_G).norm() / window;
      const double spin = RotationAngle(window_start.R_GO.transpose() * now.R_GO) / window;
      window_start = now;
      window_rest = v < op.stationary_speed && spin < op.stationary_angular_speed;
      if (opt.require_rest) {
        // Settled also when creeping without speeding up (this window no faster than the last)
        // so slowly that a whole phase of it stays within creep_margin of the slip thresholds
        // (compliant contacts sag and creep; the disturbances, measured from here, judge it).
        const bool creeping = last_window_speed >= 0 && v <= last_window_speed && spin <= last_window_spin &&
                              v * opt.duration < op.creep_margin * op.slip_translation &&
                              spin * opt.duration < op.creep_margin * op.slip_rotation;
        last_window_speed = v;
        last_window_spin = spin;
        window_rest = window_rest || creeping;
      }
      r.resting = t >= opt.min_time && (stationary >= stationary_steps || window_rest);
      if (opt.require_rest) {
        if (op.early_stop && opt.allow_early_held && r.resting) break;
        continue;
      }
      // Creep that is not speeding up (this window no faster than the last), extrapolated over
      // the rest of the phase, ends within creep_margin of the thresholds: held is certain.
      const double remaining = opt.duration - t;
      if (op.early_stop && opt.allow_early_held && t >= opt.min_time && last_window_speed >= 0 &&
          v <= last_window_speed && spin <= last_window_spin &&
          trans + v * remaining < op.creep_margin * opt.slip_translation &&
          rot + spin * remaining < op.creep_margin * opt.slip_rotation)
        break;
      last_window_speed = v;
      last_window_spin = spin;
    }
  }
  if (opt.require_rest && r.outcome == Outcome::kHeld && !r.resting) {
    r.outcome = Outcome::kSlipped;
    r.detail = "still moving relative to the palm after " + std::to_string(r.time) + " s";
  }
  return r;
}

void Accumulate(const PhaseResult& p, ProtocolResult* r) {
  r->outcome = Worse(r->outcome, p.outcome);
  r->max_translation = std::max(r->max_translation, p.max_translation);
  r->max_rotation = std::max(r->max_rotation, p.max_rotation);
  if (p.time_to_slip >= 0 && (r->time_to_slip < 0 || p.time_to_slip < r->time_to_slip))
    r->time_to_slip = p.time_to_slip;
  r->sim_time += p.time;
  r->steps += p.steps;
  r->contact_count.insert(r->contact_count.end(), p.contact_count.begin(), p.contact_count.end());
  if (!p.detail.empty()) r->detail += (r->detail.empty() ? "" : "; ") + p.detail;
}

SimState Capture(const BulletWorld& w, const std::string& label, double t, Outcome o) {
  SimState s;
  s.label = label;
  s.time = t;
  s.outcome = OutcomeName(o);
  s.X_WO = w.X_WO();
  s.X_WG = w.X_WG();
  s.X_WL = w.LinkPoses();
  s.q = w.JointValues();
  return s;
}

// Open configuration when the grasp carries none: every finger at its open limit, mimics applied.
Eigen::VectorXd DefaultOpen(const GripperModel& g) { return OpenConfiguration(g); }

int FingerJointIndex(const GripperModel& g, int f) {
  const FingerSpec& s = g.profile.fingers[f];
  return s.joint_index >= 0 ? s.joint_index : JointByName(g, s.joint);
}

// Derivative of a point fixed to `link` with respect to finger f's joint value (its chain
// derived by SetFingerJoint), in G: the pad's motion per radian (or metre).
Eigen::Vector3d PointRate(const GripperModel& g, const Eigen::VectorXd& q, int f, int link, const Eigen::Vector3d& p_G) {
  constexpr double kStep = 1e-6;  // rad (or m): central difference, ~1e-12 m truncation
  const int ji = FingerJointIndex(g, f);
  const Eigen::Isometry3d X_GL = ComputeLinkPoses(g, q)[link];
  const Eigen::Vector3d p_L = X_GL.inverse() * p_G;
  Eigen::VectorXd qp = q, qm = q;
  SetFingerJoint(g, f, q[ji] + kStep, &qp);
  SetFingerJoint(g, f, q[ji] - kStep, &qm);
  return (ComputeLinkPoses(g, qp)[link] * p_L - ComputeLinkPoses(g, qm)[link] * p_L) / (2 * kStep);
}

// Each finger's drive for this grasp (FingerDrive). A revolute finger's lever arm is the rate at
// which its pad presses along the contact normal, d(p_C . n)/dq, at the planned contacts (their
// weighted mean), or |dp/dq| at the pad's centre when the grasp has no contact for it.
std::vector<FingerDrive> FingerDrives(const SimContext& ctx, const GraspCandidate& grasp) {
  const GripperModel& g = *ctx.gripper;
  const int fingers = static_cast<int>(g.profile.fingers.size());
  std::vector<FingerDrive> drives(fingers);
  const Eigen::VectorXd q = grasp.q_grasp.size() == g.num_joints() ? grasp.q_grasp
                          : grasp.q_open.size() == g.num_joints() ? grasp.q_open : DefaultOpen(g);
  const Eigen::Isometry3d X_GO = grasp.X_OG.inverse();
  const auto X_GL = ComputeLinkPoses(g, q);
  constexpr double kMinLever = 1e-3;   // m: a pad this close to its axis cannot grip
  constexpr double kGrazing = 0.2;     // normal rate below this share of |dp/dq|: use |dp/dq|
  for (int f = 0; f < fingers; ++f) {
    FingerDrive& d = drives[f];
    d.effort = ctx.grip_force;
    const int ji = FingerJointIndex(g, f);
    if (g.joints[ji].type != GripperJoint::Type::kRevolute) continue;
    const FingerSpec& spec = g.profile.fingers[f];
    // The pad link nearest to a point (its collision vertices' centroid in G).
    std::vector<Eigen::Vector3d> pad_centre;
    for (int l : spec.pad_link_indices) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      int n = 0;
      for (const LinkGeometry& geo : g.links[l].collisions)
        for (const auto& v : geo.mesh_Geo.vertices) {
          c += X_GL[l] * (geo.X_LGeo * v);
          ++n;
        }
      pad_centre.push_back(n ? Eigen::Vector3d(c / n) : Eigen::Vector3d(X_GL[l].translation()));
    }
    auto nearest_pad = [&](const Eigen::Vector3d& p) {
      size_t best = 0;
      for (size_t i = 1; i < pad_centre.size(); ++i)
        if ((pad_centre[i] - p).norm() < (pad_centre[best] - p).norm()) best = i;
      return best;
    };
    double lever = 0, weight = 0;
    for (const Contact& c : grasp.contacts) {
      if (c.finger != f || pad_centre.empty()) continue;
      const Eigen::Vector3d p_G = X_GO * c.p_OC_O, n_G = X_GO.linear() * c.nhat_C_O;
      const Eigen::Vector3d rate = PointRate(g, q, f, spec.pad_link_indices[nearest_pad(p_G)], p_G);
      const double normal = std::abs(rate.dot(n_G));
      lever += c.weight * (normal >= kGrazing * rate.norm() ? normal : rate.norm());
      weight += c.weight;
    }
    if (weight > 0) {
      lever /= weight;
    } else if (!pad_centre.empty()) {
      lever = PointRate(g, q, f, spec.pad_link_indices[0], pad_centre[0]).norm();
    }
    d.lever_arm = std::max(lever, kMinLever);
    d.effort = ctx.grip_force * d.lever_arm;
    d.speed_scale = 1.0 / d.lever_arm;
  }
  return drives;
}

// State after close, from which every disturbance branches.
struct Settled {
  WorldState state;
  RelativePose ref;
  Eigen::Isometry3d X_WG;
};

// The deepest overlap of the hand's exact collision meshes with the exact object mesh, in the
// world's current poses (MeshPenetrationDepth), m. Needs ctx.exact_object_O and ctx.exact_hand.
double ExactOverlap(const SimContext& ctx, const BulletWorld& w) {
  const Eigen::Isometry3d X_OW = w.X_WO().inverse();
  const std::vector<Eigen::Isometry3d> X_WL = w.LinkPoses();
  double deepest = 0;
  for (const GripperCollision::Element& el : ctx.exact_hand->elements) {
    if (ctx.mb_of_model_link[el.link] == -2) continue;  // not part of the simulated hand
    deepest = std::max(deepest, MeshPenetrationDepth(*ctx.exact_object_O, el.bvh_Geo, X_OW * X_WL[el.link] * el.X_LGeo));
  }
  return deepest;
}

std::string Mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f mm", 1e3 * m);
  return buf;
}

ProtocolResult RunClose(const SimContext& ctx, const GraspCandidate& grasp, const std::vector<FingerDrive>& drives,
                        Settled* settled, std::vector<SimState>* states) {
  const GripperModel& g = *ctx.gripper;
  const CloseParams& cp = ctx.params.close;
  const OutcomeParams& op = ctx.params.outcome;
  const double dt = ctx.params.world.time_step;
  const bool strict = cp.rule == "strict";
  const bool exact = !strict && ctx.exact_object_O && ctx.exact_hand;
  ProtocolResult r;
  r.protocol = "close";
  r.params = cp.ToJson();
  r.sample_period = std::max(1L, std::lround(op.sample_period / dt)) * dt;
  const int fingers = static_cast<int>(g.profile.fingers.size());
  Eigen::VectorXd q_open = grasp.q_open.size() == g.num_joints() ? grasp.q_open : DefaultOpen(g);
  const bool has_touch = grasp.q_grasp.size() == g.num_joints();

  BulletWorld w(ctx);
  w.PlaceObject(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d X_WG_grasp = grasp.X_OG;  // W = O at the start
  const Eigen::Vector3d approach_W = X_WG_grasp.linear() * g.profile.approach_G.normalized();
  const double dist = g.profile.pregrasp_distance;
  const double t_approach = dist > 0 ? dist / cp.approach_speed : 0.0;
  auto approach_pose = [&](double t) {
    Eigen::Isometry3d X = X_WG_grasp;
    X.translation() -= std::max(0.0, dist - cp.approach_speed * t) * approach_W;
    return X;
  };
  const Eigen::Isometry3d X_WG_pre = approach_pose(0);
  // The object relative to the palm as planned (at the grasp pose, before anything moved).
  const RelativePose planned{X_WG_grasp.inverse() * ctx.object.mass.p_OScm_O, X_WG_grasp.linear().transpose()};
  auto finish = [&]() {
    const RelativePose now = Relative(w, ctx);
    r.closing_translation = (now.p_GScm_G - planned.p_GScm_G).norm();
    r.closing_rotation = RotationAngle(planned.R_GO.transpose() * now.R_GO);
    if (states && ctx.params.record_states) states->push_back(Capture(w, "close", r.sim_time, r.outcome));
    return r;
  };

  // The start, fingers open: at the pregrasp and grasp poses, and with exact geometry at every
  // pose the approach passes (the palm reaches one per step). An overlap deeper than the
  // tolerance is invalid-start when the exact meshes have it too; when only the convex shapes
  // have it, the pairs that overlap make no contact until they are apart (after the approach).
  std::vector<Eigen::Isometry3d> poses = {X_WG_pre};
  if (exact)
    for (int k = 1; k <= static_cast<int>(std::ceil(t_approach / dt - 1e-9)); ++k) poses.push_back(approach_pose(k * dt));
  poses.push_back(X_WG_grasp);
  double deepest = 0;
  for (const Eigen::Isometry3d& X : poses) {
    w.PlaceGripper(X, q_open);
    w.DetectCollisions();
    const double d = -w.Contacts().min_distance;
    deepest = std::max(deepest, d);
    if (!exact || d <= cp.start_penetration_tolerance) continue;
    const double e = ExactOverlap(ctx, w);
    if (e > cp.start_penetration_tolerance) {
      r.outcome = Outcome::kInvalidStart;
      r.detail = "the exact meshes overlap by " + (std::isfinite(e) ? Mm(e) : std::string("a whole mesh")) +
                 " at the start (collision shapes: " + Mm(d) + ")";
      return r;
    }
    w.ExemptPairsDeeperThan(cp.start_penetration_tolerance);
    r.start_overlap = std::max(r.start_overlap, d);
  }
  if (!exact && deepest > cp.start_penetration_tolerance) {
    r.outcome = Outcome::kInvalidStart;
    r.detail = "initial penetration " + std::to_string(deepest) + " m" +
               (strict ? "" : " (collision shapes; no exact object mesh given)");
    return r;
  }
  r.start_overlap_pairs = w.exempt_pairs();
  if (r.start_overlap_pairs > 0)
    r.detail = "start overlap of the collision shapes only (exact meshes clear): " + Mm(r.start_overlap) + ", " +
               std::to_string(r.start_overlap_pairs) + " piece-link pair(s) exempt until apart";
  w.PlaceGripper(X_WG_pre, q_open);
  for (int f = 0; f < fingers; ++f) {
    w.SetFingerDrive(f, drives[f]);
    w.SetFingerSpeed(f, 0.0);
  }

  // Approach (no disturbance; the object is free and weightless).
  const RelativePose start_ref = Relative(w, ctx);
  PhaseOptions approach;
  approach.duration = t_approach;
  approach.slip_translation = approach.slip_rotation = 1e300;  // motion before grasping is not slip
  approach.check_contact = false;
  PhaseResult pa = RunPhase(w, ctx, start_ref, approach, [&](double t) { w.CommandPalm(approach_pose(t)); });
  r.sim_time += pa.time;
  r.steps += pa.steps;
  if (pa.outcome == Outcome::kUnstable) {
    r.outcome = Outcome::kUnstable;
    r.detail = "approach: " + pa.detail;
    return r;
  }
  bool touched = pa.touched;
  w.ReleaseExemptionsOnceApart();

  // Close: fast, then slow within slow_zone of the planned touch; until every finger touches
  // and all are stalled for stall_time.
  // The close time limit: max_close_time, or longer when the planned closing needs it at the
  // commanded pad speeds: fast to the slow zone, slow to one slow zone past the planned touch
  // (the whole range slow without a plan), then the force ramp and a stall. A revolute
  // finger's travel is its joint travel times the lever arm.
  double close_time = cp.max_close_time;
  for (int f = 0; f < fingers; ++f) {
    double lower = 0, upper = 0;
    FingerJointRange(g, f, &lower, &upper);
    const double range = (upper - lower) / drives[f].speed_scale;  // m of pad travel
    const int ji = FingerJointIndex(g, f);
    const double to_touch = has_touch ? std::abs(grasp.q_grasp[ji] - q_open[ji]) / drives[f].speed_scale : 0.0;
    const double fast = std::max(0.0, to_touch - cp.slow_zone);
    const double slow = has_touch ? std::min(range - fast, to_touch - fast + cp.slow_zone) : range;
    const double needed =
        fast / cp.fast_close_speed + std::max(0.0, slow) / cp.slow_close_speed + cp.force_ramp_time + cp.stall_time;
    if (std::isfinite(needed)) close_time = std::max(close_time, needed);
  }
  const int close_steps = static_cast<int>(std::ceil(close_time / dt));
  const int stall_steps = std::max(1, static_cast<int>(std::ceil(cp.stall_time / dt)));
  int at_full_force = 0, squeeze_from = -1;
  // Finger joint values of the last stall_steps + 1 steps at full force (a ring). "Stalled" is a
  // mean speed below stall_speed over stall_time, not an instantaneous one: a squeezing finger on
  // compliant contacts can keep a ~20 um, ~25 Hz limit cycle (+-4 mm/s, measured on a pinched
  // box at 70 solver iterations) whose speed never stays below 2 mm/s for 20 ms in a row.
  std::vector<Eigen::VectorXd> q_ring(stall_steps + 1, Eigen::VectorXd::Zero(fingers));
  bool closed = false;
  Outcome close_fail = Outcome::kHeld;
  for (int k = 1; k <= close_steps; ++k) {
    for (int f = 0; f < fingers; ++f) {
      if (w.squeezing(f)) continue;
      double speed = cp.slow_close_speed;
      if (has_touch) {
        const int ji = FingerJointIndex(g, f);
        const double sign = g.profile.fingers[f].close_sign >= 0 ? 1.0 : -1.0;
        const double remaining = sign * (grasp.q_grasp[ji] - w.FingerJointValue(f));
        if (remaining > cp.slow_zone * drives[f].speed_scale) speed = cp.fast_close_speed;
      }
      w.SetFingerSpeed(f, speed);
    }
    w.CommandPalm(X_WG_grasp);
    if (auto st = w.Step(); !st.ok() || !w.Finite()) {
      r.outcome = Outcome::kUnstable;
      r.detail = st.ok() ? "non-finite state while closing" : st.error().message;
      return r;
    }
    r.steps += 1;
    r.sim_time += dt;
    const ContactSummary c = w.Contacts();
    if (c.min_distance < -op.max_penetration) {
      r.outcome = Outcome::kUnstable;
      r.detail = "penetration while closing";
      return r;
    }
    if (r.steps % std::max(1L, std::lround(op.sample_period / dt)) == 0) r.contact_count.push_back(c.points);
    if (c.points > 0) touched = true;
    bool all_touch = true;
    for (int f = 0; f < fingers; ++f)
      if (c.finger_points[f] == 0) all_touch = false;
    // Squeeze once every finger touches (a lone finger keeps pushing at the slow speed),
    // the force ramped up over force_ramp_time so the grasp is not struck.
    if (all_touch && squeeze_from < 0) squeeze_from = k;
    double level = 0;
    if (squeeze_from >= 0) {
      level = std::min(1.0, (k - squeeze_from + 1) * dt / std::max(cp.force_ramp_time, dt));
      for (int f = 0; f < fingers; ++f) w.SetFingerSqueeze(f, level);
    }
    at_full_force = level >= 1.0 ? at_full_force + 1 : 0;
    bool stalled = false;
    if (at_full_force > 0) {
      Eigen::VectorXd& q_now = q_ring[at_full_force % q_ring.size()];
      for (int f = 0; f < fingers; ++f) q_now[f] = w.FingerJointValue(f);
      if (at_full_force > stall_steps) {
        const Eigen::VectorXd& q_then = q_ring[(at_full_force - stall_steps) % q_ring.size()];
        stalled = true;
        for (int f = 0; f < fingers; ++f)
          stalled = stalled && std::abs(q_now[f] - q_then[f]) < cp.stall_speed * stall_steps * dt * drives[f].speed_scale;
      }
    }
    if (stalled) {
      closed = true;
      if (!all_touch) close_fail = Outcome::kDropped;
      break;
    }
  }
  if (!touched) {
    r.outcome = Outcome::kMissed;
    r.detail = "the gripper closed without ever touching the object";
    return finish();
  }
  const ContactSummary after = w.Contacts();
  std::string missing;
  for (int f = 0; f < fingers; ++f)
    if (after.finger_points[f] == 0) missing += (missing.empty() ? "" : ",") + std::to_string(f);
  if (strict && (!closed || !missing.empty())) {
    // The rule before issue 13: a finger without contact, or fingers that never stalled, end close.
    const RelativePose now = Relative(w, ctx);
    const bool moved = (now.p_GScm_G - start_ref.p_GScm_G).norm() > op.slip_translation;
    if (!missing.empty()) {
      r.outcome = moved || close_fail == Outcome::kDropped ? (moved ? Outcome::kDropped : Outcome::kInvalidStart)
                                                           : Outcome::kInvalidStart;
      r.detail = "finger(s) " + missing + (moved ? " lost the object while closing" : " without contact after closing");
    } else {
      r.outcome = Outcome::kSlipped;
      r.detail = "fingers never stalled within max_close_time";
    }
    return finish();
  }

  // Settle: hold, measure motion relative to the palm from the end of closing. Under the settled
  // rule the object may move as it settles: held once it rests relative to the palm, dropped when
  // it left the hand, slipped when still moving at max_settle_time. Under the strict rule, motion
  // beyond the slip thresholds is slipped.
  const RelativePose grasp_ref = Relative(w, ctx);
  PhaseOptions settle;
  settle.duration = std::max(cp.settle_time, cp.max_settle_time);
  settle.allow_early_held = true;
  settle.min_time = cp.settle_time;
  settle.slip_translation = strict ? op.slip_translation : 1e300;
  settle.slip_rotation = strict ? op.slip_rotation : 1e300;
  settle.require_rest = !strict;
  PhaseResult ps = RunPhase(w, ctx, grasp_ref, settle, [&](double) { w.CommandPalm(X_WG_grasp); });
  Accumulate(ps, &r);
  r.outcome = ps.outcome;
  if (!strict && r.outcome == Outcome::kSlipped && w.Contacts().points == 0) {
    // Still moving with no contact, beyond the slip distance from where it was planned: it left
    // the hand while the fingers closed (pushed out), however slowly it drifts now.
    const RelativePose now = Relative(w, ctx);
    const double moved = (now.p_GScm_G - planned.p_GScm_G).norm();
    if (moved > op.slip_translation) {
      r.outcome = Outcome::kDropped;
      r.detail += "; no contact at the end of settling, " + Mm(moved) + " from its planned pose: it left the hand";
    }
  }
  if (r.outcome != Outcome::kHeld && r.outcome != Outcome::kUnstable) {
    if (!missing.empty()) r.detail += "; finger(s) " + missing + " without contact at the end of closing";
    if (!closed) r.detail += "; fingers never stalled within max_close_time";
  }
  if (r.outcome == Outcome::kHeld) {
    settled->state = w.Save();
    settled->state.time = 0;
    settled->ref = Relative(w, ctx);
    settled->X_WG = w.X_WG();
  }
  return finish();
}

void HoldFingers(BulletWorld& w, const SimContext& ctx) {
  for (size_t f = 0; f < ctx.gripper->profile.fingers.size(); ++f)
    w.SetFingerSpeed(static_cast<int>(f), ctx.params.close.slow_close_speed);
}

// A disturbance branch starts here: `w` (fresh) takes the settled grasp, the object falls along
// gravity_W (zero: weightless) and the fingers keep squeezing.
void StartBranch(BulletWorld& w, const SimContext& ctx, const Settled& s, const Eigen::Vector3d& gravity_W) {
  w.Restore(s.state);
  w.SetObjectGravity(gravity_W);
  HoldFingers(w, ctx);
}

// A disturbance protocol's record before it runs: its name, parameters, the contact-count
// sampling period rounded to whole steps, and `held` until a branch says otherwise.
ProtocolResult BeginDisturbance(const SimContext& ctx, const char* name, nlohmann::json params) {
  const double dt = ctx.params.world.time_step;
  ProtocolResult r;
  r.protocol = name;
  r.params = std::move(params);
  r.sample_period = std::max(1L, std::lround(ctx.params.outcome.sample_period / dt)) * dt;
  r.outcome = Outcome::kHeld;
  return r;
}

PhaseOptions VerdictOptions(const SimContext& ctx, double duration, bool early, double min_time) {
  PhaseOptions o;
  o.duration = duration;
  o.allow_early_held = early;
  o.min_time = min_time;
  o.slip_translation = ctx.params.outcome.slip_translation;
  o.slip_rotation = ctx.params.outcome.slip_rotation;
  return o;
}

ProtocolResult RunGravity6(const SimContext& ctx, const Settled& s, std::vector<SimState>* states) {
  const Gravity6Params& gp = ctx.params.gravity6;
  ProtocolResult r = BeginDisturbance(ctx, "gravity6", gp.ToJson());
  const auto& names = kGravity6Directions;
  std::unique_ptr<SimState> shown;
  for (int d = 0; d < 6; ++d) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    g[d / 2] = (d % 2 == 0 ? 1.0 : -1.0) * gp.gravity;
    BulletWorld w(ctx);
    StartBranch(w, ctx, s, g);
    PhaseResult p = RunPhase(w, ctx, s.ref, VerdictOptions(ctx, gp.hold_time, true, gp.min_time),
                             [&](double) { w.CommandPalm(s.X_WG); });
    r.sub_outcomes.push_back(std::string(names[d]) + ":" + OutcomeName(p.outcome));
    const bool first_failure = p.outcome != Outcome::kHeld && r.outcome == Outcome::kHeld;
    if (!p.detail.empty()) p.detail = std::string(names[d]) + ": " + p.detail;
    Accumulate(p, &r);
    if (states && ctx.params.record_states && (first_failure || (d == 5 && !shown)))
      shown = std::make_unique<SimState>(Capture(w, "gravity6", p.time, p.outcome));
  }
  if (shown) {
    shown->outcome = OutcomeName(r.outcome);
    states->push_back(*shown);
  }
  return r;
}

ProtocolResult RunShake(const SimContext& ctx, const Settled& s, std::vector<SimState>* states) {
  const ShakeParams& sp = ctx.params.shake;
  ProtocolResult r = BeginDisturbance(ctx, "shake", sp.ToJson());
  BulletWorld w(ctx);
  StartBranch(w, ctx, s, Eigen::Vector3d(0, 0, -sp.gravity));
  PhaseResult p = RunPhase(w, ctx, s.ref, VerdictOptions(ctx, sp.duration, false, 0), [&](double t) {
    Eigen::Vector3d p_G, theta;
    for (int i = 0; i < 3; ++i) {
      p_G[i] = sp.translation_amplitude[i] * (1.0 - std::cos(2 * kPi * sp.translation_frequency[i] * t));
      theta[i] = sp.rotation_amplitude[i] * (1.0 - std::cos(2 * kPi * sp.rotation_frequency[i] * t));
    }
    Eigen::Isometry3d X_GGt = Eigen::Isometry3d::Identity();
    X_GGt.translation() = p_G;
    const double angle = theta.norm();
    if (angle > 0) X_GGt.linear() = Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
    w.CommandPalm(s.X_WG * X_GGt);
  });
  Accumulate(p, &r);
  r.outcome = p.outcome;
  if (states && ctx.params.record_states) states->push_back(Capture(w, "shake", p.time, p.outcome));
  return r;
}

ProtocolResult RunLift(const SimContext& ctx, const Settled& s, std::vector<SimState>* states) {
  const LiftParams& lp = ctx.params.lift;
  ProtocolResult r = BeginDisturbance(ctx, "lift", lp.ToJson());
  BulletWorld w(ctx);
  StartBranch(w, ctx, s, Eigen::Vector3d(0, 0, -lp.gravity));
  auto lift_to = [&](double t) {
    const double tau = std::clamp(t / lp.lift_time, 0.0, 1.0);
    const double sjerk = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    Eigen::Isometry3d X = s.X_WG;
    X.translation().z() += lp.height * sjerk;
    w.CommandPalm(X);
  };
  PhaseResult p1 = RunPhase(w, ctx, s.ref, VerdictOptions(ctx, lp.lift_time, false, 0), lift_to);
  Accumulate(p1, &r);
  r.outcome = p1.outcome;
  if (p1.outcome == Outcome::kHeld) {
    const double t0 = p1.time;
    PhaseResult p2 = RunPhase(w, ctx, s.ref, VerdictOptions(ctx, lp.hold_time, true, std::min(0.1, lp.hold_time)),
                              [&](double t) { lift_to(t0 + t); });
    if (p2.time_to_slip >= 0) p2.time_to_slip += t0;
    Accumulate(p2, &r);
    r.outcome = p2.outcome;
  }
  if (states && ctx.params.record_states) states->push_back(Capture(w, "lift", r.sim_time, r.outcome));
  return r;
}

// Raw 64-bit draws to doubles in (0, 1) and standard normals (portable bit-for-bit).
double UnitOpen(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
double Normal(std::mt19937_64& rng) {
  const double u1 = UnitOpen(rng), u2 = UnitOpen(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace

std::vector<Eigen::Matrix<double, 6, 1>> WrenchDirections(int k, uint64_t seed) {
  std::vector<Eigen::Matrix<double, 6, 1>> dirs;
  for (int i = 0; i < 6 && static_cast<int>(dirs.size()) < k; ++i)
    for (double s : {1.0, -1.0}) {
      if (static_cast<int>(dirs.size()) >= k) break;
      Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero();
      u[i] = s;
      dirs.push_back(u);
    }
  std::mt19937_64 rng(seed);
  while (static_cast<int>(dirs.size()) < k) {
    Eigen::Matrix<double, 6, 1> u;
    for (int i = 0; i < 6; ++i) u[i] = Normal(rng);
    if (u.norm() < 1e-9) continue;
    dirs.push_back(u / u.norm());
  }
  return dirs;
}

namespace {

ProtocolResult RunWrench(const SimContext& ctx, const Settled& s, double* empirical_epsilon,
                         std::vector<SimState>* states) {
  const WrenchParams& wp = ctx.params.wrench;
  const double rho = wp.rho > 0 ? wp.rho : ctx.object.rho;
  ProtocolResult r = BeginDisturbance(ctx, "wrench", wp.ToJson());
  r.params["rho_used"] = rho;
  if (!(rho > 0)) {
    r.outcome = Outcome::kNotRun;
    r.detail = "no torque scale rho (object rho and wrench.rho both unset)";
    return r;
  }
  const auto dirs = WrenchDirections(wp.directions, wp.seed);
  nlohmann::json jd = nlohmann::json::array();
  for (const auto& u : dirs) jd.push_back({u[0], u[1], u[2], u[3], u[4], u[5]});
  r.params["direction_list"] = jd;
  const double F = ctx.grip_force;
  const double rate = wp.ramp_rate * F;
  const double cap = wp.max_magnitude * F;
  double min_break = cap;
  bool any_unstable = false;
  for (size_t k = 0; k < dirs.size(); ++k) {
    const auto& u = dirs[k];
    BulletWorld w(ctx);
    StartBranch(w, ctx, s, Eigen::Vector3d::Zero());
    PhaseOptions o;
    o.duration = cap / rate;
    o.slip_translation = wp.slip_translation;
    o.slip_rotation = wp.slip_rotation;
    o.stop_at_slip = true;
    PhaseResult p = RunPhase(w, ctx, s.ref, o, [&](double t) {
      const double m = rate * t;
      w.SetObjectWrench(m * u.head<3>(), m * rho * u.tail<3>());
      w.CommandPalm(s.X_WG);
    });
    double broke = -1;
    if (p.outcome == Outcome::kUnstable) {
      any_unstable = true;
    } else if (p.outcome != Outcome::kHeld) {
      broke = rate * (p.time_to_slip >= 0 ? p.time_to_slip : p.time);
      min_break = std::min(min_break, broke);
    }
    r.breaking_wrench.push_back(broke);
    r.sub_outcomes.push_back(std::string(OutcomeName(p.outcome)));
    r.max_translation = std::max(r.max_translation, p.max_translation);
    r.max_rotation = std::max(r.max_rotation, p.max_rotation);
    r.sim_time += p.time;
    r.steps += p.steps;
    r.contact_count.insert(r.contact_count.end(), p.contact_count.begin(), p.contact_count.end());
    if (!p.detail.empty() && p.outcome == Outcome::kUnstable) r.detail += "direction " + std::to_string(k) + ": " + p.detail + "; ";
  }
  // The verdict: unstable if any direction was; otherwise held (the wrench protocol measures
  // strength: breaking is its purpose, recorded per direction, not a failure).
  r.outcome = any_unstable ? Outcome::kUnstable : Outcome::kHeld;
  *empirical_epsilon = any_unstable ? -1.0 : min_break / F;
  if (states && ctx.params.record_states) {
    BulletWorld w(ctx);
    w.Restore(s.state);
    states->push_back(Capture(w, "wrench", 0, r.outcome));
  }
  return r;
}

}  // namespace

// What a protocol's run function gets (sim/protocol_registry.h).
struct ProtocolRun {
  const SimContext& ctx;
  const Settled& settled;
  TrialRecord* record;             // the trial's record: a protocol may add to it (empirical epsilon)
  std::vector<SimState>* states;   // or null
};

namespace {

// Each protocol's suite keys, read with their planner/settings.h rows (the one home of the
// ranges, docs/cli.md) by ApplySimOverrides.
void ReadCloseRule(JsonFields& f, SimParams* p) { f.Enum("close_rule", &p->close.rule, {"settled", "strict"}); }
void ReadGravity6HoldTime(JsonFields& f, SimParams* p) { f.Setting(settings::kGravity6HoldTime, &p->gravity6.hold_time); }
void ReadShakeDuration(JsonFields& f, SimParams* p) { f.Setting(settings::kShakeDuration, &p->shake.duration); }
void ReadWrenchDirections(JsonFields& f, SimParams* p) { f.Setting(settings::kWrenchDirections, &p->wrench.directions); }

}  // namespace

// The registry: every protocol of a trial, listed once, in the order trials run them.
const std::vector<ProtocolInfo>& Protocols() {
  static const std::vector<ProtocolInfo> table = {
      {"close", "the fingers close on the weightless object and the grasp settles; every other protocol branches from it",
       true, [](const SimParams& p) { return p.close.ToJson(); },
       {{"close_rule", "", "how close is judged: \"settled\" (default) or \"strict\" (the rule before issue 13)", ReadCloseRule}},
       nullptr},
      {"gravity6", "gravity along +x, -x, +y, -y, +z, -z of the world in turn, each a branch; the worst verdict", true,
       [](const SimParams& p) { return p.gravity6.ToJson(); },
       {{"gravity6_hold_time", "s", "time per direction", ReadGravity6HoldTime}},
       [](const ProtocolRun& r) { return RunGravity6(r.ctx, r.settled, r.states); }},
      {"shake", "the palm shakes in translation and rotation on all axes at once under gravity", true,
       [](const SimParams& p) { return p.shake.ToJson(); },
       {{"shake_duration", "s", "length of the shake", ReadShakeDuration}},
       [](const ProtocolRun& r) { return RunShake(r.ctx, r.settled, r.states); }},
      {"wrench", "ramped wrenches along 6-D directions until the grasp breaks: the empirical epsilon", false,
       [](const SimParams& p) { return p.wrench.ToJson(); },
       {{"wrench_directions", "", "unit directions in the 6-D wrench space", ReadWrenchDirections}},
       [](const ProtocolRun& r) { return RunWrench(r.ctx, r.settled, &r.record->empirical_epsilon, r.states); }},
      {"lift", "the palm lifts the object along +z of the world under gravity, then holds it", false,
       [](const SimParams& p) { return p.lift.ToJson(); }, {},
       [](const ProtocolRun& r) { return RunLift(r.ctx, r.settled, r.states); }},
  };
  return table;
}

const ProtocolInfo* FindProtocol(const std::string& name) {
  for (const ProtocolInfo& p : Protocols())
    if (name == p.name) return &p;
  return nullptr;
}

const std::vector<std::string>& AllProtocols() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> v;
    for (const ProtocolInfo& p : Protocols()) v.push_back(p.name);
    return v;
  }();
  return all;
}

const std::vector<std::string>& StandardProtocols() {
  static const std::vector<std::string> standard = [] {
    std::vector<std::string> v;
    for (const ProtocolInfo& p : Protocols())
      if (p.standard) v.push_back(p.name);
    return v;
  }();
  return standard;
}

Expected<double> TimeBareStepping(const SimContext& ctx, const GraspCandidate& grasp, int steps) {
  Settled settled;
  ProtocolResult close = RunClose(ctx, grasp, FingerDrives(ctx, grasp), &settled, nullptr);
  if (close.outcome != Outcome::kHeld)
    return MakeError(ErrorCode::kSimulationFailed, std::string("grasp did not close: ") + OutcomeName(close.outcome));
  BulletWorld w(ctx);
  StartBranch(w, ctx, settled, Eigen::Vector3d(0, 0, -9.81));
  timespec a, b;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
  for (int k = 0; k < steps; ++k) {
    w.CommandPalm(settled.X_WG);
    if (auto st = w.Step(); !st.ok()) return st.error();
  }
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
  return (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
}

ProtocolResult CloseAndSettle(const SimContext& ctx, const GraspCandidate& grasp, SettledGrasp* out,
                              std::vector<SimState>* states) {
  Settled settled;
  ProtocolResult r = RunClose(ctx, grasp, FingerDrives(ctx, grasp), &settled, states);
  out->held = r.outcome == Outcome::kHeld;
  if (out->held) {
    out->state = settled.state;
    out->X_WG = settled.X_WG;
  }
  return r;
}

void StartSettledBranch(BulletWorld& w, const SimContext& ctx, const SettledGrasp& s, const Eigen::Vector3d& g_W) {
  w.Restore(s.state);
  w.SetObjectGravity(g_W);
  HoldFingers(w, ctx);
}

Status CheckProtocols(const std::vector<std::string>& protocols) {
  for (const auto& p : protocols)
    if (!FindProtocol(p)) {
      std::string known;
      for (const std::string& name : AllProtocols()) known += (known.empty() ? "" : ", ") + name;
      return MakeError(ErrorCode::kInvalidArgument, "unknown protocol '" + p + "' (known: " + known + ")");
    }
  return Ok{};
}

TrialRecord RunTrial(const SimContext& ctx, const GraspCandidate& grasp, const std::vector<std::string>& protocols,
                     std::vector<SimState>* states) {
  const auto t0 = std::chrono::steady_clock::now();
  TrialRecord rec;
  rec.object = ctx.object.name;
  rec.gripper = ctx.gripper->profile.name;
  rec.grasp_id = grasp.id;
  rec.component = grasp.component;
  rec.sim_params = ctx.params.ToJson();
  rec.sim_params["object_mass"] = ctx.object_mass;
  rec.sim_params["object_inertia_principal"] = {ctx.object_inertia_P.x(), ctx.object_inertia_P.y(),
                                                ctx.object_inertia_P.z()};
  rec.sim_params["grip_force_used"] = ctx.grip_force;
  rec.sim_params["friction_used"] = ctx.friction;
  rec.sim_params["object_pieces"] = static_cast<int>(ctx.object_pieces.size());
  {  // how faithful the simulated shape is to the mesh (issue 13)
    const CollisionShape& shape = ctx.object.shape;
    rec.sim_params["collision_shape"] = {{"hulls", static_cast<int>(shape.pieces.size())},
                                         {"volume_ratio", shape.volume_ratio},
                                         {"hausdorff", shape.hausdorff},
                                         {"budget_hausdorff", shape.budget_hausdorff},
                                         {"budget_volume_ratio", shape.budget_volume_ratio},
                                         {"budget_met", shape.budget_met},
                                         {"source", shape.source},
                                         {"warnings", shape.warnings}};
  }
  rec.sim_params["contact_breaking_threshold"] = gContactBreakingThreshold;
  if (auto st = CheckProtocols(protocols); !st.ok()) {
    rec.error = st.error().ToString();
    return rec;
  }
  if (auto st = ValidateSimParams(ctx.params); !st.ok()) {
    rec.error = st.error().ToString();
    return rec;
  }
  if (grasp.q_open.size() != 0 && grasp.q_open.size() != ctx.gripper->num_joints()) {
    rec.error = "invalid_argument: q_open has " + std::to_string(grasp.q_open.size()) + " values, the gripper " +
                std::to_string(ctx.gripper->num_joints()) + " joints";
    return rec;
  }
  // Revolute fingers are driven in their own units; what was used goes into the record.
  const std::vector<FingerDrive> drives = FingerDrives(ctx, grasp);
  for (size_t f = 0; f < drives.size(); ++f) {
    if (!(drives[f].lever_arm > 0)) continue;
    rec.sim_params["finger_drive"].push_back({{"joint", ctx.gripper->profile.fingers[f].joint},
                                              {"lever_arm", drives[f].lever_arm},
                                              {"torque", drives[f].effort},
                                              {"angular_speed_per_pad_speed", drives[f].speed_scale}});
  }
  Settled settled;
  ProtocolResult close = RunClose(ctx, grasp, drives, &settled, states);
  const bool ok = close.outcome == Outcome::kHeld;
  rec.protocols.push_back(close);
  for (const ProtocolInfo& p : Protocols()) {
    if (!p.run || std::find(protocols.begin(), protocols.end(), p.name) == protocols.end()) continue;
    ProtocolResult r;
    if (!ok) {
      r.protocol = p.name;
      r.outcome = Outcome::kNotRun;
      r.detail = "close did not hold";
    } else {
      r = p.run({ctx, settled, &rec, states});
    }
    // A protocol that simulated nothing tested nothing: never count it as held.
    if (r.outcome == Outcome::kHeld && r.steps == 0) {
      r.outcome = Outcome::kNotRun;
      r.detail = "ran no simulation steps (a protocol is never held in zero steps)";
    }
    rec.protocols.push_back(r);
  }
  bool all = true;
  for (const auto& p : rec.protocols)
    if (p.outcome != Outcome::kHeld) all = false;
  rec.held_all = all;
  rec.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

}  // namespace graspcheck
