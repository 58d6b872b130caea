#include "planner/scene_io.h"
#include "planner/json_util.h"

#include <algorithm>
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

std::string Resolve(const std::string& p, const std::string& base_dir) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// Largest |coordinate| and size a scene may give, m (the mesh loader's limits).
const NumberRange kCoordinate = NumberRange::Closed(-kMaxMeshCoordinate, kMaxMeshCoordinate);
const NumberRange kSize = NumberRange::Positive(kMaxMeshExtent);

}  // namespace

// Strict pose: only position, quaternion_wxyz and rpy.
Expected<Eigen::Isometry3d> PoseFromJson(const json& pose, const std::string& file, const std::string& pointer) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  JsonFields f(pose, file, pointer);
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  f.Vector3("position", &p, kCoordinate).Vector3("rpy", &rpy, NumberRange::Closed(-1e3, 1e3)).Known("quaternion_wxyz");
  if (f.Has("quaternion_wxyz") && f.Has("rpy")) f.Fail("rpy", "give quaternion_wxyz or rpy, not both");
  if (Status st = f.Finish(); !st.ok()) return st.error();
  X.translation() = p;
  if (f.Has("quaternion_wxyz")) {
    const json& q = pose["quaternion_wxyz"];
    const std::string where = JsonPointerChild(pointer, "quaternion_wxyz");
    if (!q.is_array() || q.size() != 4 || !std::all_of(q.begin(), q.end(), [](const json& v) { return v.is_number(); }))
      return SchemaError(file, where, "must be [w, x, y, z], 4 numbers, got " + q.dump());
    Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    if (!std::isfinite(quat.norm()) || quat.norm() < 1e-9) return SchemaError(file, where, "has zero length");
    X.linear() = quat.normalized().toRotationMatrix();
  } else if (f.Has("rpy")) {
    X.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX())).toRotationMatrix();
  }
  return X;
}

Expected<Eigen::Isometry3d> ParsePose(const json& j, const std::string& where) {
  if (j.is_null()) return Eigen::Isometry3d(Eigen::Isometry3d::Identity());
  return PoseFromJson(j, "", where);
}

json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return json{{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
              {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

namespace {

Expected<Eigen::Isometry3d> ReadPose(const json& parent, const std::string& key, const std::string& file,
                                     const std::string& parent_pointer) {
  if (!parent.contains(key) || parent[key].is_null()) return Eigen::Isometry3d(Eigen::Isometry3d::Identity());
  return PoseFromJson(parent[key], file, JsonPointerChild(parent_pointer, key));
}

// "units" and "scale" of an object or obstacle mesh, as one factor to metres.
double ScaleOf(JsonFields* f) {
  std::string units = "m";
  double factor = 1.0;
  f->Enum("units", &units, {"mm", "cm", "m"}).Setting(settings::kScale, &factor);
  return *UnitScale(units) * factor;
}

}  // namespace

Expected<Scene> ParseScene(const json& j, const std::string& base_dir, const std::string& file) {
  Scene scene;
  JsonFields root(j, file, "");
  std::string comment;
  root.String("name", &scene.name, true).String("comment", &comment, true).Require("object").Known("table");
  root.Known("obstacles").String("gripper", &scene.gripper).Known("arm").Known("planning");
  if (Status st = root.status(); !st.ok()) return st.error();
  if (!j.contains("object")) return root.Finish().error();

  JsonFields o(j["object"], file, "/object");
  std::string mesh;
  o.Require("mesh").String("mesh", &mesh).Known("pose");
  scene.object_scale = ScaleOf(&o);
  if (Status st = o.Finish(); !st.ok()) return st.error();
  scene.object_path = Resolve(mesh, base_dir);
  auto X_WO = ReadPose(j["object"], "pose", file, "/object");
  if (!X_WO) return X_WO.error();
  scene.X_WO = *X_WO;
  if (scene.name.empty()) scene.name = fs::path(scene.object_path).stem().string();

  if (j.contains("table") && !j["table"].is_null()) {
    JsonFields t(j["table"], file, "/table");
    t.Number("height", &scene.table_height, kCoordinate, "m");
    if (Status st = t.Finish(); !st.ok()) return st.error();
    scene.has_table = true;
  }

  if (j.contains("obstacles")) {
    const json& list = j["obstacles"];
    if (!list.is_array()) return SchemaError(file, "/obstacles", "must be an array of obstacles");
    for (size_t index = 0; index < list.size(); ++index) {
      const json& ob = list[index];
      const std::string pointer = JsonPointerChild("/obstacles", index);
      JsonFields f(ob, file, pointer);
      Obstacle obstacle;
      obstacle.name = "obstacles[" + std::to_string(index) + "]";
      std::string type, mesh_path, comment_text;
      f.Require("type").Enum("type", &type, {"box", "cylinder", "mesh"}).String("name", &obstacle.name).Known("pose");
      f.String("comment", &comment_text, true);
      if (type == "box") {
        f.Require("size").Vector3("size", &obstacle.box_size, kSize);
      } else if (type == "cylinder") {
        f.Require("radius").Number("radius", &obstacle.radius, kSize, "m");
        f.Require("length").Number("length", &obstacle.length, kSize, "m");
      } else if (type == "mesh") {
        f.Require("mesh").String("mesh", &mesh_path);
      }
      const double scale = type == "mesh" ? ScaleOf(&f) : 1.0;
      if (Status st = f.Finish(); !st.ok()) return st.error();
      auto X = ReadPose(ob, "pose", file, pointer);
      if (!X) return X.error();
      obstacle.X_WB = *X;
      if (type == "box") {
        obstacle.type = Obstacle::Type::kBox;
        obstacle.mesh_B = MakeBoxMesh(obstacle.box_size);
      } else if (type == "cylinder") {
        obstacle.type = Obstacle::Type::kCylinder;
        obstacle.mesh_B = MakeCylinderMesh(obstacle.radius, obstacle.length, kCylinderSegments);
      } else {
        obstacle.type = Obstacle::Type::kMesh;
        obstacle.mesh_path = Resolve(mesh_path, base_dir);
        LoadOptions lo;
        lo.scale = scale;
        auto loaded = LoadMesh(obstacle.mesh_path, lo);
        if (!loaded) return MakeError(loaded.error().code, pointer + ": " + loaded.error().message);
        obstacle.mesh_B = std::move(loaded->mesh);
      }
      scene.obstacles.push_back(std::move(obstacle));
    }
  }

  // A relative profile path is relative to the scene; a bare name is a bundled gripper.
  if (scene.gripper.find('/') != std::string::npos || fs::path(scene.gripper).extension() == ".json")
    scene.gripper = Resolve(scene.gripper, base_dir);

  if (j.contains("arm") && !j["arm"].is_null()) {
    JsonFields a(j["arm"], file, "/arm");
    Arm arm;
    std::string urdf;
    a.Require("urdf").String("urdf", &urdf).Require("base_link").String("base_link", &arm.base_link);
    a.Require("tip_link").String("tip_link", &arm.tip_link).Known("base_pose").Known("tip_to_palm");
    if (Status st = a.Finish(); !st.ok()) return st.error();
    arm.urdf_path = Resolve(urdf, base_dir);
    auto Xb = ReadPose(j["arm"], "base_pose", file, "/arm");
    if (!Xb) return Xb.error();
    arm.X_WBase = *Xb;
    auto Xt = ReadPose(j["arm"], "tip_to_palm", file, "/arm");
    if (!Xt) return Xt.error();
    arm.X_TipG = *Xt;
    scene.arm = arm;
  }
  if (Status st = root.Finish(); !st.ok()) return st.error();
  return scene;
}

Expected<Scene> LoadScene(const std::string& path) {
  auto j = ReadJsonFile(path, ErrorCode::kInvalidScene);
  if (!j) return j.error();
  return ParseScene(*j, fs::path(path).parent_path().string(), path);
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
  auto j = ReadJsonFile(path);
  return j.ok() && j->is_object() && j->contains("object");
}

}  // namespace graspcheck
