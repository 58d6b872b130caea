// MultiGripperGrasp JSON (IRVLUTD/isaac_sim_grasping, docs/grasp_data_format.md): one object-gripper
// pair per file, {"gripper", "object_ID", "pose": [[x, y, z, qw, qx, qy, qz], ...] (the gripper's
// pose in the object frame; Isaac Sim's w-first quaternions), "dofs", and after simulation
// "result" (1 passed, 0 failed) and "result_time" (s, the fall time)}. The frame is "palm": the
// file's gripper base is taken to be the palm (not checked against that dataset's models).
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "planner/json_util.h"
#include "planner/file_io.h"
#include "validation/dataset_grasps.h"
#include "validation/dataset_internal.h"

namespace graspcheck {

using dataset_internal::Bad;

Expected<DatasetGrasps> ReadMultiGripperGrasps(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  auto parsed = ParseJsonText(*text, path);
  if (!parsed) return parsed.error();
  const nlohmann::json& j = *parsed;
  if (!j.is_object() || !j.contains("pose") || !j["pose"].is_array())
    return Bad(path + ": a MultiGripperGrasp file is an object with a \"pose\" list");
  DatasetGrasps d;
  d.frame = "palm";
  if (j.contains("gripper") && j["gripper"].is_string()) d.gripper = j["gripper"].get<std::string>();
  if (j.contains("object_ID") && j["object_ID"].is_string()) d.object.name = j["object_ID"].get<std::string>();
  const nlohmann::json& poses = j["pose"];
  auto numbers = [&](const char* key) -> Expected<std::vector<double>> {
    std::vector<double> v;
    if (!j.contains(key)) return v;
    if (!j[key].is_array() || j[key].size() != poses.size())
      return Bad(path + ": \"" + key + "\" must be a list with one entry per pose");
    for (const auto& x : j[key]) {
      if (x.is_boolean()) v.push_back(x.get<bool>() ? 1.0 : 0.0);
      else if (x.is_number()) v.push_back(x.get<double>());
      else if (x.is_null()) v.push_back(std::nan(""));
      else return Bad(path + ": \"" + key + "\" holds a non-number");
    }
    return v;
  };
  auto result = numbers("result");
  if (!result) return result.error();
  auto fall = numbers("result_time");
  if (!fall) return fall.error();
  if (!result->empty()) {
    d.label_name = "result";
    d.label = *result;
  }
  if (!fall->empty()) {
    d.graded_name = "result_time";
    d.graded = *fall;
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    const std::string where = path + ": pose[" + std::to_string(k) + "]";
    const auto& p = poses[k];
    if (!p.is_array() || p.size() != 7) return Bad(where + " must be [x, y, z, qw, qx, qy, qz]");
    double v[7];
    for (int i = 0; i < 7; ++i) {
      if (!p[i].is_number()) return Bad(where + " holds a non-number");
      v[i] = p[i].get<double>();
    }
    auto X = dataset_internal::PoseFromQuaternion(v, v + 3, where);
    if (!X) return X.error();
    d.X_OA.push_back(*X);
    d.width.push_back(std::nan(""));
  }
  return d;
}

}  // namespace graspcheck
