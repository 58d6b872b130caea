#include "planner/acd.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>

#include <Eigen/Eigenvalues>

#include "planner/acd_internal.h"

namespace graspcheck {
namespace {

using Clock = std::chrono::steady_clock;
using Vec3 = Eigen::Vector3d;

// Vertices closer than this fraction of the bbox diagonal to a cutting plane are on it: far
// above double rounding (1e-16) and far below any feature worth cutting.
constexpr double kPlaneEpsRel = 1e-10;
// A cut must leave at least this fraction of the component's volume on each side; thinner
// slices are numerical slivers, not parts.
constexpr double kMinSplitFraction = 1e-6;
// Concavity below this fraction of the diagonal is rounding, so lambda = 0 still terminates.
constexpr double kConvexTolRel = 1e-9;
// Bridge detection: a hull plane is part of the surface when the surface covers this share of it.
constexpr double kCoveredShare = 0.99;
// Notches whose concavity is within this fraction of the worst are cut candidates together.
constexpr double kNotchTie = 0.05;
// A face centroid this close to a hull plane (fraction of the pocket tolerance) lies on it.
constexpr double kOnHullRel = 1e-6;
// Two candidate planes are the same when their unit normals differ by less than this (squared).
constexpr double kSamePlaneNormal2 = 1e-18;
// Hull excursions are measured within this fraction (they rank leaves; the budget decision is
// made with the absolute tolerance).
constexpr double kExcursionRelTol = 0.05;
// A leaf whose hull adds at most this fraction of the object's volume is not split for volume.
constexpr double kConvexVolumeRel = 1e-6;
// A part thinner than this fraction of the object's diagonal (volume over cap area) is a sliver.
constexpr double kSliverThickness = 0.05;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

uint64_t EdgeKey(int a, int b) { return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b); }

// Directed half-edges sorted by (from, to): lookup of the face holding a directed edge.
struct HalfEdges {
  std::vector<std::pair<uint64_t, int>> entries;  // key, face*3 + corner
  explicit HalfEdges(const TriangleMesh& m) {
    entries.reserve(m.triangles.size() * 3);
    for (size_t f = 0; f < m.triangles.size(); ++f) {
      const auto& t = m.triangles[f];
      for (int k = 0; k < 3; ++k) entries.emplace_back(EdgeKey(t[k], t[(k + 1) % 3]), static_cast<int>(f * 3 + k));
    }
    std::sort(entries.begin(), entries.end());
  }
  // Face holding a->b, -1 when none, -2 when several.
  int Face(int a, int b) const {
    const uint64_t key = EdgeKey(a, b);
    auto it = std::lower_bound(entries.begin(), entries.end(), std::make_pair(key, -1));
    if (it == entries.end() || it->first != key) return -1;
    if (std::next(it) != entries.end() && std::next(it)->first == key) return -2;
    return it->second / 3;
  }
  // Closed, manifold and consistently oriented: each directed edge once, and its twin present.
  bool ClosedOriented() const {
    for (size_t i = 0; i < entries.size(); ++i) {
      if (i + 1 < entries.size() && entries[i].first == entries[i + 1].first) return false;
      const uint64_t k = entries[i].first;
      const uint64_t twin = (k << 32) | (k >> 32);
      auto it = std::lower_bound(entries.begin(), entries.end(), std::make_pair(twin, -1));
      if (it == entries.end() || it->first != twin) return false;
    }
    return true;
  }
};

Vec3 FaceNormal(const TriangleMesh& m, int f) { return TriangleNormal(m, f); }

// FindNotches with the unit face normals already computed.
std::vector<Notch> FindNotchesWithNormals(const TriangleMesh& mesh, const std::vector<Vec3>& normals, double angle_tol_deg);

int ThirdVertex(const Eigen::Vector3i& t, int a, int b) {
  for (int k = 0; k < 3; ++k) if (t[k] != a && t[k] != b) return t[k];
  return t[0];
}

double PointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection 5.1.5 (closest point by Voronoi regions).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

TriangleMesh Compact(const std::vector<Vec3>& vertices, const std::vector<Eigen::Vector3i>& triangles) {
  TriangleMesh out;
  std::vector<int> map(vertices.size(), -1);
  out.triangles.reserve(triangles.size());
  for (const auto& t : triangles) {
    Eigen::Vector3i r;
    for (int k = 0; k < 3; ++k) {
      int& m = map[t[k]];
      if (m < 0) {
        m = static_cast<int>(out.vertices.size());
        out.vertices.push_back(vertices[t[k]]);
      }
      r[k] = m;
    }
    out.triangles.push_back(r);
  }
  return out;
}

struct HullPlane {
  Vec3 n;
  double d;
  int tri;  // hull triangle
};

std::vector<HullPlane> HullPlanes(const TriangleMesh& hull) {
  std::vector<HullPlane> planes;
  planes.reserve(hull.triangles.size());
  for (size_t f = 0; f < hull.triangles.size(); ++f) {
    const Vec3 n = FaceNormal(hull, static_cast<int>(f));
    if (n.squaredNorm() == 0) continue;
    planes.push_back({n, n.dot(hull.vertices[hull.triangles[f][0]]), static_cast<int>(f)});
  }
  return planes;
}

// Everything the analysis of one component produces.
struct Analysis {
  TriangleMesh hull;
  double hull_volume = 0;
  std::vector<Notch> notches;  // with concavities
  double protrusion = 0;       // m, largest distance from a bridge sample to the surface
  Vec3 p_worst = Vec3::Zero();  // that bridge sample
  int pocket_faces = 0;
  int bridge_facets = 0;
  std::vector<int> bridges;    // hull triangles that are bridges
};

// Length of the shortest path along mesh edges from each vertex to any of the sources, m;
// infinity when none is reachable.
std::vector<double> PathToSources(const TriangleMesh& mesh, const std::vector<int>& sources) {
  const size_t nv = mesh.vertices.size();
  std::vector<std::vector<std::pair<int, double>>> adj(nv);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a < b) continue;  // each undirected edge once (closed mesh: both directions occur)
      const double w = (mesh.vertices[a] - mesh.vertices[b]).norm();
      adj[a].emplace_back(b, w);
      adj[b].emplace_back(a, w);
    }
  }
  std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int v : sources) {
    if (dist[v] == 0) continue;
    dist[v] = 0;
    queue.emplace(0.0, v);
  }
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > dist[v]) continue;
    for (const auto& [u, w] : adj[v]) {
      if (dv + w < dist[u]) {
        dist[u] = dv + w;
        queue.emplace(dist[u], u);
      }
    }
  }
  return dist;
}

Expected<Analysis> Analyze(const TriangleMesh& mesh, const AcdParams& params, double pocket_tol, double lambda) {
  Analysis an;
  std::vector<Vec3> normals(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) normals[f] = FaceNormal(mesh, static_cast<int>(f));
  an.notches = FindNotchesWithNormals(mesh, normals, params.notch_angle_deg);
  // A closed shell without a notch is convex (locally convex everywhere, and connected): it is
  // its own hull, with no pocket and no bridge, and needs no cut (concavity 0, FillNode). Both
  // the hull (qhull: ~30 s for a 1M-triangle sphere on a loaded machine) and the pocket and
  // bridge analysis below (quadratic in the hull's facets in the worst case) are skipped: issue 18.
  if (an.notches.empty() && AnalyzeTopology(mesh).components == 1) {
    an.hull = mesh;
    an.hull_volume = MeshVolume(mesh);
    return an;
  }
  auto hull = acd_internal::QhullHull(mesh.vertices);
  if (!hull) return hull.error();
  an.hull = std::move(*hull);
  an.hull_volume = MeshVolume(an.hull);
  const std::vector<HullPlane> planes = HullPlanes(an.hull);
  const double cos_tol = std::cos(params.pocket_angle_tol_deg * M_PI / 180.0);

  // Pockets: faces not on the hull (a vertex farther than pocket_tol from the hull boundary, or
  // the face turned away from the nearest hull plane by more than the angle tolerance).
  std::vector<double> vdist(mesh.vertices.size());
  // Only "vdist <= pocket_tol" is used, and depth below the hull is 1-Lipschitz: a vertex whose
  // face-neighbour is deeper than pocket_tol plus their distance is deeper than pocket_tol
  // without a scan (vdist then holds that lower bound); a scan stops once a plane is within.
  std::vector<char> done(mesh.vertices.size(), 0);
  size_t last_plane = 0;  // the plane that last put a vertex on the hull: neighbours share it
  auto scan = [&](int v) {
    const Vec3& p = mesh.vertices[v];
    double best = planes.empty() ? std::numeric_limits<double>::infinity() : planes[last_plane].d - planes[last_plane].n.dot(p);
    for (size_t h = 0; h < planes.size() && best > pocket_tol; ++h) {
      const double dist = planes[h].d - planes[h].n.dot(p);
      if (dist < best) {
        best = dist;
        if (best <= pocket_tol) last_plane = h;
      }
    }
    return std::max(0.0, best);
  };
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int v = t[k];
      if (done[v]) continue;
      double bound = -1;
      for (int j = 0; j < 3; ++j) {
        const int u = t[j];
        if (u != v && done[u]) bound = std::max(bound, vdist[u] - (mesh.vertices[u] - mesh.vertices[v]).norm());
      }
      vdist[v] = bound > pocket_tol ? bound : scan(v);
      done[v] = 1;
    }
  }
  std::vector<char> pocket(mesh.triangles.size(), 0);
  std::vector<int> face_plane(mesh.triangles.size(), -1);
  int last_h = -1;
  const double on_hull = kOnHullRel * pocket_tol;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    if (std::max({vdist[t[0]], vdist[t[1]], vdist[t[2]]}) > pocket_tol) { pocket[f] = 1; continue; }
    const Vec3 c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    const Vec3& n = normals[f];
    int best_h = -1;
    double best = std::numeric_limits<double>::infinity();
    auto visit = [&](size_t h) {
      if (planes[h].n.dot(n) < cos_tol) return;
      const double dist = planes[h].d - planes[h].n.dot(c);
      if (dist < best) { best = dist; best_h = static_cast<int>(h); }
    };
    // The previous face's plane first: a centroid on it (within kOnHullRel) ends the search;
    // any other plane that close is coplanar with it, in the same group.
    if (last_h >= 0) visit(last_h);
    if (!(best <= on_hull)) {
      for (size_t h = 0; h < planes.size(); ++h) visit(h);
    }
    if (best_h >= 0) last_h = best_h;
    if (best_h < 0 || best > pocket_tol) { pocket[f] = 1; continue; }
    face_plane[f] = best_h;
  }
  for (char p : pocket) an.pocket_faces += p;

  // Bridges: hull facets whose plane the surface does not cover. Coplanar hull facets form one
  // plane group; coverage is the area of on-hull faces assigned to the group over its area.
  std::vector<int> group(planes.size(), -1);
  std::vector<double> group_area, group_covered;
  {
    int next = 0;
    for (size_t h = 0; h < planes.size(); ++h) {
      if (group[h] >= 0) continue;
      group[h] = next;
      for (size_t g = h + 1; g < planes.size(); ++g) {
        if (group[g] < 0 && planes[g].n.dot(planes[h].n) > 1 - 1e-12 && std::abs(planes[g].d - planes[h].d) <= pocket_tol) {
          group[g] = next;
        }
      }
      ++next;
    }
    group_area.assign(next, 0.0);
    group_covered.assign(next, 0.0);
    for (const auto& h : planes) group_area[group[&h - planes.data()]] += TriangleArea(an.hull, h.tri);
    for (size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (face_plane[f] < 0) continue;
      const double cosang = normals[f].dot(planes[face_plane[f]].n);
      group_covered[group[face_plane[f]]] += TriangleArea(mesh, static_cast<int>(f)) * cosang;
    }
  }
  std::vector<int> bridges;  // hull triangle indices
  std::vector<const HullPlane*> bridge_planes;
  for (size_t h = 0; h < planes.size(); ++h) {
    const int g = group[h];
    if (group_covered[g] < kCoveredShare * group_area[g]) {
      bridges.push_back(planes[h].tri);
      bridge_planes.push_back(&planes[h]);
    }
  }
  an.bridge_facets = static_cast<int>(bridges.size());
  if (params.bridge_protrusion && !bridges.empty() && !an.notches.empty()) {
    std::vector<Vec3> samples;
    for (int f : bridges) {
      const auto& t = an.hull.triangles[f];
      const Vec3 &a = an.hull.vertices[t[0]], &b = an.hull.vertices[t[1]], &c = an.hull.vertices[t[2]];
      samples.push_back((a + b + c) / 3.0);
      samples.push_back(0.5 * (a + b));
      samples.push_back(0.5 * (b + c));
      samples.push_back(0.5 * (c + a));
    }
    int arg = -1;
    an.protrusion = acd_internal::MaxDistanceToSurface(samples, mesh, &arg);
    if (arg >= 0) an.p_worst = samples[arg];
  }

  an.bridges = bridges;

  // Shortest-path measure: path length over the surface (along mesh edges) from each vertex to
  // the nearest vertex of a bridge (the pockets' rims), by a multi-source Dijkstra.
  std::vector<double> path;
  if (params.measure == ConcavityMeasure::kShortestPath) {
    // Hull vertices are exact copies of mesh vertices: match them by coordinates.
    std::vector<std::pair<std::array<double, 3>, int>> by_position(mesh.vertices.size());
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      by_position[v] = {{mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()}, static_cast<int>(v)};
    }
    std::sort(by_position.begin(), by_position.end());
    std::vector<int> sources;
    for (int f : bridges) {
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = an.hull.vertices[an.hull.triangles[f][k]];
        const std::array<double, 3> key = {p.x(), p.y(), p.z()};
        auto it = std::lower_bound(by_position.begin(), by_position.end(), std::make_pair(key, -1));
        for (; it != by_position.end() && it->first == key; ++it) sources.push_back(it->second);
      }
    }
    path = PathToSources(mesh, sources);
  }
  // Concavity of each notch.
  size_t last_bridge = 0;
  for (auto& notch : an.notches) {
    if (!pocket[notch.face0] && !pocket[notch.face1]) { notch.concavity = 0; continue; }
    const Vec3& m = notch.p_OM_O;
    if (params.measure == ConcavityMeasure::kShortestPath) {
      const double c = 0.5 * (path[notch.v0] + path[notch.v1]);  // at the midpoint, interpolated
      notch.concavity = std::isfinite(c) ? c : 0.0;
    } else if (params.measure == ConcavityMeasure::kHullDepth) {
      Vec3 dir = normals[notch.face0] + normals[notch.face1];
      if (dir.squaredNorm() < 1e-24) { notch.concavity = 0; continue; }
      dir.normalize();
      double t_exit = std::numeric_limits<double>::infinity();
      for (const auto& h : planes) {
        const double nd = h.n.dot(dir);
        if (nd > 1e-12) t_exit = std::min(t_exit, (h.d - h.n.dot(m)) / nd);
      }
      notch.concavity = std::isfinite(t_exit) ? std::max(0.0, t_exit) : 0.0;
    } else {
      // Exact minimum over the bridges; the last winner is tried first so the plane-distance
      // bound prunes most of the others (neighbouring notches share their nearest bridge).
      auto bridge_distance = [&](const Vec3& p) {
        double best = std::numeric_limits<double>::infinity();
        auto visit = [&](size_t i) {
          const HullPlane& h = *bridge_planes[i];
          if (std::abs(h.d - h.n.dot(p)) >= best) return;  // plane distance bounds it
          const auto& t = an.hull.triangles[h.tri];
          const double dist = PointTriangleDistance(p, an.hull.vertices[t[0]], an.hull.vertices[t[1]], an.hull.vertices[t[2]]);
          if (dist < best) { best = dist; last_bridge = i; }
        };
        if (last_bridge < bridge_planes.size()) visit(last_bridge);
        for (size_t i = 0; i < bridge_planes.size(); ++i) visit(i);
        return std::isfinite(best) ? best : 0.0;
      };
      notch.concavity = bridge_distance(m);
      if (params.concavity_at_endpoints) {
        notch.concavity = std::max({notch.concavity, bridge_distance(mesh.vertices[notch.v0]), bridge_distance(mesh.vertices[notch.v1])});
      }
    }
  }
  return an;
}

// Cap area and below-side volume of a cut, without building the parts. The below part plus its
// cap (normal +n) is closed, so the cap area is minus the below faces' area vectors along n, and
// volumes measured from a point on the plane get nothing from the cap.
struct CutEstimate {
  double cap_area = 0;
  double below_volume = 0;
};

// Per-face terms of the area and volume sums about the mesh's first vertex o, so a face wholly on
// one side costs two additions: with a' = a - o, N = (b' - a') x (c' - a'), T = a' . (b' x c'),
// the volume term about q = p - o is T - q . N.
struct FaceTerms {
  Vec3 origin = Vec3::Zero();
  std::vector<Eigen::Vector4d> nt;  // (N, T) per face
  explicit FaceTerms(const TriangleMesh& m) {
    if (!m.vertices.empty()) origin = m.vertices[0];
    nt.resize(m.triangles.size());
    for (size_t f = 0; f < m.triangles.size(); ++f) {
      const auto& tri = m.triangles[f];
      const Vec3 a = m.vertices[tri[0]] - origin, b = m.vertices[tri[1]] - origin, c = m.vertices[tri[2]] - origin;
      const Vec3 n = (b - a).cross(c - a);
      nt[f] << n, a.dot(b.cross(c));
    }
  }
};

CutEstimate EstimateCut(const TriangleMesh& m, const FaceTerms& terms, const CutPlane& plane, const Vec3& p_on_plane, double eps) {
  CutEstimate est;
  Eigen::Vector4d whole = Eigen::Vector4d::Zero();  // sum of the terms of the faces wholly below
  const size_t nv = m.vertices.size();
  thread_local std::vector<double> s;
  s.resize(nv);
  for (size_t v = 0; v < nv; ++v) {
    double sv = plane.normal.dot(m.vertices[v]) - plane.offset;
    if (std::abs(sv) <= eps) sv = 0;
    s[v] = sv;
  }
  Vec3 area_vec = Vec3::Zero();
  double vol6 = 0;
  auto add_poly = [&](const Vec3* pts, int n) {
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3 a = pts[0] - p_on_plane, b = pts[i] - p_on_plane, c = pts[i + 1] - p_on_plane;
      const Vec3 cr = (b - a).cross(c - a);
      area_vec += cr;
      vol6 += a.dot(b.cross(c));
    }
  };
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const double s0 = s[t[0]], s1 = s[t[1]], s2 = s[t[2]];
    const double hi = std::max(s0, std::max(s1, s2)), lo = std::min(s0, std::min(s1, s2));
    if (lo >= 0 && hi > 0) continue;  // wholly above
    if (hi <= 0) {
      // Wholly below, or on the plane (then below's when it faces +n: the part's top face).
      if (lo < 0 || terms.nt[f].head<3>().dot(plane.normal) > 0) whole += terms.nt[f];
      continue;
    }
    Vec3 pts[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (s[a] <= 0) pts[n++] = m.vertices[a];
      if ((s[a] < 0 && s[b] > 0) || (s[a] > 0 && s[b] < 0)) {
        pts[n++] = m.vertices[a] + (m.vertices[b] - m.vertices[a]) * (s[a] / (s[a] - s[b]));
      }
    }
    add_poly(pts, n);
  }
  area_vec += whole.head<3>();
  vol6 += whole[3] - (p_on_plane - terms.origin).dot(whole.head<3>());
  est.cap_area = std::max(0.0, -0.5 * area_vec.dot(plane.normal));
  est.below_volume = vol6 / 6.0;
  return est;
}

// The family of cutting planes through a notch: planes containing the notch edge whose
// half-plane inside the material splits the inner dihedral into two convex angles. Angles are
// measured from the face0 direction d0 towards the material; both face extensions are included.
std::vector<CutPlane> NotchPlanes(const TriangleMesh& m, const Notch& notch, int count, const std::vector<Vec3>& directions = {},
                                  const Vec3* point = nullptr) {
  std::vector<CutPlane> planes;
  const Vec3 a = m.vertices[notch.v0], b = m.vertices[notch.v1];
  Vec3 t = b - a;
  if (t.squaredNorm() == 0) return planes;
  t.normalize();
  const Vec3 n0 = FaceNormal(m, notch.face0);
  auto perp = [&](int face) {
    const Vec3 c = m.vertices[ThirdVertex(m.triangles[face], notch.v0, notch.v1)] - a;
    Vec3 d = c - c.dot(t) * t;
    return d.squaredNorm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
  };
  const Vec3 d0 = perp(notch.face0), d1 = perp(notch.face1);
  if (d0.squaredNorm() == 0 || d1.squaredNorm() == 0) return planes;
  double theta = std::atan2(d1.dot(-n0), d1.dot(d0));
  if (theta < 0) theta += 2 * M_PI;
  if (theta <= M_PI) return planes;  // not reflex after all
  const double lo = theta - M_PI, hi = M_PI;
  count = std::max(count, 2);
  for (int k = 0; k < count; ++k) {
    const double alpha = lo + (hi - lo) * k / (count - 1);
    const Vec3 h = std::cos(alpha) * d0 - std::sin(alpha) * n0;
    Vec3 normal = t.cross(h);
    if (normal.squaredNorm() == 0) continue;
    normal.normalize();
    planes.push_back({normal, normal.dot(notch.p_OM_O)});
  }
  // Exact special members of the family, which the sampled angles only approach: the planes
  // through the edge normal to (the part of) each given direction perpendicular to the edge,
  // and the plane through the edge and a given point (the component's centroid: radial cuts).
  auto add_if_valid = [&](Vec3 normal) {
    normal -= normal.dot(t) * t;
    if (normal.squaredNorm() < 1e-12) return;
    normal.normalize();
    const Vec3 h = normal.cross(t);  // in the plane, perpendicular to the edge
    for (const Vec3& hh : {h, Vec3(-h)}) {
      double alpha = std::atan2(hh.dot(-n0), hh.dot(d0));
      if (alpha < 0) alpha += 2 * M_PI;
      if (alpha >= lo - 1e-12 && alpha <= hi + 1e-12) {
        planes.push_back({normal, normal.dot(notch.p_OM_O)});
        return;
      }
    }
  };
  for (const Vec3& dir : directions) add_if_valid(dir);
  if (point) add_if_valid(t.cross(*point - a));
  return planes;
}

// Mean and principal axes (eigenvectors of the covariance, ascending eigenvalue) of the vertices.
void PrincipalAxes(const TriangleMesh& mesh, Vec3* mean_out, std::vector<Vec3>* axes) {
  Vec3 mean = Vec3::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) cov += (v - mean) * (v - mean).transpose();
  *mean_out = mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  axes->clear();
  for (int k = 0; k < 3; ++k) axes->push_back(es.eigenvectors().col(k).normalized());
}

std::string Describe(const Notch& n) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "notch (%d,%d) at [%.6g, %.6g, %.6g]", n.v0, n.v1, n.p_OM_O.x(), n.p_OM_O.y(), n.p_OM_O.z());
  return buf;
}

double PocketTolerance(const AcdParams& params, double lambda, double diagonal) {
  if (params.pocket_distance_tol > 0) return params.pocket_distance_tol;
  // Auto: a tenth of the tolerance, so on-hull faces never hide concavity that matters, and at
  // least a micro-fraction of the size for exact (CAD) input.
  return std::max(0.1 * lambda, 1e-7 * diagonal);
}

void FillNode(AcdNode* node, Analysis&& an, int notches_kept) {
  node->hull_O = std::move(an.hull);
  node->hull_volume = an.hull_volume;
  node->notches = static_cast<int>(an.notches.size());
  node->pocket_faces = an.pocket_faces;
  node->bridge_facets = an.bridge_facets;
  node->bridges = std::move(an.bridges);
  std::vector<Notch>& ns = an.notches;
  // Highest concavity first; ties by vertex indices so the order never depends on sorting details.
  std::sort(ns.begin(), ns.end(), [](const Notch& x, const Notch& y) {
    if (x.concavity != y.concavity) return x.concavity > y.concavity;
    if (x.v0 != y.v0) return x.v0 < y.v0;
    return x.v1 < y.v1;
  });
  node->concavity = ns.empty() ? 0.0 : std::max(ns.front().concavity, an.protrusion);
  if (!ns.empty() && an.protrusion > ns.front().concavity) {
    // Concave by a protruding bridge more than by any notch: cut through the notches under it.
    const Vec3 p = an.p_worst;
    std::stable_sort(ns.begin(), ns.end(), [&](const Notch& x, const Notch& y) {
      return (x.p_OM_O - p).squaredNorm() < (y.p_OM_O - p).squaredNorm();
    });
    node->worst_notch = ns.front();
    ns.resize(std::min<size_t>(ns.size(), static_cast<size_t>(std::max(1, notches_kept))));
    node->top_notches = std::move(ns);
    return;
  }
  node->worst_notch = ns.empty() ? Notch{} : ns.front();
  ns.resize(std::min<size_t>(ns.size(), static_cast<size_t>(std::max(1, notches_kept))));
  node->top_notches = std::move(ns);
}

}  // namespace

const char* ConcavityMeasureName(ConcavityMeasure m) {
  switch (m) {
    case ConcavityMeasure::kBridgeDistance: return "bridge-distance";
    case ConcavityMeasure::kHullDepth: return "hull-depth";
    case ConcavityMeasure::kShortestPath: return "shortest-path";
  }
  return "unknown";
}

const char* CutFamilyName(CutFamily f) {
  switch (f) {
    case CutFamily::kNotch: return "notch";
    case CutFamily::kAxes: return "axes";
  }
  return "unknown";
}

const char* CutCriterionName(CutCriterion c) {
  switch (c) {
    case CutCriterion::kSmallestCut: return "smallest-cut";
    case CutCriterion::kBalanced: return "balanced";
    case CutCriterion::kLookahead: return "lookahead";
  }
  return "unknown";
}

double MeshVolume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0;
  const Vec3 o = mesh.vertices[0];  // a nearby origin keeps the sum well conditioned
  double v6 = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o, c = mesh.vertices[t[2]] - o;
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

std::vector<Notch> FindNotches(const TriangleMesh& mesh, double angle_tol_deg) {
  std::vector<Vec3> normals(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) normals[f] = FaceNormal(mesh, static_cast<int>(f));
  return FindNotchesWithNormals(mesh, normals, angle_tol_deg);
}

namespace {

std::vector<Notch> FindNotchesWithNormals(const TriangleMesh& mesh, const std::vector<Vec3>& normals, double angle_tol_deg) {
  std::vector<Notch> notches;
  const HalfEdges he(mesh);
  const double sin_tol = std::sin(angle_tol_deg * M_PI / 180.0);
  for (const auto& [key, fc] : he.entries) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (a > b) continue;  // each undirected edge once
    const int f0 = fc / 3;
    const int f1 = he.Face(b, a);
    if (f1 < 0) continue;
    const Vec3 t = mesh.vertices[b] - mesh.vertices[a];
    if (t.squaredNorm() == 0) continue;
    // Reflex when face1's far vertex rises above face0's plane by more than the angle tolerance.
    const Vec3 c = mesh.vertices[ThirdVertex(mesh.triangles[f1], a, b)] - mesh.vertices[a];
    const Vec3 perp = c - (c.dot(t) / t.squaredNorm()) * t;
    if (normals[f0].dot(c) > sin_tol * perp.norm() && perp.squaredNorm() > 0) {
      Notch n;
      n.v0 = a; n.v1 = b; n.face0 = f0; n.face1 = f1;
      n.p_OM_O = 0.5 * (mesh.vertices[a] + mesh.vertices[b]);
      notches.push_back(n);
    }
  }
  return notches;
}

}  // namespace

std::vector<TriangleMesh> ConnectedComponents(const TriangleMesh& mesh) {
  const size_t nf = mesh.triangles.size();
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  // Faces sharing an undirected edge are connected.
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(nf * 3);
  for (size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(EdgeKey(std::min(a, b), std::max(a, b)), static_cast<int>(f));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].first == edges[i - 1].first) {
      const int x = find(edges[i].second), y = find(edges[i - 1].second);
      if (x != y) parent[std::max(x, y)] = std::min(x, y);
    }
  }
  std::vector<int> comp_of_root(nf, -1);
  std::vector<std::vector<Eigen::Vector3i>> tris;
  for (size_t f = 0; f < nf; ++f) {
    const int r = find(static_cast<int>(f));
    if (comp_of_root[r] < 0) { comp_of_root[r] = static_cast<int>(tris.size()); tris.emplace_back(); }
    tris[comp_of_root[r]].push_back(mesh.triangles[f]);
  }
  std::vector<TriangleMesh> out;
  out.reserve(tris.size());
  for (const auto& t : tris) out.push_back(Compact(mesh.vertices, t));
  return out;
}

Expected<PlaneSplit> SplitByPlane(const TriangleMesh& m, const CutPlane& plane) {
  const double eps = kPlaneEpsRel * ComputeAabb(m).diagonal();
  const size_t nv = m.vertices.size();
  std::vector<double> s(nv);
  for (size_t v = 0; v < nv; ++v) {
    double sv = plane.normal.dot(m.vertices[v]) - plane.offset;
    if (std::abs(sv) <= eps) sv = 0;
    s[v] = sv;
  }
  std::vector<Vec3> verts = m.vertices;
  std::vector<char> on_plane(nv);
  for (size_t v = 0; v < nv; ++v) on_plane[v] = s[v] == 0;
  // Intersection points, one per crossed edge, shared by both triangles of the edge.
  std::unordered_map<uint64_t, int> cross_cache;
  auto cross_point = [&](int a, int b) {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const uint64_t key = EdgeKey(lo, hi);
    auto found = cross_cache.find(key);
    if (found != cross_cache.end()) return found->second;
    const Vec3 p = verts[lo] + (verts[hi] - verts[lo]) * (s[lo] / (s[lo] - s[hi]));
    const int id = static_cast<int>(verts.size());
    verts.push_back(p);
    on_plane.push_back(1);
    cross_cache.emplace(key, id);
    return id;
  };
  std::vector<Eigen::Vector3i> below, above;
  for (const auto& t : m.triangles) {
    const double s0 = s[t[0]], s1 = s[t[1]], s2 = s[t[2]];
    const bool any_pos = s0 > 0 || s1 > 0 || s2 > 0;
    const bool any_neg = s0 < 0 || s1 < 0 || s2 < 0;
    if (!any_pos && !any_neg) {
      const Vec3 n = (verts[t[1]] - verts[t[0]]).cross(verts[t[2]] - verts[t[0]]);
      (n.dot(plane.normal) > 0 ? below : above).push_back(t);
      continue;
    }
    if (!any_pos) { below.push_back(t); continue; }
    if (!any_neg) { above.push_back(t); continue; }
    int lo_poly[4], hi_poly[4];
    int nlo = 0, nhi = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (s[a] <= 0) lo_poly[nlo++] = a;
      if (s[a] >= 0) hi_poly[nhi++] = a;
      if ((s[a] < 0 && s[b] > 0) || (s[a] > 0 && s[b] < 0)) {
        const int x = cross_point(a, b);
        lo_poly[nlo++] = x;
        hi_poly[nhi++] = x;
      }
    }
    for (int i = 1; i + 1 < nlo; ++i) below.emplace_back(lo_poly[0], lo_poly[i], lo_poly[i + 1]);
    for (int i = 1; i + 1 < nhi; ++i) above.emplace_back(hi_poly[0], hi_poly[i], hi_poly[i + 1]);
  }
  if (below.empty() || above.empty()) return MakeError(ErrorCode::kInvalidArgument, "plane does not cut the mesh");

  // Boundary of the below side: half-edges without a twin. They must lie on the plane.
  std::vector<std::pair<int, int>> cap_edges;  // reversed boundary edges (the cap's edges)
  {
    std::vector<uint64_t> keys;
    keys.reserve(below.size() * 3);
    for (const auto& t : below) for (int k = 0; k < 3; ++k) keys.push_back(EdgeKey(t[k], t[(k + 1) % 3]));
    std::sort(keys.begin(), keys.end());
    for (const uint64_t k : keys) {
      const uint64_t twin = (k << 32) | (k >> 32);
      if (std::binary_search(keys.begin(), keys.end(), twin)) continue;
      const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
      if (!on_plane[a] || !on_plane[b]) return MakeError(ErrorCode::kInternal, "cut boundary leaves the plane (open input?)");
      cap_edges.emplace_back(b, a);
    }
  }
  if (cap_edges.size() < 3) return MakeError(ErrorCode::kInternal, "cut has no cross-section");
  // 2-D coordinates in a basis (e1, e2) with e1 x e2 = normal, so 2-D CCW means normal +n.
  Vec3 e1 = plane.normal.unitOrthogonal();
  Vec3 e2 = plane.normal.cross(e1);
  std::vector<int> local(verts.size(), -1), global;
  std::vector<Eigen::Vector2d> p2;
  std::vector<std::pair<int, int>> e2d;
  for (const auto& [a, b] : cap_edges) {
    for (int v : {a, b}) {
      if (local[v] < 0) {
        local[v] = static_cast<int>(global.size());
        global.push_back(v);
        p2.emplace_back(verts[v].dot(e1), verts[v].dot(e2));
      }
    }
    e2d.emplace_back(local[a], local[b]);
  }
  std::vector<Eigen::Vector3i> cap;
  if (!acd_internal::TriangulateCap(p2, e2d, &cap)) {
    return MakeError(ErrorCode::kInternal, "cap triangulation failed (degenerate cross-section)");
  }
  PlaneSplit out;
  for (const auto& t : cap) {
    const Eigen::Vector3i g(global[t[0]], global[t[1]], global[t[2]]);
    below.push_back(g);
    above.emplace_back(g[0], g[2], g[1]);
    out.cap_area += 0.5 * (verts[g[1]] - verts[g[0]]).cross(verts[g[2]] - verts[g[0]]).norm();
  }
  for (int side = 0; side < 2; ++side) {
    const TriangleMesh whole = Compact(verts, side == 0 ? below : above);
    for (auto& c : ConnectedComponents(whole)) {
      if (!HalfEdges(c).ClosedOriented()) return MakeError(ErrorCode::kInternal, "a cut part is not closed and manifold");
      if (!(MeshVolume(c) > 0)) return MakeError(ErrorCode::kInternal, "a cut part has no volume");
      (side == 0 ? out.below : out.above).push_back(std::move(c));
    }
  }
  return out;
}

Expected<Decomposition> BeginDecomposition(const TriangleMesh& mesh_O, const AcdParams& params) {
  const auto t0 = Clock::now();
  if (mesh_O.triangles.empty()) return MakeError(ErrorCode::kEmptyMesh, "decomposition: mesh has no triangles");
  for (const auto& v : mesh_O.vertices) {
    if (!v.allFinite()) return MakeError(ErrorCode::kNonFiniteValue, "decomposition: mesh has NaN or Inf coordinates");
  }
  if (!(params.lambda >= 0) || !(params.lambda_rel >= 0) || params.max_parts < 1 || params.planes_per_notch < 2) {
    return MakeError(ErrorCode::kInvalidArgument, "decomposition: lambda >= 0, lambda_rel >= 0, max_parts >= 1, planes_per_notch >= 2");
  }
  for (const auto& t : mesh_O.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= static_cast<int>(mesh_O.vertices.size())) {
        return MakeError(ErrorCode::kInvalidArgument, "decomposition: triangle index out of range");
      }
    }
  }
  const MeshTopology topo = AnalyzeTopology(mesh_O);
  if (topo.non_manifold_edges > 0) {
    return MakeError(ErrorCode::kNonManifold, "decomposition needs a 2-manifold: the mesh has " +
                                                  std::to_string(topo.non_manifold_edges) + " non-manifold edges");
  }
  if (topo.boundary_edges > 0) {
    return MakeError(ErrorCode::kOpenMesh, "decomposition needs a closed mesh: the mesh has " +
                                               std::to_string(topo.boundary_edges) + " boundary edges (holes)");
  }
  if (!topo.consistently_oriented || !HalfEdges(mesh_O).ClosedOriented()) {
    return MakeError(ErrorCode::kNonManifold, "decomposition needs consistently oriented faces (repeated or flipped faces)");
  }
  const double volume = MeshVolume(mesh_O);
  if (!(volume > 0)) {
    return MakeError(ErrorCode::kZeroVolume, volume < 0 ? "decomposition: mesh is inside out (negative volume)"
                                                        : "decomposition: mesh encloses no volume");
  }
  Decomposition d;
  d.params = params;
  d.diagonal = ComputeAabb(mesh_O).diagonal();
  d.lambda_used = std::max({params.lambda, params.lambda_rel * d.diagonal, kConvexTolRel * d.diagonal});
  d.object_volume = volume;
  if (topo.components > 1) d.warnings.push_back("the mesh has " + std::to_string(topo.components) + " separate shells");
  AcdNode root;
  root.mesh_O = mesh_O;
  root.volume = volume;
  auto an = Analyze(root.mesh_O, params, PocketTolerance(params, d.lambda_used, d.diagonal), d.lambda_used);
  if (!an) return an.error();
  FillNode(&root, std::move(*an), params.notches_tried);
  d.nodes.push_back(std::move(root));
  d.leaves = {0};
  d.converged = d.nodes[0].concavity <= d.lambda_used;
  d.seconds = Seconds(t0, Clock::now());
  return d;
}

namespace {
// SplitComponent, cutting any leaf more concave than split_lambda (the budget cuts leaves that
// are within the concavity tolerance but whose hulls stray or add too much volume).
Expected<std::vector<int>> SplitLeaf(Decomposition* d, int node_id, double split_lambda);
}  // namespace

Expected<std::vector<int>> SplitComponent(Decomposition* d, int node_id) { return SplitLeaf(d, node_id, d->lambda_used); }

namespace {
Expected<std::vector<int>> SplitLeaf(Decomposition* d, int node_id, double split_lambda) {
  const auto t0 = Clock::now();
  if (node_id < 0 || node_id >= static_cast<int>(d->nodes.size()) || !d->nodes[node_id].children.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "SplitComponent: not a leaf node");
  }
  std::vector<int> new_leaves;
  if (d->nodes[node_id].concavity <= split_lambda || d->nodes[node_id].final) return new_leaves;
  const AcdParams& params = d->params;
  const double pocket_tol = PocketTolerance(params, d->lambda_used, d->diagonal);
  AcdIteration it;
  it.node = node_id;
  const TriangleMesh& mesh = d->nodes[node_id].mesh_O;
  const double vol = d->nodes[node_id].volume;
  const double eps = kPlaneEpsRel * d->diagonal;
  std::optional<PlaneSplit> chosen;
  std::vector<std::optional<Analysis>> chosen_analysis;
  CutPlane chosen_plane;
  std::optional<PlaneSplit> fallback;  // the best cut that leaves a tiny part, if nothing better
  CutPlane fallback_plane;
  // Principal axes of the component's vertices: cuts across a part's main directions.
  std::vector<Vec3> axes, object_axes;
  Vec3 centroid = Vec3::Zero(), object_centroid = Vec3::Zero();
  PrincipalAxes(mesh, &centroid, &axes);
  const FaceTerms terms(mesh);
  if (params.family == CutFamily::kAxes) PrincipalAxes(d->nodes[0].mesh_O, &object_centroid, &object_axes);
  // Groups of notches to cut through, tried in order: first every notch whose concavity ties
  // with the worst (within kNotchTie: on a triangulated ring the worst "notch" is often a
  // diagonal, its ring edges tie with it), then each notch alone, then each with the
  // principal-axis planes as a last resort.
  const std::vector<Notch>& top = d->nodes[node_id].top_notches;
  std::vector<std::pair<std::vector<const Notch*>, bool>> groups;  // notches, with axis planes
  {
    std::vector<const Notch*> tied;
    for (const Notch& n : top) if (n.concavity >= (1 - kNotchTie) * top.front().concavity) tied.push_back(&n);
    groups.emplace_back(tied, params.principal_planes);
    for (const Notch& n : top) groups.push_back({{&n}, params.principal_planes});
    for (const Notch& n : top) groups.push_back({{&n}, true});
  }
  for (const auto& [group, with_axes] : groups) {
    if (chosen || fallback) break;
    // A notch within tolerance is still cut when the component is concave by its bridges.
    if (group.front()->concavity <= split_lambda && top.front().concavity > split_lambda) continue;
    struct Candidate { CutPlane plane; double score; double area; double below; int index; const Notch* notch; };
    std::vector<Candidate> cands;
    for (const Notch* np : group) {
      const Notch& notch = *np;
      std::vector<CutPlane> planes;
      if (params.family == CutFamily::kNotch) planes = NotchPlanes(mesh, notch, params.planes_per_notch, axes, &centroid);
      if (with_axes) for (const Vec3& a : axes) planes.push_back({a, a.dot(notch.p_OM_O)});
      if (params.family == CutFamily::kAxes) {
        // Planes through the notch built from the principal axes of the component and of the
        // whole object: normal to an axis, containing an axis and the edge, and containing the
        // axis line through the centroid (a meridian plane of a body of revolution).
        const Vec3 t = (mesh.vertices[notch.v1] - mesh.vertices[notch.v0]).normalized();
        for (const auto* set : {&axes, &object_axes}) {
          const Vec3& c = set == &axes ? centroid : object_centroid;
          for (const Vec3& a : *set) {
            for (Vec3 nrm : {a, Vec3(a.cross(t)), Vec3(a.cross(notch.p_OM_O - c))}) {
              if (nrm.squaredNorm() < 1e-12 * std::max(1.0, (notch.p_OM_O - c).squaredNorm())) continue;
              nrm.normalize();
              planes.push_back({nrm, nrm.dot(notch.p_OM_O)});
            }
            {  // and through the component's centroid: normal to the axis, and the meridian plane
              for (Vec3 nrm : {a, Vec3(a.cross(centroid - object_centroid))}) {
                if (nrm.squaredNorm() < 1e-12) continue;
                nrm.normalize();
                planes.push_back({nrm, nrm.dot(centroid)});
              }
            }
          }
        }
      }
      for (size_t k = 0; k < planes.size(); ++k) {
        // Tied notches on one ring give the same axis planes: estimate and cut each plane once.
        bool seen = false;
        for (const auto& c : cands) {
          if ((c.plane.normal - planes[k].normal).squaredNorm() < kSamePlaneNormal2 && std::abs(c.plane.offset - planes[k].offset) <= eps) {
            seen = true;
            break;
          }
        }
        if (seen) continue;
        const CutEstimate est = EstimateCut(mesh, terms, planes[k], notch.p_OM_O, eps);
        ++it.planes_evaluated;
        const double frac = est.below_volume / vol;
        const double minfrac = std::min(frac, 1 - frac);
        if (!(minfrac > kMinSplitFraction) || !(est.cap_area > 0)) continue;  // does not split
        double score = est.cap_area;
        if (params.criterion != CutCriterion::kSmallestCut) score = est.cap_area / std::sqrt(minfrac);
        cands.push_back({planes[k], score, est.cap_area, est.below_volume, static_cast<int>(k), np});
      }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) { return x.score < y.score; });
    double best_score = std::numeric_limits<double>::infinity();
    int looked = 0;
    std::vector<const Candidate*> slivers;  // predicted slivers, cut for real only as a fallback
    // Cuts a candidate for real and checks its parts; records why when it is invalid.
    auto cut = [&](const Candidate& c) -> std::optional<PlaneSplit> {
      auto split = SplitByPlane(mesh, c.plane);
      std::string why;
      if (!split) {
        why = split.error().message;
      } else {
        double sum = 0;
        for (const auto* side : {&split->below, &split->above}) for (const auto& p : *side) sum += MeshVolume(p);
        if (std::abs(sum - vol) > 1e-9 * vol) why = "parts' volumes do not add up";
        for (const auto* side : {&split->below, &split->above}) {
          for (const auto& p : *side) if (MeshVolume(p) <= 1e-12 * d->object_volume) why = "a part is a sliver";
        }
      }
      if (!why.empty()) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " plane %d (cap %.4g m^2): ", c.index, c.area);
        it.skipped.push_back(Describe(*c.notch) + buf + why);
        return std::nullopt;
      }
      return std::move(*split);
    };
    for (const auto& c : cands) {
      if (params.criterion == CutCriterion::kLookahead && looked >= params.lookahead_candidates) break;
      if (params.criterion != CutCriterion::kLookahead) {
        // A whole side below the sliver thresholds (from the estimate) makes every part on it a
        // sliver: skip the real cut unless nothing better turns up.
        const double side = std::min(c.below, vol - c.below);
        if (side < params.min_part_share * vol && side < kSliverThickness * d->diagonal * c.area) {
          slivers.push_back(&c);
          continue;
        }
      }
      auto split = cut(c);
      if (!split) continue;
      if (params.criterion != CutCriterion::kLookahead) {
        // A small part that is also thin against the cut (volume / cap area) is a sliver.
        bool sliver = false;
        for (const auto* side : {&split->below, &split->above}) {
          for (const auto& p : *side) {
            const double v = MeshVolume(p);
            if (v < params.min_part_share * vol && v < kSliverThickness * d->diagonal * split->cap_area) sliver = true;
          }
        }
        if (sliver) {
          if (!fallback) { fallback = std::move(*split); fallback_plane = c.plane; }
          continue;
        }
        chosen = std::move(*split);
        chosen_plane = c.plane;
        break;
      }
      // Lookahead: the parts' concavities summed (a cut that leaves one part as concave as
      // before scores worse than one that halves both); each extra piece costs one lambda.
      ++looked;
      std::vector<std::optional<Analysis>> ans;
      double worst = 0;
      int pieces = 0;
      for (const auto* side : {&split->below, &split->above}) {
        for (const auto& p : *side) {
          auto an = Analyze(p, params, pocket_tol, d->lambda_used);
          ++pieces;
          if (an) {
            double c = an->notches.empty() ? 0.0 : an->protrusion;
            for (const auto& n : an->notches) c = std::max(c, n.concavity);
            worst += c;
            ans.emplace_back(std::move(*an));
          } else {
            ans.emplace_back(std::nullopt);
          }
        }
      }
      const double score = worst + (pieces - 2) * d->lambda_used;
      if (score < best_score) {
        best_score = score;
        chosen = std::move(*split);
        chosen_plane = c.plane;
        chosen_analysis = std::move(ans);
      }
    }
    if (!chosen && !fallback) {
      for (const Candidate* c : slivers) {
        auto split = cut(*c);
        if (!split) continue;
        fallback = std::move(*split);
        fallback_plane = c->plane;
        break;
      }
    }
    if (chosen) break;
  }
  if (!chosen && fallback) {
    chosen = std::move(fallback);
    chosen_plane = fallback_plane;
  }
  if (!chosen) {
    d->nodes[node_id].final = true;
    it.skipped.push_back("no valid cut: component kept whole");
    it.seconds = Seconds(t0, Clock::now());
    d->iterations.push_back(std::move(it));
    return new_leaves;
  }
  const int iteration = static_cast<int>(d->iterations.size());
  const int depth = d->nodes[node_id].depth + 1;
  std::vector<AcdNode> children;
  for (auto* side : {&chosen->below, &chosen->above}) {
    for (auto& part : *side) {
      AcdNode child;
      child.mesh_O = std::move(part);
      child.volume = MeshVolume(child.mesh_O);
      child.depth = depth;
      child.parent = node_id;
      const size_t piece = children.size();
      Expected<Analysis> an = piece < chosen_analysis.size()
                                  ? (chosen_analysis[piece] ? Expected<Analysis>(std::move(*chosen_analysis[piece]))
                                                            : Expected<Analysis>(MakeError(ErrorCode::kZeroVolume, "part too flat for a hull")))
                                  : Analyze(child.mesh_O, params, pocket_tol, d->lambda_used);
      if (!an) {
        // A part too flat for a hull: keep it as its own (final) component with its mesh as hull.
        child.hull_O = child.mesh_O;
        child.hull_volume = child.volume;
        child.final = true;
        it.skipped.push_back("part " + std::to_string(children.size()) + ": " + an.error().message);
      } else {
        FillNode(&child, std::move(*an), params.notches_tried);
      }
      children.push_back(std::move(child));
    }
  }
  AcdNode& parent = d->nodes[node_id];
  parent.iteration = iteration;
  parent.cut = chosen_plane;
  parent.cut_area = chosen->cap_area;
  for (auto& c : children) {
    const int id = static_cast<int>(d->nodes.size());
    d->nodes[node_id].children.push_back(id);
    d->nodes.push_back(std::move(c));
    new_leaves.push_back(id);
  }
  d->leaves.erase(std::find(d->leaves.begin(), d->leaves.end(), node_id));
  d->leaves.insert(d->leaves.end(), new_leaves.begin(), new_leaves.end());
  std::sort(d->leaves.begin(), d->leaves.end());
  it.children = new_leaves;
  it.seconds = Seconds(t0, Clock::now());
  d->iterations.push_back(std::move(it));
  d->converged = true;
  for (int l : d->leaves) if (d->nodes[l].concavity > d->lambda_used) d->converged = false;
  return new_leaves;
}
}  // namespace

Expected<Decomposition> DecomposeConvex(const TriangleMesh& mesh_O, const AcdParams& params) {
  const auto t0 = Clock::now();
  auto begun = BeginDecomposition(mesh_O, params);
  if (!begun) return begun.error();
  Decomposition d = std::move(*begun);
  while (static_cast<int>(d.leaves.size()) < params.max_parts) {
    int worst = -1;
    for (int l : d.leaves) {
      const AcdNode& n = d.nodes[l];
      if (n.final || n.concavity <= d.lambda_used) continue;
      if (worst < 0 || n.concavity > d.nodes[worst].concavity) worst = l;
    }
    if (worst < 0) break;
    // Keep the part count within max_parts: undo a split that would exceed it.
    const size_t nodes_before = d.nodes.size();
    const auto leaves_before = d.leaves;
    auto r = SplitComponent(&d, worst);
    if (!r) return r.error();
    if (static_cast<int>(d.leaves.size()) > params.max_parts) {
      d.nodes.resize(nodes_before);
      d.nodes[worst].children.clear();
      d.nodes[worst].iteration = -1;
      d.nodes[worst].final = true;
      d.leaves = leaves_before;
      d.iterations.back().children.clear();
      d.iterations.back().skipped.push_back("split undone: it would exceed max_parts");
      break;
    }
  }
  d.converged = true;
  for (int l : d.leaves) if (d.nodes[l].concavity > d.lambda_used) d.converged = false;
  d.seconds = Seconds(t0, Clock::now());
  return d;
}

}  // namespace graspcheck

namespace graspcheck {
namespace {

// One decomposition driven by the budget, with the given cut settings.
Expected<Decomposition> BudgetRun(const TriangleMesh& mesh_O, const FidelityBudget& budget, AcdParams params) {
  const auto t0 = Clock::now();
  const double diagonal = ComputeAabb(mesh_O).diagonal();
  const double hb = budget.Hausdorff(diagonal);
  params.max_parts = budget.max_hulls;
  params.lambda = hb;  // concavity within the budget distance is not cut for its own sake
  params.lambda_rel = 0;
  auto begun = BeginDecomposition(mesh_O, params);
  if (!begun) return begun.error();
  Decomposition d = std::move(*begun);
  d.budget_hausdorff = hb;
  const double split_lambda = kConvexTolRel * d.diagonal;
  const double max_volume = budget.volume_ratio * d.object_volume;
  auto hull_sum = [&] {
    double s = 0;
    for (int l : d.leaves) s += d.nodes[l].hull_volume;
    return s;
  };
  const double pocket_tol = PocketTolerance(params, d.lambda_used, d.diagonal);
  // A leaf's excursion, measured once (only leaves within the concavity tolerance need it).
  auto excursion = [&](int l) {
    AcdNode& n = d.nodes[l];
    if (n.excursion < 0) {
      n.excursion = 0;
      if (!n.bridges.empty()) {
        const std::vector<std::vector<int>> facets = {n.bridges};
        n.excursion = acd_internal::UnionToSurfaceDistance({n.hull_O}, &facets, n.mesh_O, pocket_tol, hb, -1, kExcursionRelTol).upper;
      }
    }
    return n.excursion;
  };
  bool capped = false;
  for (;;) {
    int pick = -1;
    // First, as DecomposeConvex, the most concave leaf beyond the budget distance (its hull is
    // sure to stray: no need to measure it)...
    for (int l : d.leaves) {
      const AcdNode& n = d.nodes[l];
      if (!n.final && n.concavity > hb && (pick < 0 || n.concavity > d.nodes[pick].concavity)) pick = l;
    }
    // ...then the hull that strays farthest beyond it...
    if (pick < 0) {
      for (int l : d.leaves) {
        if (d.nodes[l].final || excursion(l) <= hb) continue;
        if (pick < 0 || d.nodes[l].excursion > d.nodes[pick].excursion) pick = l;
      }
    }
    // ...then, while the hulls hold too much volume, the one that adds the most.
    if (pick < 0 && hull_sum() > max_volume) {
      double most = kConvexVolumeRel * d.object_volume;
      for (int l : d.leaves) {
        const AcdNode& n = d.nodes[l];
        if (!n.final && n.hull_volume - n.volume > most) {
          most = n.hull_volume - n.volume;
          pick = l;
        }
      }
    }
    if (pick < 0) break;
    if (static_cast<int>(d.leaves.size()) >= budget.max_hulls) {
      capped = true;
      break;
    }
    const size_t nodes_before = d.nodes.size();
    const auto leaves_before = d.leaves;
    auto r = SplitLeaf(&d, pick, split_lambda);
    if (!r) return r.error();
    if (r->empty()) {
      d.nodes[pick].final = true;  // nothing left to cut through: kept, and reported below
      continue;
    }
    if (static_cast<int>(d.leaves.size()) > budget.max_hulls) {
      d.nodes.resize(nodes_before);
      d.nodes[pick].children.clear();
      d.nodes[pick].iteration = -1;
      d.leaves = leaves_before;
      d.iterations.back().children.clear();
      d.iterations.back().skipped.push_back("split undone: it would exceed max_hulls");
      capped = true;
      break;
    }
  }
  d.hull_volume_sum = hull_sum();
  d.max_excursion = 0;
  for (int l : d.leaves) d.max_excursion = std::max(d.max_excursion, excursion(l));
  d.budget_met = d.max_excursion <= hb && d.hull_volume_sum <= max_volume;
  d.converged = d.budget_met;
  char buf[200];
  if (capped) {
    std::snprintf(buf, sizeof buf, "%s: %d hulls reached before the budget was met (excursion %.3g mm, budget %.3g mm; "
                  "hull volume %.3f x the mesh, budget %.2f)", kHullCapWarning, budget.max_hulls, d.max_excursion * 1e3, hb * 1e3,
                  d.hull_volume_sum / d.object_volume, budget.volume_ratio);
    d.warnings.push_back(buf);
  } else if (!d.budget_met) {
    std::snprintf(buf, sizeof buf, "%s: no valid cut brings every hull within the budget (excursion %.3g mm, budget %.3g mm; "
                  "hull volume %.3f x the mesh, budget %.2f)", kBudgetNotMetWarning, d.max_excursion * 1e3, hb * 1e3,
                  d.hull_volume_sum / d.object_volume, budget.volume_ratio);
    d.warnings.push_back(buf);
  }
  d.seconds = Seconds(t0, Clock::now());
  return d;
}

// How far a decomposition is from its budget: <= 1 when met.
double BudgetExcess(const Decomposition& d, const FidelityBudget& budget) {
  return std::max(d.max_excursion / d.budget_hausdorff, d.hull_volume_sum / (budget.volume_ratio * d.object_volume));
}

}  // namespace

Expected<Decomposition> DecomposeWithinBudget(const TriangleMesh& mesh_O, const FidelityBudget& budget) {
  if (!(budget.hausdorff > 0) || !(budget.hausdorff_rel >= 0) || !(budget.volume_ratio >= 1) || budget.max_hulls < 1) {
    return MakeError(ErrorCode::kInvalidArgument, "fidelity budget: hausdorff > 0, hausdorff_rel >= 0, volume_ratio >= 1, max_hulls >= 1");
  }
  const auto t0 = Clock::now();
  // The seed's cut (planes through the notch, smallest cap) first: cheap, and few parts on most shapes.
  AcdParams notch;
  auto a = BudgetRun(mesh_O, budget, notch);
  if (!a) return a.error();
  a->strategy = "notch";
  if (a->budget_met) return a;
  // Escalate: planes from the principal axes, chosen by lookahead (staves and bands of a shell).
  AcdParams axes;
  axes.family = CutFamily::kAxes;
  axes.criterion = CutCriterion::kLookahead;
  axes.lookahead_candidates = 16;
  auto b = BudgetRun(mesh_O, budget, axes);
  if (b) {
    b->strategy = "axes-lookahead";
    const bool take_b = b->budget_met ? (!a->budget_met || b->leaves.size() < a->leaves.size())
                                      : (!a->budget_met && BudgetExcess(*b, budget) < BudgetExcess(*a, budget));
    if (take_b) {
      b->seconds = Seconds(t0, Clock::now());
      return b;
    }
  }
  a->seconds = Seconds(t0, Clock::now());
  return a;
}

}  // namespace graspcheck
