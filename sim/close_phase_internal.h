// Internal to sim/: the close phase as a building block for protocol runners other than
// RunTrial (presets, sim/preset.h). Only sim/*.cpp include this.
#pragma once

#include <vector>

#include "sim/bullet_world.h"
#include "sim/protocol_registry.h"

namespace graspcheck {

// The grasp as close left it, from which every disturbance branches.
struct SettledGrasp {
  bool held = false;                 // close ended held; the fields below are set only then
  WorldState state;                  // the world at the end of settling (time 0)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // palm pose held during branches
};

// Runs close exactly as RunTrial does (docs/protocols.md, "close").
ProtocolResult CloseAndSettle(const SimContext& context, const GraspCandidate& grasp, SettledGrasp* settled,
                              std::vector<SimState>* states);

// A branch starts here: `w` (fresh) takes the settled grasp, the object falls along gravity_W
// (zero: weightless) and the fingers keep squeezing.
void StartSettledBranch(BulletWorld& w, const SimContext& context, const SettledGrasp& settled,
                        const Eigen::Vector3d& gravity_W);

// What a disturbance kind's run function gets: the settled grasp and the rule's reference pose of
// the object relative to the palm (COM position in G, orientation R_GO).
struct BranchEnv {
  const SimContext& ctx;
  const SettledGrasp& settled;
  Eigen::Vector3d p_GScm_G_ref;
  Eigen::Matrix3d R_GO_ref;
  const SuccessRule& rule;
};

// Runs one disturbance (any kind but "standard") from the settled grasp: one result per branch.
std::vector<BranchResult> RunDisturbance(const BranchEnv& env, const Disturbance& disturbance);

}  // namespace graspcheck
