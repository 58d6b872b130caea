#include "planner/decomposition_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "planner/file_io.h"
#include "planner/mesh_io.h"
#include "planner/version.h"

namespace graspcheck {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// What WriteDecomposition puts first in every part file.
constexpr const char* kPartComment = "# graspcheck decomposition component";

}  // namespace

std::string ComponentObjName(int k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "component_%03d.obj", k);
  return buf;
}

std::string ComponentHullObjName(int k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "component_%03d_hull.obj", k);
  return buf;
}

bool IsDecompositionPart(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  return in && std::getline(in, line) && line.rfind(kPartComment, 0) == 0;
}

Expected<std::vector<TriangleMesh>> ReadHullsObj(const std::string& path, double scale) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<Eigen::Vector3i>> groups(1);
  bool named = false;
  std::istringstream in(*text);
  std::string line;
  int line_no = 0;
  auto parse_error = [&](const std::string& why) {
    return MakeError(ErrorCode::kUnreadableFormat, path + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return parse_error("bad vertex");
      vertices.emplace_back(scale * x, scale * y, scale * z);
    } else if (tag == "o" || tag == "g") {
      // A new hull starts at each object or group that holds faces.
      if (!groups.back().empty()) groups.emplace_back();
      named = true;
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const long v = std::strtol(tok.c_str(), nullptr, 10);  // "a", "a/b", "a//c", "a/b/c"
        const long n = static_cast<long>(vertices.size());
        const long i = v > 0 ? v - 1 : n + v;  // negative: relative to the last vertex
        if (v == 0 || i < 0 || i >= n) return parse_error("face index out of range");
        idx.push_back(static_cast<int>(i));
      }
      if (idx.size() < 3) return parse_error("a face needs three vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k) groups.back().emplace_back(idx[0], idx[k], idx[k + 1]);
    }
  }
  std::vector<TriangleMesh> hulls;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    TriangleMesh m;
    std::map<int, int> remap;
    for (const auto& t : g) {
      Eigen::Vector3i r;
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = remap.emplace(t[k], static_cast<int>(m.vertices.size()));
        if (fresh) m.vertices.push_back(vertices[t[k]]);
        r[k] = it->second;
      }
      m.triangles.push_back(r);
    }
    if (named) {
      hulls.push_back(std::move(m));
    } else {
      for (auto& c : ConnectedComponents(m)) hulls.push_back(std::move(c));
    }
  }
  if (hulls.empty()) return MakeError(ErrorCode::kEmptyMesh, path + ": no faces");
  return hulls;
}

nlohmann::json DecompositionToJson(const Decomposition& d) {
  using nlohmann::json;
  json j;
  j["format"] = "graspcheck-decomposition-1";
  const AcdParams& p = d.params;
  j["parameters"] = {{"lambda", p.lambda},
                     {"lambda_rel", p.lambda_rel},
                     {"lambda_used", d.lambda_used},
                     {"max_parts", p.max_parts},
                     {"planes_per_notch", p.planes_per_notch},
                     {"notches_tried", p.notches_tried},
                     {"notch_angle_deg", p.notch_angle_deg},
                     {"pocket_distance_tol", p.pocket_distance_tol},
                     {"pocket_angle_tol_deg", p.pocket_angle_tol_deg},
                     {"concavity_measure", ConcavityMeasureName(p.measure)},
                     {"cut_criterion", CutCriterionName(p.criterion)},
                     {"cut_family", CutFamilyName(p.family)},
                     {"lookahead_candidates", p.lookahead_candidates},
                     {"min_part_share", p.min_part_share},
                     {"principal_planes", p.principal_planes},
                     {"concavity_at_endpoints", p.concavity_at_endpoints},
                     {"bridge_protrusion", p.bridge_protrusion}};
  j["object_volume"] = d.object_volume;
  j["diagonal"] = d.diagonal;
  j["seconds"] = d.seconds;
  j["converged"] = d.converged;
  j["warnings"] = d.warnings;
  std::map<int, int> leaf_index;
  for (size_t k = 0; k < d.leaves.size(); ++k) leaf_index[d.leaves[k]] = static_cast<int>(k);
  json nodes = json::array();
  for (size_t i = 0; i < d.nodes.size(); ++i) {
    const AcdNode& n = d.nodes[i];
    json jn = {{"id", i},
               {"parent", n.parent},
               {"children", n.children},
               {"depth", n.depth},
               {"volume", n.volume},
               {"hull_volume", n.hull_volume},
               {"concavity", n.concavity},
               {"triangles", n.mesh_O.triangles.size()},
               {"hull_vertices", n.hull_O.vertices.size()},
               {"notches", n.notches},
               {"pocket_faces", n.pocket_faces},
               {"bridge_facets", n.bridge_facets},
               {"final", n.final}};
    if (n.concavity > 0) jn["worst_notch"] = {{"midpoint", Vec(n.worst_notch.p_OM_O)}, {"concavity", n.worst_notch.concavity}};
    if (!n.children.empty()) {
      jn["split"] = {{"iteration", n.iteration}, {"plane_normal", Vec(n.cut.normal)}, {"plane_offset", n.cut.offset},
                     {"cut_area", n.cut_area}};
    }
    auto it = leaf_index.find(static_cast<int>(i));
    if (it != leaf_index.end()) {
      jn["component"] = it->second;
      jn["mesh"] = ComponentObjName(it->second);
      jn["hull"] = ComponentHullObjName(it->second);
    }
    nodes.push_back(std::move(jn));
  }
  j["nodes"] = std::move(nodes);
  j["leaves"] = d.leaves;
  json its = json::array();
  for (const auto& it : d.iterations) {
    its.push_back({{"node", it.node}, {"children", it.children}, {"seconds", it.seconds},
                   {"planes_evaluated", it.planes_evaluated}, {"skipped", it.skipped}});
  }
  j["iterations"] = std::move(its);
  double sum = 0;
  for (int l : d.leaves) sum += d.nodes[l].volume;
  j["components_volume"] = sum;
  return j;
}

Status WriteDecomposition(const Decomposition& d, const std::string& dir, const std::string& source,
                          const std::string& mesh_hash) {
  if (auto st = MakeDirectories(dir); !st) return st;
  for (size_t k = 0; k < d.leaves.size(); ++k) {
    const AcdNode& n = d.nodes[d.leaves[k]];
    const std::string note = "graspcheck decomposition component " + std::to_string(k) + " (node " +
                             std::to_string(d.leaves[k]) + ")";
    if (auto st = SaveMeshObj(n.mesh_O, dir + "/" + ComponentObjName(static_cast<int>(k)), note); !st) return st;
    if (auto st = SaveMeshObj(n.hull_O, dir + "/" + ComponentHullObjName(static_cast<int>(k)), note + ", convex hull"); !st) {
      return st;
    }
  }
  nlohmann::json j = DecompositionToJson(d);
  j["source"] = source;
  j["mesh_hash"] = mesh_hash;
  j["version"] = Version();
  return WriteFileAtomic(dir + "/decomposition.json", j.dump(2) + "\n");
}

}  // namespace graspcheck
