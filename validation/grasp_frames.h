// One registry of the grasp frames the field's datasets use, each expressed in a graspcheck
// gripper's palm frame G (docs/datasets.md). A dataset gives X_OA, the pose of its own gripper
// frame A in the object frame O; graspcheck simulates X_OG = X_OA * inverse(X_GA).
// Every frame is defined from the gripper profile's approach axis a_G and closing axis c_G and its
// palm origin, so one definition serves every bundled or corpus gripper:
//  - "palm": A = G (graspcheck's own exports; isaac_grasp files whose gripper_frame is the palm link).
//  - "acronym": ACRONYM / GraspGen's Franka frame. Origin at the palm (the hand's base), z = a_G,
//    x = -c_G (the line the fingers open along), y = z × x. For franka_hand (a_G = +z, c_G = +y)
//    X_GA = Rz(-90°), i.e. X_OG = X_OA · Rz(+90°), same origin, same +z approach.
//  - "graspnet": GraspNet-1Billion's GraspGroup frame moved to its fingertip line: x = a_G
//    (approach), y = c_G (width), z = x × y, origin at the fingertips' centre, FingertipDepth(model)
//    in front of the palm along a_G. (GraspGroup rows give the grasp point `depth` behind the tips;
//    the reader adds depth along x before the frame applies.)
// A symmetric two-finger hand grasps the same way under a 180° turn about a_G, so the closing
// axis' sign only chooses which finger is which.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/error.h"
#include "planner/gripper.h"

namespace graspcheck {

struct GraspFrameInfo {
  std::string name;        // "palm", "acronym", "graspnet"
  std::string definition;  // in words, as above
  std::string source;      // where the convention was checked
};

// Every frame, in a fixed order.
const std::vector<GraspFrameInfo>& GraspFrames();

// X_GA: the dataset frame `frame` in the palm frame of `model`.
// Errors: kInvalidArgument (unknown frame, naming the known ones).
Expected<Eigen::Isometry3d> DatasetFrameInPalm(const std::string& frame, const GripperModel& model);

// m: how far the open fingers' pads reach along the approach axis from the palm origin (the
// farthest pad-geometry vertex at the open configuration, along a_G).
double FingertipDepth(const GripperModel& model);

}  // namespace graspcheck
