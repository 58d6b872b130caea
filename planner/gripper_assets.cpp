#include "planner/gripper_assets.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planner/file_io.h"

namespace graspcheck {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Shortest decimal text that reads back as the same double (deterministic, readable).
std::string Num(double v) {
  if (v == 0) return "0";
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

// One collision/visual shape of a link.
struct Shape {
  enum Kind { kBox, kCylinder, kSphere } kind = kBox;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box extents
  double radius = 0, length = 0;
  std::string material;  // visual material name
};

Shape Box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, const std::string& material) {
  Shape s;
  s.kind = Shape::kBox;
  s.xyz = center;
  s.size = size;
  s.material = material;
  return s;
}

Shape Cylinder(const Eigen::Vector3d& center, const Eigen::Vector3d& rpy, double radius, double length,
               const std::string& material) {
  Shape s;
  s.kind = Shape::kCylinder;
  s.xyz = center;
  s.rpy = rpy;
  s.radius = radius;
  s.length = length;
  s.material = material;
  return s;
}

// Solid-body inertia of a shape of mass m about its own centre, in its own frame.
Eigen::Vector3d PrincipalInertia(const Shape& s, double m) {
  if (s.kind == Shape::kBox) {
    const Eigen::Vector3d q = s.size.cwiseProduct(s.size);
    return m / 12.0 * Eigen::Vector3d(q.y() + q.z(), q.x() + q.z(), q.x() + q.y());
  }
  if (s.kind == Shape::kCylinder) {
    const double side = m * (3 * s.radius * s.radius + s.length * s.length) / 12.0;
    return Eigen::Vector3d(side, side, 0.5 * m * s.radius * s.radius);
  }
  return Eigen::Vector3d::Constant(0.4 * m * s.radius * s.radius);
}

// A link whose inertia is that of its first shape with the given mass (the shape's pose
// becomes the inertial frame).
struct LinkSpec {
  std::string name;
  double mass = 0;
  std::vector<Shape> shapes;
};

std::string Origin(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  return "<origin xyz=\"" + Vec(xyz) + "\" rpy=\"" + Vec(rpy) + "\"/>";
}

std::string Geometry(const Shape& s) {
  switch (s.kind) {
    case Shape::kBox: return "<box size=\"" + Vec(s.size) + "\"/>";
    case Shape::kCylinder: return "<cylinder radius=\"" + Num(s.radius) + "\" length=\"" + Num(s.length) + "\"/>";
    case Shape::kSphere: return "<sphere radius=\"" + Num(s.radius) + "\"/>";
  }
  return "";
}

std::string LinkXml(const LinkSpec& link) {
  std::string out = "  <link name=\"" + link.name + "\">\n";
  const Shape& main = link.shapes.front();
  const Eigen::Vector3d I = PrincipalInertia(main, link.mass);
  out += "    <inertial>\n      " + Origin(main.xyz, main.rpy) + "\n      <mass value=\"" + Num(link.mass) + "\"/>\n";
  out += "      <inertia ixx=\"" + Num(I.x()) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + Num(I.y()) + "\" iyz=\"0\" izz=\"" +
         Num(I.z()) + "\"/>\n    </inertial>\n";
  for (const Shape& s : link.shapes) {
    out += "    <visual>\n      " + Origin(s.xyz, s.rpy) + "\n      <geometry>" + Geometry(s) +
           "</geometry>\n      <material name=\"" + s.material + "\"/>\n    </visual>\n";
    out += "    <collision>\n      " + Origin(s.xyz, s.rpy) + "\n      <geometry>" + Geometry(s) +
           "</geometry>\n    </collision>\n";
  }
  return out + "  </link>\n";
}

struct JointSpec {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, effort = 0, velocity = 0;
  std::string mimic;  // joint followed with multiplier 1, offset 0
};

std::string JointXml(const JointSpec& j) {
  std::string out = "  <joint name=\"" + j.name + "\" type=\"" + j.type + "\">\n";
  out += "    <parent link=\"" + j.parent + "\"/>\n    <child link=\"" + j.child + "\"/>\n";
  out += "    " + Origin(j.xyz, j.rpy) + "\n";
  if (j.type != "fixed") {
    out += "    <axis xyz=\"" + Vec(j.axis) + "\"/>\n";
    out += "    <limit lower=\"" + Num(j.lower) + "\" upper=\"" + Num(j.upper) + "\" effort=\"" + Num(j.effort) +
           "\" velocity=\"" + Num(j.velocity) + "\"/>\n";
  }
  if (!j.mimic.empty()) out += "    <mimic joint=\"" + j.mimic + "\" multiplier=\"1\" offset=\"0\"/>\n";
  return out + "  </joint>\n";
}

std::string Materials() {
  return "  <material name=\"body\"><color rgba=\"0.85 0.85 0.88 1\"/></material>\n"
         "  <material name=\"finger\"><color rgba=\"0.3 0.3 0.33 1\"/></material>\n"
         "  <material name=\"pad\"><color rgba=\"0.1 0.1 0.1 1\"/></material>\n"
         "  <material name=\"accent\"><color rgba=\"0.2 0.45 0.8 1\"/></material>\n";
}

std::string Robot(const std::string& name, const std::string& comment, const std::vector<LinkSpec>& links,
                  const std::vector<JointSpec>& joints) {
  std::string out = "<?xml version=\"1.0\"?>\n<!-- " + comment +
                    " Generated by graspcheck make-assets (planner/gripper_assets.cpp); do not edit. -->\n";
  out += "<robot name=\"" + name + "\">\n" + Materials();
  for (const auto& l : links) out += LinkXml(l);
  for (const auto& j : joints) out += JointXml(j);
  return out + "</robot>\n";
}

JointSpec Prismatic(const std::string& name, const std::string& parent, const std::string& child,
                    const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis, double upper, double effort,
                    const std::string& mimic = "") {
  JointSpec j;
  j.name = name;
  j.type = "prismatic";
  j.parent = parent;
  j.child = child;
  j.xyz = xyz;
  j.axis = axis;
  j.lower = 0;
  j.upper = upper;
  j.effort = effort;
  j.velocity = 0.2;  // m/s, the Franka hand's limit
  j.mimic = mimic;
  return j;
}

JointSpec Fixed(const std::string& name, const std::string& parent, const std::string& child, const Eigen::Vector3d& xyz) {
  JointSpec j;
  j.name = name;
  j.type = "fixed";
  j.parent = parent;
  j.child = child;
  j.xyz = xyz;
  return j;
}

using Json = nlohmann::ordered_json;

Json Finger(const std::string& joint, int close_direction, const std::vector<std::string>& pads) {
  return Json{{"joint", joint}, {"close_direction", close_direction}, {"pad_links", pads}};
}

std::string ProfileText(const Json& j) { return j.dump(2) + "\n"; }

// ---------------------------------------------------------------------------------------
// parallel_jaw: palm box, flange, two fingers moving along +-y, each with a 20 x 20 mm pad
// whose inner face lies on its joint's y = 0 plane, so the opening is q_left + q_right.

constexpr double kPjFingerBase = 0.058;    // m, finger joints above the palm origin (Franka: 0.0584)
constexpr double kPjStroke = 0.04;         // m per finger
constexpr double kPjForce = 70;            // N per finger
constexpr double kPjPadSize = 0.02;        // m, square pad
constexpr double kPjPadThickness = 0.004;  // m
constexpr double kPjFingerLength = 0.054;  // m, finger body along z
constexpr double kPjPadCenterZ = kPjFingerLength - 0.5 * kPjPadSize;  // pad flush with the tip

void ParallelJaw(std::map<std::string, std::string>* files) {
  std::vector<LinkSpec> links;
  links.push_back({"palm", 0.73,
                   {Box({0, 0, 0.5 * kPjFingerBase}, {0.06, 0.2, kPjFingerBase}, "body"),
                    Cylinder({0, 0, -0.005}, {0, 0, 0}, 0.04, 0.01, "accent")}});
  for (int side : {+1, -1}) {
    const std::string n = side > 0 ? "left" : "right";
    links.push_back({n + "_finger", 0.03,
                     {Box({0, side * (kPjPadThickness + 0.006), 0.5 * kPjFingerLength}, {0.02, 0.012, kPjFingerLength}, "finger")}});
    links.push_back({n + "_pad", 0.005, {Box({0, 0, 0}, {kPjPadSize, kPjPadThickness, kPjPadSize}, "pad")}});
  }
  std::vector<JointSpec> joints = {
      Prismatic("left_finger_joint", "palm", "left_finger", {0, 0, kPjFingerBase}, {0, 1, 0}, kPjStroke, kPjForce),
      Fixed("left_pad_joint", "left_finger", "left_pad", {0, 0.5 * kPjPadThickness, kPjPadCenterZ}),
      Prismatic("right_finger_joint", "palm", "right_finger", {0, 0, kPjFingerBase}, {0, -1, 0}, kPjStroke, kPjForce,
                "left_finger_joint"),
      Fixed("right_pad_joint", "right_finger", "right_pad", {0, -0.5 * kPjPadThickness, kPjPadCenterZ}),
  };
  (*files)["grippers/parallel_jaw.urdf"] =
      Robot("parallel_jaw", "Parallel-jaw gripper with Franka-hand-like dimensions: 0-80 mm opening, 20 mm pads, 70 N.",
            links, joints);
  Json p;
  p["name"] = "parallel_jaw";
  p["comment"] = "Bundled parallel-jaw gripper; format in docs/gripper_profile.md.";
  p["urdf"] = "parallel_jaw.urdf";
  p["palm_link"] = "palm";
  p["fingers"] = Json::array({Finger("left_finger_joint", -1, {"left_pad"}), Finger("right_finger_joint", -1, {"right_pad"})});
  p["approach_axis"] = {0, 0, 1};
  p["closing_axis"] = {0, 1, 0};
  p["max_grip_force"] = kPjForce;
  p["friction"] = 0.5;
  p["pregrasp_distance"] = 0.05;
  p["max_opening"] = 2 * kPjStroke;
  (*files)["grippers/parallel_jaw.profile.json"] = ProfileText(p);
}

// ---------------------------------------------------------------------------------------
// three_contact: finger A (+y side) carries pads A1, A2 at x = -+17.5 mm; finger B (-y side)
// one pad at x = 0. The three pad centres form an isosceles triangle in the plane z = 0.1.

constexpr double kTcFingerBase = 0.05;     // m
constexpr double kTcStroke = 0.05;         // m per finger
constexpr double kTcForce = 60;            // N per finger
constexpr double kTcPadSpacing = 0.035;    // m between A1 and A2
constexpr double kTcPadSize = 0.012;       // m, square pads
constexpr double kTcPadThickness = 0.004;  // m
constexpr double kTcFingerLength = 0.056;  // m
constexpr double kTcPadCenterZ = 0.05;     // m above the finger joint

void ThreeContact(std::map<std::string, std::string>* files) {
  const Eigen::Vector3d pad(kTcPadSize, kTcPadThickness, kTcPadSize);
  std::vector<LinkSpec> links;
  links.push_back({"palm", 0.8,
                   {Box({0, 0, 0.5 * kTcFingerBase}, {0.08, 0.24, kTcFingerBase}, "body"),
                    Cylinder({0, 0, -0.005}, {0, 0, 0}, 0.04, 0.01, "accent")}});
  links.push_back({"finger_a", 0.06,
                   {Box({0, kTcPadThickness + 0.006, 0.5 * kTcFingerLength}, {0.055, 0.012, kTcFingerLength}, "finger")}});
  links.push_back({"pad_a1", 0.003, {Box({0, 0, 0}, pad, "pad")}});
  links.push_back({"pad_a2", 0.003, {Box({0, 0, 0}, pad, "pad")}});
  links.push_back({"finger_b", 0.03,
                   {Box({0, -(kTcPadThickness + 0.006), 0.5 * kTcFingerLength}, {0.02, 0.012, kTcFingerLength}, "finger")}});
  links.push_back({"pad_b", 0.003, {Box({0, 0, 0}, pad, "pad")}});
  std::vector<JointSpec> joints = {
      Prismatic("finger_a_joint", "palm", "finger_a", {0, 0, kTcFingerBase}, {0, 1, 0}, kTcStroke, kTcForce),
      Fixed("pad_a1_joint", "finger_a", "pad_a1", {-0.5 * kTcPadSpacing, 0.5 * kTcPadThickness, kTcPadCenterZ}),
      Fixed("pad_a2_joint", "finger_a", "pad_a2", {0.5 * kTcPadSpacing, 0.5 * kTcPadThickness, kTcPadCenterZ}),
      Prismatic("finger_b_joint", "palm", "finger_b", {0, 0, kTcFingerBase}, {0, -1, 0}, kTcStroke, kTcForce, "finger_a_joint"),
      Fixed("pad_b_joint", "finger_b", "pad_b", {0, -0.5 * kTcPadThickness, kTcPadCenterZ}),
  };
  (*files)["grippers/three_contact.urdf"] =
      Robot("three_contact", "Two-finger, three-contact gripper: finger A has two pads 35 mm apart, finger B one.", links, joints);
  Json p;
  p["name"] = "three_contact";
  p["comment"] = "Bundled two-finger, three-contact gripper (seed paper); format in docs/gripper_profile.md.";
  p["urdf"] = "three_contact.urdf";
  p["palm_link"] = "palm";
  p["fingers"] = Json::array({Finger("finger_a_joint", -1, {"pad_a1", "pad_a2"}), Finger("finger_b_joint", -1, {"pad_b"})});
  p["approach_axis"] = {0, 0, 1};
  p["closing_axis"] = {0, 1, 0};
  p["max_grip_force"] = kTcForce;
  p["friction"] = 0.5;
  p["pregrasp_distance"] = 0.05;
  p["max_opening"] = 2 * kTcStroke;
  (*files)["grippers/three_contact.profile.json"] = ProfileText(p);
}

// A real hand from the shared corpus: only a profile; the URDF and meshes stay in the corpus,
// found through GRASPCHECK_PACKAGE_PATH, then ROS_PACKAGE_PATH (package.xml), then package_paths:
// the corpus next to the repository (planner/package_path.h). 70 N per finger, mu 0.5.
Json CorpusHandProfile(const std::string& name, const std::string& comment, const std::string& urdf,
                       const std::string& corpus_dir, const std::string& palm, const Json& fingers, double max_opening) {
  Json p;
  p["name"] = name;
  p["comment"] = comment;
  p["urdf"] = urdf;
  p["package_paths"] = {"../../../shared/corpus/grippers/" + corpus_dir};
  p["palm_link"] = palm;
  p["fingers"] = fingers;
  p["approach_axis"] = {0, 0, 1};
  p["closing_axis"] = {0, 1, 0};
  p["max_grip_force"] = 70;
  p["friction"] = 0.5;
  p["pregrasp_distance"] = 0.05;
  p["max_opening"] = max_opening;
  p["fallback_density"] = 1000;
  return p;
}

// The real Franka hand (franka_description).
void FrankaHand(std::map<std::string, std::string>* files) {
  Json p = CorpusHandProfile(
      "franka_hand",
      "Franka Emika hand from ../shared/corpus/grippers/franka_hand (franka_ros 0.6.0, not copied). "
      "Its URDF has no <inertial>: links get the documented fallback inertia. joint_effort: the URDF's finger "
      "effort is 20 N, the hand's datasheet continuous grasping force is 70 N (docs/gripper_profile.md).",
      "package://franka_description/robots/hand.urdf", "franka_hand", "panda_hand",
      Json::array({Finger("panda_finger_joint1", -1, {"panda_leftfinger"}),
                   Finger("panda_finger_joint2", -1, {"panda_rightfinger"})}),
      0.08);
  p["joint_effort"] = {{"panda_finger_joint1", 70}, {"panda_finger_joint2", 70}};
  (*files)["grippers/franka_hand.profile.json"] = ProfileText(p);
}

// The real Robotiq 2F-85: revolute fingers, five mimic followers of finger_joint and a
// four-bar per finger (inner knuckle to inner finger), as ros-industrial ships it.
void Robotiq2f85(std::map<std::string, std::string>* files) {
  const Json p = CorpusHandProfile(
      "robotiq_2f85",
      "Robotiq 2F-85 from ../shared/corpus/grippers/robotiq_2f85 (ros-industrial-attic/robotiq, not copied). "
      "finger_joint drives; right_outer_knuckle_joint is its mimic follower, moved through it. No <inertial>: "
      "links get the documented fallback inertia.",
      "package://robotiq_2f_85_gripper_visualization/urdf/robotiq_arg2f_85_model.urdf", "robotiq_2f85",
      "robotiq_arg2f_base_link",
      Json::array({Finger("finger_joint", 1, {"left_inner_finger_pad"}),
                   Finger("right_outer_knuckle_joint", 1, {"right_inner_finger_pad"})}),
      0.085);
  (*files)["grippers/robotiq_2f85.profile.json"] = ProfileText(p);
}

Status WriteAll(const std::string& asset_dir, const std::map<std::string, std::string>& files) {
  for (const auto& [rel, text] : files) {
    const std::filesystem::path path = std::filesystem::path(asset_dir) / rel;
    if (auto st = MakeDirectories(path.parent_path().string()); !st.ok()) return st;
    if (auto st = WriteFileAtomic(path.string(), text); !st.ok()) return st;
  }
  return Ok{};
}

}  // namespace

std::map<std::string, std::string> GripperAssetFiles() {
  std::map<std::string, std::string> files;
  ParallelJaw(&files);
  ThreeContact(&files);
  FrankaHand(&files);
  Robotiq2f85(&files);
  return files;
}

// six_dof_arm: UR5-like kinematics with the links along z at zero configuration (arm upright).
// Shoulder-to-wrist 0.425 + 0.392 = 0.817 m (UR5's rated reach is 0.85 m); to the tool flange
// stretched, 0.912 m.
std::map<std::string, std::string> ArmAssetFiles() {
  std::vector<LinkSpec> links = {
      {"base_link", 4.0, {Cylinder({0, 0, 0.045}, {0, 0, 0}, 0.075, 0.09, "body")}},
      {"shoulder_link", 3.7, {Cylinder({0, 0, 0}, {0, 0, 0}, 0.06, 0.15, "accent")}},
      {"upper_arm_link", 8.393, {Cylinder({0, 0, 0.2125}, {0, 0, 0}, 0.054, 0.425, "body")}},
      {"forearm_link", 2.275, {Cylinder({0, 0, 0.196}, {0, 0, 0}, 0.045, 0.392, "body")}},
      {"wrist_1_link", 1.219, {Cylinder({0, 0.093, 0}, {kPi / 2, 0, 0}, 0.04, 0.12, "accent")}},
      {"wrist_2_link", 1.219, {Cylinder({0, 0, 0.0946}, {0, 0, 0}, 0.04, 0.12, "accent")}},
      {"wrist_3_link", 0.1879, {Cylinder({0, 0.0723, 0}, {kPi / 2, 0, 0}, 0.0375, 0.02, "finger")}},
      {"tool0", 0.01, {Cylinder({0, 0, 0.0025}, {0, 0, 0}, 0.03, 0.005, "finger")}},
  };
  auto revolute = [](const std::string& name, const std::string& parent, const std::string& child,
                     const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis, double limit, double effort) {
    JointSpec j;
    j.name = name;
    j.type = "revolute";
    j.parent = parent;
    j.child = child;
    j.xyz = xyz;
    j.axis = axis;
    j.lower = -limit;
    j.upper = limit;
    j.effort = effort;
    j.velocity = kPi;  // rad/s, about UR5's 180 deg/s
    return j;
  };
  const double kElbowLimit = 2.8;  // rad, keeps the forearm out of the upper arm
  std::vector<JointSpec> joints = {
      revolute("shoulder_pan_joint", "base_link", "shoulder_link", {0, 0, 0.089159}, {0, 0, 1}, 2 * kPi, 150),
      revolute("shoulder_lift_joint", "shoulder_link", "upper_arm_link", {0, 0.13585, 0}, {0, 1, 0}, kPi, 150),
      revolute("elbow_joint", "upper_arm_link", "forearm_link", {0, -0.1197, 0.425}, {0, 1, 0}, kElbowLimit, 150),
      revolute("wrist_1_joint", "forearm_link", "wrist_1_link", {0, 0, 0.39225}, {0, 1, 0}, 2 * kPi, 28),
      revolute("wrist_2_joint", "wrist_1_link", "wrist_2_link", {0, 0.093, 0}, {0, 0, 1}, 2 * kPi, 28),
      revolute("wrist_3_joint", "wrist_2_link", "wrist_3_link", {0, 0, 0.09465}, {0, 1, 0}, 2 * kPi, 28),
  };
  JointSpec tool = Fixed("tool0_joint", "wrist_3_link", "tool0", {0, 0.0823, 0});
  tool.rpy = {-kPi / 2, 0, 0};  // tool0's z (the palm's approach) points along wrist_3's y
  joints.push_back(tool);
  std::map<std::string, std::string> files;
  files["arms/six_dof_arm.urdf"] =
      Robot("six_dof_arm", "6-DOF revolute arm for reachability tests, UR5-like link lengths (0.85 m class).", links, joints);
  Json a;
  a["name"] = "six_dof_arm";
  a["comment"] = "Chain for IK: base_link to tool0. The gripper palm G is mounted at tool0 (X_TipG identity).";
  a["urdf"] = "six_dof_arm.urdf";
  a["base_link"] = "base_link";
  a["tip_link"] = "tool0";
  a["reach"] = 0.425 + 0.39225 + 0.09465;  // m, shoulder to tool flange, stretched
  files["arms/six_dof_arm.arm.json"] = ProfileText(a);
  return files;
}

Status WriteGripperAssets(const std::string& asset_dir) { return WriteAll(asset_dir, GripperAssetFiles()); }

Status WriteArmAssets(const std::string& asset_dir) { return WriteAll(asset_dir, ArmAssetFiles()); }

}  // namespace graspcheck
