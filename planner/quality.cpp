// Contact models, primitive wrenches and the grasp quality metrics (docs/metrics.md).
#include "planner/quality.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "planner/epsilon.h"
#include "planner/quality_internal.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Normals shorter than this are treated as missing (a unit normal is expected).
constexpr double kMinNormalLength = 1e-12;
// Most friction-cone edges accepted: beyond this the linearisation is already below 0.01 % error.
constexpr int kMaxEdges = 256;

// Relative normal-force capacity of each contact (docs/metrics.md, "Patch contacts"):
// 1 for point and soft contacts; weight / (largest weight of the same finger) for patches.
std::vector<double> ContactCapacities(const std::vector<Contact>& contacts, ContactModel model) {
  std::vector<double> capacity(contacts.size(), 1.0);
  if (model != ContactModel::kPatch) return capacity;
  for (size_t i = 0; i < contacts.size(); ++i) {
    double max_weight = 0;
    for (const Contact& other : contacts)
      if (other.finger == contacts[i].finger) max_weight = std::max(max_weight, other.weight);
    capacity[i] = (max_weight > 0 && contacts[i].weight > 0) ? contacts[i].weight / max_weight : 0.0;
  }
  return capacity;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Status ValidateInputs(const std::vector<Contact>& contacts, const QualityParams& params, const TriangleMesh* mesh) {
  auto bad = [](const std::string& m) { return MakeError(ErrorCode::kInvalidArgument, m); };
  auto nonfinite = [](const std::string& m) { return MakeError(ErrorCode::kNonFiniteValue, m); };
  if (contacts.empty()) return bad("no contacts");
  if (contacts.size() > kMaxQualityContacts)
    return MakeError(ErrorCode::kLimitExceeded, std::to_string(contacts.size()) + " contacts, more than the limit of " +
                                                    std::to_string(kMaxQualityContacts));
  if (!std::isfinite(params.mu)) return nonfinite("mu is not finite");
  if (params.mu < 0) return bad("mu must be >= 0, got " + std::to_string(params.mu));
  if (params.edges < 3 || params.edges > kMaxEdges)
    return bad("edges must be in [3, " + std::to_string(kMaxEdges) + "], got " + std::to_string(params.edges));
  if (!std::isfinite(params.rho)) return nonfinite("rho is not finite");
  if (params.rho <= 0) return bad("rho (torque scale) must be > 0, got " + std::to_string(params.rho));
  if (!std::isfinite(params.torsional_coefficient)) return nonfinite("torsional coefficient is not finite");
  if (params.torsional_coefficient < 0) return bad("torsional coefficient must be >= 0");
  if (!params.p_OScm_O.allFinite()) return nonfinite("centre of mass is not finite");
  if (!std::isfinite(params.facet_angle_tolerance) || params.facet_angle_tolerance < 0)
    return bad("facet angle tolerance must be finite and >= 0");
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const std::string which = "contact " + std::to_string(i) + ": ";
    if (!c.p_OC_O.allFinite()) return nonfinite(which + "position is not finite");
    if (!c.nhat_C_O.allFinite()) return nonfinite(which + "normal is not finite");
    if (c.nhat_C_O.norm() < kMinNormalLength) return bad(which + "normal has zero length");
    if (!std::isfinite(c.weight)) return nonfinite(which + "weight is not finite");
    if (c.weight < 0) return bad(which + "weight must be >= 0");
    if (mesh && c.triangle >= static_cast<int>(mesh->num_triangles()))
      return bad(which + "triangle index " + std::to_string(c.triangle) + " out of range");
  }
  return Ok{};
}

}  // namespace

const char* ContactModelName(ContactModel model) {
  switch (model) {
    case ContactModel::kPointFriction: return "point";
    case ContactModel::kSoftFinger: return "soft";
    case ContactModel::kPatch: return "patch";
  }
  return "unknown";
}

Expected<ContactModel> ParseContactModel(const std::string& name) {
  if (name == "point") return ContactModel::kPointFriction;
  if (name == "soft") return ContactModel::kSoftFinger;
  if (name == "patch") return ContactModel::kPatch;
  return MakeError(ErrorCode::kInvalidArgument,
                   "unknown contact model '" + name + "' (expected point, soft or patch)");
}

void MakeTangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  const Eigen::Vector3d nhat = n.normalized();
  // The coordinate axis least aligned with n keeps the projection well conditioned.
  int axis = 0;
  if (std::abs(nhat.y()) < std::abs(nhat(axis))) axis = 1;
  if (std::abs(nhat.z()) < std::abs(nhat(axis))) axis = 2;
  const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
  *t1 = (a - a.dot(nhat) * nhat).normalized();
  *t2 = nhat.cross(*t1);  // t1 x t2 = n: right-handed
}

namespace internal {

WrenchSet BuildWrenchSet(const std::vector<Contact>& contacts, const QualityParams& params) {
  WrenchSet set;
  const std::vector<double> capacity = ContactCapacities(contacts, params.model);
  const bool soft = params.model == ContactModel::kSoftFinger && params.torsional_coefficient > 0;
  const int per_contact = params.edges + (soft ? 2 : 0);
  int columns = 0;
  for (double c : capacity) columns += c > 0 ? per_contact : 0;
  set.wrenches.resize(6, columns);
  set.group.reserve(columns);

  // Patch contacts of one finger share a group (one normal-force budget); others are their own.
  std::vector<int> group_of_contact(contacts.size(), -1);
  int groups = 0;
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (capacity[i] <= 0) continue;
    if (params.model == ContactModel::kPatch) {
      for (size_t k = 0; k < i; ++k)
        if (group_of_contact[k] >= 0 && contacts[k].finger == contacts[i].finger) group_of_contact[i] = group_of_contact[k];
    }
    if (group_of_contact[i] < 0) group_of_contact[i] = groups++;
  }
  set.num_groups = groups;

  int col = 0;
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (capacity[i] <= 0) continue;
    const Eigen::Vector3d n = contacts[i].nhat_C_O.normalized();
    Eigen::Vector3d t1, t2;
    MakeTangentBasis(n, &t1, &t2);
    const Eigen::Vector3d r = contacts[i].p_OC_O - params.p_OScm_O;
    for (int j = 0; j < params.edges; ++j) {
      const double theta = 2.0 * kPi * j / params.edges;
      const Eigen::Vector3d f = (n + params.mu * (std::cos(theta) * t1 + std::sin(theta) * t2)).normalized();
      set.wrenches.col(col).head<3>() = capacity[i] * f;
      set.wrenches.col(col).tail<3>() = capacity[i] * r.cross(f) / params.rho;
      set.group.push_back(group_of_contact[i]);
      ++col;
    }
    if (soft) {
      for (double sign : {1.0, -1.0}) {
        set.wrenches.col(col).head<3>().setZero();
        set.wrenches.col(col).tail<3>() = sign * params.torsional_coefficient * n / params.rho;
        set.group.push_back(group_of_contact[i]);
        ++col;
      }
    }
  }
  return set;
}

double SmallestSingularValue(const std::vector<Contact>& contacts, const QualityParams& params) {
  const std::vector<double> capacity = ContactCapacities(contacts, params.model);
  const bool soft = params.model == ContactModel::kSoftFinger && params.torsional_coefficient > 0;
  const int per_contact = soft ? 4 : 3;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, per_contact * static_cast<Eigen::Index>(contacts.size()));
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Index c0 = per_contact * static_cast<Eigen::Index>(i);
    const Eigen::Vector3d r = contacts[i].p_OC_O - params.p_OScm_O;
    g.block<3, 3>(0, c0) = capacity[i] * Eigen::Matrix3d::Identity();
    g.block<3, 3>(3, c0) = capacity[i] * Skew(r) / params.rho;
    if (soft) g.block<3, 1>(3, c0 + 3) = params.torsional_coefficient * contacts[i].nhat_C_O.normalized() / params.rho;
  }
  if (g.cols() < 6) return 0.0;  // rank < 6: some wrench direction cannot be produced at all
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
  return svd.singularValues()(5);
}

}  // namespace internal

Eigen::Matrix<double, 6, Eigen::Dynamic> BuildPrimitiveWrenches(const std::vector<Contact>& contacts,
                                                                 const QualityParams& params) {
  return internal::BuildWrenchSet(contacts, params).wrenches;
}

double DefaultTorqueScale(const TriangleMesh& mesh_O, const Eigen::Vector3d& p_OScm_O) {
  double rho = 0;
  for (const Eigen::Vector3d& v : mesh_O.vertices) rho = std::max(rho, (v - p_OScm_O).norm());
  return rho;
}

std::vector<double> ComputeFacetCentralities(const std::vector<Contact>& contacts, const TriangleMesh& mesh_O,
                                             double facet_angle_tolerance) {
  std::vector<double> out(contacts.size(), -1.0);
  const int num_tri = static_cast<int>(mesh_O.num_triangles());
  bool any = false;
  for (const Contact& c : contacts) any = any || (c.triangle >= 0 && c.triangle < num_tri);
  if (!any) return out;

  // Vertex -> incident triangles (CSR, built in two linear passes); the triangles on edge (a, b)
  // are those incident to a that also contain b.
  const int num_vert = static_cast<int>(mesh_O.num_vertices());
  std::vector<int> start(num_vert + 1, 0), incident(3 * static_cast<size_t>(num_tri));
  for (int t = 0; t < num_tri; ++t)
    for (int e = 0; e < 3; ++e) {
      const int v = mesh_O.triangles[t](e);
      if (v < 0 || v >= num_vert) return out;  // not a valid mesh: no facet is known
      ++start[v + 1];
    }
  for (int v = 0; v < num_vert; ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int t = 0; t < num_tri; ++t)
      for (int e = 0; e < 3; ++e) incident[fill[mesh_O.triangles[t](e)]++] = t;
  }
  auto for_each_on_edge = [&](int a, int b, auto&& fn) {
    for (int i = start[a]; i < start[a + 1]; ++i) {
      const Eigen::Vector3i& tri = mesh_O.triangles[incident[i]];
      if (tri(0) == b || tri(1) == b || tri(2) == b) fn(incident[i]);
    }
  };
  const double cos_tol = std::cos(facet_angle_tolerance);

  std::vector<int> mark(num_tri, -1);
  for (size_t ci = 0; ci < contacts.size(); ++ci) {
    const int t0 = contacts[ci].triangle;
    if (t0 < 0 || t0 >= num_tri) continue;
    // The facet: triangles edge-connected to t0 through pairs whose normals agree within tolerance.
    std::vector<int> facet{t0};
    mark[t0] = static_cast<int>(ci);
    for (size_t q = 0; q < facet.size(); ++q) {
      const int t = facet[q];
      const Eigen::Vector3d nt = TriangleNormal(mesh_O, t);
      for (int e = 0; e < 3; ++e) {
        for_each_on_edge(mesh_O.triangles[t](e), mesh_O.triangles[t]((e + 1) % 3), [&](int u) {
          if (mark[u] == static_cast<int>(ci)) return;
          if (TriangleNormal(mesh_O, u).dot(nt) < cos_tol) return;
          mark[u] = static_cast<int>(ci);
          facet.push_back(u);
        });
      }
    }
    // Area-weighted centroid and normal.
    double area = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    for (int t : facet) {
      const double a = TriangleArea(mesh_O, t);
      const auto& tri = mesh_O.triangles[t];
      centroid += a * (mesh_O.vertices[tri(0)] + mesh_O.vertices[tri(1)] + mesh_O.vertices[tri(2)]) / 3.0;
      normal += a * TriangleNormal(mesh_O, t);
      area += a;
    }
    if (area <= 0 || normal.norm() <= 0) continue;
    centroid /= area;
    Eigen::Vector3d e1, e2;
    MakeTangentBasis(normal, &e1, &e2);
    auto project = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d d = p - centroid;
      return Eigen::Vector2d(d.dot(e1), d.dot(e2));
    };
    const Eigen::Vector2d p = project(contacts[ci].p_OC_O);
    const double dist = p.norm();
    const double facet_size = std::sqrt(area);
    // A contact this close to the centroid is at it (roundoff of the projection).
    if (dist <= 1e-12 * facet_size) {
      out[ci] = 1.0;
      continue;
    }
    const Eigen::Vector2d dir = p / dist;
    // Exit distance along the ray centroid -> contact: nearest boundary crossing at or beyond it.
    double exit = HUGE_VAL;
    for (int t : facet) {
      for (int e = 0; e < 3; ++e) {
        const int va = mesh_O.triangles[t](e), vb = mesh_O.triangles[t]((e + 1) % 3);
        int inside = 0;
        for_each_on_edge(va, vb, [&](int u) { inside += mark[u] == static_cast<int>(ci); });
        if (inside != 1) continue;  // interior edge of the facet
        const Eigen::Vector2d a = project(mesh_O.vertices[va]), b = project(mesh_O.vertices[vb]);
        // Solve t * dir = a + u (b - a).
        const Eigen::Vector2d ab = b - a;
        const double det = dir.x() * (-ab.y()) - dir.y() * (-ab.x());
        if (std::abs(det) < 1e-300) continue;
        const double tt = (a.x() * (-ab.y()) - a.y() * (-ab.x())) / det;
        const double uu = (dir.x() * a.y() - dir.y() * a.x()) / det;
        // Parameter slack covers a crossing exactly at a boundary vertex.
        constexpr double kSlack = 1e-12;
        if (uu < -kSlack || uu > 1 + kSlack) continue;
        if (tt >= dist * (1 - 1e-12)) exit = std::min(exit, tt);
      }
    }
    out[ci] = std::isfinite(exit) && exit > 0 ? std::clamp(1.0 - dist / exit, 0.0, 1.0) : 0.0;
  }
  return out;
}

Expected<GraspQuality> EvaluateGraspQuality(const std::vector<Contact>& contacts, const QualityParams& params,
                                            const TriangleMesh* mesh_O) {
  Status status = ValidateInputs(contacts, params, mesh_O);
  if (!status) return status.error();
  GraspQuality q;
  const internal::WrenchSet set = internal::BuildWrenchSet(contacts, params);
  q.wrench_count = static_cast<int>(set.wrenches.cols());
  if (set.wrenches.cols() > 0) {
    const Eigen::MatrixXd w = set.wrenches;
    const bool volume = params.compute_volume && w.cols() <= kMaxVolumeWrenches;
    if (params.use_reference_epsilon) {
      Expected<HullEpsilon> hull = ComputeHullEpsilonQhull(w, volume);
      if (!hull) return hull.error();
      q.force_closure = hull->origin_inside;
      q.epsilon = hull->epsilon;
      if (volume) q.volume = hull->volume;
    } else {
      Expected<HullEpsilon> fast = ComputeHullEpsilonFast(w);
      if (!fast) return fast.error();
      q.force_closure = fast->origin_inside;
      q.epsilon = fast->epsilon;
      if (volume) {
        Expected<double> v = ComputeHullVolumeFast(w);
        if (!v) return v.error();
        q.volume = *v;
      }
    }
    q.volume_computed = volume;
    // epsilon_inf is 0 exactly when epsilon is: both sets have the origin inside iff the
    // primitive wrenches positively span R^6.
    // Without force closure epsilon_inf is 0 exactly: computed, at no cost.
    q.epsilon_inf_computed = params.compute_epsilon_inf && (!q.force_closure || set.num_groups <= kMaxEpsilonInfGroups);
    if (q.force_closure && q.epsilon_inf_computed) {
      std::vector<Eigen::MatrixXd> groups(set.num_groups);
      std::vector<int> count(set.num_groups, 0);
      for (int g : set.group) ++count[g];
      for (int g = 0; g < set.num_groups; ++g) groups[g].resize(6, count[g]);
      std::fill(count.begin(), count.end(), 0);
      for (Eigen::Index c = 0; c < w.cols(); ++c) groups[set.group[c]].col(count[set.group[c]]++) = w.col(c);
      Expected<HullEpsilon> inf = ComputeMinkowskiEpsilonFast(groups);
      if (!inf) return inf.error();
      q.epsilon_inf = inf->epsilon;
    }
  }
  q.sigma_min = internal::SmallestSingularValue(contacts, params);
  if (mesh_O) {
    const std::vector<double> c = ComputeFacetCentralities(contacts, *mesh_O, params.facet_angle_tolerance);
    double sum = 0;
    for (double v : c)
      if (v >= 0) {
        sum += v;
        ++q.facet_contacts;
      }
    q.facet_centrality = q.facet_contacts > 0 ? sum / q.facet_contacts : 0.0;
  }
  // The metrics that bring their own function (planner/metrics.cpp), in the table's order.
  const MetricInput input{contacts, params, set.wrenches, mesh_O, q};
  for (const MetricInfo& row : Metrics())
    if (row.compute && (!row.enabled || params.*row.enabled) && (!row.needs_mesh || mesh_O))
      q.*row.value = row.compute(input);
  return q;
}

}  // namespace graspcheck
