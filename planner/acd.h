// Approximate convex decomposition after Lien & Amato, as used by the seed paper (section 5):
// notches (reflex edges), convex hull, bridges and pockets, concavity of a notch, a cut through
// the notch of highest concavity by the plane of smallest cut surface, closed capped halves.
// All geometry in the object frame O, metres.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

// How the concavity of a notch is measured.
enum class ConcavityMeasure {
  kBridgeDistance,  // seed: Euclidean distance from the notch midpoint to the nearest bridge facet
  kHullDepth,       // distance from the notch midpoint to the hull along the notch's outward normal
  kShortestPath,    // Lien & Amato's shortest-path variant, over the surface: length of the shortest
                    // path along mesh edges from the notch midpoint to the pocket's rim (on the hull)
};
const char* ConcavityMeasureName(ConcavityMeasure m);

// How the cutting plane is chosen among the family through the chosen notch.
enum class CutCriterion {
  kSmallestCut,  // seed: the plane whose cut surface (cap) has the smallest area
  kBalanced,     // smallest cap area divided by the smaller part's volume share (avoids slivers)
  kLookahead,    // cuts the lookahead_candidates best balanced candidates for real and keeps the
                 // one whose parts' concavities sum lowest; more work per split, fewer parts
};
const char* CutCriterionName(CutCriterion c);

// Which planes through the chosen notch are candidates.
enum class CutFamily {
  kNotch,  // seed: planes containing the notch edge, sampled across its reflex angle
  kAxes,   // planes through the notch midpoint built from the principal axes of the component and
           // of the whole object: normal to an axis, containing an axis and the edge, containing
           // the axis line through the centroid (meridian planes: staves of thin-walled shells);
           // and through the component's centroid, normal to each axis and meridian
};
const char* CutFamilyName(CutFamily f);

struct AcdParams {
  double lambda = 0.0;        // m, concavity tolerance; a component is final when its concavity <= this
  double lambda_rel = 0.0;    // same, as a fraction of the object's bbox diagonal; the larger one applies
  int max_parts = 64;         // stop when this many components exist
  int planes_per_notch = 25;  // cutting planes sampled through a notch (both face extensions included)
  int notches_tried = 8;      // when every plane through the best notch fails, try the next notches
  double notch_angle_deg = 0.5;       // an edge is a notch when its inner dihedral exceeds 180 deg + this
  double pocket_distance_tol = 0.0;   // m; a face is on the hull within this distance; 0 = auto (see .cpp)
  double pocket_angle_tol_deg = 10.0; // and when its normal is within this angle of the hull facet's
  double min_part_share = 0.1;        // a cut leaving a part below this share of the component's volume,
                                      // and thin (volume / cap area < 5 % of the diagonal), is taken only
                                      // when no other plane through the notch is valid
  ConcavityMeasure measure = ConcavityMeasure::kBridgeDistance;
  CutCriterion criterion = CutCriterion::kSmallestCut;
  int lookahead_candidates = 8;  // lookahead: cuts made for real per split, best balanced scores first
  CutFamily family = CutFamily::kNotch;
  bool principal_planes = false;        // add the planes through the notch normal to the component's principal axes
  bool concavity_at_endpoints = false;  // bridge distance: also measure at the notch's two vertices (max)
  // Also count, as the component's concavity, how far its bridges stand from its surface (a ring's
  // hull lid over the hole is far from every notch's nearest bridge, but far from the surface too).
  bool bridge_protrusion = true;
};

// How faithful a collision shape must be to its mesh. The compound (union of hulls) must stay
// within `Hausdorff(diagonal)` of the mesh surface (one-sided: from the compound's boundary to the
// mesh), and for a closed mesh its volume within volume_ratio x the mesh's. The hull count is
// whatever this needs; max_hulls is only a safety limit (reaching it is warned, kHullCapWarning).
struct FidelityBudget {
  double hausdorff = 1e-3;        // m
  double hausdorff_rel = 0.005;   // of the bbox diagonal; the larger of the two applies
  double volume_ratio = 1.10;     // compound volume / mesh volume (closed meshes)
  int max_hulls = 64;
  double Hausdorff(double diagonal) const { return std::max(hausdorff, hausdorff_rel * diagonal); }
};
// The named warning when max_hulls stopped the decomposition before the budget was met.
inline constexpr const char* kHullCapWarning = "hull-cap-reached";
// The named warning when no valid cut could bring a component within the budget.
inline constexpr const char* kBudgetNotMetWarning = "fidelity-budget-not-met";

// One cutting plane: points p with normal.dot(p) == offset. The "below" side (normal.dot(p) <
// offset) is the first child, "above" the second.
struct CutPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
};

// A notch and its concavity.
struct Notch {
  int v0 = -1, v1 = -1;                      // edge vertex indices in the component mesh
  int face0 = -1, face1 = -1;                // face holding v0->v1, face holding v1->v0
  Eigen::Vector3d p_OM_O = Eigen::Vector3d::Zero();  // edge midpoint, m
  double concavity = 0;                      // m
};

// A node of the decomposition tree: a closed component, split or not.
struct AcdNode {
  TriangleMesh mesh_O;      // closed, outward-oriented component
  TriangleMesh hull_O;      // its convex hull
  double volume = 0;        // m^3 (of mesh_O)
  double hull_volume = 0;   // m^3
  double concavity = 0;     // m, the largest notch concavity, or bridge protrusion (0 for a convex component)
  // m, hull excursion: the largest distance from the hull's bridge facets to the component's
  // surface (DecomposeWithinBudget measures it when it needs it; -1 = not measured)
  double excursion = -1;
  std::vector<int> bridges;  // hull triangles that are bridges (not on the surface)
  int depth = 0;            // 0 = the whole object
  int parent = -1;
  std::vector<int> children;  // empty for a leaf; two, or more when a side fell apart
  int notches = 0;            // number of notches
  int pocket_faces = 0;       // faces not on the hull (pockets)
  int bridge_facets = 0;      // hull facets not part of the surface
  Notch worst_notch;          // the notch of highest concavity
  bool final = false;         // no valid cut was found: kept as it is
  // Filled when the node was split:
  int iteration = -1;       // which iteration split it
  CutPlane cut;             // the plane used
  double cut_area = 0;      // m^2, area of the cap
  std::vector<Notch> top_notches;  // the highest-concavity notches, best first (internal use)
};

// One split, as recorded in the output.
struct AcdIteration {
  int node = -1;                      // the node that was split
  std::vector<int> children;
  double seconds = 0;                 // wall time of the iteration (cut + analysis of the children)
  int planes_evaluated = 0;
  std::vector<std::string> skipped;   // cuts rejected as invalid, and why
};

struct Decomposition {
  std::vector<AcdNode> nodes;    // node 0 is the whole object
  std::vector<int> leaves;       // the components, in node order
  std::vector<AcdIteration> iterations;
  AcdParams params;
  double lambda_used = 0;        // m, effective tolerance
  double object_volume = 0;      // m^3
  double diagonal = 0;           // m, bbox diagonal of the object
  double seconds = 0;            // total time
  bool converged = false;        // every leaf has concavity <= lambda_used
  std::vector<std::string> warnings;
  // Filled by DecomposeWithinBudget:
  double budget_hausdorff = 0;   // m, the budget's distance for this object
  double hull_volume_sum = 0;    // m^3, sum of the leaves' hull volumes (>= the compound's volume)
  double max_excursion = 0;      // m, the largest leaf excursion (bounds the compound's distance)
  bool budget_met = false;
  std::string strategy;          // which cut family/criterion produced it ("notch", "axes-lookahead")
};

// Validates the mesh (closed, manifold, positive volume) and analyses it as the root node.
// Errors: kEmptyMesh, kOpenMesh, kNonManifold, kZeroVolume, kNonFiniteValue, kInvalidArgument.
Expected<Decomposition> BeginDecomposition(const TriangleMesh& mesh_O, const AcdParams& params);

// One decomposition iteration on leaf `node`: cuts it through its worst notch and analyses the
// children. Returns the new leaf ids (empty when the node is already within tolerance or no valid
// cut exists; it is then marked final).
Expected<std::vector<int>> SplitComponent(Decomposition* decomposition, int node);

// The whole decomposition: repeatedly splits the leaf of highest concavity until every leaf is
// within tolerance or max_parts is reached. Deterministic.
Expected<Decomposition> DecomposeConvex(const TriangleMesh& mesh_O, const AcdParams& params);

// A decomposition whose hulls meet the fidelity budget: splits the leaf whose hull strays
// farthest from its surface while any strays beyond the budget distance, then the leaf whose hull
// adds the most volume while the hulls' total exceeds volume_ratio x the mesh volume. The cut
// family is chosen per object: the seed's notch planes first, then, when they miss the budget
// or need more hulls, the axis family with lookahead (thin-walled shells); the better one is kept.
// A convex mesh returns at once as one part. Deterministic.
Expected<Decomposition> DecomposeWithinBudget(const TriangleMesh& mesh_O, const FidelityBudget& budget = {});

// --- Building blocks, exposed for tests and benchmarks ---

// Reflex edges: inner dihedral angle > 180 deg + angle_tol. Needs a closed, consistently
// oriented mesh.
std::vector<Notch> FindNotches(const TriangleMesh& mesh_O, double angle_tol_deg);

// Signed volume (divergence theorem), m^3; positive for an outward closed mesh.
double MeshVolume(const TriangleMesh& mesh_O);

// Splits a closed mesh by a plane into its closed, capped parts (each side may fall apart into
// several). Errors when a side would not be closed and manifold (kInternal) or nothing is cut.
struct PlaneSplit {
  std::vector<TriangleMesh> below, above;
  double cap_area = 0;  // m^2
};
Expected<PlaneSplit> SplitByPlane(const TriangleMesh& mesh_O, const CutPlane& plane);

// Splits a mesh into edge-connected components (vertices compacted).
std::vector<TriangleMesh> ConnectedComponents(const TriangleMesh& mesh);

}  // namespace graspcheck
