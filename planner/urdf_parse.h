// urdfdom parsing with its console_bridge output captured instead of printed. urdfdom returns
// nullptr on a bad URDF and logs the reason; console_bridge's handler is process-global, so
// every caller must go through this one function (one lock) to stay thread-safe.
#pragma once

#include <string>
#include <vector>

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include "planner/error.h"

namespace graspcheck {

struct UrdfParseResult {
  urdf::ModelInterfaceSharedPtr model;  // nullptr when urdfdom rejected the text
  std::vector<std::string> errors;      // console_bridge errors (urdfdom's reasons), in order
  std::vector<std::string> warnings;    // console_bridge warnings
  // "reason; reason" (errors, else warnings, else "no reason given").
  std::string Reason() const;
};

// Elements nest at most this deep in a URDF (a real one nests 5: robot/link/visual/geometry/mesh).
constexpr int kMaxUrdfDepth = 64;

// Checks URDF text before any XML parser sees it, by a linear scan: nesting deeper than
// kMaxUrdfDepth (kLimitExceeded: the XML parser recurses per level), and a xacro file
// (xacro: elements or ${...} expressions outside comments; kInvalidUrdf, "run xacro first").
Status CheckUrdfText(const std::string& xml, const std::string& path);

// Parses URDF XML text. Never prints, never throws. Text that fails CheckUrdfText is not
// parsed (model nullptr, the check's message in errors).
UrdfParseResult ParseUrdfCaptured(const std::string& xml);

}  // namespace graspcheck
