// Internal pieces of the decomposition, each in its own translation unit (qhull, CGAL).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck::acd_internal {

// Convex hull by qhull: closed, outward, triangulated; vertices are copies of input points.
// Errors: kEmptyMesh (< 4 points), kZeroVolume (flat input).
Expected<TriangleMesh> QhullHull(const std::vector<Eigen::Vector3d>& points);

// Triangulates the planar region bounded by directed edges (region on their left, 2-D CCW).
// points_2d: [n] projected vertices; edges: [m] (from, to) indices into points_2d.
// Output triangles are CCW in 2-D and use only the given points. False when the constrained
// triangulation needed extra points (crossing or duplicate input) or failed.
bool TriangulateCap(const std::vector<Eigen::Vector2d>& points_2d,
                    const std::vector<std::pair<int, int>>& edges,
                    std::vector<Eigen::Vector3i>* triangles);

// Largest distance from any of the points to the mesh surface (a BVH over its triangles), m.
double MaxDistanceToSurface(const std::vector<Eigen::Vector3d>& points, const TriangleMesh& mesh, int* argmax = nullptr);

// The largest distance from the boundary of the union of convex hulls to `surface` (when the
// surface is closed: to the solid it bounds, 0 inside it, so the figure is how far the union
// strays outside the object), by branch and bound over the hulls' facets. Distance is
// 1-Lipschitz and, to one surface triangle, convex: a facet part whose bound from its vertices
// (farthest + longest edge / sqrt(3), nearest + longest edge, or the largest vertex distance to
// one surface triangle) stays below the best found cannot hold a farther point. A facet part
// inside another hull is not on the union's boundary and is skipped. facets[k]: which facets of
// hulls[k] to test (a null pointer = all). Facets whose bound is within
// max(best * (1 + rel_tol) + tol, floor) are not refined: the true distance lies in
// [lower, upper], upper = max(lower * (1 + rel_tol) + tol, floor).
// With stop_above > 0 the search ends once a point farther than stop_above is found.
struct DistanceBounds {
  double lower = 0;  // m, attained at a point found
  double upper = 0;  // m, no point is farther
};
DistanceBounds UnionToSurfaceDistance(const std::vector<TriangleMesh>& hulls, const std::vector<std::vector<int>>* facets,
                                      const TriangleMesh& surface, double tol, double floor = 0, double stop_above = -1,
                                      double rel_tol = 0);

}  // namespace graspcheck::acd_internal
