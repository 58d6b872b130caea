// Mesh loading (assimp) with cleaning, repair and units; mesh writing.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

// Limits of LoadMesh (docs/errors.md): beyond them a mesh is refused with kLimitExceeded,
// checked from the file's header (PLY, STL, OFF) before anything is allocated.
constexpr size_t kMaxMeshVertices = 10'000'000;
constexpr size_t kMaxMeshTriangles = 10'000'000;
// Files that are not plain OBJ are read by assimp in a child process (a malformed file can
// crash or hang it): the child gets kMeshReadSeconds plus kMeshReadSecondsPerMiB for each MiB of
// the file before it is killed (kLimitExceeded); a crash is kUnreadableFormat.
constexpr double kMeshReadSeconds = 10.0;
constexpr double kMeshReadSecondsPerMiB = 1.0;
// m, after scaling: the sizes the weld tolerance and the degeneracy test are meaningful for.
constexpr double kMinMeshExtent = 1e-6;
constexpr double kMaxMeshExtent = 1e5;
constexpr double kMaxMeshCoordinate = 1e6;  // m, largest |coordinate|

struct LoadOptions {
  double scale = 1.0;               // multiplies coordinates (units: mm -> 0.001)
  double weld_tolerance = 1e-9;     // m, after scaling; vertices closer than this are merged
  bool repair_orientation = true;   // make orientation consistent and outward (positive volume)
};

// Parses "mm", "cm", "m" into a scale factor to metres.
Expected<double> UnitScale(const std::string& units);

// What the loader found and did, for the user to read.
struct MeshReport {
  std::string path;
  std::string format;               // file extension, lower case
  size_t input_vertices = 0;
  size_t input_triangles = 0;
  size_t welded_vertices = 0;       // vertices removed by welding
  size_t degenerate_removed = 0;    // zero-area or repeated-index triangles dropped
  size_t duplicate_removed = 0;     // identical triangles dropped
  size_t flipped = 0;               // triangles re-oriented for consistency
  bool inverted = false;            // whole mesh flipped to make the volume positive
  MeshTopology topology;            // after cleaning
  bool closed = false;              // topology.closed()
  std::vector<std::string> repairs;   // human-readable repairs made
  std::vector<std::string> warnings;  // e.g. "looks like millimetres (2.4 m across)"
};

struct LoadedMesh {
  TriangleMesh mesh;   // cleaned, in metres
  MeshReport report;
};

// Loads OBJ, STL (ASCII/binary), PLY, DAE, glTF/GLB and anything else assimp reads; all
// nodes are flattened with their transforms. Files the mesh refers to (glTF buffers, OBJ
// materials) are opened only inside the mesh's folder. Errors: kFileNotFound,
// kUnreadableFormat (also a header that promises more data than the file holds), kEmptyMesh,
// kNonFiniteValue, kLimitExceeded (the limits above).
Expected<LoadedMesh> LoadMesh(const std::string& path, const LoadOptions& options = {});

// Cleans a mesh in place: weld, drop degenerate and duplicate faces, fix orientation.
MeshReport CleanMesh(TriangleMesh* mesh, const LoadOptions& options = {});

// Writes a Wavefront OBJ (atomically). Errors: kIoError.
Status SaveMeshObj(const TriangleMesh& mesh, const std::string& path, const std::string& comment = "");

// OBJ text for a mesh (what SaveMeshObj writes).
std::string MeshToObj(const TriangleMesh& mesh, const std::string& comment = "");

}  // namespace graspcheck
