#include "planner/contacts.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace graspcheck {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Touch points closer than this are one point (duplicates from vertex and edge tests).
constexpr double kSamePoint = 1e-9;
// A touch point within this of a facet lies on it (rounding at centimetre scales is ~1e-17).
constexpr double kOnFacet = 1e-10;
// Rotation change below which a finger element is taken to translate (prismatic chain).
constexpr double kPureTranslation = 1e-9;

struct Touch {
  Vector3d p_O;
  int triangle;
};

Vector3d InwardNormal(const MeshBvh& target, int tri) { return -target.normals_M[tri]; }

double PointTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  // Distance to the plane when the projection is inside, else to the nearest edge.
  const Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len <= 0) return std::numeric_limits<double>::infinity();
  const Vector3d nh = n / len;
  const Vector3d q = p - nh.dot(p - a) * nh;
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 && (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return std::abs(nh.dot(p - a));
  auto seg = [&](const Vector3d& u, const Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

// Turns simultaneous touch points on the target into a centre contact and a patch polygon.
// `dir_O` is the pad's motion at the touch: where a touch point lies on an edge or vertex of
// the target (several incident facets), the facet that faces the pad most is the touched one.
PadTouch MakePadTouch(const MeshBvh& target, std::vector<Touch> touches, int element, int finger, const Vector3d& dir_O) {
  PadTouch pad;
  pad.element = element;
  auto facing = [&](int tri) { return target.normals_M[tri].dot(dir_O); };  // more negative faces the pad more
  auto better = [&](int a, int b) { return facing(a) != facing(b) ? facing(a) < facing(b) : a < b; };
  std::sort(touches.begin(), touches.end(), [](const Touch& a, const Touch& b) {
    for (int k = 0; k < 3; ++k) {
      if (a.p_O[k] != b.p_O[k]) return a.p_O[k] < b.p_O[k];
    }
    return a.triangle < b.triangle;
  });
  std::vector<Touch> unique;
  for (const auto& t : touches) {
    bool dup = false;
    for (auto& u : unique) {
      if ((u.p_O - t.p_O).norm() <= kSamePoint) {
        if (better(t.triangle, u.triangle)) u.triangle = t.triangle;
        dup = true;
        break;
      }
    }
    if (!dup) unique.push_back(t);
  }
  // A touch on a facet's edge or vertex may have been found on one incident facet only: look
  // at every target facet through the point and keep the one that faces the pad most. Its
  // normal is the contact normal. The pad's own direction, though inside the cone of the
  // incident normals, is not used: a mesh edge stands for a surface that turns there, and a
  // flat pad pressed on it off the tangent (the mug's bottom rim, 27 deg off) is squeezed out
  // in simulation; the facet normal tells the friction cone what the surface really offers.
  std::vector<Vector3d> normals(unique.size());
  for (size_t i = 0; i < unique.size(); ++i) {
    auto& u = unique[i];
    std::vector<int> near;
    QueryBox(target, Aabb{u.p_O - Vector3d::Constant(kOnFacet), u.p_O + Vector3d::Constant(kOnFacet)}, &near);
    for (int tri : near) {
      const auto& f = target.mesh.triangles[tri];
      const Vector3d& a = target.mesh.vertices[f[0]];
      const Vector3d& b = target.mesh.vertices[f[1]];
      const Vector3d& c = target.mesh.vertices[f[2]];
      if (PointTriangleDistance(u.p_O, a, b, c) > kOnFacet) continue;
      if (better(tri, u.triangle)) u.triangle = tri;
    }
    normals[i] = InwardNormal(target, u.triangle);
  }
  // The centre's normal: the mean of the distinct point normals (one per facet or edge).
  std::vector<Vector3d> distinct;
  for (const auto& nrm : normals) {
    bool seen = false;
    for (const auto& d : distinct) seen = seen || (d - nrm).norm() < 1e-9;
    if (!seen) distinct.push_back(nrm);
  }
  Vector3d n = Vector3d::Zero();
  for (const auto& d : distinct) n += d;
  if (n.norm() < 1e-12) n = normals.front();
  n.normalize();

  // Convex hull of the points in the plane perpendicular to n (monotone chain).
  Vector3d t1, t2;
  {
    const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    t1 = n.cross(a).normalized();
    t2 = n.cross(t1);
  }
  std::vector<int> idx(unique.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  auto uv = [&](int i) { return Eigen::Vector2d(unique[i].p_O.dot(t1), unique[i].p_O.dot(t2)); };
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    const auto pa = uv(a), pb = uv(b);
    if (pa.x() != pb.x()) return pa.x() < pb.x();
    return pa.y() < pb.y();
  });
  auto cross2 = [&](int o, int a, int b) {
    const auto po = uv(o), pa = uv(a), pb = uv(b);
    return (pa - po).x() * (pb - po).y() - (pa - po).y() * (pb - po).x();
  };
  std::vector<int> hull;
  if (idx.size() <= 2) {
    hull = idx;
  } else {
    std::vector<int> h(2 * idx.size());
    int k = 0;
    for (size_t i = 0; i < idx.size(); ++i) {
      while (k >= 2 && cross2(h[k - 2], h[k - 1], idx[i]) <= 1e-18) k--;
      h[k++] = idx[i];
    }
    for (int i = static_cast<int>(idx.size()) - 2, lo = k + 1; i >= 0; --i) {
      while (k >= lo && cross2(h[k - 2], h[k - 1], idx[i]) <= 1e-18) k--;
      h[k++] = idx[i];
    }
    h.resize(std::max(k - 1, 1));
    hull = h;
  }

  // Centre: area centroid of the polygon; the midpoint of a segment; the point itself.
  Vector3d centre = Vector3d::Zero();
  double area = 0;
  for (size_t i = 1; i + 1 < hull.size(); ++i) {
    const Vector3d& a = unique[hull[0]].p_O;
    const Vector3d& b = unique[hull[i]].p_O;
    const Vector3d& c = unique[hull[i + 1]].p_O;
    const double w = 0.5 * (b - a).cross(c - a).norm();
    centre += w * (a + b + c) / 3.0;
    area += w;
  }
  if (area > 1e-16) {
    centre /= area;
  } else {
    // Collinear: the two points farthest apart.
    int ia = 0, ib = 0;
    double best = -1;
    for (size_t i = 0; i < unique.size(); ++i) {
      for (size_t j = i; j < unique.size(); ++j) {
        const double d = (unique[i].p_O - unique[j].p_O).norm();
        if (d > best) { best = d; ia = static_cast<int>(i); ib = static_cast<int>(j); }
      }
    }
    centre = 0.5 * (unique[ia].p_O + unique[ib].p_O);
    if (hull.size() > 2) hull = {ia, ib};
  }
  int nearest = 0;
  for (size_t i = 1; i < unique.size(); ++i) {
    if ((unique[i].p_O - centre).norm() < (unique[nearest].p_O - centre).norm()) nearest = static_cast<int>(i);
  }
  pad.centre.p_OC_O = centre;
  pad.centre.nhat_C_O = n;
  pad.centre.finger = finger;
  pad.centre.triangle = unique[nearest].triangle;
  pad.centre.weight = 1.0;
  for (int h : hull) {
    Contact c;
    c.p_OC_O = unique[h].p_O;
    c.nhat_C_O = normals[h];
    c.finger = finger;
    c.triangle = unique[h].triangle;
    c.weight = 1.0 / static_cast<double>(hull.size());
    pad.patch.push_back(c);
  }
  return pad;
}

std::vector<int> FingerElements(const GripperModel& model, const GripperCollision& gc, int finger) {
  std::vector<int> out;
  for (size_t e = 0; e < gc.elements.size(); ++e) {
    if (gc.link_finger[gc.elements[e].link] == finger) out.push_back(static_cast<int>(e));
  }
  return out;
}

Isometry3d ElementPose(const GripperCollision& gc, const std::vector<Isometry3d>& X_GL, const Isometry3d& X_OG, int e) {
  return X_OG * X_GL[gc.elements[e].link] * gc.elements[e].X_LGeo;
}

FingerClosure CloseOneFinger(const GripperModel& model, const GripperCollision& gc, const MeshBvh& target,
                             const Isometry3d& X_OG, const GripperConfiguration& q_open, int f,
                             const ContactParams& params) {
  FingerClosure out;
  const FingerSpec& spec = model.profile.fingers[f];
  double lower = 0, upper = 0;
  FingerJointRange(model, f, &lower, &upper);  // a follower moves over its driver's image
  const double q0 = q_open[spec.joint_index];
  const double q_limit = spec.close_sign > 0 ? upper : lower;
  const double s_max = std::abs(q_limit - q0);
  const double sign = q_limit >= q0 ? 1.0 : -1.0;
  out.q = q_limit;
  out.travel = s_max;
  const std::vector<int> elements = FingerElements(model, gc, f);
  if (elements.empty()) {
    out.reason = "finger " + spec.joint + " has no pad geometry";
    return out;
  }
  GripperConfiguration qa = q_open, qb = q_open;
  SetFingerValue(model, gc, f, q0, &qa);
  SetFingerValue(model, gc, f, q_limit, &qb);
  const auto P0 = ComputeLinkPoses(model, qa);
  const auto P1 = ComputeLinkPoses(model, qb);
  for (int e : elements) {
    if (MeshesWithin(target, gc.elements[e].bvh_Geo, ElementPose(gc, P0, X_OG, e), 0.0, true)) {
      out.reason = "pad of " + spec.joint + " overlaps the object at the open configuration";
      return out;
    }
  }
  if (s_max <= 0) {
    out.reason = "finger " + spec.joint + " has no closing range";
    return out;
  }
  bool prismatic = true;
  for (int e : elements) {
    const Isometry3d A = ElementPose(gc, P0, X_OG, e), B = ElementPose(gc, P1, X_OG, e);
    if ((A.linear() - B.linear()).norm() > kPureTranslation) prismatic = false;
  }

  if (prismatic) {
    // Each element translates linearly with the joint value: sweep it exactly.
    struct ElementHit { int e; double s; std::vector<TouchEvent> events; Vector3d dir; };
    std::vector<ElementHit> hits;
    double s_best = std::numeric_limits<double>::infinity();
    double tie_s = 0;
    for (int e : elements) {
      const Isometry3d A = ElementPose(gc, P0, X_OG, e), B = ElementPose(gc, P1, X_OG, e);
      const Vector3d delta = B.translation() - A.translation();
      const double len = delta.norm();
      if (len < 1e-12) continue;
      const SweepResult sweep = SweepMesh(target, gc.elements[e].bvh_Geo, A, delta / len, len, params.tie_tolerance);
      if (!sweep.hit) continue;
      const double s = sweep.t / len * s_max;
      tie_s = std::max(tie_s, params.tie_tolerance / len * s_max);
      hits.push_back({e, s, sweep.events, delta / len});
      s_best = std::min(s_best, s);
    }
    if (hits.empty()) {
      out.reason = "finger " + spec.joint + " closes without touching the object";
      return out;
    }
    out.touched = true;
    out.travel = s_best;
    out.q = q0 + sign * s_best;
    for (const auto& h : hits) {
      if (h.s > s_best + tie_s) continue;
      std::vector<Touch> touches;
      for (const auto& ev : h.events) touches.push_back({ev.p_A, ev.triangle_A});
      out.pads.push_back(MakePadTouch(target, touches, h.e, f, h.dir));
    }
    return out;
  }

  // Revolute (or mixed) chain: coarse samples, then bisection on the joint value.
  auto overlaps_at = [&](double s) {
    GripperConfiguration q = q_open;
    SetFingerValue(model, gc, f, q0 + sign * s, &q);
    const auto P = ComputeLinkPoses(model, q);
    for (int e : elements) {
      if (MeshesWithin(target, gc.elements[e].bvh_Geo, ElementPose(gc, P, X_OG, e), 0.0, true)) return true;
    }
    return false;
  };
  const int steps = std::max(2, params.revolute_steps);
  double lo = 0, hi = -1;
  for (int k = 1; k <= steps; ++k) {
    const double s = s_max * k / steps;
    if (overlaps_at(s)) { hi = s; break; }
    lo = s;
  }
  if (hi < 0) {
    out.reason = "finger " + spec.joint + " closes without touching the object";
    return out;
  }
  while (hi - lo > params.revolute_tolerance) {
    const double mid = 0.5 * (lo + hi);
    if (overlaps_at(mid)) hi = mid; else lo = mid;
  }
  GripperConfiguration q = q_open;
  SetFingerValue(model, gc, f, q0 + sign * lo, &q);
  const auto P = ComputeLinkPoses(model, q);
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, std::vector<TouchEvent>>> near;
  for (int e : elements) {
    auto pts = NearPoints(target, gc.elements[e].bvh_Geo, ElementPose(gc, P, X_OG, e), params.revolute_touch_distance);
    if (pts.empty()) continue;
    best = std::min(best, pts.front().t);
    near.emplace_back(e, std::move(pts));
  }
  if (near.empty()) {
    out.reason = "finger " + spec.joint + ": touch not resolved by bisection";
    return out;
  }
  out.touched = true;
  out.travel = lo;
  out.q = q0 + sign * lo;
  GripperConfiguration q_hi = q_open;
  SetFingerValue(model, gc, f, q0 + sign * hi, &q_hi);
  const auto P_hi = ComputeLinkPoses(model, q_hi);
  for (const auto& [e, pts] : near) {
    if (pts.front().t > best + params.revolute_touch_distance) continue;
    std::vector<Touch> touches;
    Vector3d centre = Vector3d::Zero();
    for (const auto& ev : pts) {
      touches.push_back({ev.p_A, ev.triangle_A});
      centre += ev.p_A;
    }
    centre /= static_cast<double>(pts.size());
    // The pad's motion at the touch: how the touch point, fixed to the pad, moves from lo to hi.
    const Isometry3d X_lo = ElementPose(gc, P, X_OG, e), X_hi = ElementPose(gc, P_hi, X_OG, e);
    Vector3d dir = X_hi * (X_lo.inverse() * centre) - centre;
    dir = dir.norm() > 0 ? Vector3d(dir.normalized()) : Vector3d::Zero();
    out.pads.push_back(MakePadTouch(target, touches, e, f, dir));
  }
  return out;
}

}  // namespace

GripperCollision BuildGripperCollision(const GripperModel& model) {
  GripperCollision gc;
  gc.link_finger.assign(model.links.size(), -1);
  gc.finger_joint_set.assign(model.joints.size(), 0);
  for (size_t f = 0; f < model.profile.fingers.size(); ++f) {
    const auto& spec = model.profile.fingers[f];
    if (spec.joint_index >= 0 && spec.joint_index < model.num_joints()) gc.finger_joint_set[spec.joint_index] = 1;
    for (int l : spec.pad_link_indices) {
      if (l >= 0 && l < static_cast<int>(model.links.size())) gc.link_finger[l] = static_cast<int>(f);
    }
  }
  for (size_t l = 0; l < model.links.size(); ++l) {
    for (const auto& geo : model.links[l].collisions) {
      if (geo.mesh_Geo.empty()) continue;
      GripperCollision::Element el;
      el.link = static_cast<int>(l);
      el.X_LGeo = geo.X_LGeo;
      el.bvh_Geo = BuildBvh(geo.mesh_Geo);
      gc.elements.push_back(std::move(el));
    }
  }
  return gc;
}

void SetFingerValue(const GripperModel& model, const GripperCollision& gc, int finger, double value,
                    GripperConfiguration* q) {
  (void)gc;  // the chain a finger moves is the model's (SetFingerJoint)
  SetFingerJoint(model, finger, value, q);
}

ClosureResult CloseFingers(const GripperModel& model, const GripperCollision& gc, const MeshBvh& target_O,
                           const Isometry3d& X_OG, const GripperConfiguration& q_open, const ContactParams& params) {
  ClosureResult out;
  out.q_grasp = q_open;
  out.all_touched = !model.profile.fingers.empty();
  if (target_O.empty()) {
    out.all_touched = false;
    out.reason = "empty target mesh";
    return out;
  }
  for (size_t f = 0; f < model.profile.fingers.size(); ++f) {
    FingerClosure fc = CloseOneFinger(model, gc, target_O, X_OG, q_open, static_cast<int>(f), params);
    SetFingerValue(model, gc, static_cast<int>(f), fc.q, &out.q_grasp);
    if (!fc.touched) {
      if (out.all_touched) out.reason = fc.reason;
      out.all_touched = false;
    }
    for (const auto& pad : fc.pads) {
      out.point_contacts.push_back(pad.centre);
      out.patch_contacts.insert(out.patch_contacts.end(), pad.patch.begin(), pad.patch.end());
    }
    out.fingers.push_back(std::move(fc));
  }
  // Opening: the largest spread of the fingers' contact centres along the closing line.
  const Vector3d closing_O = X_OG.linear() * model.profile.closing_G.normalized();
  std::vector<Vector3d> centres;
  for (const auto& fc : out.fingers) {
    if (fc.pads.empty()) continue;
    Vector3d c = Vector3d::Zero();
    for (const auto& pad : fc.pads) c += pad.centre.p_OC_O;
    centres.push_back(c / static_cast<double>(fc.pads.size()));
  }
  for (size_t i = 0; i < centres.size(); ++i) {
    for (size_t j = i + 1; j < centres.size(); ++j) {
      out.opening = std::max(out.opening, std::abs((centres[j] - centres[i]).dot(closing_O)));
    }
  }
  return out;
}

}  // namespace graspcheck
