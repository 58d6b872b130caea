#include "sim/hull_sat.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <LinearMath/btConvexHullComputer.h>

namespace graspcheck {
namespace {

// Bullet's threshold for a direction that is no direction (per component).
bool NearlyZero(const btVector3& v) { return std::fabs(v.x()) <= 1e-6 && std::fabs(v.y()) <= 1e-6 && std::fabs(v.z()) <= 1e-6; }

btVector3 UnitOrZero(const btVector3& v) {
  const btScalar len = v.length();
  return len > 0 ? v / len : btVector3(0, 0, 0);
}

// The extent of world-space points along n, with the first points reaching the minimum and the
// maximum (the order and the strict comparisons of btConvexPolyhedron::project).
struct Extent {
  btScalar lo, hi;
  int at_lo, at_hi;
};
Extent Project(const std::vector<btVector3>& p_W, const btVector3& n) {
  Extent e{std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 0, 0};
  for (int i = 0; i < static_cast<int>(p_W.size()); ++i) {
    const btScalar d = p_W[i].dot(n);
    if (d < e.lo) {
      e.lo = d;
      e.at_lo = i;
    }
    if (d > e.hi) {
      e.hi = d;
      e.at_hi = i;
    }
  }
  return e;
}

struct Candidate {
  btScalar depth = std::numeric_limits<float>::max();
  btVector3 n_W{0, 0, 0};
  bool from_edges = false;
  btVector3 edge_a_W, edge_b_W, witness_a_W, witness_b_W;
};

// Overlap of the two point sets along n; false if n separates them. Keeps n in *best when its
// overlap is strictly smaller (the first of equal ones wins, as in Bullet).
// `floor` is a lower bound on the overlap along n (the two inner balls'); an axis whose floor is
// above the best overlap so far can neither separate the hulls nor improve on it, so it is not
// projected. The bound holds exactly; kFloorSlack keeps rounding of the projections out of it.
constexpr btScalar kFloorSlack = 1e-9;  // m

bool TestAxis(const std::vector<btVector3>& a_W, const std::vector<btVector3>& b_W, const btVector3& n,
              btScalar floor, Candidate* best, bool* improved) {
  *improved = false;
  if (floor > best->depth + kFloorSlack) return true;
  const Extent ea = Project(a_W, n), eb = Project(b_W, n);
  if (ea.hi < eb.lo || eb.hi < ea.lo) return false;
  const btScalar d0 = ea.hi - eb.lo, d1 = eb.hi - ea.lo;
  const btScalar depth = d0 < d1 ? d0 : d1;
  if (depth < best->depth) {
    best->depth = depth;
    best->n_W = n;
    best->witness_a_W = d0 < d1 ? a_W[ea.at_hi] : a_W[ea.at_lo];
    best->witness_b_W = d0 < d1 ? b_W[eb.at_lo] : b_W[eb.at_hi];
    *improved = true;
  }
  return true;
}

// Whether the arc a->b of one hull's edge and the arc c->d of the other's (its face normals
// negated) cross on the unit sphere: then the edge pair spans a face of the Minkowski difference.
// b_x_a and d_x_c are the arcs' plane normals.
// Arcs that nearly touch count as crossing: the test decides which axes are measured, never the
// measure, so slack costs a few extra axes and keeps the axes of nearly flat edges (faces a few
// microradians apart) whose crossing rounding could hide.
constexpr btScalar kArcSlack = 1e-9;

bool ArcsCross(const btVector3& a, const btVector3& b, const btVector3& b_x_a, const btVector3& c, const btVector3& d,
               const btVector3& d_x_c) {
  const btScalar cba = c.dot(b_x_a), dba = d.dot(b_x_a);
  const btScalar adc = a.dot(d_x_c), bdc = b.dot(d_x_c);
  return cba * dba < kArcSlack && adc * bdc < kArcSlack && cba * bdc > -kArcSlack;
}

}  // namespace

HullEdgeGraph BuildHullEdgeGraph(const btConvexPolyhedron& poly) {
  HullEdgeGraph g;
  const int n = poly.m_vertices.size();
  if (n < 4) return g;
  std::vector<double> coords(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = poly.m_vertices[i][k];
  btConvexHullComputer hull;
  if (hull.compute(coords.data(), 3 * static_cast<int>(sizeof(double)), n, 0, 0) < 0 || hull.faces.size() < 4)
    return g;
  // Hull vertices as the polyhedron's own points (the computer's coordinates are rounded).
  auto point = [&](int hull_vertex) { return poly.m_vertices[hull.original_vertex_index[hull_vertex]]; };
  const btConvexHullComputer::Edge* first = &hull.edges[0];
  std::vector<int> face_of_edge(hull.edges.size(), -1);
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* e0 = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = e0;
    btVector3 normal(0, 0, 0);  // Newell's method over the face's loop
    int guard = 0;
    do {
      face_of_edge[e - first] = f;
      const btVector3 p = point(e->getSourceVertex()), q = point(e->getTargetVertex());
      normal += btVector3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                          (p.x() - q.x()) * (p.y() + q.y()));
      e = e->getNextEdgeOfFace();
      if (++guard > hull.edges.size()) return g;
    } while (e != e0);
    const btScalar len = normal.length();
    if (!(len > 0)) return g;
    g.face_normals.push_back(normal / len);
  }
  for (int i = 0; i < poly.m_uniqueEdges.size(); ++i) g.axes.push_back(poly.m_uniqueEdges[i]);
  for (int i = 0; i < hull.edges.size(); ++i) {
    const int r = static_cast<int>(hull.edges[i].getReverseEdge() - first);
    if (r < i) continue;  // each undirected edge once
    const int f0 = face_of_edge[i], f1 = face_of_edge[r];
    if (f0 < 0 || f1 < 0 || f0 == f1) return g;
    if (g.face_normals[f0].cross(g.face_normals[f1]).length2() == 0) continue;  // flat: no Gauss arc
    btVector3 dir = point(hull.edges[i].getTargetVertex()) - point(hull.edges[i].getSourceVertex());
    if (!(dir.length2() > 0)) return g;
    dir.normalize();
    // Bullet keeps one direction per group of edges within 1e-6 of each other and tests every
    // pair of those; an edge close to several of them stands for each (their crosses with a
    // nearly parallel edge differ by far more than 1e-6).
    bool mapped = false;
    for (int k = 0; k < poly.m_uniqueEdges.size(); ++k)
      if (NearlyZero(g.axes[k] - dir) || NearlyZero(g.axes[k] + dir)) {
        g.edges.push_back({f0, f1, k});
        mapped = true;
      }
    (void)mapped;  // an exact edge Bullet lacks: Bullet does not test it, nor do we
  }
  // Bullet's directions that no exact edge stands for (edges of its merged faces that are not
  // edges of the exact hull): tested against every direction of the other hull, as Bullet does.
  std::vector<char> covered(g.axes.size(), 0);
  for (const auto& e : g.edges) covered[e.axis] = 1;
  for (int k = 0; k < static_cast<int>(covered.size()); ++k)
    if (!covered[k]) g.uncovered.push_back(k);
  // The ball about the polyhedron's centre inside every face plane: no axis sees the hull
  // thinner than it, which bounds the overlap of two hulls from below (FindLeastOverlapAxis).
  double inner = std::numeric_limits<double>::max();
  for (int f = 0; f < poly.m_faces.size(); ++f) {
    const btFace& face = poly.m_faces[f];
    const btVector3 n(face.m_plane[0], face.m_plane[1], face.m_plane[2]);
    inner = std::min(inner, -(n.dot(poly.m_localCenter) + face.m_plane[3]) / std::max(btScalar(1e-300), n.length()));
  }
  g.inner_radius = poly.m_faces.size() > 0 && inner > 0 ? inner : 0.0;
  g.valid = true;
  return g;
}

bool FindLeastOverlapAxis(const btConvexPolyhedron& a, const HullEdgeGraph& ga, const btTransform& X_WA,
                          const btConvexPolyhedron& b, const HullEdgeGraph& gb, const btTransform& X_WB,
                          btVector3* n_W, btDiscreteCollisionDetectorInterface::Result& result) {
  thread_local std::vector<btVector3> a_W, b_W, na_W, nb_W, eb_planes;
  thread_local std::vector<std::pair<int, int>> pairs;
  a_W.resize(a.m_vertices.size());
  b_W.resize(b.m_vertices.size());
  for (int i = 0; i < a.m_vertices.size(); ++i) a_W[i] = X_WA * a.m_vertices[i];
  for (int i = 0; i < b.m_vertices.size(); ++i) b_W[i] = X_WB * b.m_vertices[i];
  const btVector3 centres_W = X_WA * a.m_localCenter - X_WB * b.m_localCenter;  // B towards A
  Candidate best;
  bool improved = false;
  auto oriented = [&](btVector3 n) { return centres_W.dot(n) < 0 ? n * btScalar(-1) : n; };
  const btScalar inner = ga.inner_radius + gb.inner_radius;
  auto floor = [&](const btVector3& n) { return inner - std::fabs(centres_W.dot(n)) / n.length(); };
  // Face normals of A, then of B: every one, as Bullet tests them.
  for (int i = 0; i < a.m_faces.size(); ++i) {
    const btVector3 n = oriented(X_WA.getBasis() * btVector3(a.m_faces[i].m_plane[0], a.m_faces[i].m_plane[1], a.m_faces[i].m_plane[2]));
    if (!TestAxis(a_W, b_W, n, floor(n), &best, &improved)) return false;
  }
  for (int i = 0; i < b.m_faces.size(); ++i) {
    const btVector3 n = oriented(X_WB.getBasis() * btVector3(b.m_faces[i].m_plane[0], b.m_faces[i].m_plane[1], b.m_faces[i].m_plane[2]));
    if (!TestAxis(a_W, b_W, n, floor(n), &best, &improved)) return false;
  }
  // Edge pairs that span a Minkowski face, each pair of directions once, in Bullet's order.
  na_W.resize(ga.face_normals.size());
  nb_W.resize(gb.face_normals.size());
  for (size_t i = 0; i < ga.face_normals.size(); ++i) na_W[i] = X_WA.getBasis() * ga.face_normals[i];
  for (size_t i = 0; i < gb.face_normals.size(); ++i) nb_W[i] = -(X_WB.getBasis() * gb.face_normals[i]);
  pairs.clear();
  eb_planes.resize(gb.edges.size());
  for (size_t k = 0; k < gb.edges.size(); ++k) eb_planes[k] = UnitOrZero(nb_W[gb.edges[k].f1].cross(nb_W[gb.edges[k].f0]));
  for (const auto& ea : ga.edges) {
    const btVector3& p = na_W[ea.f0];
    const btVector3& q = na_W[ea.f1];
    const btVector3 q_x_p = UnitOrZero(q.cross(p));
    for (const auto& eb : gb.edges) {
      const btVector3& r = nb_W[eb.f0];
      const btVector3& s = nb_W[eb.f1];
      if (ArcsCross(p, q, q_x_p, r, s, eb_planes[&eb - gb.edges.data()])) pairs.emplace_back(ea.axis, eb.axis);
    }
  }
  for (int ia : ga.uncovered)
    for (int ib = 0; ib < static_cast<int>(gb.axes.size()); ++ib) pairs.emplace_back(ia, ib);
  for (int ib : gb.uncovered)
    for (int ia = 0; ia < static_cast<int>(ga.axes.size()); ++ia) pairs.emplace_back(ia, ib);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [ia, ib] : pairs) {
    const btVector3 e_a = X_WA.getBasis() * ga.axes[ia];
    const btVector3 e_b = X_WB.getBasis() * gb.axes[ib];
    btVector3 n = e_a.cross(e_b);
    if (NearlyZero(n)) continue;
    n = oriented(n.normalize());
    if (!TestAxis(a_W, b_W, n, floor(n), &best, &improved)) return false;
    if (improved) {  // faces were tested first: the least overlap is now this edge pair's
      best.from_edges = true;
      best.edge_a_W = e_a;
      best.edge_b_W = e_b;
    }
  }
  if (best.from_edges) {
    // Bullet's edge-edge point: the closest points of the two edge lines through the witnesses.
    const btVector3 w = best.witness_b_W - best.witness_a_W;
    const btVector3& u = best.edge_a_W;
    const btVector3& v = best.edge_b_W;
    const btScalar uv = u.dot(v), uw = u.dot(w), vw = v.dot(w);
    const btScalar den = 1 - uv * uv;
    const btScalar s = den == 0 ? btScalar(0) : (uw - vw * uv) / den;
    const btScalar t = s * uv - vw;
    btVector3 between = w - u * s + v * t;  // from the point on A's line to the one on B's
    const btScalar len2 = between.length2();
    if (len2 > SIMD_EPSILON) {
      const btScalar len = std::sqrt(len2);
      between *= btScalar(1) / len;
      if (between.dot(centres_W) < 0) between *= btScalar(-1);
      result.addContactPoint(between, best.witness_b_W + v * t, -len);
    }
  }
  *n_W = best.n_W;
  return true;
}

}  // namespace graspcheck
