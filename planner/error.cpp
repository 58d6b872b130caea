#include "planner/error.h"

namespace graspcheck {

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kFileNotFound: return "file_not_found";
    case ErrorCode::kUnreadableFormat: return "unreadable_format";
    case ErrorCode::kEmptyMesh: return "empty_mesh";
    case ErrorCode::kNonFiniteValue: return "non_finite_value";
    case ErrorCode::kZeroVolume: return "zero_volume";
    case ErrorCode::kNonManifold: return "non_manifold";
    case ErrorCode::kOpenMesh: return "open_mesh";
    case ErrorCode::kInvalidUrdf: return "invalid_urdf";
    case ErrorCode::kInvalidProfile: return "invalid_profile";
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kInvalidScene: return "invalid_scene";
    case ErrorCode::kGripperTooSmall: return "gripper_too_small";
    case ErrorCode::kNoGrasp: return "no_grasp";
    case ErrorCode::kSimulationFailed: return "simulation_failed";
    case ErrorCode::kRenderFailed: return "render_failed";
    case ErrorCode::kIoError: return "io_error";
    case ErrorCode::kSchemaViolation: return "schema_violation";
    case ErrorCode::kLimitExceeded: return "limit_exceeded";
    case ErrorCode::kInternal: return "internal";
    case ErrorCode::kInvalidPreset: return "invalid_preset";
    case ErrorCode::kGripForceAboveEffort: return "grip_force_above_effort";
    case ErrorCode::kUrdfNotProfile: return "urdf_not_profile";
  }
  return "unknown";
}

const std::vector<ErrorCode>& AllErrorCodes() {
  static const std::vector<ErrorCode> all = {
      ErrorCode::kFileNotFound,     ErrorCode::kUnreadableFormat, ErrorCode::kEmptyMesh,
      ErrorCode::kNonFiniteValue,   ErrorCode::kZeroVolume,       ErrorCode::kNonManifold,
      ErrorCode::kOpenMesh,         ErrorCode::kInvalidUrdf,      ErrorCode::kInvalidProfile,
      ErrorCode::kInvalidArgument,  ErrorCode::kInvalidScene,     ErrorCode::kGripperTooSmall,
      ErrorCode::kNoGrasp,          ErrorCode::kSimulationFailed, ErrorCode::kRenderFailed,
      ErrorCode::kIoError,          ErrorCode::kSchemaViolation,  ErrorCode::kLimitExceeded,
      ErrorCode::kInternal,         ErrorCode::kInvalidPreset,    ErrorCode::kGripForceAboveEffort,
      ErrorCode::kUrdfNotProfile};
  return all;
}

int ExitCodeFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kSchemaViolation:
    case ErrorCode::kLimitExceeded:
    case ErrorCode::kGripForceAboveEffort:
    case ErrorCode::kUrdfNotProfile: return 2;
    case ErrorCode::kGripperTooSmall:
    case ErrorCode::kNoGrasp: return 1;
    case ErrorCode::kIoError: return 4;
    case ErrorCode::kInternal: return 70;
    default: return 3;
  }
}

std::string Error::ToString() const { return std::string(ErrorCodeName(code)) + ": " + message; }

}  // namespace graspcheck
