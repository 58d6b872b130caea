// Helpers shared by the dataset readers (not installed).
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "planner/error.h"

namespace graspcheck::dataset_internal {

// Tolerance on a pose's rotation: |R^T R - I| (max entry) and |det R - 1|. Dataset files store
// float32 or rounded rotations; a matrix further from a rotation than this is an error, not
// silently re-orthonormalised.
constexpr double kRotationTolerance = 1e-4;

inline Error Bad(const std::string& m) { return MakeError(ErrorCode::kUnreadableFormat, m); }

// A 4 x 4 row-major homogeneous matrix as a pose; the rotation is re-orthonormalised only within
// kRotationTolerance (float64 rotations, within 1e-12, come back bit for bit).
Expected<Eigen::Isometry3d> PoseFromRowMajor(const double* m, const std::string& where);
// Position and quaternion [w, x, y, z] (normalised; zero or non-finite is an error).
Expected<Eigen::Isometry3d> PoseFromQuaternion(const double* p, const double* q_wxyz, const std::string& where);

}  // namespace graspcheck::dataset_internal
