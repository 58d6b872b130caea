// The pruned separating-axis search (sim/hull_sat.h) against Bullet's own
// (btPolyhedralContactClipping::findSeparatingAxis) on random hull pairs: the same verdict
// (separated or not), the same axis bit for bit, and the same edge-edge contact point.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>
#include <btBulletCollisionCommon.h>

#include "sim/hull_sat.h"

namespace graspcheck {
namespace {

struct Hull {
  std::unique_ptr<btConvexHullShape> shape;
  HullEdgeGraph graph;
  double radius = 0;
  const btConvexPolyhedron& poly() const { return *shape->getConvexPolyhedron(); }
};

Hull MakeTestHull(const std::vector<btVector3>& points) {
  Hull h;
  h.shape = std::make_unique<btConvexHullShape>();
  for (const auto& p : points) {
    h.shape->addPoint(p, false);
    h.radius = std::max(h.radius, static_cast<double>(p.length()));
  }
  h.shape->recalcLocalAabb();
  h.shape->optimizeConvexHull();
  h.shape->initializePolyhedralFeatures();
  h.graph = BuildHullEdgeGraph(h.poly());
  return h;
}

// Points on an ellipsoid with semi-axes (a, b, c), jittered inwards (a scan-like hull).
std::vector<btVector3> Ellipsoid(std::mt19937_64& rng, int n, double a, double b, double c) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.97, 1.0);
  std::vector<btVector3> p;
  for (int i = 0; i < n; ++i) {
    btVector3 d(g(rng), g(rng), g(rng));
    d.normalize();
    const double s = u(rng);
    p.emplace_back(a * d.x() * s, b * d.y() * s, c * d.z() * s);
  }
  return p;
}

std::vector<btVector3> Box(double x, double y, double z) {
  std::vector<btVector3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back((i & 1 ? x : -x), (i & 2 ? y : -y), (i & 4 ? z : -z));
  return p;
}

btTransform RandomPose(std::mt19937_64& rng, double distance) {
  std::normal_distribution<double> g(0, 1);
  btQuaternion q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  btVector3 d(g(rng), g(rng), g(rng));
  d.normalize();
  return btTransform(q, d * distance);
}

struct Points : btDiscreteCollisionDetectorInterface::Result {
  std::vector<std::array<double, 7>> added;  // normal, point, depth
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3& n, const btVector3& p, btScalar depth) override {
    added.push_back({n.x(), n.y(), n.z(), p.x(), p.y(), p.z(), depth});
  }
};

TEST(HullSat, SameAxisAsBulletOnRandomHullPairs) {
  std::mt19937_64 rng(20261220);
  std::vector<Hull> hulls;
  hulls.push_back(MakeTestHull(Box(0.01, 0.002, 0.02)));         // a finger pad
  hulls.push_back(MakeTestHull(Box(0.03, 0.03, 0.03)));          // a cube (parallel faces: ties)
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 24, 0.02, 0.03, 0.01)));
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 80, 0.04, 0.02, 0.03)));
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 100, 0.05, 0.05, 0.02)));
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 60, 0.01, 0.04, 0.005)));  // flat
  for (const auto& h : hulls) ASSERT_TRUE(h.graph.valid);
  std::uniform_real_distribution<double> reach(0.2, 1.05);
  int pairs = 0, touching = 0, edge_points = 0;
  for (size_t i = 0; i < hulls.size(); ++i)
    for (size_t j = 0; j < hulls.size(); ++j)
      for (int k = 0; k < 60; ++k) {
        const Hull& a = hulls[i];
        const Hull& b = hulls[j];
        const btTransform X_WA = RandomPose(rng, 0.0);
        const btTransform X_WB = RandomPose(rng, reach(rng) * (a.radius + b.radius));
        btVector3 n_bullet(0, 0, 0), n_ours(0, 0, 0);
        Points p_bullet, p_ours;
        const bool bullet = btPolyhedralContactClipping::findSeparatingAxis(a.poly(), b.poly(), X_WA, X_WB, n_bullet, p_bullet);
        const bool ours = FindLeastOverlapAxis(a.poly(), a.graph, X_WA, b.poly(), b.graph, X_WB, &n_ours, p_ours);
        ++pairs;
        ASSERT_EQ(bullet, ours) << "hulls " << i << ", " << j << ", pose " << k;
        if (!bullet) continue;
        ++touching;
        edge_points += !p_bullet.added.empty();
        EXPECT_EQ(n_bullet, n_ours) << "hulls " << i << ", " << j << ", pose " << k;
        EXPECT_EQ(p_bullet.added, p_ours.added) << "hulls " << i << ", " << j << ", pose " << k;
      }
  // The poses reach both cases, and edge-edge axes among the touching ones.
  RecordProperty("touching", touching);
  RecordProperty("edge_points", edge_points);
  EXPECT_GT(touching, pairs / 4);
  EXPECT_LT(touching, pairs);
  EXPECT_GT(edge_points, touching / 20);
}

// The same, with each pair's hints carried from one call to the next while B moves and turns a
// little each step, as in a trial (warm hints), and swapped to another pair's (stale ones).
TEST(HullSat, SameAxisAsBulletWithCarriedHints) {
  std::mt19937_64 rng(20261221);
  std::vector<Hull> hulls;
  hulls.push_back(MakeTestHull(Box(0.01, 0.002, 0.02)));
  hulls.push_back(MakeTestHull(Box(0.03, 0.03, 0.03)));
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 80, 0.04, 0.02, 0.03)));
  hulls.push_back(MakeTestHull(Ellipsoid(rng, 60, 0.01, 0.04, 0.005)));
  std::normal_distribution<double> g(0, 1);
  int touching = 0, calls = 0;
  SatHints stale;
  for (size_t i = 0; i < hulls.size(); ++i)
    for (size_t j = 0; j < hulls.size(); ++j) {
      const Hull& a = hulls[i];
      const Hull& b = hulls[j];
      SatHints hints = (i + j) % 2 ? stale : SatHints{};
      btTransform X_WA = RandomPose(rng, 0.0);
      btTransform X_WB = RandomPose(rng, 0.8 * (a.radius + b.radius));
      for (int k = 0; k < 100; ++k) {
        // B drifts towards A's centre and turns by ~0.02 rad a step.
        X_WB.setOrigin(X_WB.getOrigin() * 0.995 + btVector3(g(rng), g(rng), g(rng)) * 2e-4);
        X_WB.setRotation(btQuaternion(btVector3(g(rng), g(rng), g(rng)).normalized(), 0.02) * X_WB.getRotation());
        btVector3 n_bullet(0, 0, 0), n_ours(0, 0, 0);
        Points p_bullet, p_ours;
        const bool bullet = btPolyhedralContactClipping::findSeparatingAxis(a.poly(), b.poly(), X_WA, X_WB, n_bullet, p_bullet);
        const bool ours = FindLeastOverlapAxis(a.poly(), a.graph, X_WA, b.poly(), b.graph, X_WB, &n_ours, p_ours, &hints);
        ++calls;
        ASSERT_EQ(bullet, ours) << "hulls " << i << ", " << j << ", step " << k;
        if (!bullet) continue;
        ++touching;
        EXPECT_EQ(n_bullet, n_ours) << "hulls " << i << ", " << j << ", step " << k;
        EXPECT_EQ(p_bullet.added, p_ours.added) << "hulls " << i << ", " << j << ", step " << k;
      }
      stale = hints;
    }
  EXPECT_GT(touching, calls / 4);
  EXPECT_LT(touching, calls);
}

// A hull whose topology cannot be read (fewer than 4 points) is left to Bullet.
TEST(HullSat, ADegenerateHullHasNoGraph) {
  btConvexPolyhedron flat;
  flat.m_vertices.push_back(btVector3(0, 0, 0));
  flat.m_vertices.push_back(btVector3(1, 0, 0));
  flat.m_vertices.push_back(btVector3(0, 1, 0));
  EXPECT_FALSE(BuildHullEdgeGraph(flat).valid);
}

}  // namespace
}  // namespace graspcheck
