// Mesh loading through assimp, then welding, face clean-up and orientation repair.
#include "planner/mesh_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <numeric>
#include <unordered_map>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "planner/file_io.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "planner/mesh_header.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

// Objects bigger than this across were almost certainly modelled in millimetres.
constexpr double kMillimetreWarningSize = 2.0;  // m
// A triangle whose doubled area is below this fraction of its longest edge squared has
// all three vertices on a line to within rounding: it carries no area or volume.
constexpr double kDegenerateRelativeArea = 1e-14;
// Welding by grid cells: coordinates / tolerance must stay well inside int64.
constexpr double kMaxGridCoordinate = 1e15;

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string Format(const char* fmt, double a) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// Collects every triangle of every mesh instance, with the node transforms applied.
void FlattenNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh* out,
                 size_t* skipped_faces) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes[node->mMeshes[i]];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = X * m->mVertices[v];
      out->vertices.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines carry no surface
        ++*skipped_faces;
        continue;
      }
      out->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) FlattenNode(scene, node->mChildren[c], X, out, skipped_faces);
}

// Merges vertices closer than `tol`; returns the old->new index map. Deterministic: the first
// vertex (in index order) of a cluster is its representative.
std::vector<int> WeldVertices(const std::vector<Eigen::Vector3d>& vertices, double tol,
                              std::vector<Eigen::Vector3d>* welded) {
  std::vector<int> remap(vertices.size(), -1);
  welded->clear();
  double max_abs = 0;
  for (const auto& v : vertices) max_abs = std::max(max_abs, v.cwiseAbs().maxCoeff());
  const bool use_grid = tol > 0 && max_abs / tol < kMaxGridCoordinate;
  if (!use_grid) {
    // Exact positions only.
    std::map<std::array<double, 3>, int> seen;
    for (size_t i = 0; i < vertices.size(); ++i) {
      const std::array<double, 3> key{vertices[i].x(), vertices[i].y(), vertices[i].z()};
      auto [it, inserted] = seen.emplace(key, static_cast<int>(welded->size()));
      if (inserted) welded->push_back(vertices[i]);
      remap[i] = it->second;
    }
    return remap;
  }
  struct CellHash {
    size_t operator()(const std::array<int64_t, 3>& c) const {
      uint64_t h = 1469598103934665603ull;
      for (int64_t x : c) { h ^= static_cast<uint64_t>(x); h *= 1099511628211ull; }
      return static_cast<size_t>(h);
    }
  };
  // Cells twice the tolerance wide: a tolerance ball touches at most 2 x 2 x 2 of them. Each
  // cell holds a linked list (head here, links in `next`) of representatives.
  const double cell = 2 * tol;
  std::unordered_map<std::array<int64_t, 3>, int, CellHash> head;
  head.reserve(vertices.size());
  std::vector<int> next;
  next.reserve(vertices.size());
  const double tol2 = tol * tol;
  auto index = [cell](double x) { return static_cast<int64_t>(std::floor(x / cell)); };
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d& p = vertices[i];
    int found = -1;
    const int64_t x0 = index(p.x() - tol), x1 = index(p.x() + tol);
    const int64_t y0 = index(p.y() - tol), y1 = index(p.y() + tol);
    const int64_t z0 = index(p.z() - tol), z1 = index(p.z() + tol);
    // Lowest representative index within tolerance, for determinism.
    for (int64_t cx = x0; cx <= x1; ++cx)
      for (int64_t cy = y0; cy <= y1; ++cy)
        for (int64_t cz = z0; cz <= z1; ++cz) {
          auto it = head.find({cx, cy, cz});
          if (it == head.end()) continue;
          for (int r = it->second; r >= 0; r = next[r]) {
            if (((*welded)[r] - p).squaredNorm() <= tol2 && (found < 0 || r < found)) found = r;
          }
        }
    if (found < 0) {
      found = static_cast<int>(welded->size());
      welded->push_back(p);
      auto [it, inserted] = head.try_emplace({index(p.x()), index(p.y()), index(p.z())}, found);
      next.push_back(inserted ? -1 : it->second);
      if (!inserted) it->second = found;
    }
    remap[i] = found;
  }
  return remap;
}

bool IsDegenerate(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  const Eigen::Vector3d& b = mesh.vertices[t[1]];
  const Eigen::Vector3d& c = mesh.vertices[t[2]];
  const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= kDegenerateRelativeArea * longest2;
}

// Signed volume about the vertex-box centre (any point gives the same value on a closed mesh;
// the centre keeps rounding small).
double SignedVolume(const TriangleMesh& mesh, const std::vector<int>* faces = nullptr) {
  const Eigen::Vector3d o = ComputeAabb(mesh).center();
  double six_v = 0;
  auto add = [&](const Eigen::Vector3i& t) {
    six_v += (mesh.vertices[t[0]] - o).dot((mesh.vertices[t[1]] - o).cross(mesh.vertices[t[2]] - o));
  };
  if (faces) for (int f : *faces) add(mesh.triangles[f]);
  else for (const auto& t : mesh.triangles) add(t);
  return six_v / 6.0;
}

// One directed use of an undirected edge (lo, hi) by a face.
struct EdgeUse {
  int lo, hi, face;
  bool forward;  // the face traverses lo -> hi
};

// Makes orientation consistent across manifold edges, component by component (BFS). Each
// component keeps the orientation most of its faces already had. Returns the flip count and
// the components' faces.
size_t FixOrientation(TriangleMesh* mesh, std::vector<std::vector<int>>* parts) {
  const int nf = static_cast<int>(mesh->triangles.size());
  std::vector<EdgeUse> uses;
  uses.reserve(3 * mesh->triangles.size());
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh->triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      uses.push_back(a < b ? EdgeUse{a, b, f, true} : EdgeUse{b, a, f, false});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });
  // Adjacency across manifold edges: (neighbour, same_direction) — same direction means the
  // two faces disagree in orientation.
  std::vector<std::vector<std::pair<int, bool>>> adj(nf);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2 && uses[i].face != uses[i + 1].face) {
      const bool same = uses[i].forward == uses[i + 1].forward;
      adj[uses[i].face].push_back({uses[i + 1].face, same});
      adj[uses[i + 1].face].push_back({uses[i].face, same});
    }
    i = j;
  }
  std::vector<int> state(nf, -1);  // -1 unvisited, 0 keep, 1 flip (relative to the seed)
  size_t flipped = 0;
  for (int seed = 0; seed < nf; ++seed) {
    if (state[seed] >= 0) continue;
    std::vector<int> component;
    std::deque<int> queue{seed};
    state[seed] = 0;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      component.push_back(f);
      for (const auto& [g, same] : adj[f]) {
        if (state[g] >= 0) continue;  // conflicts (non-orientable) are left as they are
        state[g] = same ? 1 - state[f] : state[f];
        queue.push_back(g);
      }
    }
    size_t to_flip = 0;
    for (int f : component) to_flip += state[f];
    const bool invert_choice = 2 * to_flip > component.size();  // keep the majority's orientation
    for (int f : component) {
      if ((state[f] == 1) != invert_choice) {
        std::swap(mesh->triangles[f][1], mesh->triangles[f][2]);
        ++flipped;
      }
    }
    parts->push_back(std::move(component));
  }
  return flipped;
}

// True when every edge of the faces is used equally often in both directions among them.
bool PartIsClosed(const TriangleMesh& mesh, const std::vector<int>& faces) {
  std::vector<std::pair<std::pair<int, int>, int>> e;
  e.reserve(3 * faces.size());
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      e.push_back(a < b ? std::make_pair(std::make_pair(a, b), 1) : std::make_pair(std::make_pair(b, a), -1));
    }
  }
  std::sort(e.begin(), e.end());
  for (size_t i = 0; i < e.size();) {
    size_t j = i;
    int net = 0;
    while (j < e.size() && e[j].first == e[i].first) net += e[j++].second;
    if (net != 0) return false;
    i = j;
  }
  return true;
}

// Crossings of the ray p + t d (t > 0) with the faces.
int RayCrossings(const TriangleMesh& mesh, const std::vector<int>& faces, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& d) {
  int n = 0;
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (det == 0) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++n;
  }
  return n;
}

// A closed part of negative volume is a cavity when it lies inside a positive part, and an
// inside-out solid otherwise: flips the latter. Returns the number of parts flipped.
size_t OrientFreeParts(TriangleMesh* mesh, const std::vector<std::vector<int>>& parts, size_t* flipped_faces) {
  std::vector<double> volume(parts.size(), 0);
  std::vector<char> closed(parts.size(), 0);
  for (size_t i = 0; i < parts.size(); ++i) {
    closed[i] = PartIsClosed(*mesh, parts[i]);
    if (closed[i]) volume[i] = SignedVolume(*mesh, &parts[i]);
  }
  // A direction no mesh is likely to be aligned with.
  const Eigen::Vector3d d = Eigen::Vector3d(0.3141592653589793, 0.5772156649015329, 0.7548776662466927).normalized();
  size_t flipped_parts = 0;
  std::vector<size_t> to_flip;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!closed[i] || volume[i] >= 0) continue;
    const auto& t = mesh->triangles[parts[i][0]];
    const Eigen::Vector3d p = (mesh->vertices[t[0]] + mesh->vertices[t[1]] + mesh->vertices[t[2]]) / 3.0;
    int crossings = 0;
    for (size_t j = 0; j < parts.size(); ++j)
      if (j != i && closed[j] && volume[j] > 0) crossings += RayCrossings(*mesh, parts[j], p, d);
    if (crossings % 2 == 0) to_flip.push_back(i);
  }
  for (size_t i : to_flip) {
    for (int f : parts[i]) std::swap(mesh->triangles[f][1], mesh->triangles[f][2]);
    *flipped_faces += parts[i].size();
    ++flipped_parts;
  }
  return flipped_parts;
}

// Splits polygon `poly` into triangles when that is unambiguous: a fan whose triangles all
// face the polygon's (Newell) normal, tried from each corner of a quad. False otherwise.
bool TriangulatePolygon(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& poly,
                        std::vector<Eigen::Vector3i>* out) {
  const size_t n = poly.size();
  if (n == 3) {
    out->emplace_back(poly[0], poly[1], poly[2]);
    return true;
  }
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) normal += vertices[poly[i]].cross(vertices[poly[(i + 1) % n]]);
  const size_t starts = n == 4 ? 2 : 1;  // a concave quad has one good diagonal
  for (size_t s = 0; s < starts; ++s) {
    bool good = true;
    for (size_t i = 1; i + 1 < n && good; ++i) {
      const Eigen::Vector3d& a = vertices[poly[s]];
      const Eigen::Vector3d tn = (vertices[poly[(s + i) % n]] - a).cross(vertices[poly[(s + i + 1) % n]] - a);
      good = tn.dot(normal) > 0;
    }
    if (!good) continue;
    for (size_t i = 1; i + 1 < n; ++i) out->emplace_back(poly[s], poly[(s + i) % n], poly[(s + i + 1) % n]);
    return true;
  }
  return false;
}

// Reads the common subset of Wavefront OBJ (v, f with v/vt/vn forms and negative indices;
// groups, materials, normals and texture coordinates ignored) in double precision, so that an
// OBJ written with %.17g reloads bit for bit. Returns false, leaving the file to assimp, on
// anything else (free-form geometry, line continuations, bad indices, non-convex polygons).
bool ReadPlainObj(const std::string& text, TriangleMesh* mesh, size_t* skipped) {
  mesh->vertices.clear();
  mesh->triangles.clear();
  std::vector<std::vector<long>> faces;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.back() == '\\') return false;
    const char* c = line.c_str();
    while (*c == ' ' || *c == '\t') ++c;
    if (*c == '\0' || *c == '#') continue;
    const char* word_end = c;
    while (*word_end && *word_end != ' ' && *word_end != '\t') ++word_end;
    const std::string word(c, word_end);
    c = word_end;
    if (word == "v") {
      double xyz[3];
      for (double& x : xyz) {
        char* next = nullptr;
        x = std::strtod(c, &next);
        if (next == c) return false;
        c = next;
      }
      mesh->vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (word == "f") {
      std::vector<long> f;
      while (true) {
        while (*c == ' ' || *c == '\t') ++c;
        if (*c == '\0') break;
        char* next = nullptr;
        const long idx = std::strtol(c, &next, 10);
        if (next == c || idx == 0) return false;
        f.push_back(idx < 0 ? static_cast<long>(mesh->vertices.size()) + idx : idx - 1);  // relative or 1-based
        c = next;
        while (*c && *c != ' ' && *c != '\t') ++c;  // skip /vt/vn
      }
      if (f.size() < 3) return false;
      for (long i : f)
        if (i < 0 || i >= static_cast<long>(mesh->vertices.size())) return false;
      faces.push_back(std::move(f));
    } else if (word == "l" || word == "p") {
      ++*skipped;
    } else if (word == "vt" || word == "vn" || word == "vp" || word == "o" || word == "g" || word == "s" ||
               word == "usemtl" || word == "mtllib") {
      continue;
    } else {
      return false;
    }
  }
  std::vector<int> poly;
  for (const auto& f : faces) {
    poly.assign(f.begin(), f.end());
    if (!TriangulatePolygon(mesh->vertices, poly, &mesh->triangles)) return false;
  }
  return true;
}

// assimp's file access, confined to the mesh's own folder: a glTF buffer, an OBJ material
// library or any other file a mesh names is opened only when it lies inside that folder
// (lexically, after resolving "..": a "../" escape is refused, a symlink the user put there is not).
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  explicit ConfinedIOSystem(const fs::path& mesh_path)
      : root_(fs::absolute(mesh_path).lexically_normal().parent_path()) {}
  bool Exists(const char* file) const override { return Inside(file) && DefaultIOSystem::Exists(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!Inside(file)) {
      refused_.push_back(file);
      return nullptr;
    }
    return DefaultIOSystem::Open(file, mode);
  }
  const std::vector<std::string>& refused() const { return refused_; }
  std::string root() const { return root_.string(); }

 private:
  bool Inside(const char* file) const {
    std::error_code ec;
    const fs::path p = fs::absolute(fs::path(file), ec).lexically_normal();
    if (ec) return false;
    const fs::path rel = p.lexically_relative(root_);
    return !rel.empty() && *rel.begin() != "..";
  }
  fs::path root_;
  mutable std::vector<std::string> refused_;
};

// Reads any format assimp knows, flattening the node hierarchy with its transforms.
Expected<TriangleMesh> ReadWithAssimp(const std::string& path, size_t* skipped, std::vector<std::string>* warnings) {
  Assimp::Importer importer;
  auto* io = new ConfinedIOSystem(path);  // owned by the importer
  importer.SetIOHandler(io);
  // Per-face normals, texture coordinates and colours split vertices; remove them so welding
  // sees positions only (assimp would otherwise never join STL corners).
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS);
  // URDF frames are the file's own: do not rotate Z_UP Collada files to Y up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // The importer's output is validated (face indices inside their mesh, counts consistent)
  // before any post-processing step trusts it.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  std::string refused;
  for (const std::string& r : io->refused()) refused += (refused.empty() ? "" : ", ") + r;
  if (!refused.empty() && (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)))
    return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + " refers to files outside its folder " + io->root() +
                                                       ", which are not opened: " + refused);
  if (!refused.empty()) warnings->push_back("files outside the mesh's folder were not opened: " + refused);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "no scene";
    return MakeError(ErrorCode::kUnreadableFormat, "cannot parse mesh " + path + ": " + why);
  }
  // Check coordinates before any post-processing: assimp's vertex joining merges NaN vertices
  // into finite ones and would hide them.
  size_t vertices = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    vertices += mesh->mNumVertices;
    faces += mesh->mNumFaces;
    // A face without indices passes ValidateDataStructure but breaks Triangulate's count
    // (an ai_assert abort in Debian's assimp): refused here, by name.
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 0 || !mesh->mFaces[f].mIndices)
        return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + ": face " + std::to_string(f) + " of mesh " +
                                                           std::to_string(m) + " has no vertex indices");
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return MakeError(ErrorCode::kNonFiniteValue,
                         "mesh " + path + " has a NaN or infinite coordinate (mesh " + std::to_string(m) + ", vertex " +
                             std::to_string(v) + "; assimp stores single precision, so beyond +-3.4e38 is infinite)");
    }
  }
  if (vertices > kMaxMeshVertices || faces > kMaxMeshTriangles)
    return MakeError(ErrorCode::kLimitExceeded, "mesh " + path + " has " + std::to_string(vertices) + " vertices and " +
                                                    std::to_string(faces) + " faces; the limits are " +
                                                    std::to_string(kMaxMeshVertices) + " and " +
                                                    std::to_string(kMaxMeshTriangles));
  scene = importer.ApplyPostProcessing(aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode) {
    return MakeError(ErrorCode::kUnreadableFormat, "cannot process mesh " + path + ": " + importer.GetErrorString());
  }

  TriangleMesh mesh;
  FlattenNode(scene, scene->mRootNode, aiMatrix4x4(), &mesh, skipped);
  if (mesh.triangles.empty()) return MakeError(ErrorCode::kEmptyMesh, "mesh " + path + " has no triangles");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite())
      return MakeError(ErrorCode::kNonFiniteValue, "mesh " + path + " has a NaN or infinite coordinate (vertex " +
                                                       std::to_string(i) + ")");
  }
  return mesh;
}

// ReadWithAssimp's result as bytes, for the pipe from the child process that ran it.
void PutU64(std::string* s, uint64_t v) { s->append(reinterpret_cast<const char*>(&v), sizeof v); }
void PutString(std::string* s, const std::string& t) {
  PutU64(s, t.size());
  s->append(t);
}
std::string EncodeRead(const Expected<TriangleMesh>& r, size_t skipped, const std::vector<std::string>& warnings) {
  std::string s;
  PutU64(&s, r.ok());
  if (!r.ok()) {
    PutU64(&s, static_cast<uint64_t>(r.error().code));
    PutString(&s, r.error().message);
    return s;
  }
  PutU64(&s, skipped);
  PutU64(&s, warnings.size());
  for (const auto& w : warnings) PutString(&s, w);
  PutU64(&s, r->vertices.size());
  for (const auto& v : r->vertices) s.append(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  PutU64(&s, r->triangles.size());
  for (const auto& t : r->triangles) s.append(reinterpret_cast<const char*>(t.data()), 3 * sizeof(int));
  return s;
}

// Reads EncodeRead's bytes; false when they are cut short or inconsistent.
class ReadDecoder {
 public:
  explicit ReadDecoder(const std::string& s) : s_(s) {}
  bool Raw(void* out, uint64_t n) {
    if (!ok_ || n > s_.size() - pos_) return ok_ = false;
    std::memcpy(out, s_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  uint64_t U64() {
    uint64_t v = 0;
    Raw(&v, sizeof v);
    return v;
  }
  std::string String() {
    const uint64_t n = U64();
    if (!ok_ || n > s_.size() - pos_) return ok_ = false, std::string();
    std::string t = s_.substr(pos_, n);
    pos_ += n;
    return t;
  }
  // A count of items of `item_bytes` each that the remaining bytes can hold.
  uint64_t Count(uint64_t item_bytes) {
    const uint64_t n = U64();
    if (ok_ && n > (s_.size() - pos_) / item_bytes) ok_ = false;
    return ok_ ? n : 0;
  }
  bool ok() const { return ok_ && pos_ == s_.size(); }

 private:
  const std::string& s_;
  size_t pos_ = 0;
  bool ok_ = true;
};

// ReadWithAssimp in a child process, so that a file which crashes or hangs assimp costs one named
// error (a fuzzer finds such files in Debian's assimp 5.2 within minutes). The child writes its
// result to a pipe and exits; the parent waits at most the time limit (kMeshReadSeconds) and
// kills it after. Where no child can be made (no pipe, no fork), it reads in this process.
Expected<TriangleMesh> ReadWithAssimpIsolated(const std::string& path, uintmax_t file_size, size_t* skipped,
                                              std::vector<std::string>* warnings) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return ReadWithAssimp(path, skipped, warnings);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return ReadWithAssimp(path, skipped, warnings);
  }
  if (pid == 0) {  // the child: read, write the result, and leave without running exit handlers
    ::close(fds[0]);
    // A fault in assimp ends the child by its signal, which the parent names; handlers that the
    // parent installed (a sanitizer's, a fuzzer's) would report it as their own process's crash.
    for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
    size_t child_skipped = 0;
    std::vector<std::string> child_warnings;
    const std::string out = EncodeRead(ReadWithAssimp(path, &child_skipped, &child_warnings), child_skipped, child_warnings);
    size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fds[1], out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::_exit(done == out.size() ? 0 : 1);
  }
  ::close(fds[1]);
  const double limit_s = kMeshReadSeconds + kMeshReadSecondsPerMiB * static_cast<double>(file_size) / (1 << 20);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  std::string data;
  bool timed_out = false;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) timed_out = true;
    if (ready <= 0) break;
    const ssize_t n = ::read(fds[0], buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf.data(), static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    return MakeError(ErrorCode::kLimitExceeded, "mesh " + path + ": assimp did not finish reading it within " +
                                                    Format("%.3g s", limit_s) + " (the limit for a file of its size; "
                                                    "a malformed file can make assimp loop), so the read was stopped");
  if (WIFSIGNALED(status))
    return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + " is malformed: assimp crashed reading it (signal " +
                                                       std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) + ")");
  ReadDecoder d(data);
  const bool ok = d.U64() != 0;
  Expected<TriangleMesh> result = MakeError(ErrorCode::kInternal, "");
  if (!ok) {
    const auto code = static_cast<ErrorCode>(d.U64());
    result = MakeError(code, d.String());
  } else {
    *skipped = d.U64();
    const uint64_t n_warnings = d.Count(sizeof(uint64_t));
    for (uint64_t i = 0; i < n_warnings; ++i) warnings->push_back(d.String());
    TriangleMesh mesh;
    mesh.vertices.resize(d.Count(3 * sizeof(double)));
    for (auto& v : mesh.vertices) d.Raw(v.data(), 3 * sizeof(double));
    mesh.triangles.resize(d.Count(3 * sizeof(int)));
    for (auto& t : mesh.triangles) d.Raw(t.data(), 3 * sizeof(int));
    result = std::move(mesh);
  }
  if (!d.ok() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + ": assimp's reader ended without a result (exit status " +
                                                       std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  return result;
}

// The mesh's size must be one graspcheck's tolerances (weld 1e-9 m, degeneracy, cross
// products) are meaningful for: a 1e300 m or 1e-300 m object is refused by name, not cleaned
// into "no triangles".
Status CheckMeshSize(const TriangleMesh& mesh, const std::string& path) {
  double max_abs = 0;
  Aabb box;
  for (const auto& v : mesh.vertices) {
    max_abs = std::max(max_abs, v.cwiseAbs().maxCoeff());
    box.Extend(v);
  }
  const double across = mesh.vertices.empty() ? 0 : box.size().maxCoeff();
  auto refuse = [&](const std::string& what) {
    return MakeError(ErrorCode::kLimitExceeded,
                     "mesh " + path + " " + what + "; graspcheck handles objects " + Format("%g m", kMinMeshExtent) +
                         " to " + Format("%g m across", kMaxMeshExtent) + Format(" within %g m of the origin", kMaxMeshCoordinate) +
                         " (check its units: --units mm or --scale)");
  };
  if (max_abs > kMaxMeshCoordinate) return refuse(Format("has coordinates up to %g m", max_abs));
  if (across > kMaxMeshExtent) return refuse(Format("is %g m across", across));
  if (across > 0 && across < kMinMeshExtent) return refuse(Format("is only %g m across", across));
  return Ok{};
}
}  // namespace

Expected<double> UnitScale(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  return MakeError(ErrorCode::kInvalidArgument, "unknown unit '" + units + "' (expected mm, cm or m)");
}

MeshReport CleanMesh(TriangleMesh* mesh, const LoadOptions& options) {
  MeshReport report;
  report.input_vertices = mesh->vertices.size();
  report.input_triangles = mesh->triangles.size();

  // Drop faces with out-of-range indices first so that every later step can trust them.
  const int nv_in = static_cast<int>(mesh->vertices.size());
  size_t bad_index = 0;
  {
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh->triangles.size());
    for (const auto& t : mesh->triangles) {
      if ((t.array() < 0).any() || (t.array() >= nv_in).any()) { ++bad_index; continue; }
      kept.push_back(t);
    }
    mesh->triangles.swap(kept);
  }

  // 1. Weld by position.
  std::vector<Eigen::Vector3d> welded;
  const std::vector<int> remap = WeldVertices(mesh->vertices, options.weld_tolerance, &welded);
  for (auto& t : mesh->triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
  mesh->vertices.swap(welded);
  report.welded_vertices = report.input_vertices - mesh->vertices.size();

  // 2. Degenerate faces, after welding (welding collapses slivers of scans).
  {
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh->triangles.size());
    for (const auto& t : mesh->triangles) {
      if (IsDegenerate(*mesh, t)) { ++report.degenerate_removed; continue; }
      kept.push_back(t);
    }
    mesh->triangles.swap(kept);
  }

  size_t non_manifold_before_dedup = 0, cancelled_pairs = 0, free_parts_flipped = 0;
  // 3. Duplicate faces: faces on the same three vertices. Same-orientation copies collapse to
  // one; opposite pairs (a two-sided sheet) cancel, as they do in every surface integral.
  {
    // (sorted vertex triple, face), sorted: faces on the same vertices are adjacent.
    std::vector<std::pair<std::array<int, 3>, int>> keyed(mesh->triangles.size());
    for (int f = 0; f < static_cast<int>(mesh->triangles.size()); ++f) {
      std::array<int, 3> key{mesh->triangles[f][0], mesh->triangles[f][1], mesh->triangles[f][2]};
      std::sort(key.begin(), key.end());
      keyed[f] = {key, f};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<char> keep(mesh->triangles.size(), 1);
    bool any_duplicates = false;
    for (size_t i = 1; i < keyed.size() && !any_duplicates; ++i) any_duplicates = keyed[i].first == keyed[i - 1].first;
    if (any_duplicates) non_manifold_before_dedup = AnalyzeTopology(*mesh).non_manifold_edges;
    for (size_t i = 0; any_duplicates && i < keyed.size();) {
      size_t j = i + 1;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
      if (j - i < 2) { i = j; continue; }
      const std::array<int, 3>& key = keyed[i].first;
      // Orientation parity relative to the sorted key: even permutation = +1.
      auto parity = [&](int f) {
        const auto& t = mesh->triangles[f];
        const int r = t[0] == key[0] ? 0 : t[1] == key[0] ? 1 : 2;  // rotate so key[0] is first
        return t[(r + 1) % 3] == key[1] ? 1 : -1;
      };
      int net = 0;
      for (size_t q = i; q < j; ++q) net += parity(keyed[q].second);
      int kept_one = -1;  // the lowest-index face with the surviving orientation
      if (net != 0) {
        for (size_t q = i; q < j; ++q)
          if (parity(keyed[q].second) == (net > 0 ? 1 : -1)) { kept_one = keyed[q].second; break; }
      }
      for (size_t q = i; q < j; ++q) {
        if (keyed[q].second != kept_one) { keep[keyed[q].second] = 0; ++report.duplicate_removed; }
      }
      if (net == 0) cancelled_pairs += (j - i) / 2;
      i = j;
    }
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh->triangles.size());
    for (size_t f = 0; f < keep.size(); ++f) if (keep[f]) kept.push_back(mesh->triangles[f]);
    mesh->triangles.swap(kept);
  }

  // Unreferenced vertices would distort bounds and hulls: compact them away, keeping the
  // survivors' order (a clean mesh comes back bit-identical).
  {
    std::vector<int> new_index(mesh->vertices.size(), -1);
    for (const auto& t : mesh->triangles)
      for (int k = 0; k < 3; ++k) new_index[t[k]] = 0;
    std::vector<Eigen::Vector3d> used;
    used.reserve(mesh->vertices.size());
    for (size_t v = 0; v < new_index.size(); ++v) {
      if (new_index[v] < 0) continue;
      new_index[v] = static_cast<int>(used.size());
      used.push_back(mesh->vertices[v]);
    }
    for (auto& t : mesh->triangles)
      for (int k = 0; k < 3; ++k) t[k] = new_index[t[k]];
    mesh->vertices.swap(used);
  }
  // 4. Orientation: consistent across manifold edges, then outward (positive volume).
  if (options.repair_orientation && !mesh->triangles.empty()) {
    std::vector<std::vector<int>> parts;
    report.flipped = FixOrientation(mesh, &parts);
    if (SignedVolume(*mesh) < 0) {
      for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
      report.inverted = true;
    }
    size_t free_part_faces = 0;  // not counted in report.flipped, which is about consistency
    if (parts.size() > 1) free_parts_flipped = OrientFreeParts(mesh, parts, &free_part_faces);
  }

  report.topology = AnalyzeTopology(*mesh);
  report.closed = report.topology.closed();

  auto count = [](size_t n, const char* what) { return std::to_string(n) + " " + what; };
  if (bad_index) report.repairs.push_back(count(bad_index, "triangles with out-of-range indices dropped"));
  if (report.welded_vertices) report.repairs.push_back(count(report.welded_vertices, "vertices welded by position"));
  if (report.degenerate_removed) report.repairs.push_back(count(report.degenerate_removed, "degenerate triangles dropped"));
  if (report.duplicate_removed) report.repairs.push_back(count(report.duplicate_removed, "duplicate triangles dropped"));
  if (report.flipped) report.repairs.push_back(count(report.flipped, "triangles re-oriented for consistency"));
  if (report.inverted) report.repairs.push_back("whole mesh flipped to make its volume positive");
  if (free_parts_flipped)
    report.repairs.push_back(count(free_parts_flipped, "inside-out parts (not inside any other part) flipped outward"));
  if (cancelled_pairs)
    report.warnings.push_back(count(cancelled_pairs, "zero-thickness sheets (coincident opposite triangles) removed") +
                              "; before that the mesh had " + count(non_manifold_before_dedup, "non-manifold edges"));
  if (report.topology.boundary_edges)
    report.warnings.push_back("open mesh: " + count(report.topology.boundary_edges, "boundary edges"));
  if (report.topology.non_manifold_edges)
    report.warnings.push_back("non-manifold mesh: " + count(report.topology.non_manifold_edges, "edges shared by 3 or more triangles"));
  if (!report.topology.consistently_oriented)
    report.warnings.push_back("orientation could not be made consistent (non-orientable or non-manifold surface)");
  return report;
}

Expected<LoadedMesh> LoadMesh(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return MakeError(ErrorCode::kFileNotFound, "mesh file does not exist: " + path);
  if (fs::is_directory(path, ec)) return MakeError(ErrorCode::kUnreadableFormat, "mesh path is a folder, not a file: " + path);
  const auto size = fs::file_size(path, ec);
  if (ec) return MakeError(ErrorCode::kFileNotFound, "cannot read mesh file " + path + ": " + ec.message());
  if (size == 0) return MakeError(ErrorCode::kEmptyMesh, "mesh file is empty (0 bytes): " + path);
  if (!std::isfinite(options.scale) || options.scale <= 0)
    return MakeError(ErrorCode::kInvalidArgument, Format("scale must be a positive finite number, got %g", options.scale));
  if (!std::isfinite(options.weld_tolerance) || options.weld_tolerance < 0)
    return MakeError(ErrorCode::kInvalidArgument, "weld tolerance must be finite and >= 0");

  if (Status header = CheckMeshHeader(path, size); !header.ok()) return header.error();

  LoadedMesh out;
  size_t skipped = 0;
  bool native = false;
  std::vector<std::string> load_warnings;
  if (LowerExtension(path) == "obj") {
    auto text = ReadFile(path);
    if (!text.ok()) return text.error();
    native = ReadPlainObj(*text, &out.mesh, &skipped);
    if (native) {
      if (out.mesh.triangles.empty()) return MakeError(ErrorCode::kEmptyMesh, "mesh " + path + " has no triangles");
      for (size_t i = 0; i < out.mesh.vertices.size(); ++i) {
        if (!out.mesh.vertices[i].allFinite())
          return MakeError(ErrorCode::kNonFiniteValue, "mesh " + path + " has a NaN or infinite coordinate (vertex " +
                                                           std::to_string(i + 1) + ")");
      }
    }
  }
  if (!native) {
    out.mesh = TriangleMesh{};
    skipped = 0;
    auto read = ReadWithAssimpIsolated(path, size, &skipped, &load_warnings);
    if (!read.ok()) return read.error();
    out.mesh = std::move(*read);
  }
  if (out.mesh.triangles.size() > kMaxMeshTriangles || out.mesh.vertices.size() > kMaxMeshVertices)
    return MakeError(ErrorCode::kLimitExceeded, "mesh " + path + " has " + std::to_string(out.mesh.vertices.size()) +
                                                    " vertices and " + std::to_string(out.mesh.triangles.size()) +
                                                    " triangles; the limits are " + std::to_string(kMaxMeshVertices) +
                                                    " and " + std::to_string(kMaxMeshTriangles));
  for (auto& v : out.mesh.vertices) v *= options.scale;
  if (Status sized = CheckMeshSize(out.mesh, path); !sized.ok()) return sized.error();

  const size_t loaded_vertices = out.mesh.vertices.size();
  out.report = CleanMesh(&out.mesh, options);
  out.report.input_vertices = loaded_vertices;
  out.report.path = path;
  out.report.format = LowerExtension(path);
  for (const std::string& w : load_warnings) out.report.warnings.push_back(w);
  if (skipped) out.report.warnings.push_back(std::to_string(skipped) + " point or line primitives ignored");
  if (out.mesh.triangles.empty())
    return MakeError(ErrorCode::kEmptyMesh, "mesh " + path + " has no non-degenerate triangles after cleaning");
  const double across = ComputeAabb(out.mesh).size().maxCoeff();
  if (across > kMillimetreWarningSize)
    out.report.warnings.push_back(Format("looks like millimetres (%.3g m across); pass --units mm or --scale 0.001", across));
  return out;
}

}  // namespace graspcheck
