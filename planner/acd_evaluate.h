// Scores any convex decomposition (ours or another tool's) given as convex hulls: parts,
// two-way Hausdorff distance between the object's surface and the union's outer boundary,
// volumetric IoU with excess and missing fractions. Sampling-based; resolutions are parameters.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

// Limits of EvaluateDecomposition (docs/errors.md): the grid holds resolution^2 columns (1024:
// about 1M columns, ~100 MB), the samples two point sets.
constexpr int kMinEvaluateGrid = 4, kMaxEvaluateGrid = 1024;
constexpr int kMaxEvaluateSamples = 10000000;

struct EvaluateParams {
  int surface_samples = 60000;  // points sampled on the object surface, and as many on the hulls
  int grid_resolution = 256;    // volume columns along the longest bbox side (cell = longest / this)
  uint64_t seed = 1;            // sampling seed (std::mt19937_64, own uniform mapping)
};

struct DecompositionScore {
  int parts = 0;
  double hausdorff = 0;          // m, max(protrude, missed)
  double hausdorff_pct = 0;      // % of the object's bbox diagonal
  double protrude = 0;           // m, sup over the union's boundary of the distance to the object surface
  double missed = 0;             // m, sup over the object surface of the distance to the union's boundary
  double iou = 0;                // volume(object & union) / volume(object | union)
  double excess_fraction = 0;    // volume(union - object) / volume(object)
  double missing_fraction = 0;   // volume(object - union) / volume(object)
  double object_volume = 0;      // m^3, from the column grid (exact in z, sampled in x, y)
  double union_volume = 0;       // m^3
  double diagonal = 0;           // m
  double grid_cell = 0;          // m, column spacing used for volumes
  double sample_spacing = 0;     // m, mean spacing of the object-surface samples
  double seconds = 0;            // evaluation time
};

// Each hull is re-hulled (qhull) from its vertices, so any convex OBJ is accepted.
// Errors: kEmptyMesh (no hulls or empty object), kZeroVolume (a flat hull), kLimitExceeded
// (grid_resolution or surface_samples outside the limits above).
Expected<DecompositionScore> EvaluateDecomposition(const TriangleMesh& object_O, const std::vector<TriangleMesh>& hulls_O,
                                                   const EvaluateParams& params = {});

// Volume of the union of convex hulls by exact vertical intervals on a column grid of
// `resolution` cells along the longest side. m^3.
double ConvexUnionVolume(const std::vector<TriangleMesh>& hulls_O, int resolution);

}  // namespace graspcheck
