// Gripper kinematics: lookups, mimic coupling, open/closed configurations and forward
// kinematics relative to the palm. The model is read-only here (Pinocchio order: model, data).
#include "planner/gripper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace graspcheck {

int GripperModel::FindLink(const std::string& name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int GripperModel::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

bool Movable(const GripperJoint& j) { return j.type != GripperJoint::Type::kFixed; }

// A joint value moved inside its limits (continuous joints have infinite limits).
double Clamp(const GripperJoint& j, double q) { return std::min(std::max(q, j.lower), j.upper); }

// Value of joint i after mimic resolution; follows chains (the loader rejects cycles, the
// depth cap guards hand-built models).
double MimicValue(const GripperModel& model, const GripperConfiguration& q, int i, int depth) {
  const GripperJoint& j = model.joints[i];
  if (j.mimic_of < 0 || depth > static_cast<int>(model.joints.size())) return q[i];
  return j.mimic_multiplier * MimicValue(model, q, j.mimic_of, depth + 1) + j.mimic_offset;
}

// The joint's motion: child frame C relative to the joint frame J (URDF puts C at J).
Eigen::Isometry3d JointMotion(const GripperJoint& j, double q) {
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  switch (j.type) {
    case GripperJoint::Type::kRevolute:
    case GripperJoint::Type::kContinuous:
      X_JC.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
      break;
    case GripperJoint::Type::kPrismatic:
      X_JC.translation() = q * j.axis_J;
      break;
    case GripperJoint::Type::kFixed:
      break;
  }
  return X_JC;
}

// Finger joints at one end of their range: `closed` picks the end the closing direction
// moves toward. Other movable joints stay at 0 clamped into their limits.
GripperConfiguration LimitConfiguration(const GripperModel& model, bool closed) {
  GripperConfiguration q = GripperConfiguration::Zero(model.num_joints());
  for (int i = 0; i < model.num_joints(); ++i) {
    if (Movable(model.joints[i])) q[i] = Clamp(model.joints[i], 0.0);
  }
  for (size_t fi = 0; fi < model.profile.fingers.size(); ++fi) {
    const FingerSpec& f = model.profile.fingers[fi];
    const int i = f.joint_index >= 0 ? f.joint_index : model.FindJoint(f.joint);
    if (i < 0) continue;
    double lower = 0, upper = 0;
    FingerJointRange(model, static_cast<int>(fi), &lower, &upper);
    const bool toward_upper = (f.close_sign > 0) == closed;
    q[i] = toward_upper ? upper : lower;
  }
  // Mimic joints that are not listed as fingers follow their leaders.
  std::vector<char> is_finger(model.joints.size(), 0);
  for (const FingerSpec& f : model.profile.fingers) {
    const int i = f.joint_index >= 0 ? f.joint_index : model.FindJoint(f.joint);
    if (i >= 0) is_finger[i] = 1;
  }
  for (int i = 0; i < model.num_joints(); ++i) {
    if (model.joints[i].mimic_of >= 0 && !is_finger[i]) q[i] = MimicValue(model, q, i, 0);
  }
  return q;
}

}  // namespace

MimicDriver DriverOf(const GripperModel& model, int joint) {
  MimicDriver d;
  d.joint = joint;
  for (int steps = 0; joint >= 0 && steps <= model.num_joints(); ++steps) {
    const GripperJoint& j = model.joints[joint];
    if (j.mimic_of < 0) break;
    // q_i = m q_j + o and q_j = m' q_k + o'  =>  q_i = m m' q_k + (m o' + o)
    d.offset += d.multiplier * j.mimic_offset;
    d.multiplier *= j.mimic_multiplier;
    joint = j.mimic_of;
    d.joint = joint;
  }
  return d;
}

void FingerJointRange(const GripperModel& model, int finger, double* lower, double* upper) {
  const FingerSpec& f = model.profile.fingers[finger];
  const int i = f.joint_index >= 0 ? f.joint_index : model.FindJoint(f.joint);
  *lower = *upper = 0;
  if (i < 0) return;
  const MimicDriver d = DriverOf(model, i);
  if (d.joint == i || d.multiplier == 0) {
    *lower = model.joints[i].lower;
    *upper = model.joints[i].upper;
    return;
  }
  const GripperJoint& dj = model.joints[d.joint];
  const double a = d.multiplier * dj.lower + d.offset, b = d.multiplier * dj.upper + d.offset;
  *lower = std::min(a, b);
  *upper = std::max(a, b);
}

namespace {

int FingerJoint(const GripperModel& model, int f) {
  const FingerSpec& s = model.profile.fingers[f];
  return s.joint_index >= 0 ? s.joint_index : model.FindJoint(s.joint);
}

// Ownership as documented at SetFingerJoint: pad paths first, then nearest finger joint.
std::vector<int> FingerChains(const GripperModel& model) {
  const int nj = model.num_joints();
  std::vector<int> owner(nj, -1);
  std::vector<int> joint_of_child(model.links.size(), -1);
  for (int k = 0; k < nj; ++k)
    if (model.joints[k].child_link >= 0 && model.joints[k].child_link < static_cast<int>(model.links.size()))
      joint_of_child[model.joints[k].child_link] = k;
  const int fingers = static_cast<int>(model.profile.fingers.size());
  std::vector<char> on_path(nj, 0);
  for (int f = 0; f < fingers; ++f) {
    const int fj = FingerJoint(model, f);
    if (fj >= 0) owner[fj] = f;
  }
  for (int f = 0; f < fingers; ++f) {
    for (int l : model.profile.fingers[f].pad_link_indices) {
      for (int steps = 0; l >= 0 && steps <= nj; ++steps) {
        const int k = joint_of_child[l];
        if (k < 0) break;
        on_path[k] = 1;
        if (owner[k] < 0) owner[k] = f;
        l = model.joints[k].parent_link;
      }
    }
  }
  // Linkage followers: on no pad path, nearest (at q = 0) finger joint of the same driver.
  const auto X_GL = ComputeLinkPoses(model, GripperConfiguration::Zero(nj));
  auto origin = [&](int k) { return Eigen::Vector3d(X_GL[model.joints[k].child_link].translation()); };
  for (int k = 0; k < nj; ++k) {
    if (owner[k] >= 0 || on_path[k] || model.joints[k].mimic_of < 0 || model.joints[k].child_link < 0) continue;
    const int driver = DriverOf(model, k).joint;
    double best = 1e300;
    for (int f = 0; f < fingers; ++f) {
      const int fj = FingerJoint(model, f);
      if (fj < 0 || DriverOf(model, fj).joint != driver) continue;
      const double d = (origin(k) - origin(fj)).norm();
      if (d < best) {
        best = d;
        owner[k] = f;
      }
    }
  }
  return owner;
}

}  // namespace

void ResolveFingerChains(GripperModel* model) { model->joint_finger = FingerChains(*model); }

void SetFingerJoint(const GripperModel& model, int finger, double value, GripperConfiguration* q) {
  const int j = FingerJoint(model, finger);
  if (j < 0 || q->size() != model.num_joints()) return;
  (*q)[j] = value;
  const MimicDriver d = DriverOf(model, j);
  if (d.multiplier == 0) return;
  const double q_driver = (value - d.offset) / d.multiplier;
  const std::vector<int> computed = model.joint_finger.size() == static_cast<size_t>(model.num_joints())
                                        ? std::vector<int>() : FingerChains(model);
  const std::vector<int>& owner = computed.empty() ? model.joint_finger : computed;
  std::vector<char> is_finger(model.num_joints(), 0);
  for (int f = 0; f < static_cast<int>(model.profile.fingers.size()); ++f)
    if (FingerJoint(model, f) >= 0) is_finger[FingerJoint(model, f)] = 1;
  for (int k = 0; k < model.num_joints(); ++k) {
    if (k == j || is_finger[k]) continue;
    // This finger's followers, and unowned followers when this finger is the driver itself.
    if (owner[k] != finger && !(owner[k] < 0 && d.joint == j)) continue;
    if (k == d.joint) {
      (*q)[k] = q_driver;
      continue;
    }
    const MimicDriver dk = DriverOf(model, k);
    if (dk.joint == d.joint && dk.joint != k) (*q)[k] = dk.multiplier * q_driver + dk.offset;
  }
}

namespace {

// Collision-geometry bounds of a link in its own frame; false when it has none.
bool LinkBounds(const GripperLink& link, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(1e300);
  *hi = Eigen::Vector3d::Constant(-1e300);
  bool any = false;
  for (const LinkGeometry& g : link.collisions)
    for (const auto& v : g.mesh_Geo.vertices) {
      const Eigen::Vector3d p = g.X_LGeo * v;
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
      any = true;
    }
  return any;
}

double OutsideBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

}  // namespace

std::vector<LinkageClosure> FindLinkageClosures(const GripperModel& model) {
  std::vector<LinkageClosure> out;
  const int nj = model.num_joints();
  if (model.joint_finger.size() != static_cast<size_t>(nj)) return out;
  std::vector<char> has_child(model.links.size(), 0), is_pad(model.links.size(), 0);
  for (const GripperJoint& j : model.joints)
    if (j.parent_link >= 0) has_child[j.parent_link] = 1;
  for (const FingerSpec& f : model.profile.fingers)
    for (int l : f.pad_link_indices) is_pad[l] = 1;
  constexpr int kSamples = 7;  // closing range samples the pin must hold at
  for (int ka = 0; ka < nj; ++ka) {
    const GripperJoint& ja = model.joints[ka];
    const int f = model.joint_finger[ka];
    const int la = ja.child_link;
    if (ja.mimic_of < 0 || ja.type == GripperJoint::Type::kFixed || f < 0 || la < 0) continue;
    if (has_child[la] || is_pad[la]) continue;
    bool finger_joint = false;
    for (const FingerSpec& s : model.profile.fingers) finger_joint |= s.joint_index == ka;
    if (finger_joint) continue;
    Eigen::Vector3d lo_a, hi_a;
    if (!LinkBounds(model.links[la], &lo_a, &hi_a)) continue;
    double lower = 0, upper = 0;
    FingerJointRange(model, f, &lower, &upper);
    std::vector<std::vector<Eigen::Isometry3d>> poses;
    for (int s = 0; s < kSamples; ++s) {
      GripperConfiguration q = GripperConfiguration::Zero(nj);
      ApplyMimic(model, &q);
      SetFingerJoint(model, f, lower + (upper - lower) * s / (kSamples - 1), &q);
      poses.push_back(ComputeLinkPoses(model, q));
    }
    LinkageClosure best;
    best.residual = kLinkageTolerance;
    for (int kb = 0; kb < nj; ++kb) {
      const int lb = model.joints[kb].child_link;
      // A link fixed to its parent moves as the parent does: the loop is pinned to the parent.
      if (kb == ka || model.joint_finger[kb] != f || lb < 0 || lb == la) continue;
      if (model.joints[kb].type == GripperJoint::Type::kFixed) continue;
      Eigen::Vector3d lo_b, hi_b;
      if (!LinkBounds(model.links[lb], &lo_b, &hi_b)) continue;
      // R_a p_A + t_a = R_b p_B + t_b at every sample; a weak pull toward the middle of the two
      // links' geometry picks a point on a pin axis (the loop leaves it free).
      constexpr double kPull = 1e-3;
      const Eigen::Isometry3d X_BA_mid = poses[kSamples / 2][lb].inverse() * poses[kSamples / 2][la];
      const Eigen::Vector3d anchor_A = 0.5 * (lo_a + hi_a);
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * kSamples + 6, 6);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(3 * kSamples + 6);
      for (int s = 0; s < kSamples; ++s) {
        A.block<3, 3>(3 * s, 0) = poses[s][la].linear();
        A.block<3, 3>(3 * s, 3) = -poses[s][lb].linear();
        b.segment<3>(3 * s) = poses[s][lb].translation() - poses[s][la].translation();
      }
      A.block<3, 3>(3 * kSamples, 0) = kPull * Eigen::Matrix3d::Identity();
      b.segment<3>(3 * kSamples) = kPull * anchor_A;
      A.block<3, 3>(3 * kSamples + 3, 3) = kPull * Eigen::Matrix3d::Identity();
      b.segment<3>(3 * kSamples + 3) = kPull * (X_BA_mid * anchor_A);
      const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
      const Eigen::Vector3d p_A = x.head<3>(), p_B = x.tail<3>();
      double residual = 0, travel = 0;
      for (int s = 0; s < kSamples; ++s) {
        residual = std::max(residual, (poses[s][la] * p_A - poses[s][lb] * p_B).norm());
        travel = std::max(travel, (poses[s][la] * p_A - poses[0][la] * p_A).norm());
      }
      // A pin that does not move is a shared joint axis, not a loop.
      if (travel < 10 * kLinkageTolerance) continue;
      if (OutsideBox(p_A, lo_a, hi_a) > kLinkageReach || OutsideBox(p_B, lo_b, hi_b) > kLinkageReach) continue;
      if (residual < best.residual) {
        best.link_a = la;
        best.link_b = lb;
        best.p_A = p_A;
        best.p_B = p_B;
        best.residual = residual;
      }
    }
    if (best.link_a >= 0) out.push_back(best);
  }
  return out;
}

void ApplyMimic(const GripperModel& model, GripperConfiguration* q) {
  if (q->size() != model.num_joints()) return;
  const GripperConfiguration source = *q;
  for (int i = 0; i < model.num_joints(); ++i) {
    if (model.joints[i].mimic_of >= 0) (*q)[i] = MimicValue(model, source, i, 0);
  }
}

Eigen::Vector3d PadCentre(const GripperModel& m, const std::vector<int>& pads, const GripperConfiguration& q) {
  const std::vector<Eigen::Isometry3d> X_GL = ComputeLinkPoses(m, q);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  long n = 0;
  for (int l : pads)
    for (const LinkGeometry& g : m.links[l].collisions)
      for (const Eigen::Vector3d& v : g.mesh_Geo.vertices) {
        sum += X_GL[l] * (g.X_LGeo * v);
        ++n;
      }
  return n ? Eigen::Vector3d(sum / n) : Eigen::Vector3d(X_GL[pads.front()].translation());
}

double PadForceFromEffort(const GripperModel& model, int finger, std::string* joint) {
  const FingerSpec& spec = model.profile.fingers[finger];
  int ji = spec.joint_index;
  if (!(model.joints[ji].effort > 0) && model.joints[ji].mimic_of >= 0) ji = DriverOf(model, ji).joint;
  const GripperJoint& j = model.joints[ji];
  if (joint) *joint = j.name;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(j.effort > 0)) return kInf;
  if (j.type == GripperJoint::Type::kPrismatic) return j.effort;
  // N m over the lever arm: the closed pads' distance from the finger joint's axis.
  const GripperJoint& own = model.joints[spec.joint_index];
  const GripperConfiguration q = ClosedConfiguration(model);
  const std::vector<Eigen::Isometry3d> X_GL = ComputeLinkPoses(model, q);
  const Eigen::Isometry3d X_GJ = X_GL[own.parent_link] * own.X_PJ;
  const Eigen::Vector3d axis_G = X_GJ.linear() * own.axis_J;
  const Eigen::Vector3d r = PadCentre(model, spec.pad_link_indices, q) - X_GJ.translation();
  const double lever = (r - r.dot(axis_G) * axis_G).norm();
  constexpr double kMinLever = 1e-4;  // m: a pad on the axis gets no force from the torque
  return lever > kMinLever ? j.effort / lever : kInf;
}

GripperConfiguration OpenConfiguration(const GripperModel& model) { return LimitConfiguration(model, false); }

GripperConfiguration ClosedConfiguration(const GripperModel& model) { return LimitConfiguration(model, true); }

std::vector<Eigen::Isometry3d> ComputeLinkPoses(const GripperModel& model, const GripperConfiguration& q) {
  const size_t num_links = model.links.size();
  std::vector<Eigen::Isometry3d> X_RL(num_links, Eigen::Isometry3d::Identity());  // R: root link frame
  std::vector<char> known(num_links, 0);
  if (model.root_link >= 0 && model.root_link < static_cast<int>(num_links)) known[model.root_link] = 1;
  // The loader orders joints parent-before-child, so one pass suffices; further passes only
  // run for hand-built models in another order.
  for (size_t pass = 0; pass <= model.joints.size(); ++pass) {
    bool progress = false, pending = false;
    for (int i = 0; i < model.num_joints(); ++i) {
      const GripperJoint& j = model.joints[i];
      if (j.parent_link < 0 || j.child_link < 0 || known[j.child_link]) continue;
      if (!known[j.parent_link]) { pending = true; continue; }
      const double qi = i < q.size() ? q[i] : 0.0;
      X_RL[j.child_link] = X_RL[j.parent_link] * j.X_PJ * JointMotion(j, qi);
      known[j.child_link] = 1;
      progress = true;
    }
    if (!pending || !progress) break;
  }
  if (model.palm_link < 0 || model.palm_link >= static_cast<int>(num_links)) return X_RL;
  const Eigen::Isometry3d X_GR = X_RL[model.palm_link].inverse();
  std::vector<Eigen::Isometry3d> X_GL(num_links);
  for (size_t l = 0; l < num_links; ++l) X_GL[l] = X_GR * X_RL[l];
  return X_GL;
}

}  // namespace graspcheck
