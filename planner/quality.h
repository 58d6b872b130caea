// Wrench-space grasp quality. Conventions used everywhere in graspcheck:
//  - primitive forces f_j = normalize(n + mu (cos th_j t1 + sin th_j t2)), th_j = 2 pi j / m,
//    j = 0..m-1, n the inward normal, (t1, t2) a tangent basis from MakeTangentBasis;
//  - a wrench is w = [f; (c - com) x f / rho], rho by default the largest COM-to-vertex distance;
//  - epsilon (Ferrari-Canny, L1) is the distance from the origin to the nearest facet of the
//    convex hull of the union of all primitive wrenches, and 0 unless the origin is strictly inside.
// The full statement of every convention (soft-finger generators, patch weights, epsilon_inf,
// sigma_min, facet centrality) is docs/metrics.md.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "planner/contact.h"
#include "planner/error.h"
#include "planner/mesh.h"
#include "planner/metrics.h"  // GraspQuality and the metric list

namespace graspcheck {

enum class ContactModel {
  kPointFriction,  // hard finger: Coulomb cone, m edges
  kSoftFinger,     // adds +/- torsional moment about the normal, scaled by torsional_coefficient
  kPatch,          // contacts already carry several points per finger (see Contact::weight)
};
const char* ContactModelName(ContactModel model);
Expected<ContactModel> ParseContactModel(const std::string& name);

// Limits of EvaluateGraspQuality (docs/errors.md). More contacts than kMaxQualityContacts is
// kLimitExceeded. The 6-D hull volume costs ~cubically in the primitive wrench count (measured
// in docs/errors.md), so it is computed only up to kMaxVolumeWrenches wrenches; beyond that
// GraspQuality::volume_computed is false and volume 0. A planned grasp has far fewer (2-3
// contacts x 8-10 generators; a patch model 3 pads x 8 corners x 10).
constexpr size_t kMaxQualityContacts = 1000;
constexpr int kMaxVolumeWrenches = 256;
// epsilon_inf expands a polytope inside the Minkowski sum of one cone per finger; its cost grows
// steeply with the fingers (docs/errors.md: 8 fingers x 8 edges ~1.7 s on a loaded 2-core
// machine, 16 ~8 s, 100 ~60 s and 1.2 GB), so it is computed only up to kMaxEpsilonInfGroups
// fingers; beyond that GraspQuality::epsilon_inf_computed is false and epsilon_inf 0. A gripper
// has 2-5 fingers.
constexpr int kMaxEpsilonInfGroups = 8;

struct QualityParams {
  double mu = 0.5;                    // Coulomb friction coefficient
  int edges = 8;                      // m, friction cone edges
  ContactModel model = ContactModel::kPointFriction;
  double torsional_coefficient = 0.01;  // m: torsional moment limit per unit normal force (soft finger)
  double rho = 0;                     // m, torque scale; must be > 0 when evaluated
  Eigen::Vector3d p_OScm_O = Eigen::Vector3d::Zero();  // COM the torques are taken about
  bool compute_volume = true;       // 6-D hull volume needs a full hull (~0.2-0.5 ms for 24-32 wrenches)
  bool compute_epsilon_inf = true;  // L-infinity epsilon (support-function method)
  bool use_reference_epsilon = false;  // true: epsilon and volume from the full qhull hull, not the fast paths
  double facet_angle_tolerance = 1e-3;  // rad: edge-adjacent triangles this close in normal share a facet
};

// Orthonormal t1, t2 with (t1, t2, n) right-handed; deterministic for a given n.
void MakeTangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2);

// Columns are the primitive wrenches; shape 6 x (contacts * generators per contact).
Eigen::Matrix<double, 6, Eigen::Dynamic> BuildPrimitiveWrenches(const std::vector<Contact>& contacts,
                                                                 const QualityParams& params);

// rho's default: the largest distance from the COM to a mesh vertex, m.
double DefaultTorqueScale(const TriangleMesh& mesh_O, const Eigen::Vector3d& p_OScm_O);

// Every metric for one grasp. `mesh_O` (optional) is the mesh the contacts' triangle indices
// refer to; without it facet_centrality stays 0 with facet_contacts = 0.
// Errors: kInvalidArgument (no contacts, rho <= 0, mu < 0, edges < 3, bad triangle index,
// zero normal, negative patch weight), kNonFiniteValue (NaN/Inf anywhere), kLimitExceeded
// (more than kMaxQualityContacts contacts), kInternal (qhull).
Expected<GraspQuality> EvaluateGraspQuality(const std::vector<Contact>& contacts, const QualityParams& params,
                                            const TriangleMesh* mesh_O = nullptr);

// Per-contact facet centrality in [0, 1] (see docs/metrics.md); -1 for a contact with no
// known triangle. `mesh_O` must contain every contact's triangle index.
std::vector<double> ComputeFacetCentralities(const std::vector<Contact>& contacts, const TriangleMesh& mesh_O,
                                             double facet_angle_tolerance);

}  // namespace graspcheck
