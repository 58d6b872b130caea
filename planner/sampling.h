// Grasp frames sampled semi-randomly around a target's inertial frame (seed, section 4):
// approach directions along (or tilted a little off) the principal axes, closing directions
// perpendicular to them, rotations about the approach axis (half of them at multiples of
// 45 degrees, so that box faces are met square), and grasp centres offset from the COM along
// the two principal axes across the approach (so that a bottle's neck gets sampled).
// Every candidate draws from its own generator seeded from (seed, id): any subset, in any
// order or on any thread, gives the same frames bit for bit.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "planner/mesh.h"

namespace graspcheck {

struct SamplingParams {
  uint64_t seed = 1;
  double tilt_probability = 0.5;    // share of approaches tilted off their principal axis
  double max_tilt = 0.35;           // rad, largest tilt (about 20 degrees)
  double square_probability = 0.5;  // share of rotations about the approach at multiples of 45 deg
  double centre_probability = 0.25; // share of grasp centres exactly at the COM
  double extent_fraction = 0.9;     // other centres: uniform over this share of the target's extent
  double closing_offset_share = 0.2;  // share of the centre offset kept along the closing line
  double position_sigma = 0;        // m; > 0 replaces the uniform offsets by Gaussian ones of this sigma
  double position_sigma_rel = 0;    // > 0 (and position_sigma == 0): Gaussian offsets whose sigma along
                                    // each principal axis is this share of the target's extent there
};

// A sampled frame in the object frame O.
struct GraspFrame {
  int id = 0;
  Eigen::Vector3d approach_O = Eigen::Vector3d::UnitZ();  // unit, direction the palm moves
  Eigen::Vector3d closing_O = Eigen::Vector3d::UnitY();   // unit, perpendicular to approach
  Eigen::Vector3d p_OCentre_O = Eigen::Vector3d::Zero();  // where the grasp centre aims
};

// Target extents along its principal axes, measured from the COM: [min, max] per axis (in P).
struct PrincipalExtent {
  Eigen::Vector3d min_P = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_P = Eigen::Vector3d::Zero();
};
PrincipalExtent ComputePrincipalExtent(const TriangleMesh& mesh_O, const MassProperties& mass);

// Frame `id` of the sequence for `seed`.
GraspFrame SampleGraspFrame(const MassProperties& mass, const PrincipalExtent& extent, const SamplingParams& params, int id);

// Uniform double in [0, 1) from a 64-bit draw (53 bits), portable bit for bit.
double UnitDouble(uint64_t bits);
// Standard normal from two draws (Box-Muller), portable bit for bit given the draws.
double Gaussian(std::mt19937_64* rng);
// SplitMix64 step: decorrelates (seed, id) into a generator seed.
uint64_t MixSeed(uint64_t seed, uint64_t id);

// Palm orientation that maps the profile's approach and closing axes onto the frame's.
Eigen::Matrix3d PalmRotation(const GripperProfile& profile, const GraspFrame& frame);

// Grasp centre of the open hand in the palm frame: the mean of the pad elements' vertices.
Eigen::Vector3d GraspCentre_G(const GripperModel& model, const GripperCollision& gc, const GripperConfiguration& q_open);

// Places the open hand on the frame: starts clear of the object on the approach line through
// the aimed centre and moves along the approach until any part of the hand would come within
// `clearance` of the object, or until the grasp centre reaches the aimed point.
// Returns X_OG; *travel_left (optional) tells how far short of the aimed point it stopped.
Eigen::Isometry3d PlaceOnApproach(const GripperModel& model, const GripperCollision& gc, const GripperConfiguration& q_open,
                                  const Eigen::Vector3d& p_GCentre_G, const MeshBvh& object_O, const GraspFrame& frame,
                                  double clearance, double* stopped_short = nullptr);

}  // namespace graspcheck
