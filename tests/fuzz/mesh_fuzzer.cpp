// The mesh loader on hostile bytes. The first byte chooses the file's extension, which decides
// the reader (graspcheck's own OBJ reader or assimp's importer for that format); the rest is
// the file. Seeds: tests/fuzz/seeds/mesh (one small file per format) and the bundled objects.
#include "planner/mesh_io.h"
#include "tests/fuzz/fuzz_util.h"

namespace {
// Every format the loader documents (docs/meshes.md) plus OFF; extending the list keeps the
// meaning of the existing first bytes, so kept inputs still reach the same reader.
const char* const kExtensions[] = {"obj", "ply", "stl", "off", "dae", "gltf", "glb"};
constexpr size_t kFormats = sizeof kExtensions / sizeof kExtensions[0];
}  // namespace

GRASPCHECK_FUZZ_TARGET(mesh) {
  using namespace graspcheck;
  if (size < 1) return 0;
  const std::string ext = kExtensions[data[0] % kFormats];
  const std::string path = fuzz::WriteInput("input." + ext, data + 1, size - 1);
  const Expected<LoadedMesh> loaded = LoadMesh(path);
  if (!loaded) {
    fuzz::RequireNamedError(loaded.error(), "LoadMesh");
    return 0;
  }
  // The loader's promises (planner/mesh_io.h): a non-empty mesh of finite vertices, in metres,
  // whose triangles index existing vertices.
  const TriangleMesh& m = loaded->mesh;
  fuzz::Require(!m.triangles.empty(), "LoadMesh accepted a mesh without triangles");
  for (const auto& v : m.vertices) fuzz::Require(v.allFinite(), "LoadMesh returned a non-finite vertex");
  const int n = static_cast<int>(m.vertices.size());
  for (const auto& t : m.triangles)
    fuzz::Require((t.array() >= 0).all() && (t.array() < n).all(), "LoadMesh returned a triangle index out of range");
  return 0;
}
