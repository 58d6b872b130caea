// The bundled objects: assets/objects/objects.json (or every mesh file in assets/objects/ when
// there is no index), read once for the default suite and `plan --compare-orders bundled`.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "validation/suite.h"

namespace graspcheck {

// In index order. Errors: kFileNotFound (no objects), kUnreadableFormat, kInvalidArgument.
Expected<std::vector<SuiteObject>> ReadBundledObjects(const std::string& asset_dir);

}  // namespace graspcheck
