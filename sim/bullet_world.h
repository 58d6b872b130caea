// Internal to sim/: the Bullet world behind the protocols. Only sim/*.cpp include this.
#pragma once

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyPoint2Point.h>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "sim/hull_sat.h"
#include "sim/simulate.h"

namespace graspcheck {

// Joint lookup by name (local: keeps sim independent of the loader's helpers).
inline int JointByName(const GripperModel& g, const std::string& name) {
  for (int i = 0; i < g.num_joints(); ++i)
    if (g.joints[i].name == name) return i;
  return -1;
}

// One multibody link (Bullet index i >= 0) per movable or fixed joint reachable from the root.
struct MbLink {
  int joint = -1;        // GripperModel joint
  int model_link = -1;   // its child link
  int parent = -1;       // Bullet parent index (-1 = base)
  int finger = -1;       // profile finger whose joint this is, -1 if none
};

// A closed linkage loop (planner FindLinkageClosures) pinned in Bullet: a point fixed in link
// mb_a coincides with one fixed in mb_b (Bullet link frames Lb; -1 = base).
struct MbLoop {
  int mb_a = -1, mb_b = -1;
  Eigen::Vector3d p_a_Lb = Eigen::Vector3d::Zero(), p_b_Lb = Eigen::Vector3d::Zero();
};

// How one finger joint is driven, in the joint's own units: a prismatic joint pushes with the
// grip force F (N) at the commanded pad speed (m/s); a revolute joint with the torque that
// makes its pad press with F (F times the pad's lever arm at the planned contact, N m) at the
// pad speed divided by that lever arm (rad/s).
struct FingerDrive {
  double effort = 0;      // N (prismatic) or N m (revolute): the squeeze and the motor's cap
  double speed_scale = 1; // joint units per metre of pad travel (1, or 1 / lever arm)
  double lever_arm = 0;   // m, revolute only: pad normal displacement per radian
};

class SimContext {
 public:
  std::shared_ptr<const GripperModel> gripper;
  SimObject object;
  SimParams params;
  double object_mass = 0;
  Eigen::Vector3d object_inertia_P = Eigen::Vector3d::Zero();
  double grip_force = 0;
  double friction = 0;
  std::unique_ptr<btCompoundShape> object_shape;
  std::vector<std::unique_ptr<btConvexHullShape>> object_pieces;

  // Gripper layout. Bullet link frame Lb: origin at the link COM, axes of the URDF link L.
  int root_link = -1;
  std::vector<MbLink> mb_links;
  std::vector<int> mb_of_model_link;            // model link -> Bullet index (-1 base, -2 absent)
  std::vector<Eigen::Vector3d> p_LLcm;          // [model links] COM offset used (L frame)
  std::vector<double> link_mass;                // [model links] kg used
  std::vector<Eigen::Vector3d> link_inertia;    // [model links] diagonal used
  std::vector<std::unique_ptr<btCollisionShape>> link_shapes;  // [model links], may be null
  std::vector<std::unique_ptr<btCollisionShape>> link_shape_parts;  // owned children
  std::vector<int> finger_of_model_link;        // [model links] finger moving it, -1 = palm
  std::vector<MbLoop> loops;                    // closed linkages (four-bars), pinned
  Eigen::Isometry3d X_GRoot = Eigen::Isometry3d::Identity();  // root link in the palm frame
  // Exact geometry for the start check (only when the object's mesh was given).
  std::unique_ptr<MeshBvh> exact_object_O;
  std::unique_ptr<GripperCollision> exact_hand;
  int hull_vertices = 0;
  int gripper_hull_vertices = 0, gripper_hull_vertices_exact = 0;
  double gripper_hull_deviation = 0;  // m
  // Benchmark floor: monotonic-clock time inside stepSimulation (only while time_stepping is set).
  bool time_stepping = false;
  mutable double stepping_seconds = 0;
  mutable long stepping_steps = 0;
};

// A contact point's solver impulses, carried over to a world rebuilt from a saved state so that
// its first steps warm-start like the world that was saved (a cold start would need many more
// solver iterations to reach the same contact forces).
struct SavedContact {
  int link = 0;                        // Bullet link of the hand (-1 base)
  btVector3 p_on_object, p_on_link;    // local points (object body frame, link collider frame)
  // The point as the solver left it; Restore takes back its warm start from it: the normal and
  // lateral impulses (N s), lateral friction directions (world), contact flags and the last
  // right-hand side (which scales the warm start).
  btManifoldPoint solver;
};

// Object piece / hand link pairs whose convex shapes overlap at the start although the exact
// meshes do not: they make no contact until their shapes have separated (once `releasable`).
struct StartExemptions {
  std::vector<std::pair<int, int>> pairs;  // (compound child of the object, Bullet link of the hand)
  bool releasable = false;
  bool Has(int piece, int link) const {
    return std::find(pairs.begin(), pairs.end(), std::make_pair(piece, link)) != pairs.end();
  }
};

struct WorldState {
  btTransform object_pose;
  btVector3 object_v, object_w;
  btTransform base_pose;
  btVector3 base_v, base_w;
  std::vector<double> q, qd;           // [mb links]
  std::vector<double> squeeze;         // [fingers] force mode level in [0, 1] (0 = velocity mode)
  std::vector<FingerDrive> drives;     // [fingers] as set by SetFingerDrive
  std::vector<SavedContact> contacts;  // object-hand manifold points with their impulses
  StartExemptions exemptions;
  double time = 0;
};

struct ContactSummary {
  int points = 0;                      // object-gripper points within contact_distance
  std::vector<int> finger_points;      // [fingers]
  int palm_points = 0;
  std::vector<double> finger_normal_force;  // [fingers] N, from the last step's contact impulses
  double min_distance = 0;             // m, most negative = deepest penetration (0 if none)
};

// A convex hull shape that carries the edge graph of its polyhedron (sim/hull_sat.h); its user
// pointer points to the graph, which the hull-hull narrowphase reads.
class GraphedHullShape : public btConvexHullShape {
 public:
  HullEdgeGraph graph;
};

struct HullAlgorithmRegistration;  // bullet_world.cpp: the hull-hull narrowphase with a separation pre-test

class BulletWorld {
 public:
  explicit BulletWorld(const SimContext& context);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // Places the gripper (palm pose, model joint values) at rest.
  void PlaceGripper(const Eigen::Isometry3d& X_WG, const Eigen::VectorXd& q_model);
  void PlaceObject(const Eigen::Isometry3d& X_WO);
  WorldState Save() const;
  void Restore(const WorldState& state);

  // The palm reaches X_WG_target at the end of the next step (velocity command).
  void CommandPalm(const Eigen::Isometry3d& X_WG_target);
  // The finger's drive in its joint's units (default: the grip force, scale 1).
  void SetFingerDrive(int finger, const FingerDrive& drive);
  const FingerDrive& finger_drive(int finger) const { return drives_[finger]; }
  // Closing pad speed per finger (m/s, > 0 closes; the joint turns at speed * speed_scale),
  // force-limited at the drive's effort.
  void SetFingerSpeed(int finger, double speed);
  // Force mode: the finger joint is pushed closed by exactly the drive's effort (an applied
  // joint force or torque, not a velocity motor whose force depends on solver convergence).
  void SetFingerSqueeze(int finger, double level = 1.0);  // effort = level * drive effort
  bool squeezing(int finger) const { return squeeze_[finger] > 0; }
  void SetObjectGravity(const Eigen::Vector3d& g_W);
  // Constant external wrench at the object's COM, world frame; re-applied every step.
  void SetObjectWrench(const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W);
  // One fixed step; kSimulationFailed if Bullet did not advance exactly one step.
  Status Step();
  // Collision detection only (no dynamics), for the start-penetration check.
  void DetectCollisions();
  // After DetectCollisions: exempts every (object piece, hand link) pair with a contact point
  // deeper than `depth` (see StartExemptions); returns how many pairs were added.
  int ExemptPairsDeeperThan(double depth);
  // From now on an exempt pair whose shapes are apart is no longer exempt.
  void ReleaseExemptionsOnceApart() { exemptions_.releasable = true; }
  int exempt_pairs() const { return static_cast<int>(exemptions_.pairs.size()); }

  double time() const { return time_; }
  Eigen::Isometry3d X_WO() const;
  Eigen::Isometry3d X_WG() const;
  Eigen::Vector3d object_velocity() const;
  Eigen::Vector3d object_angular_velocity() const;
  Eigen::Vector3d palm_velocity() const;
  Eigen::Vector3d palm_angular_velocity() const;
  std::vector<Eigen::Isometry3d> LinkPoses() const;   // [model links] X_WL
  Eigen::VectorXd JointValues() const;                // [model joints]
  double FingerJointValue(int finger) const;
  double FingerJointSpeed(int finger) const;
  ContactSummary Contacts() const;
  bool Finite() const;

 private:
  const SimContext& ctx_;
  std::unique_ptr<HullAlgorithmRegistration> hull_algorithm_;  // outlives the dispatcher's algorithms
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btRigidBody> object_;
  std::unique_ptr<btMultiBody> hand_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  std::vector<btMultiBodyJointMotor*> finger_motors_;  // [fingers], owned by constraints_
  std::vector<int> finger_mb_;                          // [fingers] Bullet link of the finger joint
  std::vector<double> squeeze_;                         // [fingers] level, 0 = velocity mode
  StartExemptions exemptions_;   // reached by the hull algorithm through the object's user pointer
  std::vector<FingerDrive> drives_;                     // [fingers]
  // The squeeze torques' velocity increment in one step (largest coordinate), for the cap.
  double SqueezeVelocityIncrement();
  btAlignedObjectArray<btScalar> scratch_r_;
  btAlignedObjectArray<btVector3> scratch_v_;
  btAlignedObjectArray<btMatrix3x3> scratch_m_;
  std::vector<btScalar> squeeze_tau_, squeeze_acc_;     // [6 + dofs]
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrench_f_ = Eigen::Vector3d::Zero(), wrench_tau_ = Eigen::Vector3d::Zero();
  double time_ = 0;
  void UpdateHandKinematics();
};

}  // namespace graspcheck
