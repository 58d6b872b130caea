// Building a SimContext: Bullet shapes for the object (polyhedral hulls in a compound, child
// transforms place the principal frame at the body origin) and the gripper's multibody layout.
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "planner/collision.h"
#include "planner/convex_hull.h"
#include "sim/bullet_world.h"

namespace graspcheck {
namespace {

btTransform ToBtTransform(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(m, btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

// A polyhedral hull of the points (expressed in the frame the shape will live in), with the edge
// graph of its faces for the narrowphase (its user pointer).
std::unique_ptr<btConvexHullShape> MakeHull(const std::vector<Eigen::Vector3d>& points, double margin) {
  auto hull = std::make_unique<GraphedHullShape>();
  for (const auto& p : points) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
  hull->recalcLocalAabb();
  hull->optimizeConvexHull();        // keep only hull vertices
  hull->setMargin(margin);
  hull->initializePolyhedralFeatures();  // faces for SAT / polyhedral clipping
  if (const btConvexPolyhedron* poly = hull->getConvexPolyhedron()) hull->graph = BuildHullEdgeGraph(*poly);
  hull->setUserPointer(&hull->graph);
  return hull;
}

// Distance from p to the closed hull `h` (0 inside): the nearest of its triangles when p is
// outside some face plane.
double DistanceToHull(const TriangleMesh& h, const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& p) {
  bool outside = false;
  for (const auto& pl : planes) outside |= pl.head<3>().dot(p) + pl[3] > 0;
  if (!outside) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : h.triangles)
    best = std::min(best, (p - ClosestPointOnTriangle(p, h.vertices[t[0]], h.vertices[t[1]], h.vertices[t[2]])).norm());
  return best;
}

// GripperHullBudget's simplification of one hull (its vertices): the hull's extreme vertices
// along the axes, then, one at a time, the vertex farthest outside the hull of those chosen,
// until every vertex of the exact hull lies within max_deviation of the chosen ones' hull
// (that largest distance is the Hausdorff distance, the chosen hull lying inside the exact one).
// Returns the points to use and the deviation (0 when kept exact).
std::vector<Eigen::Vector3d> SimplifyHull(const std::vector<Eigen::Vector3d>& hull, const GripperHullBudget& budget,
                                          double* deviation) {
  *deviation = 0;
  const int n = static_cast<int>(hull.size());
  if (!budget.simplify || n <= budget.min_vertices) return hull;
  std::vector<char> taken(n, 0);
  std::vector<int> chosen;
  auto take = [&](int i) {
    if (!taken[i]) chosen.push_back(i);
    taken[i] = 1;
  };
  for (int k = 0; k < 3; ++k) {
    int lo = 0, hi = 0;
    for (int i = 1; i < n; ++i) {
      if (hull[i][k] < hull[lo][k]) lo = i;
      if (hull[i][k] > hull[hi][k]) hi = i;
    }
    take(lo);
    take(hi);
  }
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(chosen.size()) < n) {
    pts.clear();
    for (int i : chosen) pts.push_back(hull[i]);
    auto h = ComputeConvexHull(pts);
    int worst = -1;
    double worst_d = budget.max_deviation;
    if (!h) {
      // Coplanar so far: the vertex farthest from the chosen ones' centroid.
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& p : pts) c += p / static_cast<double>(pts.size());
      worst_d = -1;
      for (int i = 0; i < n; ++i)
        if (!taken[i] && (hull[i] - c).norm() > worst_d) worst_d = (hull[(worst = i)] - c).norm();
    } else {
      std::vector<Eigen::Vector4d> planes;
      for (const auto& t : h->triangles) {
        const Eigen::Vector3d& a = h->vertices[t[0]];
        const Eigen::Vector3d nrm = (h->vertices[t[1]] - a).cross(h->vertices[t[2]] - a);
        if (nrm.norm() > 0) planes.emplace_back(nrm.x() / nrm.norm(), nrm.y() / nrm.norm(), nrm.z() / nrm.norm(), -nrm.dot(a) / nrm.norm());
      }
      // The plane distance bounds the distance to the hull from below: pick by it first, and
      // measure the exact distance only once no vertex is beyond a plane by more than the budget.
      for (int i = 0; i < n; ++i) {
        if (taken[i]) continue;
        double d = -1e300;
        for (const auto& pl : planes) d = std::max(d, pl.head<3>().dot(hull[i]) + pl[3]);
        if (d > worst_d) worst_d = d, worst = i;
      }
      if (worst < 0) {
        double dev = 0;
        for (int i = 0; i < n; ++i) {
          if (taken[i]) continue;
          const double d = DistanceToHull(*h, planes, hull[i]);
          if (d > budget.max_deviation && d > worst_d) worst_d = d, worst = i;
          dev = std::max(dev, d);
        }
        if (worst < 0) {
          *deviation = dev;
          return pts;
        }
      }
    }
    take(worst);
  }
  return hull;
}

bool FiniteVector(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

CollisionShape SingleHullShape(const TriangleMesh& mesh_O, double mesh_volume) {
  CollisionShape s;
  ConvexPiece piece;
  piece.hull_O = mesh_O;
  piece.volume = mesh_volume;
  piece.component = -1;
  s.pieces.push_back(std::move(piece));
  s.mesh_volume = mesh_volume;
  s.pieces_volume = mesh_volume;
  return s;
}

Expected<std::shared_ptr<SimContext>> MakeSimContext(std::shared_ptr<const GripperModel> gripper,
                                                     const SimObject& object, const SimParams& params,
                                                     const GripperHullBudget& hull_budget) {
  if (!gripper) return MakeError(ErrorCode::kInvalidArgument, "no gripper model");
  const GripperModel& g = *gripper;
  const WorldParams& wp = params.world;
  if (!(wp.time_step > 0) || wp.time_step > 0.02 || wp.solver_iterations < 1)
    return MakeError(ErrorCode::kInvalidArgument, "time step must be in (0, 0.02] s and iterations >= 1");
  if (object.shape.pieces.empty()) return MakeError(ErrorCode::kInvalidArgument, "object has no collision pieces");
  if (!(object.mass.volume > 0)) return MakeError(ErrorCode::kZeroVolume, "object volume must be positive");
  if (g.links.empty()) return MakeError(ErrorCode::kInvalidArgument, "gripper has no links");
  if (g.profile.fingers.empty()) return MakeError(ErrorCode::kInvalidProfile, "gripper profile lists no finger");

  auto ctx = std::make_shared<SimContext>();
  ctx->gripper = gripper;
  ctx->object = object;
  ctx->params = params;
  ctx->friction = params.material.friction >= 0 ? params.material.friction : g.profile.friction;
  ctx->grip_force = params.material.grip_force > 0 ? params.material.grip_force : g.profile.max_grip_force;
  if (!(ctx->grip_force > 0)) return MakeError(ErrorCode::kInvalidArgument, "grip force must be positive");
  const double density = params.material.mass_override > 0 ? params.material.mass_override / object.mass.volume
                                                            : params.material.density;
  if (!(density > 0)) return MakeError(ErrorCode::kInvalidArgument, "density must be positive");
  ctx->object_mass = density * object.mass.volume;
  ctx->object_inertia_P = density * object.mass.principal_moments;
  if (!FiniteVector(ctx->object_inertia_P) || !(ctx->object_inertia_P.minCoeff() > 0))
    return MakeError(ErrorCode::kNonFiniteValue, "object principal moments must be finite and positive");

  // Object compound: child transform X_PO puts the O-frame hull into the principal frame P.
  ctx->object_shape = std::make_unique<btCompoundShape>(true, static_cast<int>(object.shape.pieces.size()));
  const btTransform X_PO = ToBtTransform(object.mass.X_OP().inverse());
  for (const ConvexPiece& piece : object.shape.pieces) {
    if (piece.hull_O.vertices.size() < 4) continue;
    auto hull = MakeHull(piece.hull_O.vertices, wp.collision_margin);
    ctx->hull_vertices += hull->getNumPoints();
    ctx->object_shape->addChildShape(X_PO, hull.get());
    ctx->object_pieces.push_back(std::move(hull));
  }
  if (ctx->object_pieces.empty()) return MakeError(ErrorCode::kInvalidArgument, "no collision piece has 4 points");
  if (!object.mesh_O.empty()) {
    ctx->exact_object_O = std::make_unique<MeshBvh>(BuildBvh(object.mesh_O));
    ctx->exact_hand = std::make_unique<GripperCollision>(BuildGripperCollision(g));
  }
  ctx->object_shape->setMargin(wp.collision_margin);

  // Gripper tree from the root: Bullet needs parents before children (breadth-first order).
  const int nl = static_cast<int>(g.links.size());
  std::vector<int> has_parent(nl, 0);
  for (const auto& j : g.joints)
    if (j.child_link >= 0 && j.child_link < nl) has_parent[j.child_link] = 1;
  int root = g.root_link;
  if (root < 0)
    for (int l = 0; l < nl && root < 0; ++l)
      if (!has_parent[l]) root = l;
  if (root < 0) return MakeError(ErrorCode::kInvalidUrdf, "gripper has no root link");
  ctx->root_link = root;
  ctx->mb_of_model_link.assign(nl, -2);
  ctx->mb_of_model_link[root] = -1;
  std::queue<int> frontier;
  frontier.push(root);
  while (!frontier.empty()) {
    const int p = frontier.front();
    frontier.pop();
    for (int ji = 0; ji < g.num_joints(); ++ji) {
      const GripperJoint& j = g.joints[ji];
      if (j.parent_link != p || j.child_link < 0 || j.child_link >= nl) continue;
      if (ctx->mb_of_model_link[j.child_link] != -2) continue;
      MbLink l;
      l.joint = ji;
      l.model_link = j.child_link;
      l.parent = ctx->mb_of_model_link[p];
      ctx->mb_of_model_link[j.child_link] = static_cast<int>(ctx->mb_links.size());
      ctx->mb_links.push_back(l);
      frontier.push(j.child_link);
    }
  }
  // Fingers: each profile finger's joint; links moved by it belong to the finger.
  ctx->finger_of_model_link.assign(nl, -1);
  for (size_t f = 0; f < g.profile.fingers.size(); ++f) {
    const FingerSpec& spec = g.profile.fingers[f];
    const int ji = spec.joint_index >= 0 ? spec.joint_index : JointByName(g, spec.joint);
    if (ji < 0 || ji >= g.num_joints())
      return MakeError(ErrorCode::kInvalidProfile, "finger joint '" + spec.joint + "' not in the URDF");
    const int mb = ctx->mb_of_model_link[g.joints[ji].child_link];
    if (mb < 0) return MakeError(ErrorCode::kInvalidProfile, "finger joint '" + spec.joint + "' not reachable from the root");
    const auto type = g.joints[ji].type;
    if (type == GripperJoint::Type::kFixed)
      return MakeError(ErrorCode::kInvalidProfile, "finger joint '" + spec.joint + "' is fixed");
    ctx->mb_links[mb].finger = static_cast<int>(f);
  }
  for (const MbLink& l : ctx->mb_links) {
    // A link belongs to the nearest finger joint on its path to the root.
    int cur = static_cast<int>(&l - ctx->mb_links.data());
    while (cur >= 0 && ctx->mb_links[cur].finger < 0) cur = ctx->mb_links[cur].parent;
    ctx->finger_of_model_link[l.model_link] = cur >= 0 ? ctx->mb_links[cur].finger : -1;
  }
  // Closed linkages cut open by the URDF tree, pinned in the world (Bullet link frames Lb are
  // the link frames moved to the COM; p_LLcm is filled below, so convert after it).
  const std::vector<LinkageClosure> closures = FindLinkageClosures(g);
  // Palm pose relative to the root: only fixed joints may lie between them.
  const int palm = g.palm_link >= 0 ? g.palm_link : root;
  {
    Eigen::Isometry3d X_RootPalm = Eigen::Isometry3d::Identity();
    int cur = palm;
    while (cur != root) {
      const int mb = ctx->mb_of_model_link[cur];
      if (mb < 0) return MakeError(ErrorCode::kInvalidProfile, "palm link not reachable from the root");
      const GripperJoint& j = g.joints[ctx->mb_links[mb].joint];
      if (j.type != GripperJoint::Type::kFixed)
        return MakeError(ErrorCode::kInvalidProfile, "a movable joint lies between the root and the palm");
      X_RootPalm = j.X_PJ * X_RootPalm;
      cur = j.parent_link;
    }
    ctx->X_GRoot = X_RootPalm.inverse();
  }
  // Masses, COMs and diagonal inertias (products of inertia dropped: documented).
  ctx->p_LLcm.assign(nl, Eigen::Vector3d::Zero());
  ctx->link_mass.assign(nl, 0.0);
  ctx->link_inertia.assign(nl, Eigen::Vector3d::Zero());
  constexpr double kFallbackGyrationRadius = 0.01;  // m, for links without usable inertia
  constexpr double kPalmGyrationRadius = 0.1;       // m, the heavy base's rotational inertia
  for (int l = 0; l < nl; ++l) {
    const GripperLink& link = g.links[l];
    ctx->p_LLcm[l] = FiniteVector(link.p_LLcm_L) ? link.p_LLcm_L : Eigen::Vector3d::Zero();
    if (l == root) {
      ctx->link_mass[l] = wp.palm_mass;
      ctx->link_inertia[l] = Eigen::Vector3d::Constant(wp.palm_mass * kPalmGyrationRadius * kPalmGyrationRadius);
      continue;
    }
    const double m = std::isfinite(link.mass) ? std::max(link.mass, wp.min_link_mass) : wp.min_link_mass;
    Eigen::Vector3d I = link.I_Lcm_L.diagonal();
    const double I_floor = m * kFallbackGyrationRadius * kFallbackGyrationRadius;
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(I[k]) || I[k] < I_floor) I[k] = I_floor;
    ctx->link_mass[l] = m;
    ctx->link_inertia[l] = I;
  }
  for (const LinkageClosure& c : closures) {
    MbLoop loop;
    loop.mb_a = ctx->mb_of_model_link[c.link_a];
    loop.mb_b = ctx->mb_of_model_link[c.link_b];
    if (loop.mb_a == -2 || loop.mb_b == -2 || loop.mb_a == loop.mb_b) continue;
    loop.p_a_Lb = c.p_A - ctx->p_LLcm[c.link_a];
    loop.p_b_Lb = c.p_B - ctx->p_LLcm[c.link_b];
    ctx->loops.push_back(loop);
  }
  // Link collision shapes in the Bullet link frame Lb (at the COM, axes of L).
  ctx->link_shapes.resize(nl);
  for (int l = 0; l < nl; ++l) {
    if (ctx->mb_of_model_link[l] == -2) continue;
    const GripperLink& link = g.links[l];
    std::vector<std::vector<Eigen::Vector3d>> parts;
    for (const LinkGeometry& geo : link.collisions) {
      std::vector<Eigen::Vector3d> pts;
      for (const auto& v : geo.mesh_Geo.vertices) pts.push_back(geo.X_LGeo * v - ctx->p_LLcm[l]);
      if (pts.size() >= 4) parts.push_back(std::move(pts));
    }
    if (parts.empty()) continue;
    bool pad = false;
    for (const FingerSpec& f : g.profile.fingers)
      for (int pl : f.pad_link_indices) pad |= pl == l;
    for (auto& pts : parts) {
      // The exact hull's vertices first (Bullet's own hull), then the budgeted simplification.
      auto exact = MakeHull(pts, wp.collision_margin);
      std::vector<Eigen::Vector3d> hull;
      for (int i = 0; i < exact->getNumPoints(); ++i) {
        const btVector3& v = exact->getUnscaledPoints()[i];
        hull.emplace_back(v.x(), v.y(), v.z());
      }
      ctx->gripper_hull_vertices_exact += static_cast<int>(hull.size());
      double deviation = 0;
      std::vector<Eigen::Vector3d> simple = pad ? hull : SimplifyHull(hull, hull_budget, &deviation);
      ctx->gripper_hull_deviation = std::max(ctx->gripper_hull_deviation, deviation);
      ctx->gripper_hull_vertices += static_cast<int>(simple.size());
      // An unchanged hull keeps its input points (and so Bullet's exact same shape).
      if (simple.size() < hull.size()) pts = std::move(simple);
    }
    if (parts.size() == 1) {
      auto hull = MakeHull(parts[0], wp.collision_margin);
      ctx->link_shapes[l] = std::move(hull);
    } else {
      auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(parts.size()));
      for (const auto& pts : parts) {
        auto hull = MakeHull(pts, wp.collision_margin);
        btTransform I;
        I.setIdentity();
        compound->addChildShape(I, hull.get());
        ctx->link_shape_parts.push_back(std::move(hull));
      }
      compound->setMargin(wp.collision_margin);
      ctx->link_shapes[l] = std::move(compound);
    }
  }
  return ctx;
}

void SetSteppingTimer(SimContext& c, bool on) {
  c.time_stepping = on;
  c.stepping_seconds = 0;
  c.stepping_steps = 0;
}

SteppingTime GetSteppingTime(const SimContext& c) { return {c.stepping_seconds, c.stepping_steps}; }

SimContextInfo GetSimContextInfo(const SimContext& c) {
  SimContextInfo info;
  info.object_mass = c.object_mass;
  info.object_inertia_P = c.object_inertia_P;
  info.grip_force = c.grip_force;
  info.friction = c.friction;
  info.object_pieces = static_cast<int>(c.object_pieces.size());
  info.object_hull_vertices = c.hull_vertices;
  info.gripper_links = static_cast<int>(c.mb_links.size()) + 1;
  info.gripper_hull_vertices = c.gripper_hull_vertices;
  info.gripper_hull_vertices_exact = c.gripper_hull_vertices_exact;
  info.gripper_hull_deviation = c.gripper_hull_deviation;
  for (const MbLink& l : c.mb_links)
    if (c.gripper->joints[l.joint].type != GripperJoint::Type::kFixed) ++info.gripper_dofs;
  return info;
}

}  // namespace graspcheck
