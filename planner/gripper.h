// Gripper models: kinematics and geometry from a URDF, plus the profile that says how to
// use it for grasping. Shared by the planner (contacts, collision), sim (dynamics) and
// render (drawing). Frames: G is the palm link's frame; L a link's frame.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/error.h"
#include "planner/mesh.h"

namespace graspcheck {

// One collision or visual element of a link.
struct LinkGeometry {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kMesh;
  Eigen::Isometry3d X_LGeo = Eigen::Isometry3d::Identity();  // element pose in its link frame
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();        // full extents (kBox), m
  double radius = 0;                                         // kCylinder, kSphere, m
  double length = 0;                                         // kCylinder, along its z, m
  std::string mesh_path;                                     // resolved file (kMesh)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();      // URDF <mesh scale>, applied in mesh
  // Always filled: the element's triangles in the GEOMETRY frame (primitives tessellated,
  // meshes loaded and scaled). Collision code uses it; X_LGeo places it.
  TriangleMesh mesh_Geo;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.6, 0.6, 0.65, 1.0);  // visual colour (visuals only)
};

struct GripperLink {
  std::string name;
  std::vector<LinkGeometry> collisions;
  std::vector<LinkGeometry> visuals;
  double mass = 0;                                       // kg
  Eigen::Vector3d p_LLcm_L = Eigen::Vector3d::Zero();    // link COM in L
  Eigen::Matrix3d I_Lcm_L = Eigen::Matrix3d::Zero();     // inertia about the link COM, in L
  bool inertial_from_urdf = false;  // false: documented fallback was used (see gripper_urdf.cpp)
};

struct GripperJoint {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       // unit axis in the joint frame
  double lower = 0, upper = 0;    // m or rad
  double effort = 0;              // N or N m
  double velocity = 0;            // m/s or rad/s
  int mimic_of = -1;              // index of the joint it mimics, -1 if none
  double mimic_multiplier = 1.0;  // q = multiplier * q_mimicked + offset
  double mimic_offset = 0.0;
  // A mimic follower whose target (over its driver's range) leaves its own <limit>: the
  // kinematics win. Planner and simulator both ignore this joint's limits (warned at load).
  bool limits_ignored = false;
};

// How to use a URDF as a grasping hand. Stored as a small JSON file next to the URDF;
// the format is documented in docs/gripper_profile.md.
struct FingerSpec {
  std::string joint;      // the joint that moves the finger; may be a mimic follower: the
                          // finger is then moved through its driver (MimicDriver), and every
                          // follower of that driver in the finger's chain is derived
  int joint_index = -1;   // resolved index into GripperModel::joints
  double close_sign = 1;  // +1: closing increases the joint value; -1: decreases it
  std::vector<std::string> pad_links;  // links whose geometry touches the object
  std::vector<int> pad_link_indices;
};

struct GripperProfile {
  std::string name;
  std::string urdf_path;                     // resolved
  std::vector<std::string> package_paths;    // the profile's roots for package://NAME/..., searched
                                             // after the environment's (planner/package_path.h)
  std::string palm_link;
  std::vector<FingerSpec> fingers;
  Eigen::Vector3d approach_G = Eigen::Vector3d::UnitZ();  // unit, direction the palm moves to the object
  Eigen::Vector3d closing_G = Eigen::Vector3d::UnitY();   // unit, main closing line (for sampling)
  double max_grip_force = 70;   // N, total normal force per finger at stall
  double friction = 0.5;        // Coulomb mu, pads vs object
  double pregrasp_distance = 0.05;  // m, retreat along -approach for the pregrasp pose
  double max_opening = 0.08;    // m, pad-to-pad distance at the open limit (informational)
};

// The model: immutable once loaded.
struct GripperModel {
  GripperProfile profile;
  std::vector<GripperLink> links;
  std::vector<GripperJoint> joints;
  int root_link = -1;
  int palm_link = -1;
  std::vector<std::string> warnings;  // e.g. fallback inertia used, visual mesh missing
  // [num_joints] the profile finger whose chain a joint belongs to (SetFingerJoint), -1 none.
  // Filled by LoadGripper (ResolveFingerChains); hand-built models may leave it empty.
  std::vector<int> joint_finger;

  int FindLink(const std::string& name) const;
  int FindJoint(const std::string& name) const;
  int num_joints() const { return static_cast<int>(joints.size()); }
};

// A configuration gives a value to every joint (fixed joints ignored). Mimic joints are
// overwritten from the joints they follow by ApplyMimic.
using GripperConfiguration = Eigen::VectorXd;  // [num_joints]

void ApplyMimic(const GripperModel& model, GripperConfiguration* q);

// The end of joint i's mimic chain (i itself when it mimics nothing), with the composed map
// q_i = multiplier * q_driver + offset.
struct MimicDriver {
  int joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};
MimicDriver DriverOf(const GripperModel& model, int joint);

// The range [lower, upper] a finger's joint really moves over: its own limits for a driver,
// the image of the driver's limits for a mimic follower (the kinematics win over the
// follower's own <limit>, docs/gripper_profile.md).
void FingerJointRange(const GripperModel& model, int finger, double* lower, double* upper);

// Sets finger `finger`'s joint to `value` and derives, from the driver value this implies,
// every follower of the same driver that belongs to this finger: the joints on the path from
// its pad links to the root, and linkage joints (followers on no finger's path, e.g. the
// Robotiq's inner knuckle) nearest to this finger's joint. Joints that are themselves profile
// fingers are left to their own finger. The driver joint is set only when it is this finger's.
void SetFingerJoint(const GripperModel& model, int finger, double value, GripperConfiguration* q);

// A closed kinematic loop that the URDF (a tree) cuts open: a point fixed in link_a coincides
// with a point fixed in link_b over the whole closing range (the Robotiq's inner knuckle pinned
// to its inner finger). link_a is a mimic follower's leaf link off every pad path, link_b a
// link of the same finger's pad chain. The simulator pins the two points together.
struct LinkageClosure {
  int link_a = -1, link_b = -1;
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();  // the pin in link_a's frame, m
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // the pin in link_b's frame, m
  double residual = 0;  // m, largest mismatch of the two points over the sampled range
};
// Loops whose pin stays within kLinkageTolerance over the range and lies within kLinkageReach
// of both links' collision geometry.
constexpr double kLinkageTolerance = 5e-4;  // m
constexpr double kLinkageReach = 0.01;      // m
std::vector<LinkageClosure> FindLinkageClosures(const GripperModel& model);

// Fills model->joint_finger (the ownership SetFingerJoint uses); needs joint_index and
// pad_link_indices resolved.
void ResolveFingerChains(GripperModel* model);

// Centroid of the pad links' collision vertices in the palm frame at configuration q.
Eigen::Vector3d PadCentre(const GripperModel& model, const std::vector<int>& pads, const GripperConfiguration& q);

// The largest pad force (N) that finger `finger`'s joint effort limit can give: the effort of
// the joint that moves the finger (its own <limit effort>, else its mimic driver's), which is the
// force for a prismatic joint; a revolute effort (N m) is divided by the pad's distance from the
// joint axis at the closed configuration. +infinity when no effort is given (0) or the pads sit
// on the axis. *joint (optional) names the joint whose effort it is.
double PadForceFromEffort(const GripperModel& model, int finger, std::string* joint = nullptr);

// Fully open and fully closed configurations (every finger at its open / closed limit).
GripperConfiguration OpenConfiguration(const GripperModel& model);
GripperConfiguration ClosedConfiguration(const GripperModel& model);

// Poses X_GL of every link relative to the palm frame G, for configuration q, used as given
// (call ApplyMimic first to couple mimic joints). Without a palm link: poses in the root frame.
std::vector<Eigen::Isometry3d> ComputeLinkPoses(const GripperModel& model, const GripperConfiguration& q);

// Loads a profile JSON, its URDF (through urdfdom) and every collision/visual mesh.
// `name_or_path` is a bundled gripper name ("parallel_jaw", "three_contact") or a profile path.
Expected<GripperModel> LoadGripper(const std::string& name_or_path);

// Directory of the bundled assets: GRASPCHECK_ASSETS, else found from the binary holding this
// code (the tool or the Python module) upwards, as assets/ (source tree) or
// share/graspcheck/assets (install prefix), else from the working folder.
std::string AssetDirectory();

}  // namespace graspcheck
