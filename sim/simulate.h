// Physics validation of one grasp in Bullet (double precision): close the gripper on the
// object, then branch every disturbance protocol from the settled grasp. No Bullet type
// appears here; the Bullet world lives in sim/bullet_world.{h,cpp}.
//
// Frames: W world = the object frame O at the start of a trial (X_WO(0) = identity);
// G the palm link; P the object's principal inertial frame (Bullet's body frame).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "planner/collision_shape.h"
#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "sim/sim_params.h"
#include "sim/sim_state.h"
#include "sim/trial.h"

namespace graspcheck {

// The object as the simulator needs it. The pieces may hold any point sets: each is made
// convex (its hull) before use.
struct SimObject {
  std::string name;
  CollisionShape shape;          // convex pieces in O (decomposition, or one whole-object piece)
  MassProperties mass;           // exact, unit density, of the object mesh
  double rho = 0;                // m, torque scale of the epsilon metric (wrench protocol)
  // The exact object mesh in O. Given, an overlap at the start that only the convex pieces (or the
  // gripper's link hulls) have is resolved instead of making the start invalid (docs/protocols.md);
  // empty, the start is judged on the collision shapes alone.
  TriangleMesh mesh_O;
};

// A whole-object collision shape: one piece holding the mesh (its hull is taken).
CollisionShape SingleHullShape(const TriangleMesh& mesh_O, double mesh_volume);

// Bullet shapes and the gripper's multibody layout, built once per (gripper, object) and
// reused for every trial. Not thread-safe: use one per thread (building is cheap).
class SimContext;

// Gripper link hulls are simplified within this budget (docs/protocols.md "Gripper hulls"):
// a non-pad link hull with more than `min_vertices` vertices is replaced by the hull of a subset
// of its vertices, grown greedily (the axis-extreme vertices, then the vertex farthest outside
// the hull so far) until every exact hull vertex lies within max_deviation of it: the Hausdorff
// distance to the exact hull, which contains it. Pads stay exact.
struct GripperHullBudget {
  bool simplify = true;
  int min_vertices = 32;
  double max_deviation = 1e-3;  // m
};

Expected<std::shared_ptr<SimContext>> MakeSimContext(std::shared_ptr<const GripperModel> gripper,
                                                     const SimObject& object, const SimParams& params,
                                                     const GripperHullBudget& hulls = {});

// Derived numbers of a context (what the world is built from), for records and tests.
struct SimContextInfo {
  double object_mass = 0;        // kg
  Eigen::Vector3d object_inertia_P = Eigen::Vector3d::Zero();  // kg m^2, principal moments
  double grip_force = 0;         // N per finger
  double friction = 0;           // mu
  int object_pieces = 0;
  int object_hull_vertices = 0;  // total over pieces
  int gripper_links = 0;
  int gripper_hull_vertices = 0;        // total over link hulls, as simulated
  int gripper_hull_vertices_exact = 0;  // the same before simplification
  double gripper_hull_deviation = 0;    // m, largest Hausdorff distance of a simplified hull
  int gripper_dofs = 0;
};
SimContextInfo GetSimContextInfo(const SimContext& context);

// Runs `protocols` (names from AllProtocols(); "close" is always run first) on one grasp.
// Never throws: a world that cannot be built or a diverging simulation is recorded in the
// returned record (error / unstable). States at the end of close and of each protocol are
// appended to `states` when given (and params.record_states). The record's prediction fields
// (predicted_force_closure, epsilon, metrics) are left empty: the simulator knows no metrics.
TrialRecord RunTrial(const SimContext& context, const GraspCandidate& grasp,
                     const std::vector<std::string>& protocols, std::vector<SimState>* states = nullptr);

// K unit directions of the 6-D wrench space [f; tau / rho]: the 12 axis directions first,
// then seeded normal draws, normalised. Deterministic for (k, seed).
std::vector<Eigen::Matrix<double, 6, 1>> WrenchDirections(int k, uint64_t seed);

// The benchmark floor: thread CPU seconds of `steps` bare Bullet steps of this trial's world
// (the grasp closed and settled, gravity on, the palm held; no verdict logic, no contact
// queries, no branch rebuilds). Errors: kSimulationFailed when the grasp does not close.
Expected<double> TimeBareStepping(const SimContext& context, const GraspCandidate& grasp, int steps);

// The in-situ floor: while on, the context sums the time spent inside Bullet's stepSimulation
// by every trial run with it (the same steps the trial takes, nothing else), on the monotonic
// clock: a vDSO read (~30 ns here), where the thread CPU clock is a system call (~1.6 us, and
// more while the host is slow) that would weigh on a ~100 us step. Turning it on resets the sums.
void SetSteppingTimer(SimContext& context, bool on);
struct SteppingTime {
  double seconds = 0;       // monotonic-clock s inside stepSimulation
  long steps = 0;
};
SteppingTime GetSteppingTime(const SimContext& context);

// Checks a protocol list: every name known. Errors: kInvalidArgument.
Status CheckProtocols(const std::vector<std::string>& protocols);

}  // namespace graspcheck
