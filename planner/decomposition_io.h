// Writing a decomposition: decomposition.json (tree, concavities, volumes, parameters, time of
// each iteration), one closed OBJ per component and one OBJ for its convex hull.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/acd.h"
#include "planner/error.h"

namespace graspcheck {

// The tree and its records as JSON (no meshes; those go to OBJ files). Leaves are listed in
// node order; leaf k is written as component_<k>.obj / component_<k>_hull.obj.
nlohmann::json DecompositionToJson(const Decomposition& d);

// Writes DIR/decomposition.json, DIR/component_<k>.obj and DIR/component_<k>_hull.obj
// atomically. `source` (e.g. the mesh path) and `mesh_hash` are recorded. Errors: kIoError.
Status WriteDecomposition(const Decomposition& d, const std::string& dir, const std::string& source = "",
                          const std::string& mesh_hash = "");

// Convex hulls made elsewhere, as V-HACD and CoACD write them: one OBJ with one object ("o") or
// group ("g") per hull; a file without either is split into its connected pieces. Vertices are
// multiplied by `scale` (the object's units). Errors: kFileNotFound, kIoError, kUnreadableFormat,
// kEmptyMesh.
Expected<std::vector<TriangleMesh>> ReadHullsObj(const std::string& path, double scale = 1.0);

// True when the OBJ file at `path` is a part written by WriteDecomposition: it is already in the
// decomposed object's frame and units (metres, any --scale applied), so it is never scaled again.
bool IsDecompositionPart(const std::string& path);

// Component file names, shared with readers (render, plan loop).
std::string ComponentObjName(int leaf_index);
std::string ComponentHullObjName(int leaf_index);

}  // namespace graspcheck
