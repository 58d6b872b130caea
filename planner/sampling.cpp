#include "planner/sampling.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace graspcheck {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Vector3d AnyPerpendicular(const Vector3d& n) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return n.cross(a).normalized();
}

}  // namespace

double UnitDouble(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

double Gaussian(std::mt19937_64* rng) {
  const double u1 = 1.0 - UnitDouble((*rng)());  // (0, 1]
  const double u2 = UnitDouble((*rng)());
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

uint64_t MixSeed(uint64_t seed, uint64_t id) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (id + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

PrincipalExtent ComputePrincipalExtent(const TriangleMesh& mesh_O, const MassProperties& mass) {
  PrincipalExtent ext;
  ext.min_P = Vector3d::Constant(std::numeric_limits<double>::infinity());
  ext.max_P = -ext.min_P;
  for (const auto& v : mesh_O.vertices) {
    const Vector3d p = mass.R_OP.transpose() * (v - mass.p_OScm_O);
    ext.min_P = ext.min_P.cwiseMin(p);
    ext.max_P = ext.max_P.cwiseMax(p);
  }
  if (mesh_O.vertices.empty()) ext.min_P = ext.max_P = Vector3d::Zero();
  return ext;
}

GraspFrame SampleGraspFrame(const MassProperties& mass, const PrincipalExtent& extent, const SamplingParams& params, int id) {
  std::mt19937_64 rng(MixSeed(params.seed, static_cast<uint64_t>(id)));
  GraspFrame frame;
  frame.id = id;
  // Approach along one of the six principal directions, sometimes tilted off it.
  const int axis = static_cast<int>(UnitDouble(rng()) * 3.0) % 3;
  const double sign = UnitDouble(rng()) < 0.5 ? 1.0 : -1.0;
  Vector3d a_P = Vector3d::Zero();
  a_P[axis] = sign;
  const double tilt_draw = UnitDouble(rng());
  const double tilt_angle = params.max_tilt * UnitDouble(rng());
  const double tilt_dir = 2.0 * kPi * UnitDouble(rng());
  if (tilt_draw < params.tilt_probability) {
    const Vector3d u = Vector3d::Unit((axis + 1) % 3), w = Vector3d::Unit((axis + 2) % 3);
    const Vector3d tilt_axis = std::cos(tilt_dir) * u + std::sin(tilt_dir) * w;
    a_P = Eigen::AngleAxisd(tilt_angle, tilt_axis) * a_P;
  }
  // Rotation about the approach: square (multiples of 45 deg) or uniform.
  const double square_draw = UnitDouble(rng());
  const double angle_draw = UnitDouble(rng());
  const double psi = square_draw < params.square_probability ? (kPi / 4.0) * std::floor(angle_draw * 8.0)
                                                              : 2.0 * kPi * angle_draw;
  Vector3d ref_P = Vector3d::Unit((axis + 1) % 3);
  ref_P = (ref_P - ref_P.dot(a_P) * a_P).normalized();
  const Vector3d c_P = Eigen::AngleAxisd(psi, a_P) * ref_P;
  // Grasp centre: the COM, or offset along the two principal axes across the approach.
  Vector3d offset_P = Vector3d::Zero();
  const double centre_draw = UnitDouble(rng());
  for (int k = 1; k <= 2; ++k) {
    const int j = (axis + k) % 3;
    const double u = UnitDouble(rng());
    double off = 0;
    if (params.position_sigma > 0 || params.position_sigma_rel > 0) {
      std::mt19937_64 g(MixSeed(params.seed ^ 0x5A5A5A5Aull, static_cast<uint64_t>(id) * 4 + k));
      const double sigma = params.position_sigma > 0 ? params.position_sigma
                                                     : params.position_sigma_rel * (extent.max_P[j] - extent.min_P[j]);
      off = sigma * Gaussian(&g);
    } else {
      off = params.extent_fraction * (extent.min_P[j] + u * (extent.max_P[j] - extent.min_P[j]));
    }
    if (centre_draw >= params.centre_probability) offset_P[j] = off;
  }
  // Offsets along the closing line mostly put the object beside, not between, the fingers.
  offset_P -= (1.0 - params.closing_offset_share) * offset_P.dot(c_P) * c_P;
  frame.approach_O = mass.R_OP * a_P;
  frame.closing_O = mass.R_OP * c_P;
  frame.p_OCentre_O = mass.p_OScm_O + mass.R_OP * offset_P;
  return frame;
}

Matrix3d PalmRotation(const GripperProfile& profile, const GraspFrame& frame) {
  const Vector3d a_G = profile.approach_G.normalized();
  Vector3d c_G = profile.closing_G - profile.closing_G.dot(a_G) * a_G;
  c_G = c_G.norm() > 1e-9 ? Vector3d(c_G.normalized()) : AnyPerpendicular(a_G);
  const Vector3d a_O = frame.approach_O.normalized();
  Vector3d c_O = frame.closing_O - frame.closing_O.dot(a_O) * a_O;
  c_O = c_O.norm() > 1e-9 ? Vector3d(c_O.normalized()) : AnyPerpendicular(a_O);
  Matrix3d F_G, F_O;
  F_G << a_G, c_G, a_G.cross(c_G);
  F_O << a_O, c_O, a_O.cross(c_O);
  return F_O * F_G.transpose();
}

Vector3d GraspCentre_G(const GripperModel& model, const GripperCollision& gc, const GripperConfiguration& q_open) {
  const auto X_GL = ComputeLinkPoses(model, q_open);
  Vector3d sum = Vector3d::Zero();
  double count = 0;
  for (const auto& el : gc.elements) {
    if (gc.link_finger[el.link] < 0) continue;
    // Centre of the element's bounding box: a vertex average would lean toward dense regions.
    Aabb box;
    for (const auto& v : el.bvh_Geo.mesh.vertices) box.Extend(X_GL[el.link] * el.X_LGeo * v);
    sum += box.center();
    count += 1;
  }
  return count > 0 ? Vector3d(sum / count) : Vector3d::Zero();
}

Eigen::Isometry3d PlaceOnApproach(const GripperModel& model, const GripperCollision& gc, const GripperConfiguration& q_open,
                                  const Vector3d& p_GCentre_G, const MeshBvh& object_O, const GraspFrame& frame,
                                  double clearance, double* stopped_short) {
  const Matrix3d R_OG = PalmRotation(model.profile, frame);
  const Vector3d a_O = R_OG * model.profile.approach_G.normalized();
  const auto X_GL = ComputeLinkPoses(model, q_open);
  double hand_radius = 0;
  for (const auto& el : gc.elements) {
    for (const auto& v : el.bvh_Geo.mesh.vertices) {
      hand_radius = std::max(hand_radius, (X_GL[el.link] * el.X_LGeo * v - p_GCentre_G).norm());
    }
  }
  Aabb box = object_O.empty() ? Aabb{frame.p_OCentre_O, frame.p_OCentre_O} : object_O.nodes[0].box;
  // Far enough back that the hand cannot touch the object at the start.
  const double D = (frame.p_OCentre_O - box.center()).norm() + 0.5 * box.diagonal() + hand_radius + 0.01;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  X_OG.linear() = R_OG;
  X_OG.translation() = frame.p_OCentre_O - a_O * D - R_OG * p_GCentre_G;
  double t_hit = std::numeric_limits<double>::infinity();
  for (const auto& el : gc.elements) {
    const SweepResult s = SweepMesh(object_O, el.bvh_Geo, X_OG * X_GL[el.link] * el.X_LGeo, a_O, std::min(D, t_hit));
    if (s.hit) t_hit = std::min(t_hit, s.t);
  }
  const double travel = std::clamp(std::min(D, t_hit - clearance), 0.0, D);
  if (stopped_short) *stopped_short = D - travel;
  X_OG.translation() += a_O * travel;
  return X_OG;
}

}  // namespace graspcheck
