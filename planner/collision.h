// Collision queries on triangle meshes: an AABB tree (BVH) per mesh, mesh-vs-mesh overlap
// with a margin (exact triangle-triangle distance), containment, ray casts, the table plane
// and sweeps (how far a mesh can translate along a direction before it touches another).
// Every query states its frames: a BVH lives in its mesh's own frame M; poses X_AB place B in A.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/mesh.h"

namespace graspcheck {

// Immutable after BuildBvh. Leaves hold up to kBvhLeafSize triangles.
struct MeshBvh {
  struct Node {
    Aabb box;
    int left = -1, right = -1;  // children (-1 for a leaf)
    int first = 0, count = 0;   // range in `order` (leaves)
    bool leaf() const { return left < 0; }
  };
  TriangleMesh mesh;                       // in frame M
  std::vector<Eigen::Vector3d> normals_M;  // [triangles] unit outward normals (zero if degenerate)
  std::vector<Node> nodes;                 // nodes[0] is the root (empty when the mesh is)
  std::vector<int> order;                  // triangle indices, grouped by leaf
  std::vector<Eigen::Vector2i> edges;      // unique undirected edges (vertex index pairs)
  bool closed = false;                     // topology closed: containment queries are meaningful
  bool empty() const { return nodes.empty(); }
};

MeshBvh BuildBvh(TriangleMesh mesh_M);

// First intersection of the ray origin + t dir (t in [0, t_max]) with the mesh, both faces.
struct RayHit {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();
  int triangle = -1;
  Eigen::Vector3d point_M = Eigen::Vector3d::Zero();
};
RayHit RayCast(const MeshBvh& bvh, const Eigen::Vector3d& origin_M, const Eigen::Vector3d& dir_M, double t_max);

// Whether a point is strictly inside a closed mesh (majority of three parity rays).
bool PointInside(const MeshBvh& bvh, const Eigen::Vector3d& p_M);

// The point of triangle abc closest to p.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

// Exact minimum distance between two triangles (0 when they intersect).
double TriangleTriangleDistance(const Eigen::Vector3d a[3], const Eigen::Vector3d b[3]);

// Whether mesh B (posed in A's frame by X_AB) comes within `margin` of mesh A: some pair of
// triangles closer than or equal to margin. With check_containment, also true when B lies
// wholly inside a closed A or A inside a closed B (no surfaces meet).
bool MeshesWithin(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double margin,
                  bool check_containment = true);

// Smallest signed height of mesh B's vertices above the plane {p : n_A . p = offset} of frame A.
double MinHeightAbovePlane(const MeshBvh& b, const Eigen::Isometry3d& X_AB, const Eigen::Vector3d& n_A, double offset);

// One way two meshes first touch when B translates along dir: the point (in A's frame, on
// A's surface) and the triangle of A that was touched.
struct TouchEvent {
  double t = 0;                                // m of travel along dir
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();  // touch point, in A, at the touch
  int triangle_A = -1;                          // touched triangle of A
  enum class Kind { kMovingVertex, kFixedVertex, kEdgeEdge } kind = Kind::kMovingVertex;
};

struct SweepResult {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();  // first-touch travel, m
  std::vector<TouchEvent> events;  // every touch within `tie_tolerance` of t (a flat landing gives several)
};

// Translates mesh B (posed in A by X_AB) along the unit direction dir_A by t in [0, t_max] and
// returns the exact first touch with the fixed mesh A: vertex rays both ways plus edge-edge.
// A mesh that already overlaps at t = 0 reports the first surface crossing, so callers that
// care check MeshesWithin at t = 0 first.
SweepResult SweepMesh(const MeshBvh& fixed_a, const MeshBvh& moving_b, const Eigen::Isometry3d& X_AB,
                      const Eigen::Vector3d& dir_A, double t_max, double tie_tolerance = 1e-7);

// Triangle pairs closer than `distance`: per pair, its distance (as t), the closest point on A
// and A's triangle, sorted by distance. Used to read off contacts after a bisection.
std::vector<TouchEvent> NearPoints(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double distance);

// Triangles of the BVH whose boxes overlap `box_M` (candidates; appended to `out`).
void QueryBox(const MeshBvh& bvh, const Aabb& box_M, std::vector<int>* out);

}  // namespace graspcheck

namespace graspcheck {

// How deep two meshes overlap (B posed in A by X_AB): every edge of either mesh is cut where it
// crosses the other's surface, and on the pieces that lie inside the other (closed) mesh, points
// `step` apart are measured for their distance to its surface; the deepest (to within step / 2).
// 0 when the meshes are apart or only touch (an edge on, or ending on, the other's surface);
// +infinity when one closed mesh lies wholly inside the other. An open mesh is only measured
// inside a closed one. A thin wall pierced right through counts with the depth its pieces reach
// inside the wall (at least half the wall where an edge passes through it, and the depth of the
// wall's edges inside the piercing mesh).
double MeshPenetrationDepth(const MeshBvh& a, const MeshBvh& b, const Eigen::Isometry3d& X_AB, double step = 2.5e-4);

}  // namespace graspcheck
