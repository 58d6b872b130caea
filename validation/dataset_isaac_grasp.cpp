// isaac_grasp YAML (Isaac Sim's Grasp Editor; GraspGen / GraspDataGen write the same format):
//   format: isaac_grasp, format_version: 1.0, object_frame / gripper_frame (USD paths),
//   object_file, object_scale (GraspDataGen), grasps: {NAME: {confidence, position: [x, y, z],
//   orientation: {w, xyz: [x, y, z]}, cspace_position: {joint: value}, ...}}.
// The poses are of the gripper_frame in the object_frame; the frame is "palm" (the file's
// gripper_frame is taken to be the gripper's palm link, e.g. /World/panda_hand for franka_hand).
#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "validation/dataset_grasps.h"
#include "validation/dataset_internal.h"

namespace graspcheck {

using dataset_internal::Bad;

Expected<DatasetGrasps> ReadIsaacGraspYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) return MakeError(ErrorCode::kFileNotFound, path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    return Bad(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap() || !root["format"] || root["format"].as<std::string>("") != "isaac_grasp")
    return Bad(path + ": not an isaac_grasp file (needs format: isaac_grasp)");
  DatasetGrasps d;
  d.frame = "palm";
  d.label_name = "confidence";
  try {
    if (root["gripper_frame"]) d.gripper = root["gripper_frame"].as<std::string>();
    if (root["gripper_frame_link"]) d.gripper = root["gripper_frame_link"].as<std::string>();
    if (root["object_file"]) {
      d.object.mesh_path = root["object_file"].as<std::string>();
      d.object.name = std::filesystem::path(d.object.mesh_path).stem().string();
    }
    if (root["object_scale"]) {
      const YAML::Node s = root["object_scale"];
      const double scale = s.IsSequence() ? s[0].as<double>() : s.as<double>();
      if (!(scale > 0) || !std::isfinite(scale)) return Bad(path + ": object_scale must be positive");
      d.object.scale = scale;
    }
    const YAML::Node grasps = root["grasps"];
    if (!grasps || !grasps.IsMap()) return Bad(path + ": grasps must be a mapping of grasp names");
    for (const auto& kv : grasps) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node g = kv.second;
      const std::string where = path + ": grasps." + name;
      if (!g.IsMap() || !g["position"] || !g["orientation"]) return Bad(where + " needs position and orientation");
      const YAML::Node p = g["position"], o = g["orientation"];
      if (!p.IsSequence() || p.size() != 3) return Bad(where + ".position must be [x, y, z]");
      if (!o.IsMap() || !o["w"] || !o["xyz"] || !o["xyz"].IsSequence() || o["xyz"].size() != 3)
        return Bad(where + ".orientation must be {w: .., xyz: [x, y, z]}");
      const double pos[3] = {p[0].as<double>(), p[1].as<double>(), p[2].as<double>()};
      const double q[4] = {o["w"].as<double>(), o["xyz"][0].as<double>(), o["xyz"][1].as<double>(), o["xyz"][2].as<double>()};
      auto X = dataset_internal::PoseFromQuaternion(pos, q, where);
      if (!X) return X.error();
      d.X_OA.push_back(*X);
      d.names.push_back(name);
      d.label.push_back(g["confidence"] ? g["confidence"].as<double>() : std::nan(""));
      d.width.push_back(std::nan(""));
    }
  } catch (const std::exception& e) {
    return Bad(path + ": " + e.what());
  }
  return d;
}

}  // namespace graspcheck
