#include "planner/collision.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace graspcheck {
namespace {

using Eigen::Vector3d;

constexpr int kBvhLeafSize = 4;
// Barycentric slack so that rays through a shared edge or vertex hit one of its triangles.
constexpr double kBarycentricSlack = 1e-10;
// Relative determinant below which a ray is treated as parallel to a triangle's plane.
constexpr double kParallelDet = 1e-14;

Aabb TriangleBox(const TriangleMesh& m, int t) {
  Aabb b;
  for (int k = 0; k < 3; ++k) b.Extend(m.vertices[m.triangles[t][k]]);
  return b;
}

bool BoxesOverlap(const Aabb& a, const Aabb& b, double margin) {
  return (a.min.array() - margin <= b.max.array()).all() && (b.min.array() - margin <= a.max.array()).all();
}

int BuildNode(MeshBvh* bvh, const std::vector<Vector3d>& centroids, int first, int count) {
  const int index = static_cast<int>(bvh->nodes.size());
  bvh->nodes.emplace_back();
  Aabb box, cbox;
  for (int i = first; i < first + count; ++i) {
    box.Extend(TriangleBox(bvh->mesh, bvh->order[i]));
    cbox.Extend(centroids[bvh->order[i]]);
  }
  bvh->nodes[index].box = box;
  if (count <= kBvhLeafSize) {
    bvh->nodes[index].first = first;
    bvh->nodes[index].count = count;
    return index;
  }
  int axis = 0;
  const Vector3d ext = cbox.size();
  if (ext[1] > ext[axis]) axis = 1;
  if (ext[2] > ext[axis]) axis = 2;
  const int mid = first + count / 2;
  // Ties broken by triangle index so the tree is the same on every platform.
  std::nth_element(bvh->order.begin() + first, bvh->order.begin() + mid, bvh->order.begin() + first + count,
                   [&](int a, int b) {
                     if (centroids[a][axis] != centroids[b][axis]) return centroids[a][axis] < centroids[b][axis];
                     return a < b;
                   });
  const int left = BuildNode(bvh, centroids, first, mid - first);
  const int right = BuildNode(bvh, centroids, mid, first + count - mid);
  bvh->nodes[index].left = left;
  bvh->nodes[index].right = right;
  return index;
}

// Moller-Trumbore, two-sided. Returns t or +inf.
double RayTriangle(const Vector3d& o, const Vector3d& d, const Vector3d& v0, const Vector3d& v1, const Vector3d& v2) {
  const Vector3d e1 = v1 - v0, e2 = v2 - v0;
  const Vector3d pvec = d.cross(e2);
  const double det = e1.dot(pvec);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) <= kParallelDet * scale) return std::numeric_limits<double>::infinity();
  const double inv = 1.0 / det;
  const Vector3d tvec = o - v0;
  const double u = tvec.dot(pvec) * inv;
  if (u < -kBarycentricSlack || u > 1 + kBarycentricSlack) return std::numeric_limits<double>::infinity();
  const Vector3d qvec = tvec.cross(e1);
  const double v = d.dot(qvec) * inv;
  if (v < -kBarycentricSlack || u + v > 1 + kBarycentricSlack) return std::numeric_limits<double>::infinity();
  return e2.dot(qvec) * inv;
}

bool RayBox(const Vector3d& o, const Vector3d& inv_d, const Aabb& b, double t_max) {
  double t0 = 0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double ta = (b.min[k] - o[k]) * inv_d[k];
    double tb = (b.max[k] - o[k]) * inv_d[k];
    if (std::isnan(ta) || std::isnan(tb)) {  // 0 * inf: origin on a slab plane, direction parallel
      if (o[k] < b.min[k] || o[k] > b.max[k]) return false;
      continue;
    }
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}


double SegmentSegmentDistance(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2,
                              Vector3d* on_first = nullptr, Vector3d* on_second = nullptr) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0, t = 0;
  if (on_first) *on_first = p1;
  if (on_second) *on_second = p2;
  if (a <= 1e-300 && e <= 1e-300) return r.norm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  if (on_first) *on_first = p1 + d1 * s;
  if (on_second) *on_second = p2 + d2 * t;
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

// Closest pair between two disjoint triangles; returns the distance and the point on a.
double TriangleClosestOnA(const Vector3d a[3], const Vector3d b[3], Vector3d* on_a) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Vector3d cb = ClosestPointOnTriangle(a[k], b[0], b[1], b[2]);
    if ((a[k] - cb).norm() < best) { best = (a[k] - cb).norm(); *on_a = a[k]; }
    const Vector3d ca = ClosestPointOnTriangle(b[k], a[0], a[1], a[2]);
    if ((b[k] - ca).norm() < best) { best = (b[k] - ca).norm(); *on_a = ca; }
    for (int l = 0; l < 3; ++l) {
      Vector3d pa, pb;
      const double d = SegmentSegmentDistance(a[k], a[(k + 1) % 3], b[l], b[(l + 1) % 3], &pa, &pb);
      if (d < best) { best = d; *on_a = pa; }
    }
  }
  return best;
}

bool SegmentCrossesTriangle(const Vector3d& p, const Vector3d& q, const Vector3d t[3]) {
  const double s = RayTriangle(p, q - p, t[0], t[1], t[2]);
  return s >= 0 && s <= 1;
}

struct PairQuery {
  const MeshBvh* a;
  const MeshBvh* b;
  Eigen::Matrix3d R_AB;
  Eigen::Matrix3d absR;
  Vector3d p_AB;
  std::vector<Vector3d> vb_A;  // B's vertices in A
  double margin;
};

Aabb TransformedBox(const PairQuery& q, const Aabb& box_B) {
  const Vector3d c = q.R_AB * box_B.center() + q.p_AB;
  const Vector3d h = q.absR * (0.5 * box_B.size());
  Aabb out;
  out.min = c - h;
  out.max = c + h;
  return out;
}

// True when triangles a and b are certainly farther apart than `margin`: their boxes are, or
// all of one lies beyond `margin` from the other's plane. Both are lower bounds on the distance,
// with a little slack so that a pair at the margin itself still gets the exact test.
bool TrianglesSurelyApart(const Vector3d a[3], const Vector3d b[3], double margin) {
  const double m = margin * (1 + 1e-9) + 1e-15;
  for (int k = 0; k < 3; ++k) {
    const double a_min = std::min({a[0][k], a[1][k], a[2][k]}), a_max = std::max({a[0][k], a[1][k], a[2][k]});
    const double b_min = std::min({b[0][k], b[1][k], b[2][k]}), b_max = std::max({b[0][k], b[1][k], b[2][k]});
    if (b_min - a_max > m || a_min - b_max > m) return true;
  }
  auto beyond_plane = [m](const Vector3d t[3], const Vector3d o[3]) {
    const Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
    const double len = n.norm();
    if (!(len > 0)) return false;
    const double h0 = n.dot(o[0] - t[0]) / len, h1 = n.dot(o[1] - t[0]) / len, h2 = n.dot(o[2] - t[0]) / len;
    return std::min({h0, h1, h2}) > m || std::max({h0, h1, h2}) < -m;
  };
  return beyond_plane(a, b) || beyond_plane(b, a);
}

bool PairRecurse(const PairQuery& q, int na, int nb) {
  const auto& A = q.a->nodes[na];
  const auto& B = q.b->nodes[nb];
  if (!BoxesOverlap(A.box, TransformedBox(q, B.box), q.margin)) return false;
  if (A.leaf() && B.leaf()) {
    for (int i = A.first; i < A.first + A.count; ++i) {
      const int ta = q.a->order[i];
      const Vector3d va[3] = {q.a->mesh.vertices[q.a->mesh.triangles[ta][0]], q.a->mesh.vertices[q.a->mesh.triangles[ta][1]],
                              q.a->mesh.vertices[q.a->mesh.triangles[ta][2]]};
      for (int j = B.first; j < B.first + B.count; ++j) {
        const int tb = q.b->order[j];
        const Vector3d vb[3] = {q.vb_A[q.b->mesh.triangles[tb][0]], q.vb_A[q.b->mesh.triangles[tb][1]],
                                q.vb_A[q.b->mesh.triangles[tb][2]]};
        if (TrianglesSurelyApart(va, vb, q.margin)) continue;
        if (TriangleTriangleDistance(va, vb) <= q.margin) return true;
      }
    }
    return false;
  }
  const bool descend_a = !A.leaf() && (B.leaf() || A.box.size().squaredNorm() >= B.box.size().squaredNorm());
  if (descend_a) return PairRecurse(q, A.left, nb) || PairRecurse(q, A.right, nb);
  return PairRecurse(q, na, B.left) || PairRecurse(q, na, B.right);
}

void NearRecurse(const PairQuery& q, int na, int nb, std::vector<TouchEvent>* out) {
  const auto& A = q.a->nodes[na];
  const auto& B = q.b->nodes[nb];
  if (!BoxesOverlap(A.box, TransformedBox(q, B.box), q.margin)) return;
  if (A.leaf() && B.leaf()) {
    for (int i = A.first; i < A.first + A.count; ++i) {
      const int ta = q.a->order[i];
      const Vector3d va[3] = {q.a->mesh.vertices[q.a->mesh.triangles[ta][0]], q.a->mesh.vertices[q.a->mesh.triangles[ta][1]],
                              q.a->mesh.vertices[q.a->mesh.triangles[ta][2]]};
      for (int j = B.first; j < B.first + B.count; ++j) {
        const int tb = q.b->order[j];
        const Vector3d vb[3] = {q.vb_A[q.b->mesh.triangles[tb][0]], q.vb_A[q.b->mesh.triangles[tb][1]],
                                q.vb_A[q.b->mesh.triangles[tb][2]]};
        Vector3d on_a;
        const double d = TriangleClosestOnA(va, vb, &on_a);
        if (d <= q.margin) out->push_back(TouchEvent{d, on_a, ta, TouchEvent::Kind::kMovingVertex});
      }
    }
    return;
  }
  const bool descend_a = !A.leaf() && (B.leaf() || A.box.size().squaredNorm() >= B.box.size().squaredNorm());
  if (descend_a) {
    NearRecurse(q, A.left, nb, out);
    NearRecurse(q, A.right, nb, out);
  } else {
    NearRecurse(q, na, B.left, out);
    NearRecurse(q, na, B.right, out);
  }
}

void QueryBoxRecurse(const MeshBvh& bvh, int n, const Aabb& box, std::vector<int>* out) {
  const auto& node = bvh.nodes[n];
  if (!BoxesOverlap(node.box, box, 0)) return;
  if (node.leaf()) {
    for (int i = node.first; i < node.first + node.count; ++i) {
      if (BoxesOverlap(TriangleBox(bvh.mesh, bvh.order[i]), box, 0)) out->push_back(bvh.order[i]);
    }
    return;
  }
  QueryBoxRecurse(bvh, node.left, box, out);
  QueryBoxRecurse(bvh, node.right, box, out);
}

int CountCrossings(const MeshBvh& bvh, const Vector3d& o, const Vector3d& d) {
  const Vector3d inv_d = d.cwiseInverse();
  int count = 0;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const auto& node = bvh.nodes[n];
    if (!RayBox(o, inv_d, node.box, std::numeric_limits<double>::infinity())) continue;
    if (node.leaf()) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const auto& f = bvh.mesh.triangles[bvh.order[i]];
        const double t = RayTriangle(o, d, bvh.mesh.vertices[f[0]], bvh.mesh.vertices[f[1]], bvh.mesh.vertices[f[2]]);
        if (t > 0 && std::isfinite(t)) count++;
      }
    } else {
      stack.push_back(node.left);
      stack.push_back(node.right);
    }
  }
  return count;
}

}  // namespace

Vector3d ClosestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

MeshBvh BuildBvh(TriangleMesh mesh_M) {
  MeshBvh bvh;
  bvh.mesh = std::move(mesh_M);
  const int n = static_cast<int>(bvh.mesh.num_triangles());
  bvh.normals_M.resize(n);
  std::vector<Vector3d> centroids(n);
  bvh.order.resize(n);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * n);
  for (int t = 0; t < n; ++t) {
    bvh.normals_M[t] = TriangleNormal(bvh.mesh, t);
    const auto& f = bvh.mesh.triangles[t];
    centroids[t] = (bvh.mesh.vertices[f[0]] + bvh.mesh.vertices[f[1]] + bvh.mesh.vertices[f[2]]) / 3.0;
    bvh.order[t] = t;
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& e : edges) bvh.edges.emplace_back(e.first, e.second);
  if (n > 0) {
    bvh.nodes.reserve(2 * n / kBvhLeafSize + 2);
    BuildNode(&bvh, centroids, 0, n);
    bvh.closed = AnalyzeTopology(bvh.mesh).closed();
  }
  return bvh;
}

RayHit RayCast(const MeshBvh& bvh, const Vector3d& origin_M, const Vector3d& dir_M, double t_max) {
  RayHit best;
  if (bvh.empty()) return best;
  const Vector3d inv_d = dir_M.cwiseInverse();
  double limit = t_max;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const auto& node = bvh.nodes[stack[--top]];
    if (!RayBox(origin_M, inv_d, node.box, limit)) continue;
    if (node.leaf()) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int tri = bvh.order[i];
        const auto& f = bvh.mesh.triangles[tri];
        const double t = RayTriangle(origin_M, dir_M, bvh.mesh.vertices[f[0]], bvh.mesh.vertices[f[1]], bvh.mesh.vertices[f[2]]);
        // Ties go to the lower triangle index so results do not depend on traversal order.
        if (t >= 0 && t <= limit && (t < best.t || (t == best.t && tri < best.triangle))) {
          best.hit = true;
          best.t = t;
          best.triangle = tri;
          limit = t;
        }
      }
    } else if (top + 2 <= 128) {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  if (best.hit) best.point_M = origin_M + best.t * dir_M;
  return best;
}

bool PointInside(const MeshBvh& bvh, const Vector3d& p_M) {
  if (bvh.empty() || !bvh.closed) return false;
  if (!BoxesOverlap(bvh.nodes[0].box, Aabb{p_M, p_M}, 0)) return false;
  // Irrational-looking directions make grazing an edge or vertex unlikely; the vote removes the rest.
  static const Vector3d kDirs[3] = {Vector3d(0.5773502691896258, 0.5773502691896257, 0.5773502691896259).normalized(),
                                    Vector3d(-0.3141592653589793, 0.8660254037844386, 0.3889183423396631).normalized(),
                                    Vector3d(0.2718281828459045, -0.4142135623730950, -0.8688888888888888).normalized()};
  int inside_votes = 0;
  for (const auto& d : kDirs) inside_votes += CountCrossings(bvh, p_M, d) % 2;
  return inside_votes >= 2;
}

double TriangleTriangleDistance(const Vector3d a[3], const Vector3d b[3]) {
  for (int k = 0; k < 3; ++k) {
    if (SegmentCrossesTriangle(a[k], a[(k + 1) % 3], b)) return 0;
    if (SegmentCrossesTriangle(b[k], b[(k + 1) % 3], a)) return 0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    best = std::min(best, (a[k] - ClosestPointOnTriangle(a[k], b[0], b[1], b[2])).norm());
    best = std::min(best, (b[k] - ClosestPointOnTriangle(b[k], a[0], a[1], a[2])).norm());
    for (int l = 0; l < 3; ++l) {
      best = std::min(best, SegmentSegmentDistance(a[k], a[(k + 1) % 3], b[l], b[(l + 1) % 3]));
    }
  }
  return best;
}

bool MeshesWithin(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double margin,
                  bool check_containment) {
  if (a.empty() || b.empty()) return false;
  PairQuery q;
  q.a = &a;
  q.b = &b;
  q.R_AB = X_AB.linear();
  q.absR = q.R_AB.cwiseAbs();
  q.p_AB = X_AB.translation();
  q.margin = margin;
  if (!BoxesOverlap(a.nodes[0].box, TransformedBox(q, b.nodes[0].box), margin)) return false;
  q.vb_A.reserve(b.mesh.num_vertices());
  for (const auto& v : b.mesh.vertices) q.vb_A.push_back(X_AB * v);
  if (PairRecurse(q, 0, 0)) return true;
  if (!check_containment) return false;
  // No surfaces meet: one mesh is wholly inside the other, or they are apart.
  if (a.closed && PointInside(a, q.vb_A[b.mesh.triangles[0][0]])) return true;
  if (b.closed && PointInside(b, X_AB.inverse() * a.mesh.vertices[a.mesh.triangles[0][0]])) return true;
  return false;
}

double MinHeightAbovePlane(const MeshBvh& b, const Eigen::Isometry3d& X_AB, const Vector3d& n_A, double offset) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : b.mesh.triangles) {
    for (int k = 0; k < 3; ++k) best = std::min(best, n_A.dot(X_AB * b.mesh.vertices[f[k]]) - offset);
  }
  return best;
}

std::vector<TouchEvent> NearPoints(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double distance) {
  std::vector<TouchEvent> out;
  if (a.empty() || b.empty()) return out;
  PairQuery q;
  q.a = &a;
  q.b = &b;
  q.R_AB = X_AB.linear();
  q.absR = q.R_AB.cwiseAbs();
  q.p_AB = X_AB.translation();
  q.margin = distance;
  for (const auto& v : b.mesh.vertices) q.vb_A.push_back(X_AB * v);
  NearRecurse(q, 0, 0, &out);
  std::sort(out.begin(), out.end(), [](const TouchEvent& x, const TouchEvent& y) {
    if (x.t != y.t) return x.t < y.t;
    return x.triangle_A < y.triangle_A;
  });
  return out;
}

void QueryBox(const MeshBvh& bvh, const Aabb& box_M, std::vector<int>* out) {
  if (bvh.empty()) return;
  QueryBoxRecurse(bvh, 0, box_M, out);
}

SweepResult SweepMesh(const MeshBvh& fixed_a, const MeshBvh& moving_b, const Eigen::Isometry3d& X_AB,
                      const Vector3d& dir_A, double t_max, double tie_tolerance) {
  SweepResult result;
  if (fixed_a.empty() || moving_b.empty() || !(t_max >= 0)) return result;
  std::vector<Vector3d> vb_A;
  vb_A.reserve(moving_b.mesh.num_vertices());
  Aabb start;
  for (const auto& v : moving_b.mesh.vertices) {
    vb_A.push_back(X_AB * v);
    start.Extend(vb_A.back());
  }
  Aabb swept = start;
  swept.Extend(Aabb{start.min + dir_A * t_max, start.max + dir_A * t_max});
  std::vector<int> candidates;
  QueryBox(fixed_a, swept, &candidates);
  if (candidates.empty()) return result;
  std::sort(candidates.begin(), candidates.end());

  std::vector<TouchEvent> events;
  double best = std::numeric_limits<double>::infinity();
  auto record = [&](double t, const Vector3d& p, int tri, TouchEvent::Kind kind) {
    if (!(t >= 0) || t > t_max || t > best + tie_tolerance) return;
    best = std::min(best, t);
    events.push_back(TouchEvent{t, p, tri, kind});
  };

  // Travel beyond best + tie_tolerance can no longer be recorded, so every later search is
  // bounded by it: the same events, found in boxes that shrink as touches are found.
  auto reach = [&]() { return std::min(t_max, best + tie_tolerance); };
  auto swept_to = [&](const Aabb& box, double t) {
    Aabb out = box;
    out.Extend(Aabb{box.min + dir_A * t, box.max + dir_A * t});
    return out;
  };

  // 1. Moving vertices along dir onto A (only vertices B's triangles use).
  std::vector<char> used(moving_b.mesh.num_vertices(), 0);
  for (const auto& f : moving_b.mesh.triangles) used[f[0]] = used[f[1]] = used[f[2]] = 1;
  for (size_t i = 0; i < vb_A.size(); ++i) {
    if (!used[i]) continue;
    const RayHit hit = RayCast(fixed_a, vb_A[i], dir_A, std::min(t_max, best + tie_tolerance));
    if (hit.hit) record(hit.t, hit.point_M, hit.triangle, TouchEvent::Kind::kMovingVertex);
  }

  // 2. Fixed vertices of candidate triangles along -dir onto B. The touched facet is the
  // vertex's incident candidate triangle that faces the motion most. Only triangles within the
  // travel still open can hold such a vertex (every triangle at a vertex in that box overlaps it).
  if (std::isfinite(best)) {
    candidates.clear();
    QueryBox(fixed_a, swept_to(start, reach()), &candidates);
    std::sort(candidates.begin(), candidates.end());
  }
  Aabb swept_now = swept_to(start, reach());
  std::vector<std::pair<int, int>> vertex_tri;  // (vertex, triangle) for vertices in the box
  vertex_tri.reserve(3 * candidates.size());
  for (int t : candidates) {
    for (int k = 0; k < 3; ++k) {
      const int v = fixed_a.mesh.triangles[t][k];
      const Vector3d& w = fixed_a.mesh.vertices[v];
      if (BoxesOverlap(swept_now, Aabb{w, w}, 0)) vertex_tri.emplace_back(v, t);
    }
  }
  std::sort(vertex_tri.begin(), vertex_tri.end());
  const Eigen::Isometry3d X_BA = X_AB.inverse();
  const Vector3d back_B = X_BA.linear() * (-dir_A);
  for (size_t i = 0; i < vertex_tri.size();) {
    // The vertex's triangles in order; the one facing the motion most (lowest n . dir, then the
    // lowest index) is the touched facet.
    const int v = vertex_tri[i].first;
    int tri = vertex_tri[i].second;
    double facing = fixed_a.normals_M[tri].dot(dir_A);
    for (++i; i < vertex_tri.size() && vertex_tri[i].first == v; ++i) {
      const double f = fixed_a.normals_M[vertex_tri[i].second].dot(dir_A);
      if (f < facing) facing = f, tri = vertex_tri[i].second;
    }
    const Vector3d& w = fixed_a.mesh.vertices[v];
    if (!BoxesOverlap(swept_now, Aabb{w, w}, 0)) continue;
    const RayHit hit = RayCast(moving_b, X_BA * w, back_B, std::min(t_max, best + tie_tolerance));
    if (hit.hit) {
      record(hit.t, w, tri, TouchEvent::Kind::kFixedVertex);
      swept_now = swept_to(start, reach());
    }
  }

  // 3. Edge-edge: p0 + s e1 + t d = q0 + u e2 with s, u in [0, 1] and t in [0, t_max].
  std::vector<int> near;
  for (const auto& e : moving_b.edges) {
    const Vector3d& p0 = vb_A[e[0]];
    const Vector3d& p1 = vb_A[e[1]];
    const Aabb eb = swept_to(Aabb{p0.cwiseMin(p1), p0.cwiseMax(p1)}, reach());
    near.clear();
    QueryBox(fixed_a, eb, &near);
    const Vector3d e1 = p1 - p0;
    for (int tri : near) {
      const auto& f = fixed_a.mesh.triangles[tri];
      for (int k = 0; k < 3; ++k) {
        const Vector3d& q0 = fixed_a.mesh.vertices[f[k]];
        const Vector3d e2 = fixed_a.mesh.vertices[f[(k + 1) % 3]] - q0;
        const Vector3d b = -e2;
        const Vector3d bxc = b.cross(dir_A);
        const double det = e1.dot(bxc);
        if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) continue;
        const Vector3d r = q0 - p0;
        const double s = r.dot(bxc) / det;
        if (s < 0 || s > 1) continue;
        const double u = e1.dot(r.cross(dir_A)) / det;
        if (u < 0 || u > 1) continue;
        const double t = e1.dot(b.cross(r)) / det;
        record(t, q0 + u * e2, tri, TouchEvent::Kind::kEdgeEdge);
      }
    }
  }

  if (!std::isfinite(best)) return result;
  result.hit = true;
  result.t = best;
  for (const auto& ev : events) {
    if (ev.t <= best + tie_tolerance) result.events.push_back(ev);
  }
  return result;
}

}  // namespace graspcheck

namespace graspcheck {
namespace {

// Distance from p to the nearest triangle of a (searching boxes that grow until one is found).
double SurfaceDistance(const MeshBvh& a, const Vector3d& p, double start) {
  const double limit = 2.0 * (a.nodes[0].box.max - a.nodes[0].box.min).norm() + 1.0;
  std::vector<int> tris;
  for (double r = std::max(start, 1e-6);; r *= 2.0) {
    Aabb box;
    box.min = p - Vector3d::Constant(r);
    box.max = p + Vector3d::Constant(r);
    tris.clear();
    QueryBox(a, box, &tris);
    double best = std::numeric_limits<double>::infinity();
    for (int t : tris) {
      const auto& f = a.mesh.triangles[t];
      best = std::min(best, (ClosestPointOnTriangle(p, a.mesh.vertices[f[0]], a.mesh.vertices[f[1]], a.mesh.vertices[f[2]]) - p).norm());
    }
    if (best <= r || r > limit) return best;  // nothing closer can lie outside the box
  }
}

// Edges of `e` (vertices given in A's frame) inside the closed mesh A: each edge is cut where it
// crosses A's surface; on every piece that lies inside A, points `step` apart are measured for
// their distance to A's surface. The deepest.
double InsideDepth(const MeshBvh& a, const MeshBvh& e, const std::vector<Vector3d>& ve_A, double step) {
  double deepest = 0;
  std::vector<int> tris;
  std::vector<double> cuts;
  for (const Eigen::Vector2i& edge : e.edges) {
    const Vector3d& p = ve_A[edge[0]];
    const Vector3d& q = ve_A[edge[1]];
    Aabb box;
    box.min = p.cwiseMin(q);
    box.max = p.cwiseMax(q);
    tris.clear();
    QueryBox(a, box, &tris);
    if (tris.empty()) continue;  // no surface near: wholly inside or outside (the caller checks containment)
    cuts.assign({0.0, 1.0});
    for (int t : tris) {
      const auto& f = a.mesh.triangles[t];
      const double c = RayTriangle(p, q - p, a.mesh.vertices[f[0]], a.mesh.vertices[f[1]], a.mesh.vertices[f[2]]);
      if (c > 0 && c < 1) cuts.push_back(c);
    }
    std::sort(cuts.begin(), cuts.end());
    const double len = (q - p).norm();
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double piece = (cuts[i + 1] - cuts[i]) * len;
      if (!(piece > 1e-12)) continue;
      const Vector3d mid = p + 0.5 * (cuts[i] + cuts[i + 1]) * (q - p);
      if (!PointInside(a, mid)) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(piece / step)));
      for (int k = 0; k < n; ++k) {
        const double c = cuts[i] + (k + 0.5) / n * (cuts[i + 1] - cuts[i]);
        deepest = std::max(deepest, SurfaceDistance(a, p + c * (q - p), step));
      }
    }
  }
  return deepest;
}

}  // namespace

double MeshPenetrationDepth(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double step) {
  if (a.empty() || b.empty()) return 0;
  if (!MeshesWithin(a, b, X_AB, 0.0, false)) {
    // No surfaces meet: apart, or one inside the other.
    if (a.closed && PointInside(a, X_AB * b.mesh.vertices[b.mesh.triangles[0][0]])) return std::numeric_limits<double>::infinity();
    if (b.closed && PointInside(b, X_AB.inverse() * a.mesh.vertices[a.mesh.triangles[0][0]])) return std::numeric_limits<double>::infinity();
    return 0;
  }
  double depth = 0;
  if (a.closed) {
    std::vector<Vector3d> vb_A;
    vb_A.reserve(b.mesh.num_vertices());
    for (const auto& v : b.mesh.vertices) vb_A.push_back(X_AB * v);
    depth = std::max(depth, InsideDepth(a, b, vb_A, step));
  }
  if (b.closed) {
    const Eigen::Isometry3d X_BA = X_AB.inverse();
    std::vector<Vector3d> va_B;
    va_B.reserve(a.mesh.num_vertices());
    for (const auto& v : a.mesh.vertices) va_B.push_back(X_BA * v);
    depth = std::max(depth, InsideDepth(b, a, va_B, step));
  }
  return depth;
}

}  // namespace graspcheck
