// Expected failures as values: every fallible public function returns Expected<T>.
// Physical outcomes (a grasp that slips) are data, never errors.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace graspcheck {

enum class ErrorCode {
  kFileNotFound,      // the path does not exist
  kUnreadableFormat,  // the loader cannot parse the file
  kEmptyMesh,         // no triangles after loading and cleaning
  kNonFiniteValue,    // NaN or Inf in coordinates or parameters
  kZeroVolume,        // closed mesh encloses no volume (flat or degenerate)
  kNonManifold,       // the operation needs a 2-manifold and the mesh is not one
  kOpenMesh,          // the operation needs a closed mesh
  kInvalidUrdf,       // urdfdom rejected the URDF; message carries its reason
  kInvalidProfile,    // gripper profile is malformed or names unknown links/joints
  kInvalidArgument,   // caller passed a bad parameter
  kInvalidScene,      // scene file malformed
  kGripperTooSmall,   // object cannot fit between the fingers at full opening
  kNoGrasp,           // planning produced no feasible grasp (not a crash)
  kSimulationFailed,  // Bullet world could not be built
  kRenderFailed,      // OSMesa context, framebuffer or PNG failure
  kIoError,           // cannot write an output file
  kSchemaViolation,   // a JSON input has a wrong type, an out-of-range value, an unknown or duplicate key
  kLimitExceeded,     // an input or a request is beyond a documented resource limit (docs/errors.md)
  kInternal,          // a broken internal invariant reached the API boundary
  kInvalidPreset,     // a protocol preset file is malformed (unknown field, wrong type, out of range)
  kGripForceAboveEffort,  // a profile's grip force is more than a finger joint's effort limit can give
  kUrdfNotProfile,        // a URDF was given where a gripper profile (JSON) was expected
};

// Stable lower-case name, used in JSON output and CLI messages.
const char* ErrorCodeName(ErrorCode code);

// Every code, in declaration order (for the table in docs/errors.md and its test).
const std::vector<ErrorCode>& AllErrorCodes();

// The exit code the graspcheck tool gives for an error of this code (docs/errors.md):
// 2 the request is invalid (a value, a schema, a limit), 3 an input file is unusable,
// 4 an output cannot be written, 70 an internal error.
int ExitCodeFor(ErrorCode code);

struct Error {
  ErrorCode code;
  std::string message;
  // "code: message", the form the CLI prints.
  std::string ToString() const;
};

// Either a value or an Error. Minimal on purpose; std::expected is C++23.
template <typename T>
class Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}            // NOLINT: implicit by design
  Expected(Error error) : data_(std::move(error)) {}        // NOLINT: implicit by design
  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const Error& error() const { return std::get<Error>(data_); }

 private:
  std::variant<T, Error> data_;
};

// For functions that only succeed or fail.
struct Ok {};
using Status = Expected<Ok>;

inline Error MakeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace graspcheck
