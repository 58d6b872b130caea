// Scene files (JSON, documented in docs/scene.md) and scenes made from a bare mesh path.
#pragma once

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/scene.h"

namespace graspcheck {

// Reads a scene file; relative paths in it are resolved against the file's folder. Obstacle
// primitives are tessellated and obstacle meshes loaded. Errors: kFileNotFound,
// kInvalidScene (not JSON), kSchemaViolation (a wrong type, an out-of-range value, an unknown
// or duplicate key: the file, the JSON pointer and what is allowed), kLimitExceeded (nesting),
// and the mesh loader's errors for obstacle meshes.
Expected<Scene> LoadScene(const std::string& path);

// Parses scene JSON strictly (docs/scene.md); `base_dir` resolves relative paths, `file` names
// the source in messages.
Expected<Scene> ParseScene(const nlohmann::json& j, const std::string& base_dir, const std::string& file = "scene");

// A scene holding only the object at the identity pose, no table, no obstacles.
Scene SceneFromMesh(const std::string& mesh_path, double scale = 1.0);

// True when the path names a scene file (ends in .scene.json, or .json holding "object").
bool IsSceneFile(const std::string& path);

// Pose JSON: {"position":[x,y,z], "quaternion_wxyz":[w,x,y,z]} or {"position":..., "rpy":[r,p,y]}
// (URDF convention, R = Rz(y) Ry(p) Rx(r)). Missing fields are identity.
// Strict: any other key is kSchemaViolation. `where` names the pose in messages.
Expected<Eigen::Isometry3d> ParsePose(const nlohmann::json& j, const std::string& where);
// The same for a pose at JSON pointer `pointer` of `file`.
Expected<Eigen::Isometry3d> PoseFromJson(const nlohmann::json& pose, const std::string& file, const std::string& pointer);
nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

}  // namespace graspcheck
