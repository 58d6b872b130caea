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
    case ErrorCode::kInternal: return "internal";
    case ErrorCode::kInvalidPreset: return "invalid_preset";
  }
  return "unknown";
}

std::string Error::ToString() const { return std::string(ErrorCodeName(code)) + ": " + message; }

}  // namespace graspcheck
