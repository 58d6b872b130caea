#include "planner/scene_io.h"
#include "planner/json_util.h"

#include <cmath>
#include <filesystem>

#include "planner/file_io.h"
#include "planner/mesh_io.h"
#include "planner/primitives.h"

namespace graspcheck {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

// Cylinder obstacles are tessellated finely enough that the chord error (r (1 - cos(pi/n)))
// stays under 0.5 mm for a 10 cm radius.
constexpr int kCylinderSegments = 48;

Error SceneError(const std::string& msg) { return MakeError(ErrorCode::kInvalidScene, msg); }

Expected<Eigen::Vector3d> ReadVec3(const json& j, const std::string& where) {
  return ReadJsonVector3(j, where, ErrorCode::kInvalidScene);
}

Expected<double> ReadPositive(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) return SceneError(where + "." + key + " must be a number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v) || v <= 0) return SceneError(where + "." + key + " must be positive");
  return v;
}

std::string Resolve(const std::string& p, const std::string& base_dir) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

Expected<double> ReadScale(const json& j, const std::string& where) {
  double scale = 1.0;
  if (j.contains("units")) {
    if (!j["units"].is_string()) return SceneError(where + ".units must be \"mm\", \"cm\" or \"m\"");
    auto s = UnitScale(j["units"].get<std::string>());
    if (!s) return SceneError(where + ".units: " + s.error().message);
    scale = *s;
  }
  if (j.contains("scale")) {
    if (!j["scale"].is_number()) return SceneError(where + ".scale must be a number");
    const double f = j["scale"].get<double>();
    if (!std::isfinite(f) || f <= 0) return SceneError(where + ".scale must be positive");
    scale *= f;
  }
  return scale;
}

}  // namespace

Expected<Eigen::Isometry3d> ParsePose(const json& j, const std::string& where) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.is_null()) return X;
  if (!j.is_object()) return SceneError(where + " must be an object with position and quaternion_wxyz or rpy");
  if (j.contains("position")) {
    auto p = ReadVec3(j["position"], where + ".position");
    if (!p) return p.error();
    X.translation() = *p;
  }
  if (j.contains("quaternion_wxyz") && j.contains("rpy")) return SceneError(where + " gives both quaternion_wxyz and rpy");
  if (j.contains("quaternion_wxyz")) {
    const json& q = j["quaternion_wxyz"];
    if (!q.is_array() || q.size() != 4) return SceneError(where + ".quaternion_wxyz must be [w, x, y, z]");
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!q[k].is_number()) return SceneError(where + ".quaternion_wxyz must be [w, x, y, z]");
      v[k] = q[k].get<double>();
    }
    Eigen::Quaterniond quat(v[0], v[1], v[2], v[3]);
    if (!std::isfinite(quat.norm()) || quat.norm() < 1e-9) return SceneError(where + ".quaternion_wxyz has zero length");
    X.linear() = quat.normalized().toRotationMatrix();
  } else if (j.contains("rpy")) {
    auto r = ReadVec3(j["rpy"], where + ".rpy");
    if (!r) return r.error();
    X.linear() = (Eigen::AngleAxisd((*r)[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd((*r)[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd((*r)[0], Eigen::Vector3d::UnitX())).toRotationMatrix();
  }
  return X;
}

json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return json{{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
              {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

namespace {
Expected<Scene> ParseSceneFields(const json& j, const std::string& base_dir);
}  // namespace

// A field of the wrong type (an obstacle "name" that is an object) is a named error, never an
// escaping json::type_error.
Expected<Scene> ParseScene(const json& j, const std::string& base_dir) {
  try {
    return ParseSceneFields(j, base_dir);
  } catch (const json::exception& e) {
    return SceneError(std::string("a field has the wrong type: ") + e.what());
  }
}

namespace {
Expected<Scene> ParseSceneFields(const json& j, const std::string& base_dir) {
  if (!j.is_object()) return SceneError("scene must be a JSON object");
  Scene scene;
  scene.name = j.value("name", std::string());
  if (!j.contains("object") || !j["object"].is_object()) return SceneError("scene needs an \"object\" with a \"mesh\"");
  const json& o = j["object"];
  if (!o.contains("mesh") || !o["mesh"].is_string()) return SceneError("object.mesh must be a path");
  scene.object_path = Resolve(o["mesh"].get<std::string>(), base_dir);
  auto scale = ReadScale(o, "object");
  if (!scale) return scale.error();
  scene.object_scale = *scale;
  auto X_WO = ParsePose(o.value("pose", json()), "object.pose");
  if (!X_WO) return X_WO.error();
  scene.X_WO = *X_WO;
  if (scene.name.empty()) scene.name = fs::path(scene.object_path).stem().string();

  if (j.contains("table") && !j["table"].is_null()) {
    const json& t = j["table"];
    if (!t.is_object()) return SceneError("table must be an object {\"height\": z}");
    scene.has_table = true;
    if (t.contains("height")) {
      if (!t["height"].is_number()) return SceneError("table.height must be a number");
      scene.table_height = t["height"].get<double>();
      if (!std::isfinite(scene.table_height)) return MakeError(ErrorCode::kNonFiniteValue, "table.height is not finite");
    }
  }

  if (j.contains("obstacles")) {
    if (!j["obstacles"].is_array()) return SceneError("obstacles must be an array");
    int index = 0;
    for (const json& ob : j["obstacles"]) {
      const std::string where = "obstacles[" + std::to_string(index++) + "]";
      if (!ob.is_object() || !ob.contains("type") || !ob["type"].is_string())
        return SceneError(where + " needs a \"type\": box, cylinder or mesh");
      Obstacle obstacle;
      obstacle.name = ob.value("name", where);
      auto X = ParsePose(ob.value("pose", json()), where + ".pose");
      if (!X) return X.error();
      obstacle.X_WB = *X;
      const std::string type = ob["type"].get<std::string>();
      if (type == "box") {
        obstacle.type = Obstacle::Type::kBox;
        if (!ob.contains("size")) return SceneError(where + ".size must be [x, y, z]");
        auto size = ReadVec3(ob["size"], where + ".size");
        if (!size) return size.error();
        if ((size->array() <= 0).any()) return SceneError(where + ".size must be positive");
        obstacle.box_size = *size;
        obstacle.mesh_B = MakeBoxMesh(*size);
      } else if (type == "cylinder") {
        obstacle.type = Obstacle::Type::kCylinder;
        auto r = ReadPositive(ob, "radius", where);
        if (!r) return r.error();
        auto l = ReadPositive(ob, "length", where);
        if (!l) return l.error();
        obstacle.radius = *r;
        obstacle.length = *l;
        obstacle.mesh_B = MakeCylinderMesh(*r, *l, kCylinderSegments);
      } else if (type == "mesh") {
        obstacle.type = Obstacle::Type::kMesh;
        if (!ob.contains("mesh") || !ob["mesh"].is_string()) return SceneError(where + ".mesh must be a path");
        obstacle.mesh_path = Resolve(ob["mesh"].get<std::string>(), base_dir);
        auto s = ReadScale(ob, where);
        if (!s) return s.error();
        LoadOptions lo;
        lo.scale = *s;
        auto loaded = LoadMesh(obstacle.mesh_path, lo);
        if (!loaded) return MakeError(loaded.error().code, where + ": " + loaded.error().message);
        obstacle.mesh_B = std::move(loaded->mesh);
      } else {
        return SceneError(where + ".type \"" + type + "\" is not box, cylinder or mesh");
      }
      scene.obstacles.push_back(std::move(obstacle));
    }
  }

  if (j.contains("gripper")) {
    if (!j["gripper"].is_string()) return SceneError("gripper must be a bundled name or a profile path");
    std::string g = j["gripper"].get<std::string>();
    // A relative profile path is relative to the scene; a bare name is a bundled gripper.
    if (g.find('/') != std::string::npos || fs::path(g).extension() == ".json") g = Resolve(g, base_dir);
    scene.gripper = g;
  }

  if (j.contains("arm") && !j["arm"].is_null()) {
    const json& a = j["arm"];
    if (!a.is_object() || !a.contains("urdf") || !a["urdf"].is_string())
      return SceneError("arm needs \"urdf\", \"base_link\" and \"tip_link\"");
    Arm arm;
    arm.urdf_path = Resolve(a["urdf"].get<std::string>(), base_dir);
    if (!a.contains("base_link") || !a["base_link"].is_string() || !a.contains("tip_link") || !a["tip_link"].is_string())
      return SceneError("arm needs \"base_link\" and \"tip_link\" names");
    arm.base_link = a["base_link"].get<std::string>();
    arm.tip_link = a["tip_link"].get<std::string>();
    auto Xb = ParsePose(a.value("base_pose", json()), "arm.base_pose");
    if (!Xb) return Xb.error();
    arm.X_WBase = *Xb;
    auto Xt = ParsePose(a.value("tip_to_palm", json()), "arm.tip_to_palm");
    if (!Xt) return Xt.error();
    arm.X_TipG = *Xt;
    scene.arm = arm;
  }
  return scene;
}

}  // namespace

Expected<Scene> LoadScene(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  json j;
  try {
    j = json::parse(*text);
  } catch (const std::exception& e) {
    return SceneError(path + ": not valid JSON: " + e.what());
  }
  auto scene = ParseScene(j, fs::path(path).parent_path().string());
  if (!scene) return MakeError(scene.error().code, path + ": " + scene.error().message);
  return scene;
}

Scene SceneFromMesh(const std::string& mesh_path, double scale) {
  Scene scene;
  scene.object_path = mesh_path;
  scene.object_scale = scale;
  scene.name = fs::path(mesh_path).stem().string();
  return scene;
}

bool IsSceneFile(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  auto ends = [&](const std::string& s) { return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0; };
  if (ends(".scene.json")) return true;
  if (!ends(".json")) return false;
  auto text = ReadFile(path);
  if (!text) return false;
  try {
    const json j = json::parse(*text);
    return j.is_object() && j.contains("object");
  } catch (...) {
    return false;
  }
}

}  // namespace graspcheck
