// `graspcheck gripper init URDF`: a skeleton gripper profile (docs/gripper_profile.md) guessed
// from a URDF as it ships, for the user to confirm.
//
// What is guessed, and from what:
//  - fingers: each branch of the tree below the palm whose path to a link with collision
//    geometry passes through a movable joint; the finger joint is the first movable joint on
//    that path (a mimic follower is kept: the planner moves it through its driver), the pad is
//    the deepest link of the branch with collision geometry (a leaf wins over its parent);
//  - palm link: the deepest link above every finger joint;
//  - close direction: the sign of joint motion that brings the finger's pad towards the other
//    pads' centre (geometry at the open and closed ends of the joint's range);
//  - approach axis: from the palm origin to the pads' centre, in the palm frame; closing axis:
//    from the second finger's pad to the first's (or the first's to the others' centre),
//    orthogonalised against the approach; both snapped to a palm axis within 10 degrees;
//  - max_opening: the pad-to-pad opening at the open end;
//  - max_grip_force: 70 N, lowered to what the finger joint's URDF effort allows;
//  - package_paths: the folders above each package:// package the URDF names (found by its
//    package.xml upwards from the URDF).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"

namespace graspcheck {

struct GripperProfileGuess {
  nlohmann::ordered_json profile;  // ready to write; paths relative to the profile's folder
  std::vector<std::string> notes;  // one line per guess, with its reason: what the user confirms
};

// `profile_dir` is the folder the profile will be written to (its paths are made relative to
// it); `name` the profile's name ("" = the URDF's robot name).
// Errors: kFileNotFound, kInvalidUrdf (urdfdom's reason; no movable finger joint; a finger
// without collision geometry; a finger whose pad does not move towards the others), and the
// loader's errors for the guessed profile.
Expected<GripperProfileGuess> GuessGripperProfile(const std::string& urdf_path, const std::string& profile_dir,
                                                  const std::string& name = "");

}  // namespace graspcheck
