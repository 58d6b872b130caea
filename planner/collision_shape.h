// Convex pieces for a physics engine, made from a convex decomposition (or a single hull).
// This is the planner-level type the simulation builds its compound collision shape from.
#pragma once

#include <string>
#include <vector>

#include "planner/acd.h"
#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

struct ConvexPiece {
  TriangleMesh hull_O;    // closed convex hull, in the object frame O
  double volume = 0;      // m^3
  int component = -1;     // decomposition component it came from, -1 = whole-object hull
};

struct CollisionShapeParams {
  // Pieces beyond this are merged (smallest first) whatever the budget: a safety limit only,
  // warned as kHullCapWarning.
  int max_pieces = 64;
  int max_vertices_per_piece = 64; // hull vertices are simplified down to this
  FidelityBudget budget;           // what the shape must meet, and what merging may not break
  bool merge_within_budget = true; // join neighbouring pieces whose joint hull stays within budget
  // The shape validate and run simulated before the budget (issue 13): at most 16 pieces, merged
  // smallest first whatever that costs. Kept as the default there until the baseline is refreshed.
  static CollisionShapeParams Legacy() {
    CollisionShapeParams p;
    p.max_pieces = 16;
    p.merge_within_budget = false;
    return p;
  }
};

struct CollisionShape {
  std::vector<ConvexPiece> pieces;
  double mesh_volume = 0;           // exact volume of the object mesh
  double pieces_volume = 0;         // sum of piece volumes
  // (volume of the union of pieces - mesh volume) / mesh volume: what the pieces add.
  double added_volume_fraction = 0;
  // How faithful the shape is (issue 13): recorded with every trial.
  double volume_ratio = 0;          // volume of the union of pieces / mesh volume; 0 for an open mesh
  double hausdorff = 0;             // m, one-sided: farthest point of the union's boundary from the mesh (from
                                    // the solid when the mesh is closed: how far the union strays outside it)
  double budget_hausdorff = 0;      // m, the budget's distance for this object
  double budget_volume_ratio = 0;   // the budget's volume ratio (0 = not applicable: open mesh)
  bool budget_met = false;
  std::string source;               // "acd", "hull", or the file the hulls were read from
  std::vector<std::string> warnings;  // named: kHullCapWarning, kBudgetNotMetWarning, ...
};

struct Decomposition;  // planner/acd.h

// Pieces from a decomposition's leaves: each the convex hull of a component, with at most
// max_vertices_per_piece vertices (extreme vertices along spread directions, so the piece stays
// inside the exact hull), and at most max_pieces (the smallest piece is merged, as one hull,
// with the piece whose merged hull adds the least volume). Deterministic.
// Errors: kEmptyMesh, kInvalidArgument (caps < 1, or max_vertices_per_piece < 4).
Expected<CollisionShape> MakeCollisionShape(const Decomposition& decomposition, const CollisionShapeParams& params = {});

// The single-hull fallback: one piece, the convex hull of the whole mesh (open meshes allowed).
Expected<CollisionShape> MakeHullCollisionShape(const TriangleMesh& mesh_O, const CollisionShapeParams& params = {});

// The simulator's shape of an object, within params.budget: DecomposeWithinBudget, then pieces
// merged where the budget allows. A mesh the decomposition cannot take (open, non-manifold) is
// first repaired (RepairForDecomposition); when that fails too the shape is the convex hull,
// with a warning that says so (never silently). Deterministic.
Expected<CollisionShape> MakeSimulationShape(const TriangleMesh& mesh_O, const CollisionShapeParams& params = {});

// Pieces given as convex hulls made elsewhere (V-HACD, CoACD: one OBJ object or group per
// hull), scored against the object mesh like our own. Errors: kEmptyMesh.
Expected<CollisionShape> CollisionShapeFromHulls(const std::vector<TriangleMesh>& hulls_O, const TriangleMesh& mesh_O,
                                                 const std::string& source, const CollisionShapeParams& params = {});

// The one-line warning validate and run give when `shape` misses its budget: hull count, H and
// volume ratio against the budget's.
std::string FidelityBudgetNote(const CollisionShape& shape);

// Closes what keeps a scan from the decomposition: faces on non-manifold edges are dropped, and
// each boundary loop is capped by a fan around its centroid. The result is closed when it says
// so (AnalyzeTopology); `notes` tells what was done.
TriangleMesh RepairForDecomposition(const TriangleMesh& mesh_O, std::vector<std::string>* notes);

}  // namespace graspcheck
