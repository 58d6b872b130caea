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

// Vertices whose projections bound the two overlaps of an axis from below (-1: none):
// d0 = max_A - min_B >= a_hi.n - b_lo.n and d1 = max_B - min_A >= b_hi.n - a_lo.n, computed as
// Project computes them, so the bounds hold in floating point as they do exactly.
struct Witnesses {
  int a_hi = -1, a_lo = -1, b_hi = -1, b_lo = -1;
};

// `floor` bounds the smaller overlap (d1, n pointing from B's centre to A's) from below and
// `floor_far` the other (d0), both from the inner balls. An axis whose bounded overlap is not
// below the best overlap so far can neither separate the hulls nor improve on it: it is not
// projected (*projected false). Else the extreme vertices of the projection go to *seen.
bool TestAxis(const std::vector<btVector3>& a_W, const std::vector<btVector3>& b_W, const btVector3& n,
              btScalar floor, btScalar floor_far, const Witnesses& w, Candidate* best, bool* improved,
              Witnesses* seen = nullptr) {
  *improved = false;
  btScalar lb0 = floor_far - kFloorSlack, lb1 = floor - kFloorSlack;
  if (w.a_hi >= 0 && w.b_lo >= 0) lb0 = std::max(lb0, a_W[w.a_hi].dot(n) - b_W[w.b_lo].dot(n));
  if (w.b_hi >= 0 && w.a_lo >= 0) lb1 = std::max(lb1, b_W[w.b_hi].dot(n) - a_W[w.a_lo].dot(n));
  if (std::min(lb0, lb1) >= best->depth) return true;
  const Extent ea = Project(a_W, n), eb = Project(b_W, n);
  if (seen) *seen = Witnesses{ea.at_hi, ea.at_lo, eb.at_hi, eb.at_lo};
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
// Given b_x_a and d_x_c, the arcs' plane normals: cba = c.b_x_a, dba = d.b_x_a, adc = a.d_x_c,
// bdc = b.d_x_c (the test is symmetric in the two arcs).
// Arcs that nearly touch count as crossing: the test decides which axes are measured, never the
// measure, so slack costs a few extra axes and keeps the axes of nearly flat edges (faces a few
// microradians apart) whose crossing rounding could hide.
constexpr btScalar kArcSlack = 1e-9;

bool ArcsCross(btScalar cba, btScalar dba, btScalar adc, btScalar bdc) {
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
        g.edges.push_back({f0, f1, k, hull.original_vertex_index[hull.edges[i].getSourceVertex()],
                           UnitOrZero(g.face_normals[f1].cross(g.face_normals[f0]))});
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
  for (int f = 0; f < poly.m_faces.size(); ++f) {
    const btVector3 nf(poly.m_faces[f].m_plane[0], poly.m_faces[f].m_plane[1], poly.m_faces[f].m_plane[2]);
    int hi = 0, lo = 0;
    for (int i = 1; i < n; ++i) {
      const btScalar d = poly.m_vertices[i].dot(nf);
      if (d > poly.m_vertices[hi].dot(nf)) hi = i;
      if (d < poly.m_vertices[lo].dot(nf)) lo = i;
    }
    g.face_hi.push_back(hi);
    g.face_lo.push_back(lo);
  }
  g.valid = true;
  return g;
}

bool FindLeastOverlapAxis(const btConvexPolyhedron& a, const HullEdgeGraph& ga, const btTransform& X_WA,
                          const btConvexPolyhedron& b, const HullEdgeGraph& gb, const btTransform& X_WB,
                          btVector3* n_W, btDiscreteCollisionDetectorInterface::Result& result, SatHints* hints) {
  struct AxisPair {
    int ia, ib, va, vb;  // axis indices, and one end of an edge of A and of B standing for them (-1: none)
    bool operator<(const AxisPair& o) const { return ia != o.ia ? ia < o.ia : ib < o.ib; }
  };
  thread_local std::vector<btVector3> a_W, b_W, turned, small_arcs, signed_normals;
  thread_local std::vector<btScalar> normal_x_small, turned_x_big;
  thread_local std::vector<AxisPair> pairs;
  thread_local SatHints no_hints;
  SatHints& h = hints ? *hints : no_hints;
  if (!hints) h = SatHints{};
  h.b_hi.resize(a.m_faces.size(), 0);
  h.b_lo.resize(a.m_faces.size(), 0);
  h.a_hi.resize(b.m_faces.size(), 0);
  h.a_lo.resize(b.m_faces.size(), 0);
  for (std::vector<int>* v : {&h.b_hi, &h.b_lo})
    for (int& i : *v) i = i < b.m_vertices.size() ? i : 0;
  for (std::vector<int>* v : {&h.a_hi, &h.a_lo})
    for (int& i : *v) i = i < a.m_vertices.size() ? i : 0;
  const bool own_extremes_a = static_cast<int>(ga.face_hi.size()) == a.m_faces.size();
  const bool own_extremes_b = static_cast<int>(gb.face_hi.size()) == b.m_faces.size();
  a_W.resize(a.m_vertices.size());
  b_W.resize(b.m_vertices.size());
  for (int i = 0; i < a.m_vertices.size(); ++i) a_W[i] = X_WA * a.m_vertices[i];
  for (int i = 0; i < b.m_vertices.size(); ++i) b_W[i] = X_WB * b.m_vertices[i];
  const btVector3 centres_W = X_WA * a.m_localCenter - X_WB * b.m_localCenter;  // B towards A
  Candidate best;
  bool improved = false;
  const btScalar inner = ga.inner_radius + gb.inner_radius;
  auto floor = [&](const btVector3& n) { return inner - std::fabs(centres_W.dot(n)) / n.length(); };
  auto floor_far = [&](const btVector3& n) { return inner + std::fabs(centres_W.dot(n)) / n.length(); };
  // Face normals of A, then of B: every one, as Bullet tests them. A face's own extremes and the
  // other hull's hinted ones (kept along the unflipped normal) are the witnesses.
  for (int i = 0; i < a.m_faces.size(); ++i) {
    btVector3 n = X_WA.getBasis() * btVector3(a.m_faces[i].m_plane[0], a.m_faces[i].m_plane[1], a.m_faces[i].m_plane[2]);
    const bool flip = centres_W.dot(n) < 0;
    if (flip) n *= btScalar(-1);
    Witnesses w{-1, -1, flip ? h.b_lo[i] : h.b_hi[i], flip ? h.b_hi[i] : h.b_lo[i]};
    if (own_extremes_a) {
      w.a_hi = flip ? ga.face_lo[i] : ga.face_hi[i];
      w.a_lo = flip ? ga.face_hi[i] : ga.face_lo[i];
    }
    Witnesses seen;
    if (!TestAxis(a_W, b_W, n, floor(n), floor_far(n), w, &best, &improved, &seen)) return false;
    if (seen.b_hi >= 0) {
      h.b_hi[i] = flip ? seen.b_lo : seen.b_hi;
      h.b_lo[i] = flip ? seen.b_hi : seen.b_lo;
    }
  }
  for (int i = 0; i < b.m_faces.size(); ++i) {
    btVector3 n = X_WB.getBasis() * btVector3(b.m_faces[i].m_plane[0], b.m_faces[i].m_plane[1], b.m_faces[i].m_plane[2]);
    const bool flip = centres_W.dot(n) < 0;
    if (flip) n *= btScalar(-1);
    Witnesses w{flip ? h.a_lo[i] : h.a_hi[i], flip ? h.a_hi[i] : h.a_lo[i], -1, -1};
    if (own_extremes_b) {
      w.b_hi = flip ? gb.face_lo[i] : gb.face_hi[i];
      w.b_lo = flip ? gb.face_hi[i] : gb.face_lo[i];
    }
    Witnesses seen;
    if (!TestAxis(a_W, b_W, n, floor(n), floor_far(n), w, &best, &improved, &seen)) return false;
    if (seen.a_hi >= 0) {
      h.a_hi[i] = flip ? seen.a_lo : seen.a_hi;
      h.a_lo[i] = flip ? seen.a_hi : seen.a_lo;
    }
  }
  // Edge pairs that span a Minkowski face, each pair of directions once, in Bullet's order. The
  // arcs are compared in the frame of the hull with more edges (only the other's are turned):
  // A's arcs run between its face normals, B's between its negated ones.
  pairs.clear();
  const bool in_a = ga.edges.size() >= gb.edges.size();
  const HullEdgeGraph& big = in_a ? ga : gb;
  const HullEdgeGraph& small = in_a ? gb : ga;
  const btMatrix3x3 R = in_a ? X_WA.getBasis().transpose() * X_WB.getBasis() : X_WB.getBasis().transpose() * X_WA.getBasis();
  const btScalar big_sign = in_a ? 1 : -1;  // B's normals are negated
  turned.resize(small.face_normals.size());
  for (size_t i = 0; i < small.face_normals.size(); ++i) turned[i] = (R * small.face_normals[i]) * -big_sign;
  small_arcs.resize(small.edges.size());
  for (size_t k = 0; k < small.edges.size(); ++k) small_arcs[k] = R * small.edges[k].arc;
  signed_normals.resize(big.face_normals.size());
  for (size_t i = 0; i < big.face_normals.size(); ++i) signed_normals[i] = big.face_normals[i] * big_sign;
  // ArcsCross's four dot products, each computed once: every big-side normal with every small
  // arc's plane, every small-side normal with every big arc's plane.
  const size_t ns = small.edges.size(), nt = turned.size();
  normal_x_small.resize(signed_normals.size() * ns);
  for (size_t i = 0; i < signed_normals.size(); ++i)
    for (size_t k = 0; k < ns; ++k) normal_x_small[i * ns + k] = signed_normals[i].dot(small_arcs[k]);
  turned_x_big.resize(big.edges.size() * nt);
  for (size_t e = 0; e < big.edges.size(); ++e)
    for (size_t j = 0; j < nt; ++j) turned_x_big[e * nt + j] = turned[j].dot(big.edges[e].arc);
  for (size_t ei = 0; ei < big.edges.size(); ++ei) {
    const auto& e = big.edges[ei];
    const btScalar* p_x = &normal_x_small[e.f0 * ns];
    const btScalar* q_x = &normal_x_small[e.f1 * ns];
    const btScalar* x_big = &turned_x_big[ei * nt];
    for (size_t k = 0; k < ns; ++k) {
      const auto& f = small.edges[k];
      // The big arc p->q (planes e.arc) against the small arc r->s (its ends f.f0, f.f1).
      if (ArcsCross(x_big[f.f0], x_big[f.f1], p_x[k], q_x[k])) {
        if (in_a)
          pairs.push_back({e.axis, f.axis, e.vertex, f.vertex});
        else
          pairs.push_back({f.axis, e.axis, f.vertex, e.vertex});
      }
    }
  }
  for (int ia : ga.uncovered)
    for (int ib = 0; ib < static_cast<int>(gb.axes.size()); ++ib) pairs.push_back({ia, ib, -1, -1});
  for (int ib : gb.uncovered)
    for (int ia = 0; ia < static_cast<int>(ga.axes.size()); ++ia) pairs.push_back({ia, ib, -1, -1});
  // In axis order; of the entries of one axis pair the first (stable: an edge pair's) is kept.
  std::stable_sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end(),
                          [](const AxisPair& x, const AxisPair& y) { return x.ia == y.ia && x.ib == y.ib; }),
              pairs.end());
  for (const AxisPair& pr : pairs) {
    const btVector3 e_a = X_WA.getBasis() * ga.axes[pr.ia];
    const btVector3 e_b = X_WB.getBasis() * gb.axes[pr.ib];
    btVector3 n = e_a.cross(e_b);
    if (NearlyZero(n)) continue;
    n.normalize();
    if (centres_W.dot(n) < 0) n *= btScalar(-1);
    // The edge pair's ends: each hull's support along the Minkowski face's normal (+-n).
    const Witnesses w{pr.va, pr.va, pr.vb, pr.vb};
    if (!TestAxis(a_W, b_W, n, floor(n), floor_far(n), w, &best, &improved)) return false;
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
