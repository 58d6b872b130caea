// Contacts by closing fingers, against analytic answers: a parallel jaw across a box (contacts
// exactly on the faces, inward normals, opening = box width, patch corners), a hinged finger
// whose touch angle has a closed form, and the bundled grippers.
#include "planner/contacts.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "planner/primitives.h"
#include "planner/quality.h"

namespace graspcheck {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// The sweep is exact up to rounding on centimetre coordinates.
constexpr double kExact = 1e-12;
// Bisection stops at 1e-7 rad; at 7 cm that moves a point by 7e-9 m.
constexpr double kBisection = 1e-6;

Isometry3d Translation(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p;
  return X;
}

LinkGeometry BoxGeometry(const Vector3d& size, const Vector3d& centre_L) {
  LinkGeometry g;
  g.type = LinkGeometry::Type::kBox;
  g.box_size = size;
  g.X_LGeo = Translation(centre_L);
  g.mesh_Geo = MakeBoxMesh(size);
  return g;
}

// Palm at G; two prismatic fingers along +y and -y; each pad's inner face sits at |y| = q.
// Approach +z; pads span z in [0.05, 0.07]; pads 20 mm x 20 mm, 10 mm thick.
GripperModel TwoJawModel() {
  GripperModel m;
  m.links.resize(3);
  m.links[0].name = "palm";
  m.links[0].collisions.push_back(BoxGeometry(Vector3d(0.03, 0.12, 0.02), Vector3d(0, 0, 0.0)));
  m.links[1].name = "left_pad";
  m.links[1].collisions.push_back(BoxGeometry(Vector3d(0.02, 0.01, 0.02), Vector3d(0, 0.005, 0.06)));
  m.links[2].name = "right_pad";
  m.links[2].collisions.push_back(BoxGeometry(Vector3d(0.02, 0.01, 0.02), Vector3d(0, 0.005, 0.06)));
  for (int side = 0; side < 2; ++side) {
    GripperJoint j;
    j.name = side == 0 ? "left" : "right";
    j.type = GripperJoint::Type::kPrismatic;
    j.parent_link = 0;
    j.child_link = 1 + side;
    Isometry3d X = Isometry3d::Identity();
    if (side == 1) X.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitZ()).toRotationMatrix();
    j.X_PJ = X;
    j.axis_J = Vector3d::UnitY();
    j.lower = 0.0;
    j.upper = 0.04;
    m.joints.push_back(j);
    FingerSpec f;
    f.joint = j.name;
    f.joint_index = side;
    f.close_sign = -1;
    f.pad_links = {m.links[1 + side].name};
    f.pad_link_indices = {1 + side};
    m.profile.fingers.push_back(f);
  }
  m.root_link = 0;
  m.palm_link = 0;
  m.profile.name = "two_jaw_test";
  m.profile.approach_G = Vector3d::UnitZ();
  m.profile.closing_G = Vector3d::UnitY();
  return m;
}

GripperConfiguration Open(const GripperModel& m) {
  GripperConfiguration q(m.num_joints());
  for (int i = 0; i < m.num_joints(); ++i) q[i] = m.joints[i].upper;
  return q;
}

TEST(ContactsTest, ParallelJawAcrossBoxIsExact) {
  const GripperModel model = TwoJawModel();
  const GripperCollision gc = BuildGripperCollision(model);
  const double width = 0.05;
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(0.1, width, 0.1)));
  // Palm 6 cm below the box centre: the pads straddle the centre.
  const Isometry3d X_OG = Translation(Vector3d(0.003, 0, -0.06));
  const ClosureResult r = CloseFingers(model, gc, box, X_OG, Open(model));
  ASSERT_TRUE(r.all_touched) << r.reason;
  EXPECT_NEAR(r.opening, width, kExact);
  EXPECT_NEAR(r.q_grasp[0], width / 2, kExact);
  EXPECT_NEAR(r.q_grasp[1], width / 2, kExact);
  ASSERT_EQ(r.point_contacts.size(), 2u);
  for (const auto& c : r.point_contacts) {
    const double side = c.finger == 0 ? 1.0 : -1.0;
    EXPECT_NEAR(c.p_OC_O.y(), side * width / 2, kExact);
    EXPECT_NEAR(c.p_OC_O.x(), 0.003, kExact);  // centre of the pad face
    EXPECT_NEAR(c.p_OC_O.z(), 0.0, kExact);
    EXPECT_NEAR((c.nhat_C_O - Vector3d(0, -side, 0)).norm(), 0.0, kExact);  // inward
    EXPECT_GE(c.triangle, 0);
  }
  // Patch: the 20 mm square pad face clipped to the box face: four corners, weights 1/4.
  ASSERT_EQ(r.patch_contacts.size(), 8u);
  double weight_sum[2] = {0, 0};
  for (const auto& c : r.patch_contacts) {
    weight_sum[c.finger] += c.weight;
    EXPECT_NEAR(std::abs(c.p_OC_O.x() - 0.003), 0.01, kExact);
    EXPECT_NEAR(std::abs(c.p_OC_O.z()), 0.01, kExact);
  }
  EXPECT_NEAR(weight_sum[0], 1.0, kExact);
  EXPECT_NEAR(weight_sum[1], 1.0, kExact);
}

TEST(ContactsTest, PatchIsClippedToTheFace) {
  // The pad overhangs the box's top edge by 5 mm: the patch is the 20 x 15 mm overlap.
  const GripperModel model = TwoJawModel();
  const GripperCollision gc = BuildGripperCollision(model);
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(0.1, 0.05, 0.1)));
  const Isometry3d X_OG = Translation(Vector3d(0, 0, 0.05 + 0.005 - 0.07));  // pad top 5 mm above the face
  const ClosureResult r = CloseFingers(model, gc, box, X_OG, Open(model));
  ASSERT_TRUE(r.all_touched) << r.reason;
  double zmax = -1, zmin = 1;
  for (const auto& c : r.patch_contacts) {
    zmax = std::max(zmax, c.p_OC_O.z());
    zmin = std::min(zmin, c.p_OC_O.z());
  }
  EXPECT_NEAR(zmax, 0.05, kExact);
  EXPECT_NEAR(zmin, 0.05 - 0.015, kExact);
  // The centre contact is the clipped rectangle's centroid.
  EXPECT_NEAR(r.point_contacts[0].p_OC_O.z(), 0.05 - 0.0075, kExact);
}

TEST(ContactsTest, TooWideObjectTouchesNothing) {
  const GripperModel model = TwoJawModel();
  const GripperCollision gc = BuildGripperCollision(model);
  // 10 cm wide: the open pads (8 cm apart) start inside it.
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(0.1, 0.1, 0.1)));
  const ClosureResult r = CloseFingers(model, gc, box, Translation(Vector3d(0, 0, -0.06)), Open(model));
  EXPECT_FALSE(r.all_touched);
  EXPECT_NE(r.reason.find("overlaps the object at the open"), std::string::npos) << r.reason;
  // Placed beside the object: the fingers close on air.
  const ClosureResult miss = CloseFingers(model, gc, box, Translation(Vector3d(0.3, 0, -0.06)), Open(model));
  EXPECT_FALSE(miss.all_touched);
  EXPECT_NE(miss.reason.find("without touching"), std::string::npos) << miss.reason;
}

TEST(ContactsTest, OffCentreObjectStopsEachFingerOnItsOwn) {
  const GripperModel model = TwoJawModel();
  const GripperCollision gc = BuildGripperCollision(model);
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(0.1, 0.03, 0.1)));
  const ClosureResult r = CloseFingers(model, gc, box, Translation(Vector3d(0, -0.01, -0.06)), Open(model));
  ASSERT_TRUE(r.all_touched);
  // Box spans y in [-0.015, 0.015]; palm at y = -0.01: left face 0.025 away, right 0.005.
  EXPECT_NEAR(r.q_grasp[0], 0.025, kExact);
  EXPECT_NEAR(r.q_grasp[1], 0.005, kExact);
  EXPECT_NEAR(r.opening, 0.03, kExact);
}

TEST(ContactsTest, PadOnABoxEdgeTakesTheTouchedFacetsNormal) {
  // A 40 x 40 x 100 mm box turned 30 deg about z: each pad (closing along y) meets a vertical
  // edge, not a face. The edge's two faces have outward normals at 120 and 30 deg from +x; the
  // one facing the +y pad most (120 deg, 30 deg off the pad) is the touched facet, and its
  // normal, not the pad's direction, is the contact normal.
  const GripperModel model = TwoJawModel();
  const GripperCollision gc = BuildGripperCollision(model);
  const double half = 0.02, turn = M_PI / 6;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(turn, Vector3d::UnitZ()).toRotationMatrix();
  TriangleMesh mesh = MakeBoxMesh(Vector3d(2 * half, 2 * half, 0.1));
  for (auto& v : mesh.vertices) v = R * v;
  const MeshBvh box = BuildBvh(mesh);
  const ClosureResult r = CloseFingers(model, gc, box, Translation(Vector3d(0, 0, -0.06)), Open(model));
  ASSERT_TRUE(r.all_touched) << r.reason;
  ASSERT_EQ(r.point_contacts.size(), 2u);
  const Vector3d corner = R * Vector3d(half, half, 0);                 // the edge the +y pad meets
  const Vector3d n_face_O(-std::sin(turn), std::cos(turn), 0);         // outward, 120 deg from +x
  for (const auto& c : r.point_contacts) {
    const double side = c.finger == 0 ? 1.0 : -1.0;  // finger 0 sits at +y; the box is point-symmetric
    EXPECT_NEAR((c.p_OC_O - side * corner).norm(), 0.0, kExact);
    EXPECT_NEAR((c.nhat_C_O + side * n_face_O).norm(), 0.0, kExact);
    const Vector3d push_O(0, -side, 0);
    EXPECT_NEAR(std::acos(c.nhat_C_O.dot(push_O)), turn, kExact);
  }
  for (const auto& c : r.patch_contacts) {
    const double side = c.finger == 0 ? 1.0 : -1.0;
    EXPECT_NEAR((c.nhat_C_O + side * n_face_O).norm(), 0.0, kExact);
  }
  // The contacts' line runs 45 deg off these normals: a pinch on the edges holds only when
  // the friction cone is wider than 45 deg (mu > 1). The pad's direction (15 deg off the
  // line) would have called it force closure at mu = 0.5, which the simulator refutes.
  QualityParams q;
  q.model = ContactModel::kSoftFinger;
  q.rho = 0.06;
  q.compute_volume = false;
  q.mu = 0.5;
  auto slippery = EvaluateGraspQuality(r.point_contacts, q, &box.mesh);
  ASSERT_TRUE(slippery.ok()) << slippery.error().ToString();
  EXPECT_FALSE(slippery->force_closure);
  q.mu = 1.2;  // cone half-angle 50 deg; the 8-edge pyramid's narrowest is atan(1.2 cos 22.5) = 48 deg
  auto grippy = EvaluateGraspQuality(r.point_contacts, q, &box.mesh);
  ASSERT_TRUE(grippy.ok()) << grippy.error().ToString();
  EXPECT_TRUE(grippy->force_closure);
}

TEST(ContactsTest, RevoluteFingerTouchAngleHasClosedForm) {
  // One finger hinged about x at pivot (0, 0.045, -0.06); its pad spans z in [0.05, 0.07] and
  // y in [-0.01, 0] of the link. Rotating by theta moves the inner tip edge (y = -0.01,
  // z = 0.07) to y = 0.045 - 0.01 cos(theta) - 0.07 sin(theta); it meets the face y = 0.025 at
  // 0.01 cos(theta) + 0.07 sin(theta) = 0.02.
  GripperModel m;
  m.links.resize(2);
  m.links[0].name = "palm";
  m.links[1].name = "finger";
  m.links[1].collisions.push_back(BoxGeometry(Vector3d(0.02, 0.01, 0.02), Vector3d(0, -0.005, 0.06)));
  GripperJoint j;
  j.name = "hinge";
  j.type = GripperJoint::Type::kRevolute;
  j.parent_link = 0;
  j.child_link = 1;
  j.X_PJ = Translation(Vector3d(0, 0.045, 0));
  j.axis_J = Vector3d::UnitX();
  j.lower = 0;
  j.upper = 1.0;
  m.joints.push_back(j);
  FingerSpec f;
  f.joint = "hinge";
  f.joint_index = 0;
  f.close_sign = 1;
  f.pad_links = {"finger"};
  f.pad_link_indices = {1};
  m.profile.fingers.push_back(f);
  m.root_link = m.palm_link = 0;
  const GripperCollision gc = BuildGripperCollision(m);
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(0.1, 0.05, 0.1)));
  GripperConfiguration q_open(1);
  q_open[0] = 0;
  const ClosureResult r = CloseFingers(m, gc, box, Translation(Vector3d(0, 0, -0.06)), q_open);
  ASSERT_TRUE(r.all_touched) << r.reason;
  const double R = std::hypot(0.01, 0.07);
  const double theta = std::asin(0.02 / R) - std::atan2(0.01, 0.07);
  EXPECT_NEAR(r.q_grasp[0], theta, kBisection);
  ASSERT_EQ(r.point_contacts.size(), 1u);
  const Contact& c = r.point_contacts[0];
  EXPECT_NEAR(c.p_OC_O.y(), 0.025, 1e-5);  // touch read 2e-5 m before contact at most
  EXPECT_NEAR(c.p_OC_O.z(), -0.06 + (-0.01) * std::sin(theta) + 0.07 * std::cos(theta), 1e-5);
  EXPECT_NEAR(c.p_OC_O.x(), 0.0, 1e-9);  // the tip edge touches along its length
  EXPECT_NEAR((c.nhat_C_O - Vector3d(0, -1, 0)).norm(), 0.0, kExact);
}

TEST(ContactsTest, BundledParallelJawAcrossBox) {
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  const GripperCollision gc = BuildGripperCollision(*model);
  const double width = 0.05;
  const MeshBvh box = BuildBvh(MakeBoxMesh(Vector3d(width, width, 0.1)));
  // Put the pads' centre at the box centre: approach +z of G along +z of O.
  GripperConfiguration q_open = OpenConfiguration(*model);
  ApplyMimic(*model, &q_open);
  const auto X_GL = ComputeLinkPoses(*model, q_open);
  Vector3d centre = Vector3d::Zero();
  int n = 0;
  for (const auto& el : gc.elements) {
    if (gc.link_finger[el.link] < 0) continue;
    Aabb b;
    for (const auto& v : el.bvh_Geo.mesh.vertices) b.Extend(X_GL[el.link] * el.X_LGeo * v);
    centre += b.center();
    n++;
  }
  centre /= n;
  Isometry3d X_OG = Isometry3d::Identity();
  Eigen::Matrix3d F_G;
  const Vector3d a = model->profile.approach_G, c = model->profile.closing_G;
  F_G << a, c, a.cross(c);
  Eigen::Matrix3d F_O;
  F_O << Vector3d::UnitZ(), Vector3d::UnitY(), Vector3d::UnitZ().cross(Vector3d::UnitY());
  X_OG.linear() = F_O * F_G.transpose();
  X_OG.translation() = -(X_OG.linear() * centre);
  const ClosureResult r = CloseFingers(*model, gc, box, X_OG, q_open);
  ASSERT_TRUE(r.all_touched) << r.reason;
  EXPECT_NEAR(r.opening, width, 1e-9);
  for (const auto& contact : r.point_contacts) {
    EXPECT_NEAR(std::abs(contact.p_OC_O.y()), width / 2, 1e-9);
    EXPECT_NEAR(std::abs(contact.nhat_C_O.y()), 1.0, 1e-9);
    EXPECT_LT(contact.nhat_C_O.y() * contact.p_OC_O.y(), 0);  // inward
  }
}

}  // namespace
}  // namespace graspcheck
