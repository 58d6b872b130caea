// grasps.json: the planner's output and the simulator's input (format: docs/grasps_format.md).
// Also a reader for other planners' grasps (JSON list or CSV of palm poses in the object frame
// plus openings), so that `graspcheck validate` can check any planner.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/plan.h"

namespace graspcheck {

constexpr int kGraspsFormatVersion = 1;

// The object a grasps.json (and every trial record) is about, so that the next command loads
// the same object at the same scale without being told, and refuses another. The physical
// fields are optional: datasets and object URDFs may give them (issue 16); absent, the
// simulator uses its material settings and the mesh's own uniform-density mass properties.
struct ObjectDescription {
  std::string name;
  std::string mesh_path;                    // as planned (relative paths: to the working folder)
  std::string mesh_hash;                    // HashMesh of the mesh as loaded at `scale` (metres)
  double scale = 1.0;                       // loader scale, file units to metres (includes `units`)
  std::string units = "m";                  // the units given to the planner (m, cm, mm)
  std::optional<double> mass;               // kg
  std::optional<double> density;            // kg/m^3
  std::optional<double> friction;           // pad-object Coulomb mu
  std::optional<Eigen::Vector3d> p_OScm_O;  // m, a given centre of mass in O
};

// {"name", "path", "mesh_hash", "scale", "units", "mass", "density", "friction",
//  "given_center_of_mass"}; absent optionals are null.
nlohmann::json ObjectDescriptionToJson(const ObjectDescription& d);
// Errors: kUnreadableFormat (a field of the wrong type, a scale that is not positive).
Expected<ObjectDescription> ObjectDescriptionFromJson(const nlohmann::json& j);

// The object of a planning problem: name, mesh path, hash and scale; units named from the scale
// (m, cm, mm; "m" with the scale for any other).
ObjectDescription DescribeObject(const PlanningProblem& problem);

// The mesh loaded now (its HashMesh at d.scale) against the description: a different hash means
// another file or another scale than the grasps were planned on.
// Errors: kUnreadableFormat, message "object_mismatch: ...".
Status CheckObjectHash(const ObjectDescription& d, const std::string& loaded_hash, const std::string& loaded_from);

// What a grasps.json holds besides the candidates.
struct GraspFileInfo {
  ObjectDescription object;
  std::string scene_path;           // "" when planned on a bare mesh
  std::string gripper_name;
  std::string gripper_profile;      // profile path as given (bundled name or path)
  std::vector<std::string> joint_names;  // order of q_open / q_grasp
  uint64_t seed = 0;
  nlohmann::json params;            // PlanResult::params
  FilterCounts counts;
  double seconds = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  std::string version;              // graspcheck version that wrote it
  Eigen::Vector3d p_OScm_O = Eigen::Vector3d::Zero();
  double volume = 0;
  double rho = 0;
};

struct GraspFile {
  GraspFileInfo info;
  std::vector<GraspCandidate> candidates;  // in file order (ranked)
};

// The JSON document (conventions stated in the file itself).
nlohmann::json GraspFileToJson(const GraspFile& file);
nlohmann::json CandidateToJson(const GraspCandidate& c);
Expected<GraspCandidate> CandidateFromJson(const nlohmann::json& j);
// A plan's filter counts as grasps.json writes them (the Python module returns the same keys).
nlohmann::json CountsToJson(const FilterCounts& c);

// Builds the file contents from a plan.
GraspFile MakeGraspFile(const PlanningProblem& problem, const PlanResult& result, const std::string& gripper_arg,
                        const std::string& scene_path);

// Writes atomically. Errors: kIoError.
Status WriteGraspFile(const GraspFile& file, const std::string& path);

// Reads a grasps.json written by WriteGraspFile. Errors: kFileNotFound, kUnreadableFormat.
Expected<GraspFile> ReadGraspFile(const std::string& path);

// Other planners' grasps, in the object frame:
//  - JSON: a list, or {"grasps": [...]}, of {"position":[x,y,z], "quaternion_wxyz":[w,x,y,z],
//    "opening": m (optional)}; "rpy" may replace the quaternion.
//  - CSV: a header naming at least x,y,z,qw,qx,qy,qz (any order; "opening" optional; '#'
//    comment lines skipped), then one grasp per row.
// Candidates come back with X_OG, opening (-1 when not given), ids in file order, and every
// filter kNotEvaluated; q_open/q_grasp are empty (the simulator derives them from the gripper).
// Also accepts a grasps.json from this planner (returns its candidates).
// Errors: kFileNotFound, kUnreadableFormat (with the line or entry at fault).
Expected<std::vector<GraspCandidate>> ReadExternalGrasps(const std::string& path);

}  // namespace graspcheck
