#include "planner/gripper.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <set>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "planner/file_io.h"
#include "planner/gripper_assets.h"
#include "planner/mesh_io.h"
#include "planner/package_path.h"
#include "planner/primitives.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
// FK composes a handful of rotations and translations of O(0.1 m): a few ulps each.
constexpr double kPoseTol = 1e-12;
// Pad faces are box vertices placed by the same FK: same rounding budget.
constexpr double kOpeningTol = 1e-12;

const std::string kSourceDir = GRASPCHECK_SOURCE_DIR;
const std::string kCorpusHand = kSourceDir + "/../shared/corpus/grippers/franka_hand";
const std::string kCorpusRobotiq = kSourceDir + "/../shared/corpus/grippers/robotiq_2f85";

// A fresh temporary folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/gripper_test_XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Write(const std::string& rel, const std::string& text) const {
    const fs::path p = fs::path(path_) / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) setenv(name_, old_.c_str(), 1); else unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

std::string Profile(const std::string& urdf, const std::string& palm, const std::string& fingers,
                    const std::string& extra = "") {
  return "{\"urdf\": \"" + urdf + "\", \"palm_link\": \"" + palm + "\", \"fingers\": " + fingers + extra + "}";
}

// A test hand whose palm is NOT the root: base -(fixed, rotated)-> palm; palm -(revolute y)->
// finger1 -(prismatic x)-> tip1; palm -(revolute y, mimic of j1: -1, +0.1)-> finger2.
const char* kTestUrdf = R"(<?xml version="1.0"?>
<robot name="test_hand">
  <link name="base"/>
  <link name="palm">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="3e-3"/></inertial>
    <collision><geometry><box size="0.1 0.04 0.02"/></geometry></collision>
  </link>
  <link name="finger1">
    <inertial><origin xyz="0 0 0.04" rpy="0 0 1.5707963267948966"/><mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="3e-5"/></inertial>
    <visual><geometry><mesh filename="missing_visual.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.01" length="0.08"/></geometry></collision>
  </link>
  <link name="tip1">
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="finger2">
    <collision><geometry><mesh filename="package://testpkg/meshes/cube.obj" scale="0.01 0.02 0.03"/></geometry></collision>
  </link>
  <joint name="j0" type="fixed"><parent link="base"/><child link="palm"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="finger1"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="50" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="finger1"/><child link="tip1"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.02" effort="10" velocity="0.1"/></joint>
  <joint name="j3" type="revolute"><parent link="palm"/><child link="finger2"/>
    <origin xyz="-0.05 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="50" velocity="2"/>
    <mimic joint="j1" multiplier="-1" offset="0.1"/></joint>
</robot>
)";

// Writes the test hand: URDF, a package folder with a unit cube OBJ, and a profile.
std::string WriteTestHand(const TempDir& dir, const std::string& extra = "") {
  dir.Write("hand/test_hand.urdf", kTestUrdf);
  dir.Write("pkgs/testpkg/meshes/cube.obj", MeshToObj(MakeBoxMesh(Eigen::Vector3d::Ones())));
  return dir.Write("hand/test.profile.json",
                   Profile("test_hand.urdf", "palm",
                           R"([{"joint": "j1", "close_direction": 1, "pad_links": ["tip1"]},
                               {"joint": "j3", "close_direction": -1, "pad_links": ["finger2"]}])",
                           R"(, "package_paths": ["../pkgs"], "max_grip_force": 12)"));
}

Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(GripperKinematics, ForwardKinematicsMatchesHandComputedPoses) {
  TempDir dir;
  auto model = LoadGripper(WriteTestHand(dir));
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  const int base = model->FindLink("base"), palm = model->FindLink("palm"), f1 = model->FindLink("finger1");
  const int tip = model->FindLink("tip1"), f2 = model->FindLink("finger2");
  ASSERT_TRUE(base >= 0 && palm >= 0 && f1 >= 0 && tip >= 0 && f2 >= 0);
  EXPECT_EQ(model->root_link, base);
  EXPECT_EQ(model->palm_link, palm);
  const int j1 = model->FindJoint("j1"), j2 = model->FindJoint("j2"), j3 = model->FindJoint("j3");
  EXPECT_EQ(model->FindJoint("nope"), -1);
  EXPECT_EQ(model->FindLink("nope"), -1);

  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const double theta = -1.0 + 2.0 * static_cast<double>(rng() >> 11) / 9007199254740992.0;
    const double d = 0.02 * static_cast<double>(rng() >> 11) / 9007199254740992.0;
    GripperConfiguration q = GripperConfiguration::Zero(model->num_joints());
    q[j1] = theta;
    q[j2] = d;
    ApplyMimic(*model, &q);
    EXPECT_NEAR(q[j3], -theta + 0.1, 1e-15);
    const auto X_GL = ComputeLinkPoses(*model, q);
    ASSERT_EQ(X_GL.size(), model->links.size());
    EXPECT_TRUE(X_GL[palm].isApprox(Eigen::Isometry3d::Identity(), kPoseTol));
    // base: inverse of (Rz(pi/2), (0, 0, 0.1)).
    EXPECT_TRUE(X_GL[base].linear().isApprox(Rz(-kPi / 2), kPoseTol));
    EXPECT_LT((X_GL[base].translation() - Eigen::Vector3d(0, 0, -0.1)).norm(), kPoseTol);
    EXPECT_TRUE(X_GL[f1].linear().isApprox(Ry(theta), kPoseTol));
    EXPECT_LT((X_GL[f1].translation() - Eigen::Vector3d(0.05, 0, 0)).norm(), kPoseTol);
    const Eigen::Vector3d p_tip(0.05 + d * std::cos(theta) + 0.08 * std::sin(theta), 0,
                                -d * std::sin(theta) + 0.08 * std::cos(theta));
    EXPECT_LT((X_GL[tip].translation() - p_tip).norm(), kPoseTol);
    EXPECT_TRUE(X_GL[tip].linear().isApprox(Ry(theta), kPoseTol));
    EXPECT_TRUE(X_GL[f2].linear().isApprox(Ry(0.1 - theta), kPoseTol));
    EXPECT_LT((X_GL[f2].translation() - Eigen::Vector3d(-0.05, 0, 0)).norm(), kPoseTol);
  }
  // Without ApplyMimic, q is used as given: finger2 follows its own value.
  GripperConfiguration q = GripperConfiguration::Zero(model->num_joints());
  q[j1] = 0.3;
  q[j3] = -0.7;
  EXPECT_TRUE(ComputeLinkPoses(*model, q)[f2].linear().isApprox(Ry(-0.7), kPoseTol));
}

TEST(GripperKinematics, LimitsInertiaGeometryAndFallbacks) {
  TempDir dir;
  auto model = LoadGripper(WriteTestHand(dir));
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  const GripperJoint& j1 = model->joints[model->FindJoint("j1")];
  EXPECT_EQ(j1.type, GripperJoint::Type::kRevolute);
  EXPECT_EQ(j1.lower, -1);
  EXPECT_EQ(j1.upper, 1);
  EXPECT_EQ(j1.effort, 50);
  EXPECT_EQ(j1.velocity, 2);
  const GripperJoint& j2 = model->joints[model->FindJoint("j2")];
  EXPECT_EQ(j2.type, GripperJoint::Type::kPrismatic);
  EXPECT_EQ(j2.effort, 10);
  EXPECT_EQ(j2.velocity, 0.1);
  const GripperJoint& j3 = model->joints[model->FindJoint("j3")];
  EXPECT_EQ(j3.mimic_of, model->FindJoint("j1"));
  EXPECT_EQ(j3.mimic_multiplier, -1);
  EXPECT_EQ(j3.mimic_offset, 0.1);
  EXPECT_EQ(model->profile.max_grip_force, 12);
  EXPECT_EQ(model->profile.fingers[1].joint_index, model->FindJoint("j3"));

  // URDF inertial: the inertial frame's rotation (Rz(pi/2)) swaps ixx and iyy.
  const GripperLink& f1 = model->links[model->FindLink("finger1")];
  EXPECT_TRUE(f1.inertial_from_urdf);
  EXPECT_EQ(f1.mass, 0.05);
  EXPECT_LT((f1.p_LLcm_L - Eigen::Vector3d(0, 0, 0.04)).norm(), 1e-15);
  EXPECT_TRUE(f1.I_Lcm_L.isApprox(Eigen::Vector3d(2e-5, 1e-5, 3e-5).asDiagonal().toDenseMatrix(), 1e-12));
  // Primitive geometry is tessellated and placed.
  ASSERT_EQ(f1.collisions.size(), 1u);
  EXPECT_EQ(f1.collisions[0].type, LinkGeometry::Type::kCylinder);
  EXPECT_EQ(f1.collisions[0].radius, 0.01);
  EXPECT_TRUE(AnalyzeTopology(f1.collisions[0].mesh_Geo).closed());
  // Missing visual mesh: falls back to the collision geometry, with a warning.
  ASSERT_EQ(f1.visuals.size(), 1u);
  EXPECT_EQ(f1.visuals[0].type, LinkGeometry::Type::kCylinder);
  auto has_warning = [&](const std::string& a, const std::string& b) {
    for (const auto& w : model->warnings)
      if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has_warning("finger1", "missing_visual.stl"));
  // Mesh through package:// with its scale: a unit cube becomes 0.01 x 0.02 x 0.03.
  const GripperLink& f2 = model->links[model->FindLink("finger2")];
  ASSERT_EQ(f2.collisions.size(), 1u);
  EXPECT_EQ(f2.collisions[0].type, LinkGeometry::Type::kMesh);
  EXPECT_EQ(fs::path(f2.collisions[0].mesh_path).filename(), "cube.obj");
  EXPECT_TRUE(ComputeAabb(f2.collisions[0].mesh_Geo).size().isApprox(Eigen::Vector3d(0.01, 0.02, 0.03), 1e-12));
  // Fallback inertia for finger2 (no <inertial>): 1000 kg/m^3 x 6e-6 m^3, box inertia.
  EXPECT_FALSE(f2.inertial_from_urdf);
  EXPECT_NEAR(f2.mass, 1000 * 6e-6, 1e-15);
  EXPECT_NEAR(f2.I_Lcm_L(0, 0), f2.mass / 12 * (0.02 * 0.02 + 0.03 * 0.03), 1e-18);
  EXPECT_NEAR(f2.I_Lcm_L(2, 2), f2.mass / 12 * (0.01 * 0.01 + 0.02 * 0.02), 1e-18);
  EXPECT_TRUE(has_warning("finger2", "no <inertial>"));
  // Sphere: 4/3 pi r^3 of its inscribed tessellation, below the sphere's.
  const GripperLink& tip = model->links[model->FindLink("tip1")];
  EXPECT_GT(tip.mass, 0.9 * 1000 * 4.0 / 3.0 * kPi * 1e-6);
  EXPECT_LT(tip.mass, 1000 * 4.0 / 3.0 * kPi * 1e-6);
  // base: no inertial and no geometry -> 1 g.
  EXPECT_EQ(model->links[model->FindLink("base")].mass, 1e-3);
  EXPECT_TRUE(has_warning("base", "neither"));
}

TEST(GripperKinematics, OpenCollisionMeshIsReportedNotRejected) {
  TempDir dir;
  TriangleMesh open_box = MakeBoxMesh(Eigen::Vector3d::Constant(0.02));
  open_box.triangles.pop_back();  // one missing face: 3 boundary edges
  dir.Write("open.obj", MeshToObj(open_box));
  dir.Write("o.urdf", R"(<robot name="o"><link name="palm"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="f"><collision><geometry><mesh filename="open.obj"/></geometry></collision></link>
    <joint name="j1" type="prismatic"><parent link="palm"/><child link="f"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="70" velocity="1"/></joint></robot>)");
  auto model = LoadGripper(dir.Write("o.json", Profile("o.urdf", "palm", R"([{"joint": "j1", "close_direction": -1, "pad_links": ["f"]}])")));
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  bool warned = false;
  for (const auto& w : model->warnings) warned |= w.find("open.obj") != std::string::npos && w.find("not closed") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_GT(model->links[model->FindLink("f")].mass, 0);
}

TEST(GripperKinematics, OpenAndClosedConfigurationsFollowCloseDirection) {
  TempDir dir;
  auto model = LoadGripper(WriteTestHand(dir));
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  const int j1 = model->FindJoint("j1"), j2 = model->FindJoint("j2"), j3 = model->FindJoint("j3");
  const GripperConfiguration open = OpenConfiguration(*model), closed = ClosedConfiguration(*model);
  // j1 closes upward (+1): open at its lower limit; j3 closes downward (-1): open at upper.
  EXPECT_EQ(open[j1], -1);
  EXPECT_EQ(closed[j1], 1);
  // j3 is a finger but also j1's mimic follower (q3 = -q1 + 0.1): it moves through j1, over the
  // image of j1's range (the kinematics win over j3's own [-1, 1], docs/gripper_profile.md).
  EXPECT_DOUBLE_EQ(open[j3], 1.1);
  EXPECT_DOUBLE_EQ(closed[j3], -0.9);
  EXPECT_EQ(open[j2], 0);  // not a finger: 0 clamped into [0, 0.02]
}

// Pad-to-pad distance along the closing axis: the gap between the pads' inner faces.
double Opening(const GripperModel& model, const GripperConfiguration& q) {
  const auto X_GL = ComputeLinkPoses(model, q);
  const Eigen::Vector3d c = model.profile.closing_G;
  double plus_min = 1e9, minus_max = -1e9;  // fingers 0 on +closing side, 1 on - side
  for (int f = 0; f < 2; ++f) {
    for (int l : model.profile.fingers[f].pad_link_indices) {
      for (const auto& g : model.links[l].collisions) {
        for (const auto& v : g.mesh_Geo.vertices) {
          const double s = c.dot(X_GL[l] * (g.X_LGeo * v));
          if (f == 0) plus_min = std::min(plus_min, s); else minus_max = std::max(minus_max, s);
        }
      }
    }
  }
  return plus_min - minus_max;
}

TEST(BundledGrippers, ParallelJawLikeFrankaHand) {
  auto model = LoadGripper("parallel_jaw");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
  EXPECT_EQ(model->profile.name, "parallel_jaw");
  EXPECT_EQ(model->links[model->palm_link].name, "palm");
  ASSERT_EQ(model->profile.fingers.size(), 2u);
  EXPECT_EQ(model->profile.max_grip_force, 70);
  EXPECT_TRUE(model->profile.approach_G.isApprox(Eigen::Vector3d::UnitZ()));
  const int left = model->FindJoint("left_finger_joint"), right = model->FindJoint("right_finger_joint");
  EXPECT_EQ(model->joints[right].mimic_of, left);
  for (int j : {left, right}) {
    EXPECT_EQ(model->joints[j].lower, 0);
    EXPECT_EQ(model->joints[j].upper, 0.04);
    EXPECT_EQ(model->joints[j].effort, 70);
  }
  for (const auto& link : model->links) {
    EXPECT_TRUE(link.inertial_from_urdf) << link.name;
    EXPECT_GT(link.mass, 0) << link.name;
    EXPECT_FALSE(link.collisions.empty()) << link.name;
  }
  EXPECT_NEAR(Opening(*model, OpenConfiguration(*model)), 0.08, kOpeningTol);
  EXPECT_NEAR(Opening(*model, ClosedConfiguration(*model)), 0.0, kOpeningTol);
  GripperConfiguration q = OpenConfiguration(*model);
  q[left] = 0.013;
  ApplyMimic(*model, &q);
  EXPECT_EQ(q[right], 0.013);
  EXPECT_NEAR(Opening(*model, q), 0.026, kOpeningTol);
  // Visual colours come from the URDF's named materials (urdfdom stores them as float).
  constexpr double kFloatColorTol = 1e-6;
  const GripperLink& palm = model->links[model->palm_link];
  ASSERT_EQ(palm.visuals.size(), 2u);
  EXPECT_TRUE(palm.visuals[0].rgba.isApprox(Eigen::Vector4d(0.85, 0.85, 0.88, 1), kFloatColorTol));
  EXPECT_TRUE(palm.visuals[1].rgba.isApprox(Eigen::Vector4d(0.2, 0.45, 0.8, 1), kFloatColorTol));
  // 20 x 20 mm pads centred 102 mm along the approach axis.
  const int pad = model->FindLink("left_pad");
  const Aabb box = ComputeAabb(model->links[pad].collisions[0].mesh_Geo);
  EXPECT_NEAR(box.size().x(), 0.02, 1e-15);
  EXPECT_NEAR(box.size().z(), 0.02, 1e-15);
  EXPECT_NEAR(ComputeLinkPoses(*model, q)[pad].translation().z(), 0.102, 1e-15);
}

TEST(BundledGrippers, ThreeContactPadsFormATriangle) {
  auto model = LoadGripper("three_contact");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  ASSERT_EQ(model->profile.fingers.size(), 2u);
  ASSERT_EQ(model->profile.fingers[0].pad_link_indices.size(), 2u);
  ASSERT_EQ(model->profile.fingers[1].pad_link_indices.size(), 1u);
  EXPECT_NEAR(Opening(*model, OpenConfiguration(*model)), 0.10, kOpeningTol);
  EXPECT_NEAR(Opening(*model, ClosedConfiguration(*model)), 0.0, kOpeningTol);
  GripperConfiguration q = OpenConfiguration(*model);
  q[model->profile.fingers[0].joint_index] = 0.02;
  ApplyMimic(*model, &q);
  const auto X_GL = ComputeLinkPoses(*model, q);
  const Eigen::Vector3d a1 = X_GL[model->FindLink("pad_a1")].translation();
  const Eigen::Vector3d a2 = X_GL[model->FindLink("pad_a2")].translation();
  const Eigen::Vector3d b = X_GL[model->FindLink("pad_b")].translation();
  EXPECT_NEAR((a1 - a2).norm(), 0.035, 1e-15);
  // Pads face each other across the closing axis; B sits opposite the midpoint of A1 A2.
  EXPECT_NEAR(b.x(), 0.5 * (a1.x() + a2.x()), 1e-15);
  EXPECT_GT(a1.y(), 0);
  EXPECT_LT(b.y(), 0);
  const double area = 0.5 * (a2 - a1).cross(b - a1).norm();
  EXPECT_NEAR(area, 0.5 * 0.035 * (a1.y() - b.y()), 1e-12);
}

TEST(BundledGrippers, LoadingIsDeterministic) {
  auto a = LoadGripper("three_contact"), b = LoadGripper("three_contact");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->links.size(), b->links.size());
  for (size_t l = 0; l < a->links.size(); ++l) {
    EXPECT_EQ(a->links[l].name, b->links[l].name);
    EXPECT_EQ(a->links[l].mass, b->links[l].mass);
    ASSERT_EQ(a->links[l].collisions.size(), b->links[l].collisions.size());
    for (size_t g = 0; g < a->links[l].collisions.size(); ++g)
      EXPECT_EQ(HashMesh(a->links[l].collisions[g].mesh_Geo), HashMesh(b->links[l].collisions[g].mesh_Geo));
  }
}

TEST(BundledGrippers, EveryBundledProfileLoads) {
  int loaded = 0;
  for (const auto& e : fs::directory_iterator(kSourceDir + "/assets/grippers")) {
    const std::string f = e.path().filename().string();
    if (f.size() < 13 || f.substr(f.size() - 13) != ".profile.json") continue;
    if (f == "franka_hand.profile.json" && !fs::exists(kCorpusHand)) continue;  // tested below
    if (f == "robotiq_2f85.profile.json" && !fs::exists(kCorpusRobotiq)) continue;  // tested below
    auto model = LoadGripper(e.path().string());
    EXPECT_TRUE(model.ok()) << f << ": " << model.error().ToString();
    ++loaded;
  }
  EXPECT_GE(loaded, 2);
}

TEST(BundledGrippers, AssetsRegenerateBitIdentically) {
  auto files = GripperAssetFiles();
  for (const auto& [rel, text] : ArmAssetFiles()) files[rel] = text;
  ASSERT_GE(files.size(), 7u);
  for (const auto& [rel, text] : files) {
    auto committed = ReadFile(kSourceDir + "/assets/" + rel);
    ASSERT_TRUE(committed.ok()) << rel << " is not committed: run graspcheck make-assets --only grippers";
    EXPECT_TRUE(committed.value() == text) << rel << " differs from its generator's output";
  }
  // The CLI writes the same bytes.
  const std::string binary = GRASPCHECK_BINARY;
  if (!fs::exists(binary)) GTEST_SKIP() << "graspcheck binary not built at " << binary;
  TempDir dir;
  const std::string cmd = binary + " make-assets --only grippers --out " + dir.path() + " > /dev/null && " + binary +
                          " make-assets --only arms --out " + dir.path() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const auto& [rel, text] : files) {
    auto written = ReadFile(dir.path() + "/" + rel);
    ASSERT_TRUE(written.ok()) << rel;
    EXPECT_TRUE(written.value() == text) << rel;
  }
}

TEST(BundledArm, ReachAndLimits) {
  // Loaded through the gripper loader (the arm is a kinematic tree like any other); the
  // profile treats base_link as the palm so poses come out in the arm's base frame.
  TempDir dir;
  const std::string profile = dir.Write(
      "arm.profile.json", Profile(kSourceDir + "/assets/arms/six_dof_arm.urdf", "base_link",
                                  R"([{"joint": "wrist_3_joint", "close_direction": 1, "pad_links": ["tool0"]}])"));
  auto arm = LoadGripper(profile);
  ASSERT_TRUE(arm.ok()) << arm.error().ToString();
  EXPECT_EQ(arm->num_joints(), 7);
  int revolute = 0;
  for (const auto& j : arm->joints) {
    if (j.type != GripperJoint::Type::kRevolute) continue;
    ++revolute;
    EXPECT_LT(j.lower, 0);
    EXPECT_GT(j.upper, 0);
    EXPECT_GT(j.effort, 0);
    EXPECT_GT(j.velocity, 0);
  }
  EXPECT_EQ(revolute, 6);
  // Shoulder lifted by 90 degrees: the arm stretches horizontally along +x.
  GripperConfiguration q = GripperConfiguration::Zero(arm->num_joints());
  q[arm->FindJoint("shoulder_lift_joint")] = kPi / 2;
  const auto X = ComputeLinkPoses(*arm, q);
  const Eigen::Vector3d p_tool = X[arm->FindLink("tool0")].translation();
  const Eigen::Vector3d p_shoulder = X[arm->FindLink("upper_arm_link")].translation();
  EXPECT_NEAR(p_tool.x() - p_shoulder.x(), 0.425 + 0.39225 + 0.09465, 1e-12);
  EXPECT_GT(p_tool.x(), 0.85);
}

TEST(GripperCli, PrintsModelAndFailsCleanly) {
  const std::string binary = GRASPCHECK_BINARY;
  if (!fs::exists(binary)) GTEST_SKIP() << "graspcheck binary not built at " << binary;
  TempDir dir;
  const std::string out = dir.path() + "/out.json";
  ASSERT_EQ(std::system((binary + " gripper parallel_jaw --json > " + out).c_str()), 0);
  auto text = ReadFile(out);
  ASSERT_TRUE(text.ok());
  const auto j = nlohmann::json::parse(text.value());
  EXPECT_EQ(j["palm_link"], "palm");
  EXPECT_NEAR(j["opening_open"].get<double>(), 0.08, kOpeningTol);
  EXPECT_EQ(j["joints"].size(), 4u);
  // Unknown gripper: input error (exit code 3), message on stderr.
  const int rc = std::system((binary + " gripper no_such_gripper > /dev/null 2> " + out).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  EXPECT_NE(ReadFile(out).value().find("file_not_found"), std::string::npos);
}

// The search path of planner/package_path.h: GRASPCHECK_PACKAGE_PATH, then ROS_PACKAGE_PATH by
// package.xml, then the profile's package_paths; the first place holding the package wins.
TEST(GripperPackages, SearchOrderIsGraspcheckThenRosThenProfile) {
  TempDir dir;
  ScopedEnv no_graspcheck("GRASPCHECK_PACKAGE_PATH", "");
  ScopedEnv no_ros("ROS_PACKAGE_PATH", "");
  const std::string xml = "<?xml version=\"1.0\"?>\n<package format=\"2\">\n  <name> pkg </name>\n</package>\n";
  dir.Write("g/pkg/marker", "");
  dir.Write("ws/src/some_folder/package.xml", xml);  // named by package.xml, not by its folder
  dir.Write("ws/src/other/package.xml", "<package><name>other</name></package>");
  dir.Write("ws/src/.hidden/pkg/package.xml", xml);
  dir.Write("p/pkg/marker", "");
  const std::vector<std::string> profile = {dir.path() + "/p"};
  auto found = [&]() {
    auto r = FindPackage("pkg", MakePackageSearchPath(profile));
    return r.ok() ? r.value() : "error: " + r.error().ToString();
  };
  EXPECT_EQ(found(), dir.path() + "/p/pkg");
  {
    ScopedEnv ros("ROS_PACKAGE_PATH", "/nonexistent:" + dir.path() + "/ws");
    EXPECT_EQ(found(), dir.path() + "/ws/src/some_folder");
    ScopedEnv graspcheck("GRASPCHECK_PACKAGE_PATH", dir.path() + "/g");
    EXPECT_EQ(found(), dir.path() + "/g/pkg");
  }
  // A ROS root whose folders only carry the package's name, without package.xml, is no package.
  {
    ScopedEnv ros("ROS_PACKAGE_PATH", dir.path() + "/g");
    auto r = FindPackage("pkg", MakePackageSearchPath({}));
    ASSERT_FALSE(r.ok());
  }
}

TEST(GripperPackages, NotFoundNamesAllThreePlaces) {
  TempDir dir;
  ScopedEnv graspcheck("GRASPCHECK_PACKAGE_PATH", dir.path() + "/g");
  ScopedEnv ros("ROS_PACKAGE_PATH", dir.path() + "/ws");
  // The bundled franka_hand profile, with its corpus root pointing at an empty folder.
  auto text = ReadFile(AssetDirectory() + "/grippers/franka_hand.profile.json");
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  auto j = nlohmann::json::parse(text.value());
  j["package_paths"] = {dir.path() + "/no_corpus"};
  auto r = LoadGripper(dir.Write("franka_elsewhere.profile.json", j.dump()));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kFileNotFound);
  for (const std::string& needle : std::vector<std::string>{"franka_description", "GRASPCHECK_PACKAGE_PATH [" + dir.path() + "/g]",
                                    "ROS_PACKAGE_PATH [" + dir.path() + "/ws]", "package.xml",
                                    "corpus next to the repository [" + dir.path() + "/no_corpus]"})
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << needle << " not in: " << r.error().message;
}

TEST(GripperPackages, BundledFrankaHandThroughEachPlace) {
  if (!fs::exists(kCorpusHand)) GTEST_SKIP() << "corpus absent: " << kCorpusHand << " (see /work/shared/corpus/README.md)";
  ScopedEnv no_graspcheck("GRASPCHECK_PACKAGE_PATH", "");
  ScopedEnv no_ros("ROS_PACKAGE_PATH", "");
  const std::string urdf = fs::canonical(kCorpusHand + "/franka_description/robots/hand.urdf").string();
  auto urdf_of = [](const std::string& gripper) {
    auto m = LoadGripper(gripper);
    return m.ok() ? fs::canonical(m->profile.urdf_path).string() : "error: " + m.error().ToString();
  };
  // The bundled name, with nothing in the environment: the corpus next to the repository.
  EXPECT_EQ(urdf_of("franka_hand"), urdf);
  // The same profile without its corpus root: found only through the environment.
  TempDir dir;
  auto j = nlohmann::json::parse(ReadFile(AssetDirectory() + "/grippers/franka_hand.profile.json").value());
  j.erase("package_paths");
  const std::string profile = dir.Write("franka_no_corpus.profile.json", j.dump());
  EXPECT_NE(urdf_of(profile), urdf);
  {
    ScopedEnv ros("ROS_PACKAGE_PATH", fs::path(kCorpusHand).parent_path().string());  // crawled for package.xml
    EXPECT_EQ(urdf_of(profile), urdf);
  }
  {
    ScopedEnv graspcheck("GRASPCHECK_PACKAGE_PATH", kCorpusHand);
    EXPECT_EQ(urdf_of(profile), urdf);
  }
}

// ---------------------------------------------------------------------------------------
// The real Franka hand from the shared corpus, given only our profile.

TEST(FrankaHand, LoadsWithFallbackInertiaAndFingerLimits) {
  if (!fs::exists(kCorpusHand)) GTEST_SKIP() << "corpus absent: " << kCorpusHand << " (see /work/shared/corpus/README.md)";
  auto model = LoadGripper("franka_hand");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  EXPECT_EQ(model->links.size(), 3u);
  EXPECT_EQ(model->links[model->palm_link].name, "panda_hand");
  for (const char* name : {"panda_finger_joint1", "panda_finger_joint2"}) {
    const int j = model->FindJoint(name);
    ASSERT_GE(j, 0) << name;
    EXPECT_EQ(model->joints[j].type, GripperJoint::Type::kPrismatic);
    EXPECT_EQ(model->joints[j].lower, 0.0);
    EXPECT_EQ(model->joints[j].upper, 0.04);
    EXPECT_EQ(model->joints[j].effort, 70);  // the profile's joint_effort; hand.urdf says 20 (docs/gripper_profile.md)
    EXPECT_EQ(model->joints[j].velocity, 0.2);
  }
  EXPECT_EQ(model->joints[model->FindJoint("panda_finger_joint2")].mimic_of, model->FindJoint("panda_finger_joint1"));
  int fallback_warnings = 0;
  for (const auto& w : model->warnings) fallback_warnings += w.find("no <inertial>") != std::string::npos;
  EXPECT_EQ(fallback_warnings, 3);
  for (const auto& link : model->links) {
    EXPECT_FALSE(link.inertial_from_urdf) << link.name;
    EXPECT_GT(link.mass, 0) << link.name;
    EXPECT_GT(link.I_Lcm_L.trace(), 0) << link.name;
    ASSERT_EQ(link.collisions.size(), 1u) << link.name;
    EXPECT_GT(link.collisions[0].mesh_Geo.num_triangles(), 10u) << link.name;
    ASSERT_EQ(link.visuals.size(), 1u) << link.name;
    // The Z_UP visual DAE lines up with the STL collision mesh (same link frame).
    const Aabb vis = ComputeAabb(link.visuals[0].mesh_Geo), col = ComputeAabb(link.collisions[0].mesh_Geo);
    constexpr double kVisualCollisionTol = 0.01;  // m: the collision STL is a slightly inflated hull
    EXPECT_LT((vis.center() - col.center()).norm(), kVisualCollisionTol) << link.name;
    EXPECT_LT((vis.size() - col.size()).cwiseAbs().maxCoeff(), kVisualCollisionTol) << link.name;
  }
  // Finger geometry moves 40 mm each way: opening grows by 80 mm from closed to open.
  const double open = Opening(*model, OpenConfiguration(*model));
  const double closed = Opening(*model, ClosedConfiguration(*model));
  EXPECT_NEAR(open - closed, 0.08, 1e-12);
}

// ---------------------------------------------------------------------------------------
// The real Robotiq 2F-85 (revolute fingers, mimic chains, four-bar linkages) as it ships.

TEST(Robotiq2f85, MimicLimitsWarnedUnitsTrustedLinkagesFound) {
  if (!fs::exists(kCorpusRobotiq)) GTEST_SKIP() << "corpus absent: " << kCorpusRobotiq << " (see /work/shared/corpus/README.md)";
  auto model = LoadGripper("robotiq_2f85");
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  // The inner-finger joints' [0, 0.8757] cannot hold -1 x [0, 0.8]: warned by name, limits ignored.
  std::set<std::string> warned;
  for (const auto& w : model->warnings) {
    EXPECT_EQ(w.find("millimetres"), std::string::npos) << "the URDF scales its meshes: " << w;
    for (const char* j : {"left_inner_finger_joint", "right_inner_finger_joint", "left_inner_knuckle_joint"})
      if (w.find(std::string("joint '") + j + "' mimics") != std::string::npos) warned.insert(j);
  }
  EXPECT_EQ(warned, (std::set<std::string>{"left_inner_finger_joint", "right_inner_finger_joint"}));
  for (const auto& j : model->joints)
    EXPECT_EQ(j.limits_ignored, j.name == "left_inner_finger_joint" || j.name == "right_inner_finger_joint") << j.name;
  // The follower finger moves through finger_joint: every joint of its chain follows.
  const int drv = model->FindJoint("finger_joint");
  const int rok = model->FindJoint("right_outer_knuckle_joint");
  const int rif = model->FindJoint("right_inner_finger_joint");
  const int rik = model->FindJoint("right_inner_knuckle_joint");
  const int lif = model->FindJoint("left_inner_finger_joint");
  GripperConfiguration q = OpenConfiguration(*model);
  ApplyMimic(*model, &q);
  SetFingerJoint(*model, 1, 0.229, &q);
  EXPECT_DOUBLE_EQ(q[rok], 0.229);
  EXPECT_DOUBLE_EQ(q[rif], -0.229);
  EXPECT_DOUBLE_EQ(q[rik], 0.229);
  EXPECT_DOUBLE_EQ(q[drv], 0.0);  // the other finger keeps its own value
  EXPECT_DOUBLE_EQ(q[lif], 0.0);
  // Closing keeps each pad parallel to its open orientation (the four-bar of the real gripper).
  const int lpad = model->FindLink("left_inner_finger_pad"), rpad = model->FindLink("right_inner_finger_pad");
  const auto open = ComputeLinkPoses(*model, OpenConfiguration(*model));
  for (double v : {0.2, 0.5, 0.8}) {
    GripperConfiguration qc = OpenConfiguration(*model);
    ApplyMimic(*model, &qc);
    SetFingerJoint(*model, 0, v, &qc);
    SetFingerJoint(*model, 1, v, &qc);
    const auto X = ComputeLinkPoses(*model, qc);
    constexpr double kParallelTol = 1e-12;  // rad: +v and -v about the same axis cancel exactly
    for (int pad : {lpad, rpad})
      EXPECT_LT(Eigen::AngleAxisd(open[pad].linear().transpose() * X[pad].linear()).angle(), kParallelTol) << v;
    // The pads close toward each other along the closing axis y.
    EXPECT_LT(X[rpad].translation().y() - X[lpad].translation().y(), open[rpad].translation().y() - open[lpad].translation().y());
  }
  // One four-bar per finger: inner knuckle pinned to the inner finger.
  const auto loops = FindLinkageClosures(*model);
  ASSERT_EQ(loops.size(), 2u);
  std::set<std::string> pairs;
  for (const auto& c : loops) {
    std::printf("loop %s - %s residual %.2e m\n", model->links[c.link_a].name.c_str(), model->links[c.link_b].name.c_str(), c.residual);
    pairs.insert(model->links[c.link_a].name + "-" + model->links[c.link_b].name);
    EXPECT_LT(c.residual, kLinkageTolerance);
  }
  EXPECT_EQ(pairs, (std::set<std::string>{"left_inner_knuckle-left_inner_finger", "right_inner_knuckle-right_inner_finger"}));
}

// ---------------------------------------------------------------------------------------
// Bad input: clear errors, never a crash.

TEST(GripperErrors, MalformedUrdfCarriesUrdfdomReason) {
  TempDir dir;
  // A joint whose parent link does not exist: urdfdom returns nullptr and logs why.
  dir.Write("bad.urdf", R"(<robot name="bad"><link name="a"/><link name="b"/>
    <joint name="j" type="fixed"><parent link="ghost"/><child link="b"/></joint></robot>)");
  auto r = LoadGripper(dir.Write("p.json", Profile("bad.urdf", "a", "[]")));
  ASSERT_FALSE(r.ok());
  // An empty finger list is rejected before the URDF is read.
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidProfile);
  r = LoadGripper(dir.Write("p.json", Profile("bad.urdf", "a", R"([{"joint": "j", "close_direction": 1, "pad_links": ["b"]}])")));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidUrdf);
  EXPECT_NE(r.error().message.find("ghost"), std::string::npos) << r.error().message;
  // Not XML at all.
  dir.Write("bad.urdf", "<robot name=\"x\"><link name=\"a\">");
  r = LoadGripper(dir.path() + "/p.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidUrdf);
  EXPECT_NE(r.error().message.find("urdfdom"), std::string::npos);
  EXPECT_GT(r.error().message.size(), std::string("urdfdom rejected '': ").size() + dir.path().size() + 12) << r.error().message;
}

TEST(GripperErrors, ConcurrentLoadsKeepTheirOwnUrdfdomReasons) {
  // console_bridge's handler is process-global: each load must still get its own reason.
  TempDir dir;
  std::string profiles[2];
  for (int k = 0; k < 2; ++k) {
    const std::string ghost = k == 0 ? "ghostA" : "ghostB";
    dir.Write("bad" + std::to_string(k) + ".urdf",
              "<robot name=\"bad\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\">"
              "<parent link=\"" + ghost + "\"/><child link=\"b\"/></joint></robot>");
    profiles[k] = dir.Write("p" + std::to_string(k) + ".json",
                            Profile("bad" + std::to_string(k) + ".urdf", "a",
                                    R"([{"joint": "j", "close_direction": 1, "pad_links": ["b"]}])"));
  }
  int wrong[2] = {0, 0};
  auto worker = [&](int k) {
    for (int i = 0; i < 25; ++i) {
      auto r = LoadGripper(profiles[k]);
      const std::string& msg = r.ok() ? std::string() : r.error().message;
      if (r.ok() || msg.find(k == 0 ? "ghostA" : "ghostB") == std::string::npos ||
          msg.find(k == 0 ? "ghostB" : "ghostA") != std::string::npos)
        ++wrong[k];
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(wrong[0], 0);
  EXPECT_EQ(wrong[1], 0);
}

TEST(GripperErrors, EveryMalformedInputIsANamedError) {
  TempDir dir;
  const std::string good = WriteTestHand(dir);
  ASSERT_TRUE(LoadGripper(good).ok());
  const std::string fingers = R"([{"joint": "j1", "close_direction": 1, "pad_links": ["tip1"]}])";
  const std::string pp = R"(, "package_paths": ["../pkgs"])";
  auto expect = [&](const std::string& profile_text, ErrorCode code, const std::string& needle) {
    const std::string path = dir.Write("hand/case.profile.json", profile_text);
    auto r = LoadGripper(path);
    ASSERT_FALSE(r.ok()) << profile_text;
    EXPECT_EQ(r.error().code, code) << r.error().ToString();
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  expect("{not json", ErrorCode::kInvalidProfile, "not valid JSON");
  expect("[1, 2]", ErrorCode::kInvalidProfile, "JSON object");
  expect(Profile("missing.urdf", "palm", fingers), ErrorCode::kFileNotFound, "missing.urdf");
  expect(Profile("test_hand.urdf", "hand", fingers), ErrorCode::kInvalidProfile, "palm_link 'hand'");
  expect(Profile("test_hand.urdf", "palm", R"([{"joint": "jx", "close_direction": 1, "pad_links": ["tip1"]}])"),
         ErrorCode::kInvalidProfile, "'jx'");
  expect(Profile("test_hand.urdf", "palm", R"([{"joint": "j0", "close_direction": 1, "pad_links": ["tip1"]}])", pp),
         ErrorCode::kInvalidProfile, "prismatic or revolute");
  expect(Profile("test_hand.urdf", "palm", R"([{"joint": "j1", "close_direction": 2, "pad_links": ["tip1"]}])"),
         ErrorCode::kInvalidProfile, "close_direction");
  expect(Profile("test_hand.urdf", "palm", R"([{"joint": "j1", "close_direction": 1, "pad_links": ["base"]}])", pp),
         ErrorCode::kInvalidProfile, "no collision geometry");
  expect(Profile("test_hand.urdf", "palm", R"([{"joint": "j1", "close_direction": 1, "pad_links": ["ghost"]}])"),
         ErrorCode::kInvalidProfile, "pad link 'ghost'");
  expect(Profile("test_hand.urdf", "palm", fingers, R"(, "frction": 0.3)"), ErrorCode::kInvalidProfile, "frction");
  expect(Profile("test_hand.urdf", "palm", fingers, R"(, "approach_axis": [0, 0, 0])"), ErrorCode::kInvalidProfile, "zero");
  expect(Profile("test_hand.urdf", "palm", fingers, R"(, "max_grip_force": -3)"), ErrorCode::kInvalidProfile, "max_grip_force");
  expect("{\"palm_link\": \"palm\", \"fingers\": " + fingers + "}", ErrorCode::kInvalidProfile, "'urdf'");
  // package:// that resolves nowhere (no package_paths): the mesh is missing.
  expect(Profile("test_hand.urdf", "palm", fingers), ErrorCode::kFileNotFound, "testpkg");
  // A profile that does not exist, and an unknown bundled name.
  auto r = LoadGripper(dir.path() + "/nope.profile.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kFileNotFound);
  r = LoadGripper("no_such_gripper");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kFileNotFound);
  EXPECT_NE(r.error().message.find("parallel_jaw"), std::string::npos) << r.error().message;  // lists bundled ones
  // Mimic of an unknown joint; a collision mesh that is missing.
  dir.Write("hand/m.urdf", R"(<robot name="m"><link name="palm"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
    <link name="f"><collision><geometry><mesh filename="gone.stl"/></geometry></collision></link>
    <joint name="j1" type="prismatic"><parent link="palm"/><child link="f"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)");
  expect(Profile("m.urdf", "palm", R"([{"joint": "j1", "close_direction": 1, "pad_links": ["f"]}])"),
         ErrorCode::kFileNotFound, "gone.stl");
}

// A profile asking more grip force than a finger joint's effort limit gives is a named error:
// a prismatic effort is the force; a revolute effort over the pads' lever arm (here 2 N m at
// 0.1 m: 20 N). The profile's joint_effort states the hardware's limit instead of the URDF's.
TEST(GripperErrors, GripForceAboveTheEffortLimitIsNamed) {
  TempDir dir;
  dir.Write("e.urdf", R"(<robot name="e"><link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
    <link name="slider"><collision><origin xyz="0 0 0.05"/><geometry><box size="0.02 0.004 0.02"/></geometry></collision></link>
    <link name="arm"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.02 0.004 0.02"/></geometry></collision></link>
    <joint name="slide" type="prismatic"><parent link="palm"/><child link="slider"/><origin xyz="0 0.03 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
    <joint name="turn" type="revolute"><parent link="palm"/><child link="arm"/><origin xyz="0 -0.03 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="2" velocity="1"/></joint></robot>)");
  const std::string fingers = R"([{"joint": "slide", "close_direction": -1, "pad_links": ["slider"]},
                                  {"joint": "turn", "close_direction": 1, "pad_links": ["arm"]}])";
  auto load = [&](const std::string& extra) { return LoadGripper(dir.Write("e.profile.json", Profile("e.urdf", "palm", fingers, extra))); };
  auto ok = load(R"(, "max_grip_force": 19.9)");
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_DOUBLE_EQ(PadForceFromEffort(*ok, 0), 20);        // N, the prismatic effort
  EXPECT_NEAR(PadForceFromEffort(*ok, 1), 20, 1e-9);      // 2 N m / 0.1 m
  auto r = load(R"(, "max_grip_force": 70)");              // the default would be 70 too
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kGripForceAboveEffort) << r.error().ToString();
  EXPECT_EQ(ExitCodeFor(r.error().code), 2);
  EXPECT_NE(r.error().message.find("joint 'slide'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("effort limit of 20 N"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("joint_effort"), std::string::npos) << r.error().message;
  // The revolute finger alone over its limit: 25 N against 20 N from 2 N m at 0.1 m.
  r = load(R"(, "max_grip_force": 25, "joint_effort": {"slide": 70})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kGripForceAboveEffort);
  EXPECT_NE(r.error().message.find("joint 'turn'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("2 N m"), std::string::npos) << r.error().message;
  // joint_effort replaces the URDF's effort; a name that is no joint, or a bad value, is a profile error.
  ok = load(R"(, "max_grip_force": 70, "joint_effort": {"slide": 70, "turn": 7})");
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_EQ(ok->joints[ok->FindJoint("slide")].effort, 70);
  EXPECT_NEAR(PadForceFromEffort(*ok, 1), 70, 1e-9);
  r = load(R"(, "joint_effort": {"slid": 70})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidProfile);
  EXPECT_NE(r.error().message.find("'slid'"), std::string::npos) << r.error().message;
  r = load(R"(, "joint_effort": {"slide": 0})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidProfile);
}

// A URDF (XML) given where a profile (JSON) belongs is named as such, not a JSON parse error.
TEST(GripperErrors, AUrdfGivenForAProfileIsNamed) {
  TempDir dir;
  const std::string urdf = dir.Write("hand/test_hand.urdf", kTestUrdf);
  for (const std::string& path : {urdf, dir.Write("hand/hand.json", std::string("\xEF\xBB\xBF  \n") + kTestUrdf)}) {
    auto r = LoadGripper(path);
    ASSERT_FALSE(r.ok()) << path;
    EXPECT_EQ(r.error().code, ErrorCode::kUrdfNotProfile) << r.error().ToString();
    EXPECT_EQ(ExitCodeFor(r.error().code), 2);
    EXPECT_NE(r.error().message.find("graspcheck gripper init " + path), std::string::npos) << r.error().message;
  }
  // Broken JSON stays a profile error.
  auto r = LoadGripper(dir.Write("hand/broken.profile.json", "{\"urdf\": "));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidProfile);
}

TEST(GripperPackages, ResolvesPackageUrisFromEnvironmentSearchPaths) {
  TempDir dir;
  WriteTestHand(dir);
  // Same hand, but the profile names no package_paths: the environment supplies them.
  const std::string profile = dir.Write(
      "hand/env.profile.json",
      Profile("test_hand.urdf", "palm", R"([{"joint": "j1", "close_direction": 1, "pad_links": ["tip1"]}])"));
  {
    ScopedEnv env("GRASPCHECK_PACKAGE_PATH", "/nonexistent:" + dir.path() + "/pkgs");
    auto model = LoadGripper(profile);
    ASSERT_TRUE(model.ok()) << model.error().ToString();
    EXPECT_EQ(model->links[model->FindLink("finger2")].collisions[0].mesh_path,
              dir.path() + "/pkgs/testpkg/meshes/cube.obj");
  }
  {
    // ROS_PACKAGE_PATH may name the package folder itself (a ROS package has its package.xml).
    dir.Write("pkgs/testpkg/package.xml", "<package format=\"2\"><name>testpkg</name></package>\n");
    ScopedEnv env("ROS_PACKAGE_PATH", dir.path() + "/pkgs/testpkg");
    EXPECT_TRUE(LoadGripper(profile).ok());
  }
  // The URDF itself through package:// and file://.
  const std::string urdf = dir.path() + "/hand/test_hand.urdf";
  dir.Write("pkgs/handpkg/urdf/h.urdf", kTestUrdf);
  const std::string fingers = R"([{"joint": "j1", "close_direction": 1, "pad_links": ["tip1"]}])";
  auto pkg = LoadGripper(dir.Write("hand/pkg.profile.json",
                                   Profile("package://handpkg/urdf/h.urdf", "palm", fingers, R"(, "package_paths": ["../pkgs"])")));
  ASSERT_TRUE(pkg.ok()) << pkg.error().ToString();
  EXPECT_EQ(pkg->profile.urdf_path, dir.path() + "/pkgs/handpkg/urdf/h.urdf");
  auto file = LoadGripper(dir.Write("hand/file.profile.json",
                                    Profile("file://" + urdf, "palm", fingers, R"(, "package_paths": ["../pkgs"])")));
  ASSERT_TRUE(file.ok()) << file.error().ToString();
  EXPECT_EQ(file->profile.urdf_path, urdf);
}

}  // namespace
}  // namespace graspcheck
