// A mesh file's own promises checked against its bytes before assimp reads it: a truncated
// binary PLY crashes assimp's post-processing, and a header claiming 1e9 vertices makes it
// allocate them. Internal to mesh_io (and its tests and fuzzers).
#pragma once

#include <cstdint>
#include <string>

#include "planner/error.h"

namespace graspcheck {

// PLY (ascii and binary, any extension: recognised by its "ply" magic), binary STL and OFF:
// every element the header declares must be present in the file (kUnreadableFormat names the
// element, what was promised and what the file holds), and the vertex and face counts must
// be within kMaxMeshVertices / kMaxMeshTriangles (kLimitExceeded). Other files pass. Linear
// in the file size, and reads it in fixed-size chunks. COLLADA: its number lists hold only
// numbers (kUnreadableFormat names the element and the character).
Status CheckMeshHeader(const std::string& path, uintmax_t file_size);

}  // namespace graspcheck
