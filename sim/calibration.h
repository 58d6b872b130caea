// The simulation proving itself against analytic truths: slip threshold (m g vs 2 mu F),
// friction limits, torque, free fall. Shared by tests/sim/calibration_test.cpp and
// `graspcheck calibrate`. The analytic fixtures (a parallel jaw with Franka-like 20 mm pads,
// boxes, a bar, a sphere) have closed-form geometry and mass properties, so every expected
// value below is exact physics, not a sim reference.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "planner/grasp.h"
#include "planner/gripper.h"
#include "sim/simulate.h"

namespace graspcheck {

// Parallel jaw: palm box below z = 0 in G, approach +z, two prismatic fingers along +-y. Each
// joint value q is the distance of a pad's inner face from the centre line; closing decreases
// q; the right finger mimics the left. Pads span z in [pad_z0, pad_z0 + pad_length].
struct JawGeometry {
  double max_half_opening = 0.04;   // m (80 mm opening)
  double pad_width = 0.02;          // m, along x
  double pad_length = 0.02;         // m, along z
  double pad_z0 = 0.035;            // m, finger root to pad start
  double finger_thickness = 0.01;   // m, along y
};
std::shared_ptr<GripperModel> MakeCalibrationJaw(double grip_force, double mu, const JawGeometry& jaw = {});

// Revolute jaw: the same palm, two fingers hinged at y = +-hinge_half_width on the palm face
// (z = 0), turning about x; at q = 0 a finger stands along +z with its pad's inner face in the
// plane y = +-hinge_half_width; q > 0 tilts it outward (opening), closing decreases q. The pad
// spans z in [pad_z0, pad_z0 + pad_length] of the finger, so its lever arm at the pad centre is
// pad_z0 + pad_length / 2.
struct RevoluteJawGeometry {
  double hinge_half_width = 0.025;  // m: the pads are flush with a 50 mm wide box at q = 0
  double open_angle = 0.4;          // rad, upper limit (open)
  double close_angle = -0.2;        // rad, lower limit
  // m. The pad is a 4 mm rib at the box's COM height: a rigid tilting pad bears on one edge, and
  // with a 20 mm pad that edge sits 10 mm off the COM, so the pinch would fail by spinning
  // about the pad normal before it slips (a real pad is compliant and bears flat).
  double pad_width = 0.02, pad_length = 0.004, pad_z0 = 0.043, finger_thickness = 0.01;
};
std::shared_ptr<GripperModel> MakeRevoluteCalibrationJaw(double grip_force, double mu,
                                                         const RevoluteJawGeometry& jaw = {});
// Grasp of the revolute jaw whose pads meet at p_O (q = 0 at the touch), with a planned contact
// at each pad centre (inward normals +-y) for the lever arm.
GraspCandidate RevolutePinchAt(const Eigen::Vector3d& p_O, const RevoluteJawGeometry& jaw = {});

// Box of full extents `size` centred at O (principal axes = O axes), exact mass properties.
SimObject MakeBoxObject(const Eigen::Vector3d& size);
// Sphere of radius r (a 162-point polyhedral approximation), exact sphere mass properties.
SimObject MakeSphereObject(double r);
// Grasp whose pad centre line passes through p_O, approach +z, pads touching at half_width.
GraspCandidate PinchAt(const Eigen::Vector3d& p_O, double half_width, const JawGeometry& jaw = {});

struct SlipThresholdResult {
  double mu = 0, grip_force = 0;
  double predicted_mass = 0;   // kg, 2 mu F / g
  double sim_mass = 0;         // kg, bisected threshold (midpoint of the final bracket)
  double bracket_low = 0, bracket_high = 0;  // kg: held at low, slipped at high
  double relative_error = 0;   // sim / predicted - 1
  int trials = 0;
};
// Box pinched through its COM, gravity along the pads (+x); bisection over the box mass.
SlipThresholdResult CalibrateSlipThreshold(double mu, double grip_force, const SimParams& params, int iterations = 7);
// The same with the revolute jaw: F is the pad force (the joint torque is F times the lever arm).
SlipThresholdResult CalibrateRevoluteSlipThreshold(double mu, double grip_force, const SimParams& params,
                                                   int iterations = 7);

struct ProtocolCheck {
  std::string name;
  bool passed = false;
  std::string expected, observed;
};
// A sphere with mu ~ 0 must drop under gravity.
ProtocolCheck CheckFrictionlessSphereDrops(const SimParams& params);
// A box pinched through its COM with mu = 1 must hold in all of gravity6.
ProtocolCheck CheckBoxHoldsGravity6(const SimParams& params);
// A long bar pinched far from its COM: rotates out at low grip force, holds at high.
ProtocolCheck CheckBarTorque(const SimParams& params, double low_force, double high_force);
// An object with no support falls z = g t^2 / 2 (within the integrator's O(dt) error).
ProtocolCheck CheckFreeFall(const SimParams& params);
// The same trial gives the same record bit for bit (every field but wall_time): a box pinched off
// its COM through close, gravity6 and shake, in a fresh context and again in a context that ran
// another trial first.
ProtocolCheck CheckDeterminism(const SimParams& params);

// `graspcheck calibrate` and run's calibration gate: a slip threshold passes within +-10 % of
// 2 mu F / g (issue 4).
constexpr double kSlipThresholdTolerance = 0.10;

}  // namespace graspcheck
