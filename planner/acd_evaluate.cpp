#include "planner/acd_evaluate.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "planner/acd_internal.h"

namespace graspcheck {
namespace {

using Vec3 = Eigen::Vector3d;

// Column centres are offset from the cell centre by this fraction of a cell so that the grid
// never runs exactly along the axis-aligned edges of CAD meshes (double-counted crossings).
constexpr double kColumnJitter = 0.0137;

struct Convex {
  std::vector<Vec3> n;
  std::vector<double> d;
  Aabb box;
  TriangleMesh mesh;
  // Largest signed plane distance: <= 0 inside.
  double Outside(const Vec3& p) const {
    double m = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n.size(); ++i) m = std::max(m, n[i].dot(p) - d[i]);
    return m;
  }
  // Vertical line through (x, y): [lo, hi], empty when lo > hi.
  void Column(double x, double y, double* lo, double* hi) const {
    *lo = -std::numeric_limits<double>::infinity();
    *hi = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n.size(); ++i) {
      const double r = d[i] - n[i].x() * x - n[i].y() * y;
      const double nz = n[i].z();
      if (nz > 1e-12) *hi = std::min(*hi, r / nz);
      else if (nz < -1e-12) *lo = std::max(*lo, r / nz);
      else if (r < 0) { *lo = 1; *hi = 0; return; }
    }
  }
};

Expected<Convex> MakeConvex(const TriangleMesh& m) {
  auto hull = acd_internal::QhullHull(m.vertices);
  if (!hull) return hull.error();
  Convex c;
  c.mesh = std::move(*hull);
  c.box = ComputeAabb(c.mesh);
  for (size_t f = 0; f < c.mesh.triangles.size(); ++f) {
    const Vec3 n = TriangleNormal(c.mesh, static_cast<int>(f));
    if (n.squaredNorm() == 0) continue;
    c.n.push_back(n);
    c.d.push_back(n.dot(c.mesh.vertices[c.mesh.triangles[f][0]]));
  }
  return c;
}

double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Area-weighted uniform samples on a triangle soup, with their face normals.
std::vector<Vec3> SampleSurface(const std::vector<const TriangleMesh*>& meshes, int count, std::mt19937_64& rng,
                                std::vector<Vec3>* normals = nullptr) {
  std::vector<double> cum;
  std::vector<std::pair<int, int>> ids;
  double total = 0;
  for (size_t k = 0; k < meshes.size(); ++k) {
    for (size_t f = 0; f < meshes[k]->triangles.size(); ++f) {
      total += TriangleArea(*meshes[k], static_cast<int>(f));
      cum.push_back(total);
      ids.emplace_back(static_cast<int>(k), static_cast<int>(f));
    }
  }
  std::vector<Vec3> pts;
  if (total <= 0) return pts;
  pts.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double u = Uniform(rng) * total;
    const size_t j = std::min<size_t>(std::lower_bound(cum.begin(), cum.end(), u) - cum.begin(), cum.size() - 1);
    const TriangleMesh& m = *meshes[ids[j].first];
    const auto& t = m.triangles[ids[j].second];
    const double r1 = std::sqrt(Uniform(rng)), r2 = Uniform(rng);
    pts.push_back((1 - r1) * m.vertices[t[0]] + r1 * (1 - r2) * m.vertices[t[1]] + r1 * r2 * m.vertices[t[2]]);
    if (normals) normals->push_back(TriangleNormal(m, ids[j].second));
  }
  return pts;
}

double PointTriangleDistanceSq(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).squaredNorm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

// Bounding-volume hierarchy over triangles for closest-distance queries.
class TriangleBvh {
 public:
  explicit TriangleBvh(std::vector<std::array<Vec3, 3>> tris) : tris_(std::move(tris)) {
    order_.resize(tris_.size());
    std::iota(order_.begin(), order_.end(), 0);
    centroid_.resize(tris_.size());
    for (size_t i = 0; i < tris_.size(); ++i) centroid_[i] = (tris_[i][0] + tris_[i][1] + tris_[i][2]) / 3.0;
    if (!tris_.empty()) Build(0, static_cast<int>(tris_.size()));
  }
  // Distance from p to the nearest triangle. With `floor`, the search stops as soon as a triangle
  // within floor is found and returns that (<= floor) distance: exact whenever the result > floor.
  // `nearest` (optional) gets the triangle the returned distance is to.
  double Distance(const Vec3& p, double floor = -1, int* nearest = nullptr) const {
    if (nearest) *nearest = -1;
    if (nodes_.empty()) return std::numeric_limits<double>::infinity();
    double best = std::numeric_limits<double>::infinity();
    const double floor_sq = floor > 0 ? floor * floor : -1;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (BoxDistSq(n.box, p) >= best) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const auto& t = tris_[order_[i]];
          const double dsq = PointTriangleDistanceSq(p, t[0], t[1], t[2]);
          if (dsq < best) {
            best = dsq;
            if (nearest) *nearest = order_[i];
          }
        }
        if (best <= floor_sq) return std::sqrt(best);
      } else {
        const double dl = BoxDistSq(nodes_[n.left].box, p), dr = BoxDistSq(nodes_[n.right].box, p);
        if (top + 2 > 128) continue;
        if (dl < dr) { stack[top++] = n.right; stack[top++] = n.left; }
        else { stack[top++] = n.left; stack[top++] = n.right; }
      }
    }
    return std::sqrt(best);
  }

  // Distance from p to triangle `tri` (an index into the soup).
  double DistanceTo(const Vec3& p, int tri) const {
    const auto& t = tris_[tri];
    return std::sqrt(PointTriangleDistanceSq(p, t[0], t[1], t[2]));
  }

  // Whether p is inside the closed surface: the parity of a ray's crossings, by the majority of
  // three rays in unrelated directions (a ray through an edge or a vertex may count it twice).
  bool Inside(const Vec3& p) const {
    static const Vec3 kDirs[3] = {Vec3(0.5773, 0.5774, 0.5775).normalized(), Vec3(-0.8165, 0.4083, 0.4082).normalized(),
                                  Vec3(0.1237, -0.7071, 0.6962).normalized()};
    int odd = 0;
    for (const Vec3& dir : kDirs) odd += Crossings(p, dir) % 2;
    return odd >= 2;
  }

 private:
  // Triangles the ray p + t dir (t > 0) crosses.
  int Crossings(const Vec3& p, const Vec3& dir) const {
    if (nodes_.empty()) return 0;
    const Vec3 inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
    int count = 0;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      // Slab test of the ray against the node's box.
      const Vec3 t0 = (n.box.min - p).cwiseProduct(inv), t1 = (n.box.max - p).cwiseProduct(inv);
      const double tmin = t0.cwiseMin(t1).maxCoeff(), tmax = t0.cwiseMax(t1).minCoeff();
      if (tmax < std::max(tmin, 0.0)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) count += RayHits(p, dir, tris_[order_[i]]);
      } else if (top + 2 <= 128) {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
    return count;
  }
  // Moller-Trumbore: does the ray p + t dir (t > 0) cross the triangle?
  static int RayHits(const Vec3& p, const Vec3& dir, const std::array<Vec3, 3>& t) {
    const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
    const Vec3 q = dir.cross(e2);
    const double det = e1.dot(q);
    if (det == 0) return 0;
    const Vec3 s = p - t[0];
    const double u = s.dot(q) / det;
    if (u < 0 || u > 1) return 0;
    const Vec3 r = s.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0 || u + v > 1) return 0;
    return e2.dot(r) / det > 0 ? 1 : 0;
  }

  struct Node { Aabb box; int left = -1, right = -1, first = 0, count = 0; };
  static double BoxDistSq(const Aabb& b, const Vec3& p) {
    return (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0).squaredNorm();
  }
  int Build(int first, int last) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Aabb box, cbox;
    for (int i = first; i < last; ++i) {
      for (const auto& v : tris_[order_[i]]) box.Extend(v);
      cbox.Extend(centroid_[order_[i]]);
    }
    nodes_[id].box = box;
    if (last - first <= 4) {
      nodes_[id].first = first;
      nodes_[id].count = last - first;
      return id;
    }
    int axis;
    cbox.size().maxCoeff(&axis);
    const int mid = (first + last) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](int a, int b) { return centroid_[a][axis] < centroid_[b][axis] || (centroid_[a][axis] == centroid_[b][axis] && a < b); });
    const int l = Build(first, mid);
    const int r = Build(mid, last);
    nodes_[id].left = l;
    nodes_[id].right = r;
    return id;
  }
  std::vector<std::array<Vec3, 3>> tris_;
  std::vector<int> order_;
  std::vector<Vec3> centroid_;
  std::vector<Node> nodes_;
};

std::vector<std::array<Vec3, 3>> Soup(const TriangleMesh& m) {
  std::vector<std::array<Vec3, 3>> s;
  s.reserve(m.triangles.size());
  for (const auto& t : m.triangles) s.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]});
  return s;
}

using Intervals = std::vector<std::pair<double, double>>;

double Length(const Intervals& iv) {
  double s = 0;
  for (const auto& [a, b] : iv) s += b - a;
  return s;
}

Intervals Merge(Intervals iv) {
  std::sort(iv.begin(), iv.end());
  Intervals out;
  for (const auto& x : iv) {
    if (!out.empty() && x.first <= out.back().second) out.back().second = std::max(out.back().second, x.second);
    else out.push_back(x);
  }
  return out;
}

double IntersectionLength(const Intervals& a, const Intervals& b) {
  double s = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first), hi = std::min(a[i].second, b[j].second);
    if (hi > lo) s += hi - lo;
    if (a[i].second < b[j].second) ++i; else ++j;
  }
  return s;
}

struct Grid {
  double x0, y0, h;
  int nx, ny;
  double X(int i) const { return x0 + (i + 0.5 + kColumnJitter) * h; }
  double Y(int j) const { return y0 + (j + 0.5 + kColumnJitter * 0.618) * h; }
};

Grid MakeGrid(const Aabb& box, int resolution) {
  Grid g;
  const Vec3 size = box.size();
  g.h = std::max(size.x(), size.y()) / std::max(1, resolution);
  if (!(g.h > 0)) g.h = 1;
  g.nx = std::max(1, static_cast<int>(std::ceil(size.x() / g.h)));
  g.ny = std::max(1, static_cast<int>(std::ceil(size.y() / g.h)));
  g.x0 = box.min.x();
  g.y0 = box.min.y();
  return g;
}

// Inside intervals of a closed mesh along every column (winding number > 0).
std::vector<Intervals> MeshColumns(const TriangleMesh& m, const Grid& g) {
  std::vector<std::vector<std::pair<double, int>>> hits(static_cast<size_t>(g.nx) * g.ny);
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0) continue;
    const double xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
    const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::floor((xmin - g.x0) / g.h - 0.5 - kColumnJitter)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((xmax - g.x0) / g.h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((ymin - g.y0) / g.h - 0.5 - kColumnJitter)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((ymax - g.y0) / g.h)));
    for (int j = j0; j <= j1; ++j) {
      const double y = g.Y(j);
      for (int i = i0; i <= i1; ++i) {
        const double x = g.X(i);
        const double w0 = ((b.x() - x) * (c.y() - y) - (b.y() - y) * (c.x() - x)) / area2;
        const double w1 = ((c.x() - x) * (a.y() - y) - (c.y() - y) * (a.x() - x)) / area2;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
        hits[static_cast<size_t>(j) * g.nx + i].emplace_back(z, area2 > 0 ? -1 : +1);  // up-facing exits
      }
    }
  }
  std::vector<Intervals> cols(hits.size());
  for (size_t k = 0; k < hits.size(); ++k) {
    auto& h = hits[k];
    if (h.empty()) continue;
    std::sort(h.begin(), h.end());
    int wind = 0;
    double start = 0;
    for (const auto& [z, s] : h) {
      const int before = wind;
      wind += s;
      if (before <= 0 && wind > 0) start = z;
      if (before > 0 && wind <= 0) cols[k].emplace_back(start, z);
    }
  }
  return cols;
}

std::vector<Intervals> ConvexColumns(const std::vector<Convex>& hulls, const Grid& g) {
  std::vector<Intervals> cols(static_cast<size_t>(g.nx) * g.ny);
  for (const auto& c : hulls) {
    const int i0 = std::max(0, static_cast<int>(std::floor((c.box.min.x() - g.x0) / g.h - 1)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((c.box.max.x() - g.x0) / g.h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((c.box.min.y() - g.y0) / g.h - 1)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((c.box.max.y() - g.y0) / g.h)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        double lo, hi;
        c.Column(g.X(i), g.Y(j), &lo, &hi);
        if (hi > lo) cols[static_cast<size_t>(j) * g.nx + i].emplace_back(lo, hi);
      }
    }
  }
  for (auto& c : cols) if (c.size() > 1) c = Merge(std::move(c));
  return cols;
}

}  // namespace

namespace acd_internal {
double MaxDistanceToSurface(const std::vector<Eigen::Vector3d>& points, const TriangleMesh& mesh, int* argmax) {
  if (argmax) *argmax = -1;
  if (points.empty()) return 0;
  const TriangleBvh bvh(Soup(mesh));
  double m = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double dist = bvh.Distance(points[i], m);  // only whether it beats m matters
    if (dist > m) {
      m = dist;
      if (argmax) *argmax = static_cast<int>(i);
    }
  }
  return m;
}

DistanceBounds UnionToSurfaceDistance(const std::vector<TriangleMesh>& hulls_in, const std::vector<std::vector<int>>* facets,
                                      const TriangleMesh& surface, double tol, double floor, double stop_above,
                                      double rel_tol) {
  if (hulls_in.empty() || surface.triangles.empty()) return {};
  const TriangleBvh bvh(Soup(surface));
  // A closed surface bounds a solid: the distance is signed (negative inside), and the figure is
  // its positive part (the union strays from the object only outside it). The signed distance is
  // 1-Lipschitz as well, so seams where hulls meet inside the object are dismissed at once.
  const bool solid = AnalyzeTopology(surface).closed();
  // The hulls as plane sets, for "inside another hull" (only needed with several hulls).
  std::vector<Convex> others;
  if (hulls_in.size() > 1) {
    for (const auto& h : hulls_in) {
      Convex c;
      c.mesh = h;
      c.box = ComputeAabb(h);
      for (size_t f = 0; f < h.triangles.size(); ++f) {
        const Vec3 n = TriangleNormal(h, static_cast<int>(f));
        if (n.squaredNorm() == 0) continue;
        c.n.push_back(n);
        c.d.push_back(n.dot(h.vertices[h.triangles[f][0]]));
      }
      others.push_back(std::move(c));
    }
  }
  const double diag = std::max(1e-12, ComputeAabb(surface).diagonal());
  const double step = 1e-7 * diag, inside_tol = 1e-9 * diag;
  // A point of hull `self`'s facet (outward n) is covered, not on the union's boundary, when a
  // small step outwards is still inside another hull: returns that hull, or -1.
  auto cover = [&](const Vec3& p, const Vec3& n, size_t self) {
    const Vec3 q = p + step * n;
    for (size_t j = 0; j < others.size(); ++j) {
      if (j == self) continue;
      const Convex& c = others[j];
      if ((c.box.min.array() - step > q.array()).any() || (q.array() > c.box.max.array() + step).any()) continue;
      if (c.Outside(q) <= inside_tol) return static_cast<int>(j);
    }
    return -1;
  };
  // d: signed distance to the solid (exact beyond the search's `early`, else an upper bound);
  // in: the hull that covers the point, or -1; near: a surface triangle no farther than |d|.
  struct Tri { Vec3 v[3]; double d[3]; int in[3]; int near[3]; };
  double best = 0;
  auto threshold = [&] { return std::max(best * (1 + rel_tol) + tol, floor); };
  std::vector<Tri> stack;
  const int e[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (size_t k = 0; k < hulls_in.size(); ++k) {
    const TriangleMesh& h = hulls_in[k];
    std::vector<int> all;
    const std::vector<int>* list = facets ? &(*facets)[k] : nullptr;
    if (!list) {
      all.resize(h.triangles.size());
      std::iota(all.begin(), all.end(), 0);
      list = &all;
    }
    for (int f : *list) {
      const Vec3 n = TriangleNormal(h, f);
      if (n.squaredNorm() == 0) continue;
      // True distances bound the facet (Lipschitz); only uncovered points count towards best.
      auto measure = [&](Tri* t, int i) {
        // A point nearer than the pruning threshold cannot raise the result: the search may stop
        // at any triangle within it (the value is then an upper bound, still sound for pruning).
        // Half the threshold leaves the Lipschitz bound room to prune (edge / sqrt(3) <= the rest).
        const double early = 0.5 * threshold();
        t->d[i] = bvh.Distance(t->v[i], early, &t->near[i]);
        if (solid && t->d[i] > early && bvh.Inside(t->v[i])) t->d[i] = -t->d[i];
        t->in[i] = others.empty() ? -1 : cover(t->v[i], n, k);
        if (t->in[i] < 0 && t->d[i] > early) best = std::max(best, t->d[i]);  // exact above `early`
      };
      Tri t;
      for (int i = 0; i < 3; ++i) {
        t.v[i] = h.vertices[h.triangles[f][i]];
        measure(&t, i);
      }
      stack.push_back(t);
      while (!stack.empty()) {
        if (stop_above > 0 && best > stop_above) return {best, std::numeric_limits<double>::infinity()};
        const Tri c = stack.back();
        stack.pop_back();
        if (c.in[0] >= 0) {  // wholly inside one convex hull: covered
          const Convex& o = others[c.in[0]];
          if ((c.in[1] == c.in[0] || o.Outside(c.v[1] + step * n) <= inside_tol) &&
              (c.in[2] == c.in[0] || o.Outside(c.v[2] + step * n) <= inside_tol)) {
            continue;
          }
        }
        // Bounds on the distance over the triangle, all sound for its uncovered points:
        // Lipschitz from the vertices (the farthest point is within edge / sqrt(3) of a vertex,
        // and within `edge` of every vertex), and the distance to one surface triangle, which is
        // convex and so largest at a vertex.
        const double edge = std::sqrt(std::max({(c.v[0] - c.v[1]).squaredNorm(), (c.v[1] - c.v[2]).squaredNorm(),
                                                (c.v[2] - c.v[0]).squaredNorm()}));
        double upper = std::min(std::max({c.d[0], c.d[1], c.d[2]}) + edge / std::sqrt(3.0),
                                std::min({c.d[0], c.d[1], c.d[2]}) + edge);
        const double limit = threshold();
        for (int j = 0; j < 3 && upper > limit; ++j) {
          if (c.near[j] < 0 || (j > 0 && c.near[j] == c.near[0]) || (j > 1 && c.near[j] == c.near[1])) continue;
          double m = 0;
          for (int i = 0; i < 3 && m < upper; ++i) m = std::max(m, bvh.DistanceTo(c.v[i], c.near[j]));
          upper = std::min(upper, m);
        }
        if (upper <= limit) continue;
        if (edge < 1e-9 * diag) continue;  // below any resolution that matters
        Tri m;  // edge midpoints m01, m12, m20
        for (int i = 0; i < 3; ++i) {
          m.v[i] = 0.5 * (c.v[e[i][0]] + c.v[e[i][1]]);
          measure(&m, i);
        }
        auto sub = [&](int a, int b, int cc, bool am, bool bm, bool cm) {
          Tri s;
          const int idx[3] = {a, b, cc};
          const bool mid[3] = {am, bm, cm};
          for (int i = 0; i < 3; ++i) {
            const Tri& from = mid[i] ? m : c;
            s.v[i] = from.v[idx[i]];
            s.d[i] = from.d[idx[i]];
            s.in[i] = from.in[idx[i]];
            s.near[i] = from.near[idx[i]];
          }
          stack.push_back(s);
        };
        sub(0, 0, 2, false, true, true);   // v0, m01, m20
        sub(0, 1, 1, true, false, true);   // m01, v1, m12
        sub(2, 1, 2, true, true, false);   // m20, m12, v2
        sub(0, 1, 2, true, true, true);    // m01, m12, m20
      }
    }
  }
  return {best, threshold()};
}
}  // namespace acd_internal

double ConvexUnionVolume(const std::vector<TriangleMesh>& hulls_O, int resolution) {
  std::vector<Convex> hulls;
  Aabb box;
  for (const auto& h : hulls_O) {
    auto c = MakeConvex(h);
    if (!c) continue;
    box.Extend(c->box);
    hulls.push_back(std::move(*c));
  }
  if (hulls.empty()) return 0;
  const Grid g = MakeGrid(box, resolution);
  double s = 0;
  for (const auto& c : ConvexColumns(hulls, g)) s += Length(c);
  return s * g.h * g.h;
}

Expected<DecompositionScore> EvaluateDecomposition(const TriangleMesh& object_O, const std::vector<TriangleMesh>& hulls_O,
                                                   const EvaluateParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  if (object_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "evaluate: the object mesh is empty");
  if (hulls_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "evaluate: no parts given");
  if (params.grid_resolution < kMinEvaluateGrid || params.grid_resolution > kMaxEvaluateGrid)
    return MakeError(ErrorCode::kLimitExceeded, "evaluate: grid resolution " + std::to_string(params.grid_resolution) +
                                                    " is outside " + std::to_string(kMinEvaluateGrid) + ".." +
                                                    std::to_string(kMaxEvaluateGrid));
  if (params.surface_samples < 1 || params.surface_samples > kMaxEvaluateSamples)
    return MakeError(ErrorCode::kLimitExceeded, "evaluate: surface samples " + std::to_string(params.surface_samples) +
                                                    " is outside 1.." + std::to_string(kMaxEvaluateSamples));
  std::vector<Convex> hulls;
  for (size_t k = 0; k < hulls_O.size(); ++k) {
    auto c = MakeConvex(hulls_O[k]);
    if (!c) return MakeError(c.error().code, "evaluate: part " + std::to_string(k) + ": " + c.error().message);
    hulls.push_back(std::move(*c));
  }
  DecompositionScore sc;
  sc.parts = static_cast<int>(hulls.size());
  const Aabb obox = ComputeAabb(object_O);
  sc.diagonal = obox.diagonal();
  const double tol = 1e-9 * sc.diagonal;

  // Volumes on one column grid over everything.
  Aabb box = obox;
  for (const auto& c : hulls) box.Extend(c.box);
  const Grid g = MakeGrid(box, params.grid_resolution);
  sc.grid_cell = g.h;
  const auto ocols = MeshColumns(object_O, g);
  const auto ucols = ConvexColumns(hulls, g);
  double vo = 0, vu = 0, vi = 0;
  for (size_t k = 0; k < ocols.size(); ++k) {
    vo += Length(ocols[k]);
    vu += Length(ucols[k]);
    vi += IntersectionLength(ocols[k], ucols[k]);
  }
  const double cell = g.h * g.h;
  sc.object_volume = vo * cell;
  sc.union_volume = vu * cell;
  const double inter = vi * cell;
  if (sc.object_volume > 0) {
    sc.iou = inter / (sc.object_volume + sc.union_volume - inter);
    sc.excess_fraction = (sc.union_volume - inter) / sc.object_volume;
    sc.missing_fraction = (sc.object_volume - inter) / sc.object_volume;
  }

  // Hausdorff by sampling both surfaces.
  std::mt19937_64 rng(params.seed);
  const std::vector<Vec3> obj_pts = SampleSurface({&object_O}, params.surface_samples, rng);
  double obj_area = 0;
  for (size_t f = 0; f < object_O.triangles.size(); ++f) obj_area += TriangleArea(object_O, static_cast<int>(f));
  sc.sample_spacing = std::sqrt(obj_area / std::max(1, params.surface_samples));
  std::vector<const TriangleMesh*> hull_meshes;
  for (const auto& c : hulls) hull_meshes.push_back(&c.mesh);
  std::vector<Vec3> hull_normals;
  std::vector<Vec3> hull_pts = SampleSurface(hull_meshes, params.surface_samples, rng, &hull_normals);
  // A point on a hull's facet (outward normal n) is on the union's outer boundary unless a step
  // of `step` outwards is still inside some hull (another hull covers or touches the facet there).
  const double step = 1e-7 * sc.diagonal;
  auto covered = [&](const Vec3& p, const Vec3& n) {
    const Vec3 q = p + step * n;
    for (size_t k = 0; k < hulls.size(); ++k) {
      if ((hulls[k].box.min.array() - step > q.array()).any() || (q.array() > hulls[k].box.max.array() + step).any()) continue;
      if (hulls[k].Outside(q) <= tol) return true;
    }
    return false;
  };
  std::vector<Vec3> boundary;
  boundary.reserve(hull_pts.size());
  for (size_t i = 0; i < hull_pts.size(); ++i) if (!covered(hull_pts[i], hull_normals[i])) boundary.push_back(hull_pts[i]);
  const TriangleBvh object_bvh(Soup(object_O));
  for (const auto& p : boundary) sc.protrude = std::max(sc.protrude, object_bvh.Distance(p));

  std::vector<std::array<Vec3, 3>> hull_soup;
  for (const auto& c : hulls) for (const auto& t : Soup(c.mesh)) hull_soup.push_back(t);
  const TriangleBvh hull_bvh(std::move(hull_soup));
  for (const auto& p : obj_pts) {
    double dist = std::numeric_limits<double>::infinity();
    bool inside_any = false;
    for (size_t k = 0; k < hulls.size(); ++k) {
      const Convex& c = hulls[k];
      if ((c.box.min.array() - tol > p.array()).any() || (p.array() > c.box.max.array() + tol).any()) continue;
      // Depth below the nearest facet and the foot point on it.
      double depth = std::numeric_limits<double>::infinity();
      int arg = -1;
      for (size_t i = 0; i < c.n.size(); ++i) {
        const double s = c.d[i] - c.n[i].dot(p);
        if (s < depth) { depth = s; arg = static_cast<int>(i); }
      }
      if (depth < -tol) continue;  // outside this hull
      inside_any = true;
      const Vec3 foot = p + std::max(depth, 0.0) * c.n[arg];
      if (!covered(foot, c.n[arg])) dist = std::min(dist, std::max(depth, 0.0));
    }
    if (!inside_any) {
      dist = hull_bvh.Distance(p);  // outside every hull: the nearest hull point is on the union's boundary
    } else if (!std::isfinite(dist)) {
      // Every nearest foot is covered by another hull: try the feet on all facets of the hulls
      // holding p (exact when the nearest boundary point lies inside a facet), then the samples.
      for (size_t k = 0; k < hulls.size(); ++k) {
        const Convex& c = hulls[k];
        if (c.Outside(p) > tol) continue;
        for (size_t i = 0; i < c.n.size(); ++i) {
          const double s = std::max(0.0, c.d[i] - c.n[i].dot(p));
          if (s >= dist) continue;
          const Vec3 foot = p + s * c.n[i];
          if (c.Outside(foot) <= tol && !covered(foot, c.n[i])) dist = s;
        }
      }
      // From each nearest foot, step out of whichever hull covers it (to that hull's nearest
      // facet) until a boundary point is reached: another upper bound, tight along seams.
      for (size_t k = 0; k < hulls.size(); ++k) {
        if (hulls[k].Outside(p) > tol) continue;
        Vec3 x = p;
        int from = static_cast<int>(k);
        for (int step_i = 0; step_i < 16 && from >= 0; ++step_i) {
          const Convex& c = hulls[from];
          double depth = std::numeric_limits<double>::infinity();
          int arg = 0;
          for (size_t i = 0; i < c.n.size(); ++i) {
            const double sd = c.d[i] - c.n[i].dot(x);
            if (sd < depth) { depth = sd; arg = static_cast<int>(i); }
          }
          x += std::max(depth, 0.0) * c.n[arg];
          from = -1;
          const Vec3 probe = x + step * c.n[arg];
          for (size_t j = 0; j < hulls.size(); ++j) if (hulls[j].Outside(probe) <= tol) { from = static_cast<int>(j); break; }
          if (from < 0) dist = std::min(dist, (x - p).norm());
        }
      }
      // All are points of the boundary, so all bound the distance from above: keep the lowest.
      for (const auto& q : boundary) dist = std::min(dist, (q - p).norm());
    }
    if (std::isfinite(dist)) sc.missed = std::max(sc.missed, dist);
  }
  sc.hausdorff = std::max(sc.protrude, sc.missed);
  sc.hausdorff_pct = sc.diagonal > 0 ? 100.0 * sc.hausdorff / sc.diagonal : 0;
  sc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sc;
}

}  // namespace graspcheck
