#include "sim/calibration.h"

#include <cmath>
#include <cstdio>

#include "sim/bullet_world.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;

TriangleMesh BoxPoints(const Eigen::Vector3d& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(0.5 * Eigen::Vector3d((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(),
                                               (i & 4) ? size.z() : -size.z()));
  // Outward triangles (two per face), so the point set is also a valid closed mesh.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back(Eigen::Vector3i(f[0], f[1], f[2]));
    m.triangles.push_back(Eigen::Vector3i(f[0], f[2], f[3]));
  }
  return m;
}

LinkGeometry BoxGeometry(const Eigen::Vector3d& size, const Eigen::Vector3d& center) {
  LinkGeometry g;
  g.type = LinkGeometry::Type::kBox;
  g.box_size = size;
  g.X_LGeo.translation() = center;
  g.mesh_Geo = BoxPoints(size);
  return g;
}

std::string Fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

std::shared_ptr<GripperModel> MakeCalibrationJaw(double grip_force, double mu, const JawGeometry& jg) {
  auto g = std::make_shared<GripperModel>();
  GripperLink palm;
  palm.name = "palm";
  palm.mass = 0.5;
  palm.collisions.push_back(BoxGeometry(Eigen::Vector3d(0.06, 0.2, 0.04), Eigen::Vector3d(0, 0, -0.02)));
  const double finger_len = jg.pad_z0 + jg.pad_length;
  GripperLink left;
  left.name = "left_finger";
  left.mass = 0.05;
  // One box from the palm to the pad's far end; the inner face is the pad.
  left.collisions.push_back(BoxGeometry(Eigen::Vector3d(jg.pad_width, jg.finger_thickness, finger_len),
                                        Eigen::Vector3d(0, 0.5 * jg.finger_thickness, 0.5 * finger_len)));
  // The root part (below the pad) is recessed 5 mm so only the pad touches.
  left.collisions[0].box_size.z() = jg.pad_length;
  left.collisions[0].mesh_Geo = BoxPoints(Eigen::Vector3d(jg.pad_width, jg.finger_thickness, jg.pad_length));
  left.collisions[0].X_LGeo.translation() = Eigen::Vector3d(0, 0.5 * jg.finger_thickness, jg.pad_z0 + 0.5 * jg.pad_length);
  const double stem_len = jg.pad_z0;
  left.collisions.push_back(BoxGeometry(Eigen::Vector3d(jg.pad_width, jg.finger_thickness, stem_len),
                                        Eigen::Vector3d(0, 0.005 + 0.5 * jg.finger_thickness, 0.5 * stem_len)));
  GripperLink right = left;
  right.name = "right_finger";
  g->links = {palm, left, right};
  GripperJoint jl;
  jl.name = "left_joint";
  jl.type = GripperJoint::Type::kPrismatic;
  jl.parent_link = 0;
  jl.child_link = 1;
  jl.axis_J = Eigen::Vector3d::UnitY();
  jl.lower = 0;
  jl.upper = jg.max_half_opening;
  jl.effort = grip_force;
  jl.velocity = 0.2;
  GripperJoint jr = jl;
  jr.name = "right_joint";
  jr.child_link = 2;
  // The right finger's frame is turned 180 deg about z: its +y (axis, pad offset) is world -y.
  jr.X_PJ.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  jr.mimic_of = 0;
  jr.mimic_multiplier = 1;
  jr.mimic_offset = 0;
  g->joints = {jl, jr};
  g->root_link = 0;
  g->palm_link = 0;
  g->profile.name = "calibration_jaw";
  g->profile.palm_link = "palm";
  FingerSpec fl;
  fl.joint = "left_joint";
  fl.joint_index = 0;
  fl.close_sign = -1;
  fl.pad_links = {"left_finger"};
  fl.pad_link_indices = {1};
  FingerSpec fr = fl;
  fr.joint = "right_joint";
  fr.joint_index = 1;
  fr.pad_links = {"right_finger"};
  fr.pad_link_indices = {2};
  g->profile.fingers = {fl, fr};
  g->profile.approach_G = Eigen::Vector3d::UnitZ();
  g->profile.closing_G = Eigen::Vector3d::UnitY();
  g->profile.max_grip_force = grip_force;
  g->profile.friction = mu;
  g->profile.pregrasp_distance = 0.05;
  g->profile.max_opening = 2 * jg.max_half_opening;
  return g;
}

std::shared_ptr<GripperModel> MakeRevoluteCalibrationJaw(double grip_force, double mu, const RevoluteJawGeometry& rj) {
  JawGeometry jg;
  jg.pad_width = rj.pad_width;
  jg.pad_length = rj.pad_length;
  jg.pad_z0 = rj.pad_z0;
  jg.finger_thickness = rj.finger_thickness;
  auto g = MakeCalibrationJaw(grip_force, mu, jg);
  for (int side = 0; side < 2; ++side) {
    GripperJoint& j = g->joints[side];
    j.type = GripperJoint::Type::kRevolute;
    j.axis_J = -Eigen::Vector3d::UnitX();  // +q turns the finger's +z toward its +y: outward
    j.lower = rj.close_angle;
    j.upper = rj.open_angle;
    j.effort = grip_force * (rj.pad_z0 + 0.5 * rj.pad_length);
    j.velocity = 2.0;
    // The joint frame at the hinge; the right one turned 180 deg about z as in the prismatic jaw.
    j.X_PJ.translation() = (side == 0 ? 1.0 : -1.0) * rj.hinge_half_width * Eigen::Vector3d::UnitY();
  }
  g->profile.name = "calibration_revolute_jaw";
  g->profile.max_opening = 2 * (rj.hinge_half_width + (rj.pad_z0 + rj.pad_length) * std::sin(rj.open_angle));
  return g;
}

GraspCandidate RevolutePinchAt(const Eigen::Vector3d& p_O, const RevoluteJawGeometry& rj) {
  GraspCandidate c;
  c.X_OG.setIdentity();
  const double z_c = rj.pad_z0 + 0.5 * rj.pad_length;
  c.X_OG.translation() = p_O - Eigen::Vector3d(0, 0, z_c);
  c.q_open = Eigen::Vector2d(rj.open_angle, rj.open_angle);
  c.q_grasp = Eigen::Vector2d(0, 0);
  c.opening = 2 * rj.hinge_half_width;
  for (int f = 0; f < 2; ++f) {
    Contact k;
    k.finger = f;
    const double side = f == 0 ? 1.0 : -1.0;
    k.p_OC_O = p_O + side * rj.hinge_half_width * Eigen::Vector3d::UnitY();
    k.nhat_C_O = -side * Eigen::Vector3d::UnitY();
    c.contacts.push_back(k);
  }
  c.quality.force_closure = true;
  return c;
}

SimObject MakeBoxObject(const Eigen::Vector3d& size) {
  SimObject o;
  o.name = "box";
  const double V = size.x() * size.y() * size.z();
  o.mass.volume = V;
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  o.mass.principal_moments = V / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
  o.mass.I_Scm_O = o.mass.principal_moments.asDiagonal();
  o.mass.R_OP.setIdentity();
  o.shape = SingleHullShape(BoxPoints(size), V);
  o.rho = 0.5 * size.norm();
  return o;
}

SimObject MakeSphereObject(double r) {
  SimObject o;
  o.name = "sphere";
  TriangleMesh pts;
  pts.vertices.push_back(Eigen::Vector3d(0, 0, r));
  pts.vertices.push_back(Eigen::Vector3d(0, 0, -r));
  const int rings = 10, segs = 16;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * j / segs;
      pts.vertices.push_back(r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  const double V = 4.0 / 3.0 * kPi * r * r * r;
  o.mass.volume = V;
  o.mass.principal_moments = Eigen::Vector3d::Constant(0.4 * V * r * r);
  o.mass.I_Scm_O = o.mass.principal_moments.asDiagonal();
  o.shape = SingleHullShape(pts, V);
  o.rho = r;
  return o;
}

GraspCandidate PinchAt(const Eigen::Vector3d& p_O, double half_width, const JawGeometry& jg) {
  GraspCandidate c;
  c.X_OG.setIdentity();
  c.X_OG.translation() = p_O - Eigen::Vector3d(0, 0, jg.pad_z0 + 0.5 * jg.pad_length);
  c.q_open = Eigen::Vector2d(jg.max_half_opening, jg.max_half_opening);
  c.q_grasp = Eigen::Vector2d(half_width, half_width);
  c.opening = 2 * half_width;
  c.quality.force_closure = true;
  return c;
}

namespace {

// Outcome of close + gravity along +x for a box of the given mass, pinched by the prismatic or
// the revolute jaw.
Outcome PinchedBoxUnderGravityX(double mass, double mu, double F, const SimParams& base, bool revolute) {
  SimParams p = base;
  p.material.mass_override = mass;
  p.material.friction = mu;
  p.material.grip_force = F;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  auto ctx = MakeSimContext(revolute ? MakeRevoluteCalibrationJaw(F, mu) : MakeCalibrationJaw(F, mu),
                            MakeBoxObject(size), p);
  if (!ctx.ok()) return Outcome::kUnstable;
  // gravity6's +x direction alone: the first sub-outcome.
  const GraspCandidate grasp =
      revolute ? RevolutePinchAt(Eigen::Vector3d::Zero()) : PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y());
  TrialRecord rec = RunTrial(**ctx, grasp, {"close", "gravity6"});
  if (rec.protocols.size() < 2 || rec.protocols[0].outcome != Outcome::kHeld) return Outcome::kInvalidStart;
  const std::string& s = rec.protocols[1].sub_outcomes.at(0);  // "+x:held"
  return ParseOutcome(s.substr(s.find(':') + 1));
}

SlipThresholdResult BisectSlipThreshold(double mu, double F, const SimParams& params, int iterations, bool revolute) {
  SlipThresholdResult r;
  r.mu = mu;
  r.grip_force = F;
  const double g = params.gravity6.gravity;
  r.predicted_mass = 2 * mu * F / g;
  double lo = 0.5 * r.predicted_mass, hi = 1.5 * r.predicted_mass;
  // Widen until the bracket holds at lo and fails at hi (at most a few times).
  for (int i = 0; i < 3 && PinchedBoxUnderGravityX(lo, mu, F, params, revolute) != Outcome::kHeld; ++i, ++r.trials) lo *= 0.5;
  for (int i = 0; i < 3 && PinchedBoxUnderGravityX(hi, mu, F, params, revolute) == Outcome::kHeld; ++i, ++r.trials) hi *= 1.5;
  r.trials += 2;
  for (int i = 0; i < iterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    (PinchedBoxUnderGravityX(mid, mu, F, params, revolute) == Outcome::kHeld ? lo : hi) = mid;
    ++r.trials;
  }
  r.bracket_low = lo;
  r.bracket_high = hi;
  r.sim_mass = 0.5 * (lo + hi);
  r.relative_error = r.sim_mass / r.predicted_mass - 1;
  return r;
}

}  // namespace

SlipThresholdResult CalibrateSlipThreshold(double mu, double F, const SimParams& params, int iterations) {
  return BisectSlipThreshold(mu, F, params, iterations, false);
}

SlipThresholdResult CalibrateRevoluteSlipThreshold(double mu, double F, const SimParams& params, int iterations) {
  return BisectSlipThreshold(mu, F, params, iterations, true);
}

ProtocolCheck CheckFrictionlessSphereDrops(const SimParams& base) {
  ProtocolCheck c;
  c.name = "frictionless sphere drops";
  c.expected = "dropped";
  SimParams p = base;
  p.material.friction = 1e-4;
  const double r = 0.03;
  auto ctx = MakeSimContext(MakeCalibrationJaw(20, 1e-4), MakeSphereObject(r), p);
  if (!ctx.ok()) {
    c.observed = ctx.error().ToString();
    return c;
  }
  // Gravity along the pads (+-x, +-z toward the tips): nothing but friction could hold it.
  TrialRecord rec = RunTrial(**ctx, PinchAt(Eigen::Vector3d::Zero(), r), {"close", "gravity6"});
  c.observed = std::string("close ") + OutcomeName(rec.protocols[0].outcome);
  c.passed = rec.protocols[0].outcome == Outcome::kHeld && rec.protocols.size() == 2;
  if (c.passed) {
    const auto& sub = rec.protocols[1].sub_outcomes;  // +x -x +y -y +z -z
    c.observed += ", gravity6";
    for (const auto& s : sub) c.observed += " " + s;
    for (int d : {0, 1, 4}) c.passed = c.passed && sub.at(d).substr(3) == "dropped";
  }
  return c;
}

ProtocolCheck CheckBoxHoldsGravity6(const SimParams& base) {
  ProtocolCheck c;
  c.name = "box mu=1 holds gravity6";
  c.expected = "held in all 6 directions";
  SimParams p = base;
  p.material.friction = 1.0;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  auto ctx = MakeSimContext(MakeCalibrationJaw(20, 1.0), MakeBoxObject(size), p);
  if (!ctx.ok()) {
    c.observed = ctx.error().ToString();
    return c;
  }
  TrialRecord rec = RunTrial(**ctx, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y()), {"close", "gravity6"});
  c.passed = rec.protocols.size() == 2 && rec.protocols[1].outcome == Outcome::kHeld;
  for (const auto& s : rec.protocols.back().sub_outcomes) c.observed += s + " ";
  c.observed += Fmt("max %.2g m", rec.protocols.back().max_translation);
  return c;
}

ProtocolCheck CheckBarTorque(const SimParams& base, double low_force, double high_force) {
  ProtocolCheck c;
  c.name = "long bar pinched off its COM";
  c.expected = Fmt("rotates out at %.0f N, holds at %.0f N", low_force, high_force);
  const Eigen::Vector3d size(0.3, 0.03, 0.03);
  const double offset = 0.12;  // m from the COM along the bar
  Outcome out[2];
  double rot[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    SimParams p = base;
    p.material.friction = 0.5;
    p.material.grip_force = i == 0 ? low_force : high_force;
    auto ctx = MakeSimContext(MakeCalibrationJaw(p.material.grip_force, 0.5), MakeBoxObject(size), p);
    if (!ctx.ok()) {
      c.observed = ctx.error().ToString();
      return c;
    }
    // Gravity -z of the world: torque m g offset about the closing axis y.
    TrialRecord rec = RunTrial(**ctx, PinchAt(Eigen::Vector3d(offset, 0, 0), 0.5 * size.y()), {"close", "lift"});
    out[i] = rec.protocols.back().outcome;
    rot[i] = rec.protocols.back().max_rotation;
  }
  c.observed = std::string(OutcomeName(out[0])) + Fmt(" (%.1f deg) / ", rot[0] * 180 / kPi) + OutcomeName(out[1]) +
               Fmt(" (%.2f deg)", rot[1] * 180 / kPi);
  c.passed = (out[0] == Outcome::kSlipped || out[0] == Outcome::kDropped) && out[1] == Outcome::kHeld;
  return c;
}

ProtocolCheck CheckFreeFall(const SimParams& base) {
  ProtocolCheck c;
  c.name = "free fall";
  auto ctx = MakeSimContext(MakeCalibrationJaw(20, 0.5), MakeBoxObject(Eigen::Vector3d(0.04, 0.04, 0.04)), base);
  if (!ctx.ok()) {
    c.observed = ctx.error().ToString();
    return c;
  }
  const double g = base.gravity6.gravity, dt = base.world.time_step;
  BulletWorld w(**ctx);
  w.PlaceObject(Eigen::Isometry3d::Identity());
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0, 10.0);  // the hand well out of the way
  w.PlaceGripper(far, Eigen::VectorXd::Zero(2));
  w.SetObjectGravity(Eigen::Vector3d(0, 0, -g));
  const int n = static_cast<int>(std::lround(0.5 / dt));
  for (int k = 0; k < n; ++k) {
    w.CommandPalm(far);
    if (!w.Step().ok()) return c;
  }
  const double t = n * dt;
  const double z = -w.X_WO().translation().z();
  const double analytic = 0.5 * g * t * t;
  // Semi-implicit Euler: z_n = g dt^2 n (n + 1) / 2, i.e. analytic + g t dt / 2.
  const double discrete = 0.5 * g * dt * dt * n * (n + 1);
  c.expected = Fmt("%.6f m (g t^2/2 at t = %.3f s)", analytic, t);
  c.observed = Fmt("%.6f m (integrator: %.6f m)", z, discrete);
  c.passed = std::abs(z - discrete) < 1e-9 && std::abs(z - analytic) <= 0.5 * g * t * dt + 1e-9;
  return c;
}

ProtocolCheck CheckDeterminism(const SimParams& base) {
  ProtocolCheck c;
  c.name = "determinism";
  c.expected = "identical trial records (3 runs)";
  SimParams p = base;
  p.material.friction = 0.5;
  p.material.mass_override = 0.3;
  p.record_states = false;
  const Eigen::Vector3d size(0.04, 0.05, 0.04);
  auto jaw = MakeCalibrationJaw(20, 0.5);
  auto a = MakeSimContext(jaw, MakeBoxObject(size), p), b = MakeSimContext(jaw, MakeBoxObject(size), p);
  if (!a.ok() || !b.ok()) {
    c.observed = (a.ok() ? b : a).error().ToString();
    return c;
  }
  const std::vector<std::string> protocols = {"close", "gravity6", "shake"};
  const GraspCandidate grasp = PinchAt(Eigen::Vector3d(0.008, 0, 0), 0.5 * size.y());
  auto record = [&](const SimContext& ctx) {
    TrialRecord r = RunTrial(ctx, grasp, protocols);
    r.wall_time = 0;
    return ToJson(r).dump();
  };
  const std::string first = record(**a);
  RunTrial(**b, PinchAt(Eigen::Vector3d::Zero(), 0.5 * size.y()), protocols);  // another trial before
  const std::string second = record(**b), third = record(**a);
  int same = (second == first) + (third == first);
  c.passed = same == 2;
  c.observed = std::to_string(1 + same) + " of 3 records identical (" + std::to_string(first.size()) + " bytes)";
  return c;
}

}  // namespace graspcheck
