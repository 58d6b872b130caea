// Contact models and grasp quality metrics against closed forms and physical facts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <chrono>
#include <functional>
#include <random>

#include <Eigen/Geometry>

#include <cstdio>
#include <cstring>

#include "planner/epsilon.h"
#include "planner/primitives.h"
#include "planner/quality.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Closed forms evaluated in double precision: hull facets are solved from O(1) points, so
// roundoff stays near 1e-15; 1e-12 leaves room without hiding a wrong facet.
constexpr double kClosedFormTol = 1e-12;

Contact MakeContact(const Eigen::Vector3d& p, const Eigen::Vector3d& n_inward, int finger = 0, double weight = 1.0) {
  Contact c;
  c.p_OC_O = p;
  c.nhat_C_O = n_inward.normalized();
  c.finger = finger;
  c.weight = weight;
  return c;
}

// Two contacts pinching a box of half-width a along x through its COM at the origin.
std::vector<Contact> Pinch(double a) {
  return {MakeContact({a, 0, 0}, {-1, 0, 0}, 0), MakeContact({-a, 0, 0}, {1, 0, 0}, 1)};
}

// A pad of 2x2 points at half-size h on each side of the pinch, weights 1/4.
std::vector<Contact> PatchPinch(double a, double h) {
  std::vector<Contact> c;
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? a : -a;
    const Eigen::Vector3d n(side == 0 ? -1 : 1, 0, 0);
    for (double y : {-h, h})
      for (double z : {-h, h}) c.push_back(MakeContact({x, y, z}, n, side, 0.25));
  }
  return c;
}

TEST(ContactModel, NamesRoundTrip) {
  for (ContactModel m : {ContactModel::kPointFriction, ContactModel::kSoftFinger, ContactModel::kPatch}) {
    Expected<ContactModel> parsed = ParseContactModel(ContactModelName(m));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, m);
  }
  Expected<ContactModel> bad = ParseContactModel("sticky");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
}

TEST(TangentBasis, OrthonormalRightHanded) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d n;
    for (int k = 0; k < 3; ++k) n(k) = static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2 - 1;
    if (n.norm() < 1e-3) continue;
    n.normalize();
    Eigen::Vector3d t1, t2;
    MakeTangentBasis(n, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1, kClosedFormTol);
    EXPECT_NEAR(t2.norm(), 1, kClosedFormTol);
    EXPECT_NEAR(t1.dot(n), 0, kClosedFormTol);
    EXPECT_NEAR(t2.dot(n), 0, kClosedFormTol);
    EXPECT_NEAR((t1.cross(t2) - n).norm(), 0, kClosedFormTol);
  }
}

TEST(PrimitiveWrenches, FollowTheDocumentedConvention) {
  QualityParams params;
  params.mu = 0.4;
  params.edges = 6;
  params.rho = 0.2;
  params.p_OScm_O = {0.01, 0.02, 0.03};
  const Contact c = MakeContact({0.1, -0.05, 0.02}, {0, 0, 1});
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = BuildPrimitiveWrenches({c}, params);
  ASSERT_EQ(w.cols(), 6);
  Eigen::Vector3d t1, t2;
  MakeTangentBasis(c.nhat_C_O, &t1, &t2);
  for (int j = 0; j < 6; ++j) {
    const double th = 2 * kPi * j / 6;
    const Eigen::Vector3d f = (c.nhat_C_O + 0.4 * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
    EXPECT_NEAR((w.col(j).head<3>() - f).norm(), 0, kClosedFormTol);
    EXPECT_NEAR((w.col(j).tail<3>() - (c.p_OC_O - params.p_OScm_O).cross(f) / 0.2).norm(), 0, kClosedFormTol);
    // Every primitive force lies on the cone of half-angle atan(mu).
    EXPECT_NEAR(std::acos(f.dot(c.nhat_C_O)), std::atan(0.4), kClosedFormTol);
  }
  params.model = ContactModel::kSoftFinger;
  params.torsional_coefficient = 0.01;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> ws = BuildPrimitiveWrenches({c}, params);
  ASSERT_EQ(ws.cols(), 8);
  EXPECT_NEAR((ws.col(6) - (Eigen::Matrix<double, 6, 1>() << 0, 0, 0, 0, 0, 0.05).finished()).norm(), 0, kClosedFormTol);
  EXPECT_NEAR((ws.col(7) + ws.col(6)).norm(), 0, kClosedFormTol);
}

// Closed form (docs/metrics.md): two soft contacts pinching through the COM, rho = a:
// epsilon = 1 / sqrt(s^2 (1 + 2 / (mu^2 cos^2(pi/m))) + (rho / gamma)^2), s = sqrt(1 + mu^2).
TEST(GraspQuality, SoftPinchClosedForm) {
  for (double mu : {0.3, 0.5, 1.0}) {
    for (int m : {4, 8, 16}) {
      const double a = 0.04, gamma = 0.01;
      QualityParams params;
      params.mu = mu;
      params.edges = m;
      params.rho = a;
      params.model = ContactModel::kSoftFinger;
      params.torsional_coefficient = gamma;
      params.compute_epsilon_inf = false;
      Expected<GraspQuality> q = EvaluateGraspQuality(Pinch(a), params);
      ASSERT_TRUE(q.ok()) << q.error().ToString();
      const double s2 = 1 + mu * mu, c = std::cos(kPi / m);
      const double expected = 1 / std::sqrt(s2 * (1 + 2 / (mu * mu * c * c)) + (a / gamma) * (a / gamma));
      EXPECT_TRUE(q->force_closure);
      EXPECT_NEAR(q->epsilon, expected, kClosedFormTol) << "mu " << mu << " m " << m;
    }
  }
}

TEST(GraspQuality, TwoHardContactsNeverForceClosure) {
  std::mt19937_64 rng(11);
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
  QualityParams params;
  params.rho = 0.1;
  params.mu = 1.5;  // even very high friction cannot resist torque about the contact line
  for (int i = 0; i < 50; ++i) {
    Eigen::Vector3d p1(uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05));
    Eigen::Vector3d p2(uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05));
    const Eigen::Vector3d n = (p2 - p1).normalized();
    Expected<GraspQuality> q = EvaluateGraspQuality({MakeContact(p1, n), MakeContact(p2, -n)}, params);
    ASSERT_TRUE(q.ok()) << q.error().ToString();
    EXPECT_FALSE(q->force_closure);
    EXPECT_EQ(q->epsilon, 0.0);
  }
  Expected<GraspQuality> box = EvaluateGraspQuality(Pinch(0.03), params);
  ASSERT_TRUE(box.ok());
  EXPECT_FALSE(box->force_closure);
}

TEST(GraspQuality, PatchAndSoftPinchAreForceClosure) {
  QualityParams params;
  params.rho = 0.05;
  params.mu = 0.5;
  params.model = ContactModel::kPatch;
  Expected<GraspQuality> patch = EvaluateGraspQuality(PatchPinch(0.03, 0.01), params);
  ASSERT_TRUE(patch.ok()) << patch.error().ToString();
  EXPECT_TRUE(patch->force_closure);
  EXPECT_GT(patch->epsilon, 0);
  EXPECT_GE(patch->epsilon_inf, patch->epsilon);
  params.model = ContactModel::kSoftFinger;
  Expected<GraspQuality> soft = EvaluateGraspQuality(Pinch(0.03), params);
  ASSERT_TRUE(soft.ok());
  EXPECT_TRUE(soft->force_closure);
  // The same pad points as independent hard contacts are also force closure: patches differ
  // from point contacts only in sharing one normal-force budget per finger.
  params.model = ContactModel::kPointFriction;
  Expected<GraspQuality> points = EvaluateGraspQuality(PatchPinch(0.03, 0.01), params);
  ASSERT_TRUE(points.ok());
  EXPECT_TRUE(points->force_closure);
  EXPECT_NEAR(points->epsilon, patch->epsilon, kClosedFormTol);  // uniform weights: same L1 hull
}

// Three contacts at 120 degrees on a circle of radius a in the xy plane, rho = a:
// G G^T = diag(3, 3, 3, 1.5, 1.5, 3), so sigma_min = sqrt(1.5).
TEST(GraspQuality, SigmaMinClosedForm) {
  const double a = 0.05;
  std::vector<Contact> contacts;
  for (int i = 0; i < 3; ++i) {
    const double th = 2 * kPi * i / 3;
    const Eigen::Vector3d p(a * std::cos(th), a * std::sin(th), 0);
    contacts.push_back(MakeContact(p, -p));
  }
  QualityParams params;
  params.rho = a;
  params.compute_volume = false;
  Expected<GraspQuality> q = EvaluateGraspQuality(contacts, params);
  ASSERT_TRUE(q.ok());
  EXPECT_NEAR(q->sigma_min, std::sqrt(1.5), kClosedFormTol);
  EXPECT_TRUE(q->force_closure);
  // Two contacts: the grasp matrix has rank 5 (no torque about the contact line).
  Expected<GraspQuality> two = EvaluateGraspQuality(Pinch(a), params);
  ASSERT_TRUE(two.ok());
  EXPECT_NEAR(two->sigma_min, 0, kClosedFormTol);
}

TEST(GraspQuality, FacetCentralityOnABoxFace) {
  // Face z = 0 of a 0.1 x 0.1 square split into two triangles, plus a tilted neighbour.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}, {0.2, 0.05, 0.1}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}};
  auto contact_at = [](double x, double y, int tri) {
    Contact c = MakeContact({x, y, 0}, {0, 0, 1});
    c.triangle = tri;
    return c;
  };
  // Centre -> 1; halfway to the x = 0.1 edge -> 0.5; on the edge -> 0; along the diagonal a
  // quarter of the way to the corner -> 0.75. Triangle 1 belongs to the same facet as 0.
  const std::vector<Contact> contacts = {contact_at(0.05, 0.05, 0), contact_at(0.075, 0.05, 0),
                                         contact_at(0.1, 0.05, 0), contact_at(0.0375, 0.0375, 1)};
  const std::vector<double> c = ComputeFacetCentralities(contacts, mesh, 1e-3);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0], 1.0, kClosedFormTol);
  EXPECT_NEAR(c[1], 0.5, kClosedFormTol);
  EXPECT_NEAR(c[2], 0.0, kClosedFormTol);
  EXPECT_NEAR(c[3], 0.75, kClosedFormTol);
  Contact unknown = contact_at(0.05, 0.05, 0);
  unknown.triangle = -1;
  EXPECT_EQ(ComputeFacetCentralities({unknown}, mesh, 1e-3)[0], -1.0);
}

TEST(GraspQuality, BadInputIsANamedError) {
  QualityParams params;
  params.rho = 0.05;
  EXPECT_EQ(EvaluateGraspQuality({}, params).error().code, ErrorCode::kInvalidArgument);
  QualityParams no_rho;
  EXPECT_EQ(EvaluateGraspQuality(Pinch(0.03), no_rho).error().code, ErrorCode::kInvalidArgument);
  QualityParams nan_mu = params;
  nan_mu.mu = std::nan("");
  EXPECT_EQ(EvaluateGraspQuality(Pinch(0.03), nan_mu).error().code, ErrorCode::kNonFiniteValue);
  std::vector<Contact> c = Pinch(0.03);
  c[0].nhat_C_O.setZero();
  EXPECT_EQ(EvaluateGraspQuality(c, params).error().code, ErrorCode::kInvalidArgument);
  c = Pinch(0.03);
  c[1].p_OC_O.x() = INFINITY;
  EXPECT_EQ(EvaluateGraspQuality(c, params).error().code, ErrorCode::kNonFiniteValue);
  QualityParams few_edges = params;
  few_edges.edges = 2;
  EXPECT_EQ(EvaluateGraspQuality(Pinch(0.03), few_edges).error().code, ErrorCode::kInvalidArgument);
}

// Property tests on random grasps on ellipsoids.
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

struct Sample {
  std::vector<Contact> contacts;
  QualityParams params;
};

Sample RandomSample(std::mt19937_64& rng, int k) {
  Sample s;
  const Eigen::Vector3d axes(Uniform(rng, 0.02, 0.1), Uniform(rng, 0.02, 0.1), Uniform(rng, 0.02, 0.1));
  for (int i = 0; i < k; ++i) {
    Eigen::Vector3d d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    d.normalize();
    const Eigen::Vector3d p = axes.cwiseProduct(d);
    s.contacts.push_back(MakeContact(p, -(p.array() / axes.array().square()).matrix(), i));
  }
  s.params.mu = Uniform(rng, 0.2, 1.0);
  s.params.rho = axes.maxCoeff();
  s.params.p_OScm_O = 0.2 * axes.cwiseProduct(Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)));
  s.params.compute_volume = false;
  return s;
}

// Relative agreement for metrics recomputed from transformed input: roundoff of the transform
// (1e-16) amplified by the hull solve stays far below 1e-9.
constexpr double kInvarianceRel = 1e-9;
bool Close(double a, double b) { return std::abs(a - b) <= kInvarianceRel * std::max({std::abs(a), std::abs(b), 1e-6}); }

// Rigid motions that map the tangent-basis construction onto itself (signed axis permutations,
// even m) plus any translation leave every metric unchanged. (A general rotation also rotates
// each m-gon about its normal, which changes the linearised cones; see docs/metrics.md.)
TEST(GraspQualityProperties, RigidMotionLeavesMetricsUnchanged) {
  std::mt19937_64 rng(21);
  int fc = 0;
  for (int i = 0; i < 60; ++i) {
    Sample s = RandomSample(rng, 3 + i % 2);
    s.params.model = i % 3 == 0 ? ContactModel::kSoftFinger : ContactModel::kPointFriction;
    Expected<GraspQuality> base = EvaluateGraspQuality(s.contacts, s.params);
    ASSERT_TRUE(base.ok());
    fc += base->force_closure;
    // A signed permutation: axes shuffled, signs flipped, determinant +1.
    int perm[3] = {0, 1, 2};
    std::shuffle(perm, perm + 3, rng);
    Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a) r(a, perm[a]) = (rng() & 1) ? 1.0 : -1.0;
    if (r.determinant() < 0) r.row(0) *= -1;
    const Eigen::Vector3d t(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    Sample moved = s;
    for (Contact& c : moved.contacts) {
      c.p_OC_O = r * c.p_OC_O + t;
      c.nhat_C_O = r * c.nhat_C_O;
    }
    moved.params.p_OScm_O = r * s.params.p_OScm_O + t;
    Expected<GraspQuality> q = EvaluateGraspQuality(moved.contacts, moved.params);
    ASSERT_TRUE(q.ok());
    EXPECT_EQ(q->force_closure, base->force_closure) << i;
    EXPECT_TRUE(Close(q->epsilon, base->epsilon)) << i << ": " << q->epsilon << " vs " << base->epsilon;
    EXPECT_TRUE(Close(q->epsilon_inf, base->epsilon_inf)) << i;
    EXPECT_TRUE(Close(q->sigma_min, base->sigma_min)) << i;
  }
  EXPECT_GT(fc, 5);
  // Any rotation: the soft pinch keeps its closed form (its m-gons' orientation does not enter).
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1)).normalized().toRotationMatrix();
    const Eigen::Vector3d t(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    std::vector<Contact> c = Pinch(0.04);
    for (Contact& ci : c) {
      ci.p_OC_O = r * ci.p_OC_O + t;
      ci.nhat_C_O = r * ci.nhat_C_O;
    }
    QualityParams params;
    params.rho = 0.04;
    params.p_OScm_O = t;
    params.model = ContactModel::kSoftFinger;
    Expected<GraspQuality> q = EvaluateGraspQuality(c, params);
    ASSERT_TRUE(q.ok());
    const double s2 = 1.25, cc = std::cos(kPi / 8);
    EXPECT_NEAR(q->epsilon, 1 / std::sqrt(s2 * (1 + 2 / (0.25 * cc * cc)) + 16.0), 1e-11);
  }
}

// Friction: the cone of mu1 < mu2 lies inside that of mu2, so force closure is never lost. With
// unit-length primitive forces, each mu1 edge is s2/s1 times a point of the mu2 hull
// (s = sqrt(1 + mu^2)), hence epsilon(mu2) >= epsilon(mu1) * s1 / s2 (docs/metrics.md).
TEST(GraspQualityProperties, EpsilonAgainstRisingFriction) {
  std::mt19937_64 rng(8);
  int gained = 0, rose = 0, fell = 0, pairs = 0;
  for (int i = 0; i < 80; ++i) {
    Sample s = RandomSample(rng, 3);
    s.params.compute_epsilon_inf = false;
    double prev_eps = 0, prev_mu = 0;
    bool prev_fc = false;
    for (double mu : {0.1, 0.2, 0.3, 0.5, 0.8, 1.2}) {
      s.params.mu = mu;
      Expected<GraspQuality> q = EvaluateGraspQuality(s.contacts, s.params);
      ASSERT_TRUE(q.ok());
      if (prev_mu > 0) {
        EXPECT_TRUE(q->force_closure || !prev_fc) << "force closure lost when mu rose to " << mu;
        const double bound = prev_eps * std::sqrt(1 + prev_mu * prev_mu) / std::sqrt(1 + mu * mu);
        EXPECT_GE(q->epsilon, bound * (1 - kEpsilonAgreement)) << i << " mu " << mu;
        gained += q->force_closure && !prev_fc;
        if (prev_fc) {
          rose += q->epsilon > prev_eps;
          fell += q->epsilon < prev_eps;
          ++pairs;
        }
      }
      prev_eps = q->epsilon;
      prev_mu = mu;
      prev_fc = q->force_closure;
    }
  }
  EXPECT_GT(gained, 0);       // the sweep really crosses into force closure
  EXPECT_GT(rose, pairs / 2);  // and epsilon mostly rises with friction
  std::printf("force-closure pairs: %d, epsilon rose in %d, fell (within the bound) in %d\n", pairs, rose, fell);
}

TEST(GraspQualityProperties, ForceClosureIffPositiveEpsilonAndSameBits) {
  std::mt19937_64 rng(4);
  for (int i = 0; i < 100; ++i) {
    Sample s = RandomSample(rng, 2 + i % 4);
    s.params.model = static_cast<ContactModel>(i % 3);
    s.params.compute_volume = i % 10 == 0;
    Expected<GraspQuality> a = EvaluateGraspQuality(s.contacts, s.params);
    Expected<GraspQuality> b = EvaluateGraspQuality(s.contacts, s.params);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->force_closure, a->epsilon > 0);
    EXPECT_EQ(a->force_closure, a->epsilon_inf > 0);
    EXPECT_GE(a->epsilon_inf, a->epsilon * (1 - kEpsilonAgreement));  // the L1 hull lies inside the L-inf set
    for (double GraspQuality::*f : {&GraspQuality::epsilon, &GraspQuality::epsilon_inf, &GraspQuality::volume,
                                    &GraspQuality::sigma_min}) {
      const double x = (*a).*f, y = (*b).*f;
      EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0);
    }
    // The reference path gives the same verdict and epsilon.
    QualityParams ref = s.params;
    ref.use_reference_epsilon = true;
    Expected<GraspQuality> r = EvaluateGraspQuality(s.contacts, ref);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r->epsilon, a->epsilon, kEpsilonAgreement * a->epsilon + 1e-13);
  }
}

// Scaling the object, its contacts and rho together leaves every dimensionless metric unchanged.
TEST(GraspQualityProperties, ScaleInvariance) {
  std::mt19937_64 rng(31);
  for (int i = 0; i < 30; ++i) {
    Sample s = RandomSample(rng, 3);
    Sample big = s;
    for (Contact& c : big.contacts) c.p_OC_O *= 10;
    big.params.p_OScm_O *= 10;
    big.params.rho *= 10;
    Expected<GraspQuality> a = EvaluateGraspQuality(s.contacts, s.params);
    Expected<GraspQuality> b = EvaluateGraspQuality(big.contacts, big.params);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(Close(a->epsilon, b->epsilon));
    EXPECT_TRUE(Close(a->sigma_min, b->sigma_min));
  }
}

// Facet centrality through EvaluateGraspQuality on a real box mesh: the pinch at face centres
// scores 1; moving both contacts a quarter of the face width toward an edge scores 0.5.
TEST(GraspQuality, FacetCentralityOnABoxMesh) {
  const TriangleMesh box = MakeBoxMesh({0.06, 0.08, 0.1});
  auto on_face = [&box](const Eigen::Vector3d& p, const Eigen::Vector3d& n_in) {
    Contact c = MakeContact(p, n_in);
    for (int t = 0; t < static_cast<int>(box.num_triangles()); ++t) {
      const Eigen::Vector3d a = box.vertices[box.triangles[t](0)], b = box.vertices[box.triangles[t](1)],
                            d = box.vertices[box.triangles[t](2)];
      const Eigen::Vector3d n = (b - a).cross(d - a);
      if (std::abs(n.normalized().dot(p - a)) > 1e-12) continue;
      // Inside (or on) the triangle: same side of all three edges.
      const double s1 = (b - a).cross(p - a).dot(n), s2 = (d - b).cross(p - b).dot(n), s3 = (a - d).cross(p - d).dot(n);
      if (s1 >= -1e-18 && s2 >= -1e-18 && s3 >= -1e-18) c.triangle = t;
    }
    return c;
  };
  QualityParams params;
  params.rho = DefaultTorqueScale(box, Eigen::Vector3d::Zero());
  EXPECT_NEAR(params.rho, 0.5 * std::sqrt(0.06 * 0.06 + 0.08 * 0.08 + 0.1 * 0.1), kClosedFormTol);
  params.model = ContactModel::kSoftFinger;
  std::vector<Contact> centre = {on_face({0.03, 0, 0}, {-1, 0, 0}), on_face({-0.03, 0, 0}, {1, 0, 0})};
  ASSERT_GE(centre[0].triangle, 0);
  ASSERT_GE(centre[1].triangle, 0);
  Expected<GraspQuality> q = EvaluateGraspQuality(centre, params, &box);
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->facet_contacts, 2);
  EXPECT_NEAR(q->facet_centrality, 1.0, kClosedFormTol);
  EXPECT_TRUE(q->force_closure);
  std::vector<Contact> off = {on_face({0.03, 0.02, 0}, {-1, 0, 0}), on_face({-0.03, 0.02, 0}, {1, 0, 0})};
  Expected<GraspQuality> q2 = EvaluateGraspQuality(off, params, &box);
  ASSERT_TRUE(q2.ok());
  EXPECT_NEAR(q2->facet_centrality, 0.5, kClosedFormTol);
  // Moving off the COM line costs epsilon (the gravity torque arm grows).
  EXPECT_LT(q2->epsilon, q->epsilon);
}


// n contacts spread evenly over a sphere of radius r (a Fibonacci lattice), inward normals, each
// its own finger.
std::vector<Contact> SphereContacts(int n, double r) {
  std::vector<Contact> c;
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, s = std::sqrt(1 - z * z), t = golden * i;
    const Eigen::Vector3d p = r * Eigen::Vector3d(s * std::cos(t), s * std::sin(t), z);
    c.push_back(MakeContact(p, -p, i));
  }
  return c;
}

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Issue 18: 1,000 contacts ran for more than 120 s (the 6-D volume; then epsilon_inf, ~60 s and
// 1.2 GB at 100 fingers). Within the limits the costly parts are skipped and say so; beyond
// kMaxQualityContacts the request is refused at once.
TEST(GraspQualityLimits, ThousandContactsFinishAndSayWhatWasSkipped) {
  QualityParams params;
  params.rho = 0.05;
  const std::vector<Contact> many = SphereContacts(static_cast<int>(kMaxQualityContacts), 0.05);
  Expected<GraspQuality> q = MakeError(ErrorCode::kInternal, "not run");
  const double seconds = SecondsOf([&] { q = EvaluateGraspQuality(many, params); });
  ASSERT_TRUE(q.ok()) << q.error().ToString();
  EXPECT_LT(seconds, 60.0) << "documented in docs/errors.md, with room for a loaded 2-core machine";
  EXPECT_TRUE(q->force_closure);
  EXPECT_GT(q->epsilon, 0);
  EXPECT_EQ(q->wrench_count, 8000);
  EXPECT_FALSE(q->volume_computed);
  EXPECT_EQ(q->volume, 0);
  EXPECT_FALSE(q->epsilon_inf_computed);
  EXPECT_EQ(q->epsilon_inf, 0);

  std::vector<Contact> too_many = SphereContacts(static_cast<int>(kMaxQualityContacts) + 1, 0.05);
  const double refused = SecondsOf([&] { q = EvaluateGraspQuality(too_many, params); });
  ASSERT_FALSE(q.ok());
  EXPECT_EQ(q.error().code, ErrorCode::kLimitExceeded);
  EXPECT_NE(q.error().message.find("1001 contacts"), std::string::npos) << q.error().message;
  EXPECT_LT(refused, 1.0);
}

TEST(GraspQualityLimits, AtTheLimitsEverythingIsComputed) {
  QualityParams params;
  params.rho = 0.05;
  // 8 fingers x 8 edges = 64 wrenches: both epsilon_inf and the volume.
  Expected<GraspQuality> q = EvaluateGraspQuality(SphereContacts(kMaxEpsilonInfGroups, 0.05), params);
  ASSERT_TRUE(q.ok()) << q.error().ToString();
  EXPECT_TRUE(q->epsilon_inf_computed);
  EXPECT_TRUE(q->volume_computed);
  EXPECT_GE(q->epsilon_inf, q->epsilon);  // conv(W) lies inside the Minkowski sum
  EXPECT_GT(q->volume, 0);
  // One finger more: epsilon_inf is skipped, epsilon and the volume (72 wrenches) are not.
  q = EvaluateGraspQuality(SphereContacts(kMaxEpsilonInfGroups + 1, 0.05), params);
  ASSERT_TRUE(q.ok()) << q.error().ToString();
  EXPECT_FALSE(q->epsilon_inf_computed);
  EXPECT_TRUE(q->volume_computed);
  // 32 contacts x 8 = 256 wrenches: the volume's limit; 33 x 8 = 264 is beyond it.
  params.compute_epsilon_inf = false;
  q = EvaluateGraspQuality(SphereContacts(kMaxVolumeWrenches / 8, 0.05), params);
  ASSERT_TRUE(q.ok());
  EXPECT_TRUE(q->volume_computed);
  q = EvaluateGraspQuality(SphereContacts(kMaxVolumeWrenches / 8 + 1, 0.05), params);
  ASSERT_TRUE(q.ok());
  EXPECT_FALSE(q->volume_computed);
  EXPECT_EQ(q->volume, 0);
  // A two-finger pinch (what planning evaluates) gets every metric.
  params.compute_epsilon_inf = true;
  params.model = ContactModel::kSoftFinger;
  q = EvaluateGraspQuality(Pinch(0.03), params);
  ASSERT_TRUE(q.ok());
  EXPECT_TRUE(q->epsilon_inf_computed);
  EXPECT_TRUE(q->volume_computed);
}

}  // namespace
}  // namespace graspcheck
