// Internal to sim/: the separating-axis test of two convex hulls that the hull-hull narrowphase
// runs in place of Bullet's btPolyhedralContactClipping::findSeparatingAxis.
//
// Bullet tests every face normal of both hulls and the cross product of every pair of unique edge
// directions, projecting both hulls on each axis: for two scanned hulls of ~100 vertices that is
// ~30,000 axes and 3 million vertex projections per pair and step, most of a real gripper's
// trial time. Only the edge pairs whose arcs on the Gauss map cross span a face of the Minkowski
// difference, and the least overlap over all directions is reached at the normal of such a face
// (or of a face of either hull). This test keeps Bullet's face axes and its measure of overlap
// (the smaller of the two interval overlaps, on the same world-space vertices, in the same
// order, with the same tie rule) and drops the edge pairs that cannot span a Minkowski face,
// so it returns Bullet's axis and depth at a small fraction of the cost. It also adds Bullet's
// edge-edge contact point when the least-overlap axis comes from an edge pair.
#pragma once

#include <vector>

#include <btBulletCollisionCommon.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>

namespace graspcheck {

// The edge structure of a hull's polyhedron (btConvexPolyhedron, Bullet's merged faces), built
// once per shape.
struct HullEdgeGraph {
  struct Edge {
    int f0 = 0, f1 = 0;    // the two faces of `face_normals` it separates
    int axis = -1;         // index into axes: the Bullet direction it stands for
    int vertex = 0;        // one end, an index into the polyhedron's m_vertices
    btVector3 arc{0, 0, 0};  // unit normal of its Gauss arc's plane, normals[f1] x normals[f0]
  };
  std::vector<btVector3> face_normals;  // unit, outward, shape frame (of the exact hull's faces)
  std::vector<Edge> edges;              // each non-flat edge once
  std::vector<btVector3> axes;          // the polyhedron's m_uniqueEdges (Bullet's edge directions)
  std::vector<int> uncovered;           // axes no exact edge stands for, paired with every axis
  // For each of the polyhedron's m_faces: its vertices farthest along and against the face's
  // normal (m_plane), in the shape frame; witnesses of the hull's extent along that axis.
  std::vector<int> face_hi, face_lo;
  double inner_radius = 0;              // m, of the largest ball about m_localCenter inside the hull
  bool valid = false;                   // false: the hull's topology could not be read; use Bullet's test
};

// From the polyhedron's own vertices (the exact hull of them, through btConvexHullComputer).
HullEdgeGraph BuildHullEdgeGraph(const btConvexPolyhedron& polyhedron);

// Per hull pair, carried from one call to the next: for each face axis of one hull, the other
// hull's vertices that were extreme along it when last projected. Only hints: any vertex bounds
// the overlap from below (see FindLeastOverlapAxis), so stale or empty hints cost time, never
// the result.
struct SatHints {
  std::vector<int> b_hi, b_lo;  // [faces of A] vertices of B
  std::vector<int> a_hi, a_lo;  // [faces of B] vertices of A
};

// The axis of least overlap between hull A at X_WA and hull B at X_WB, oriented from B's centre
// towards A's (Bullet's normal-on-B). Returns false when some axis separates the hulls (no
// contact); else sets *n_W and adds the edge-edge point to `result` as Bullet does.
// An axis is projected on every vertex (as Bullet does) only when a lower bound on its overlap
// does not already exceed the least overlap so far: the bound is the difference of two vertices'
// projections computed exactly as the full projection computes them (the face's own extreme
// vertices, the other hull's hinted ones, an edge pair's ends), or the two inner balls', so an
// axis skipped could neither separate the hulls nor improve on the best, and the result is
// Bullet's bit for bit. `hints` may be null.
bool FindLeastOverlapAxis(const btConvexPolyhedron& a, const HullEdgeGraph& ga, const btTransform& X_WA,
                          const btConvexPolyhedron& b, const HullEdgeGraph& gb, const btTransform& X_WB,
                          btVector3* n_W, btDiscreteCollisionDetectorInterface::Result& result,
                          SatHints* hints = nullptr);

}  // namespace graspcheck
