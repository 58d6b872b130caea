// The pad-to-pad opening of a two-finger gripper at a configuration.
#pragma once

#include "planner/gripper.h"

namespace graspcheck {

// m: the gap between the facing sides of finger 0's and finger 1's pad collision geometry along
// the closing axis (negative when they overlap). NaN when the gripper does not have two fingers.
double PadOpening(const GripperModel& model, const GripperConfiguration& q);

}  // namespace graspcheck
