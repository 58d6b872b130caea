#include "planner/collision_shape.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "planner/acd.h"
#include "planner/acd_evaluate.h"
#include "planner/acd_internal.h"

namespace graspcheck {
namespace {

// Column grid for the union volume of the pieces: 1/192 of the longest side keeps the
// added-volume figure within about 1 % on household objects in a few milliseconds.
constexpr int kUnionResolution = 192;
constexpr double kUnionVolumeTolRel = 0.01;
// Distances are measured exact within this fraction of the budget distance.
constexpr double kDistanceTolRel = 0.05;

// Keeps at most max_vertices of the hull's vertices: for growing sets of directions spread over
// the sphere (Fibonacci lattice), the extreme vertex along each; the hull of the chosen subset.
Expected<TriangleMesh> SimplifyHull(const TriangleMesh& hull, int max_vertices) {
  if (static_cast<int>(hull.vertices.size()) <= max_vertices) return hull;
  std::vector<Eigen::Vector3d> best_set;
  for (int dirs = max_vertices; dirs <= 16 * max_vertices; dirs += std::max(1, max_vertices / 4)) {
    std::vector<char> chosen(hull.vertices.size(), 0);
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < dirs; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / dirs;
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
      int arg = 0;
      double m = -std::numeric_limits<double>::infinity();
      for (size_t v = 0; v < hull.vertices.size(); ++v) {
        const double s = u.dot(hull.vertices[v]);
        if (s > m) { m = s; arg = static_cast<int>(v); }
      }
      chosen[arg] = 1;
    }
    std::vector<Eigen::Vector3d> set;
    for (size_t v = 0; v < hull.vertices.size(); ++v) if (chosen[v]) set.push_back(hull.vertices[v]);
    if (static_cast<int>(set.size()) > max_vertices) break;
    best_set = std::move(set);
  }
  if (best_set.size() < 4) return hull;
  auto simplified = acd_internal::QhullHull(best_set);
  if (!simplified) return hull;
  return simplified;
}

Status CheckParams(const CollisionShapeParams& p) {
  if (p.max_pieces < 1 || p.max_vertices_per_piece < 4) {
    return MakeError(ErrorCode::kInvalidArgument, "collision shape: max_pieces >= 1 and max_vertices_per_piece >= 4");
  }
  return Ok{};
}

// Fills the volumes and the fidelity figures, measured against the object mesh itself.
void Finish(CollisionShape* shape, const TriangleMesh& mesh_O, const FidelityBudget& budget, bool closed) {
  shape->pieces_volume = 0;
  std::vector<TriangleMesh> hulls;
  for (const auto& p : shape->pieces) {
    shape->pieces_volume += p.volume;
    hulls.push_back(p.hull_O);
  }
  const double diagonal = ComputeAabb(mesh_O).diagonal();
  shape->budget_hausdorff = budget.Hausdorff(diagonal);
  shape->budget_volume_ratio = closed ? budget.volume_ratio : 0.0;
  if (shape->mesh_volume > 0) {
    const double u = ConvexUnionVolume(hulls, kUnionResolution);
    shape->added_volume_fraction = (u - shape->mesh_volume) / shape->mesh_volume;
    shape->volume_ratio = closed ? u / shape->mesh_volume : 0.0;
  }
  // The upper bound: exact within kDistanceTolRel of the budget above half the budget, and
  // "at most half the budget" below.
  shape->hausdorff = acd_internal::UnionToSurfaceDistance(hulls, nullptr, mesh_O, kDistanceTolRel * shape->budget_hausdorff,
                                                          0.5 * shape->budget_hausdorff).upper;
  // The union volume is sampled on a grid (about 1 %): the ratio is judged with that margin.
  shape->budget_met = shape->hausdorff <= shape->budget_hausdorff &&
                      (!closed || shape->volume_ratio <= budget.volume_ratio * (1 + kUnionVolumeTolRel));
}

Status CheckBudget(const FidelityBudget& b) {
  if (!(b.hausdorff > 0) || !(b.hausdorff_rel >= 0) || !(b.volume_ratio >= 1) || b.max_hulls < 1) {
    return MakeError(ErrorCode::kInvalidArgument, "fidelity budget: hausdorff > 0, hausdorff_rel >= 0, volume_ratio >= 1, max_hulls >= 1");
  }
  return Ok{};
}

TriangleMesh Concatenate(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int off = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) m.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  return m;
}

}  // namespace

Expected<CollisionShape> MakeHullCollisionShape(const TriangleMesh& mesh_O, const CollisionShapeParams& params) {
  if (auto st = CheckParams(params); !st) return st.error();
  if (mesh_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "collision shape: the mesh is empty");
  auto hull = acd_internal::QhullHull(mesh_O.vertices);
  if (!hull) return hull.error();
  auto simple = SimplifyHull(*hull, params.max_vertices_per_piece);
  if (!simple) return simple.error();
  CollisionShape shape;
  ConvexPiece piece;
  piece.hull_O = std::move(*simple);
  piece.volume = MeshVolume(piece.hull_O);
  shape.pieces.push_back(std::move(piece));
  const MeshTopology topo = AnalyzeTopology(mesh_O);
  // An open mesh has no volume of its own: measure against its hull (added volume 0).
  shape.mesh_volume = topo.closed() ? MeshVolume(mesh_O) : shape.pieces[0].volume;
  shape.source = "hull";
  Finish(&shape, mesh_O, params.budget, topo.closed() && shape.mesh_volume > 0);
  return shape;
}

Expected<CollisionShape> MakeCollisionShape(const Decomposition& d, const CollisionShapeParams& params) {
  if (auto st = CheckParams(params); !st) return st.error();
  if (auto st = CheckBudget(params.budget); !st) return st.error();
  if (d.leaves.empty()) return MakeError(ErrorCode::kEmptyMesh, "collision shape: the decomposition has no components");
  struct Group { std::vector<Eigen::Vector3d> points; TriangleMesh hull; TriangleMesh mesh; double volume; int component; Aabb box; };
  std::vector<Group> groups;
  for (int l : d.leaves) {
    const AcdNode& n = d.nodes[l];
    Group g;
    g.hull = n.hull_O;
    g.points = n.hull_O.vertices;
    g.mesh = n.mesh_O;
    g.volume = MeshVolume(n.hull_O);
    g.component = l;
    g.box = ComputeAabb(n.hull_O);
    groups.push_back(std::move(g));
  }
  CollisionShape shape;
  const double hb = params.budget.Hausdorff(d.diagonal);
  const double max_volume = params.budget.volume_ratio * d.object_volume;
  auto hull_sum = [&] {
    double s = 0;
    for (const auto& g : groups) s += g.volume;
    return s;
  };
  // Merge within budget: neighbouring pieces (touching boxes) whose joint hull strays no farther
  // than the budget distance from their surfaces and keeps the hulls' total volume within the
  // budget; the pair that adds the least volume first. Pairs that failed stay failed (a merged
  // group only grows).
  if (params.merge_within_budget && groups.size() > 1) {
    const double touch = 1e-6 * d.diagonal;
    std::set<std::pair<int, int>> failed;  // by component ids
    for (;;) {
      double sum = hull_sum();
      struct Pair { size_t i, j; double added; };
      std::vector<Pair> pairs;
      for (size_t i = 0; i < groups.size(); ++i) {
        for (size_t j = i + 1; j < groups.size(); ++j) {
          const Aabb& a = groups[i].box;
          const Aabb& b = groups[j].box;
          if ((a.min.array() > b.max.array() + touch).any() || (b.min.array() > a.max.array() + touch).any()) continue;
          if (failed.count({groups[i].component, groups[j].component})) continue;
          pairs.push_back({i, j, 0.0});
        }
      }
      // Cheap first: the joint hull's volume.
      std::vector<std::pair<Pair, TriangleMesh>> viable;
      for (auto& p : pairs) {
        std::vector<Eigen::Vector3d> pts = groups[p.i].points;
        pts.insert(pts.end(), groups[p.j].points.begin(), groups[p.j].points.end());
        auto h = acd_internal::QhullHull(pts);
        if (!h) continue;
        p.added = MeshVolume(*h) - groups[p.i].volume - groups[p.j].volume;
        if (sum + p.added > max_volume) {
          failed.insert({groups[p.i].component, groups[p.j].component});
          continue;
        }
        viable.emplace_back(p, std::move(*h));
      }
      std::stable_sort(viable.begin(), viable.end(), [](const auto& x, const auto& y) { return x.first.added < y.first.added; });
      bool merged = false;
      for (auto& [p, h] : viable) {
        const TriangleMesh joint = Concatenate(groups[p.i].mesh, groups[p.j].mesh);
        const auto dist = acd_internal::UnionToSurfaceDistance({h}, nullptr, joint, kDistanceTolRel * hb, hb, hb);
        if (dist.upper > hb) {
          failed.insert({groups[p.i].component, groups[p.j].component});
          continue;
        }
        Group& g = groups[p.i];
        g.hull = std::move(h);
        g.points = g.hull.vertices;
        g.mesh = joint;
        g.volume = MeshVolume(g.hull);
        g.box = ComputeAabb(g.hull);
        // The merged group keeps the smaller component id; failures with it no longer hold.
        const int gone = groups[p.j].component;
        g.component = std::min(g.component, gone);
        for (auto it = failed.begin(); it != failed.end();) {
          if (it->first == g.component || it->second == g.component || it->first == gone || it->second == gone) it = failed.erase(it);
          else ++it;
        }
        groups.erase(groups.begin() + static_cast<long>(p.j));
        merged = true;
        break;
      }
      if (!merged) break;
    }
  }
  // Too many pieces all the same (the safety limit): merge the smallest with the partner whose
  // joint hull adds the least volume, and say so.
  if (static_cast<int>(groups.size()) > params.max_pieces) {
    shape.warnings.push_back(std::string(kHullCapWarning) + ": " + std::to_string(groups.size()) + " pieces merged down to " +
                             std::to_string(params.max_pieces) + " regardless of the fidelity budget");
  }
  while (static_cast<int>(groups.size()) > params.max_pieces) {
    size_t small = 0;
    for (size_t i = 1; i < groups.size(); ++i) if (groups[i].volume < groups[small].volume) small = i;
    size_t best = small;
    double best_added = std::numeric_limits<double>::infinity();
    TriangleMesh best_hull;
    for (size_t j = 0; j < groups.size(); ++j) {
      if (j == small) continue;
      std::vector<Eigen::Vector3d> pts = groups[small].points;
      pts.insert(pts.end(), groups[j].points.begin(), groups[j].points.end());
      auto h = acd_internal::QhullHull(pts);
      if (!h) continue;
      const double added = MeshVolume(*h) - groups[small].volume - groups[j].volume;
      if (added < best_added) { best_added = added; best = j; best_hull = std::move(*h); }
    }
    if (best == small) break;
    groups[best].hull = std::move(best_hull);
    groups[best].points = groups[best].hull.vertices;
    groups[best].volume = MeshVolume(groups[best].hull);
    groups.erase(groups.begin() + static_cast<long>(small));
  }
  for (auto& g : groups) {
    auto simple = SimplifyHull(g.hull, params.max_vertices_per_piece);
    if (!simple) return simple.error();
    ConvexPiece piece;
    piece.hull_O = std::move(*simple);
    piece.volume = MeshVolume(piece.hull_O);
    piece.component = g.component;
    shape.pieces.push_back(std::move(piece));
  }
  shape.mesh_volume = d.object_volume;
  shape.source = "acd";
  for (const auto& w : d.warnings) shape.warnings.push_back(w);
  Finish(&shape, d.nodes[0].mesh_O, params.budget, true);
  return shape;
}

Expected<CollisionShape> CollisionShapeFromHulls(const std::vector<TriangleMesh>& hulls_O, const TriangleMesh& mesh_O,
                                                 const std::string& source, const CollisionShapeParams& params) {
  if (auto st = CheckParams(params); !st) return st.error();
  if (hulls_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "collision shape: " + source + " holds no hulls");
  if (mesh_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "collision shape: the mesh is empty");
  CollisionShape shape;
  for (size_t k = 0; k < hulls_O.size(); ++k) {
    auto hull = acd_internal::QhullHull(hulls_O[k].vertices);
    if (!hull) return MakeError(hull.error().code, source + ": hull " + std::to_string(k) + ": " + hull.error().message);
    auto simple = SimplifyHull(*hull, params.max_vertices_per_piece);
    if (!simple) return simple.error();
    ConvexPiece piece;
    piece.hull_O = std::move(*simple);
    piece.volume = MeshVolume(piece.hull_O);
    piece.component = static_cast<int>(k);
    shape.pieces.push_back(std::move(piece));
  }
  if (static_cast<int>(shape.pieces.size()) > params.max_pieces) {
    shape.warnings.push_back(std::string(kHullCapWarning) + ": " + source + " holds " + std::to_string(shape.pieces.size()) +
                             " hulls, more than the limit of " + std::to_string(params.max_pieces) + " (kept)");
  }
  const MeshTopology topo = AnalyzeTopology(mesh_O);
  const double volume = topo.closed() ? MeshVolume(mesh_O) : 0.0;
  shape.mesh_volume = volume > 0 ? volume : 0.0;
  shape.source = source;
  Finish(&shape, mesh_O, params.budget, volume > 0);
  if (!shape.budget_met) shape.warnings.push_back(std::string(kBudgetNotMetWarning) + ": the hulls of " + source + " miss the fidelity budget");
  return shape;
}

std::string FidelityBudgetNote(const CollisionShape& shape) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "collision shape misses the fidelity budget: %zu hulls, H %.3g mm (budget %.3g mm), volume ratio %.3f (budget %.2f)",
                shape.pieces.size(), shape.hausdorff * 1e3, shape.budget_hausdorff * 1e3, shape.volume_ratio,
                shape.budget_volume_ratio);
  return buf;
}

TriangleMesh RepairForDecomposition(const TriangleMesh& mesh_O, std::vector<std::string>* notes) {
  // Faces on an edge with three or more faces go: what is left is a 2-manifold with holes.
  std::map<std::pair<int, int>, int> edge_faces;
  for (const auto& t : mesh_O.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  }
  TriangleMesh m;
  m.vertices = mesh_O.vertices;
  int dropped = 0;
  for (const auto& t : mesh_O.triangles) {
    bool bad = t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
    for (int k = 0; k < 3 && !bad; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (edge_faces[{std::min(a, b), std::max(a, b)}] > 2) bad = true;
    }
    if (bad) ++dropped;
    else m.triangles.push_back(t);
  }
  if (dropped > 0 && notes) notes->push_back("repair: dropped " + std::to_string(dropped) + " faces on non-manifold edges");
  // Boundary half-edges: a directed edge whose twin is absent. Walk them into loops.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::multimap<int, int> next;  // boundary loop runs opposite to the faces: b -> a for a face edge a -> b
  for (const auto& [e, c] : directed) {
    if (!directed.count({e.second, e.first})) next.emplace(e.second, e.first);
  }
  int loops = 0;
  while (!next.empty()) {
    std::vector<int> loop;
    auto it = next.begin();
    const int start = it->first;
    int v = start;
    bool closed = false;
    for (size_t guard = 0; guard <= mesh_O.vertices.size() + 1; ++guard) {
      auto n = next.find(v);
      if (n == next.end()) break;
      loop.push_back(v);
      const int w = n->second;
      next.erase(n);
      v = w;
      if (v == start) { closed = true; break; }
    }
    if (!closed || loop.size() < 3) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int u : loop) c += m.vertices[u];
    c /= static_cast<double>(loop.size());
    const int ci = static_cast<int>(m.vertices.size());
    m.vertices.push_back(c);
    for (size_t k = 0; k < loop.size(); ++k) m.triangles.emplace_back(loop[k], loop[(k + 1) % loop.size()], ci);
    ++loops;
  }
  if (loops > 0 && notes) notes->push_back("repair: capped " + std::to_string(loops) + " holes");
  return m;
}

Expected<CollisionShape> MakeSimulationShape(const TriangleMesh& mesh_O, const CollisionShapeParams& params) {
  if (auto st = CheckParams(params); !st) return st.error();
  if (auto st = CheckBudget(params.budget); !st) return st.error();
  if (mesh_O.empty()) return MakeError(ErrorCode::kEmptyMesh, "collision shape: the mesh is empty");
  FidelityBudget budget = params.budget;
  budget.max_hulls = std::min(budget.max_hulls, params.max_pieces);
  auto d = DecomposeWithinBudget(mesh_O, budget);
  std::vector<std::string> notes;
  if (!d && (d.error().code == ErrorCode::kOpenMesh || d.error().code == ErrorCode::kNonManifold)) {
    notes.push_back("the mesh cannot be decomposed as it is (" + d.error().message + ")");
    const TriangleMesh repaired = RepairForDecomposition(mesh_O, &notes);
    d = DecomposeWithinBudget(repaired, budget);
  }
  if (d) {
    auto shape = MakeCollisionShape(*d, params);
    if (!shape) return shape.error();
    if (!notes.empty()) {
      // Judged against the mesh that was given, not the repaired one.
      const MeshTopology topo = AnalyzeTopology(mesh_O);
      const double volume = topo.closed() ? MeshVolume(mesh_O) : 0.0;
      shape->mesh_volume = volume > 0 ? volume : shape->mesh_volume;
      Finish(&*shape, mesh_O, params.budget, volume > 0);
      for (const auto& n : notes) shape->warnings.push_back(n);
    }
    if (!shape->budget_met && shape->warnings.empty()) shape->warnings.push_back(std::string(kBudgetNotMetWarning));
    return shape;
  }
  auto hull = MakeHullCollisionShape(mesh_O, params);
  if (!hull) return hull.error();
  hull->warnings.push_back("decomposition-failed: " + d.error().message + "; simulating the convex hull of the whole mesh");
  for (const auto& n : notes) hull->warnings.push_back(n);
  if (!hull->budget_met) hull->warnings.push_back(std::string(kBudgetNotMetWarning));
  return hull;
}

}  // namespace graspcheck
