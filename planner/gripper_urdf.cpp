// LoadGripper: a profile JSON (docs/gripper_profile.md) plus its URDF, parsed by urdfdom.
//
// Fallbacks, each reported in GripperModel::warnings:
// - A link without <inertial> gets mass = fallback_density (profile, default 1000 kg/m^3)
//   times the volume its collision geometry encloses, its COM at that volume's centroid and
//   the inertia of a solid box of that mass filling the geometry's bounding box (about the
//   COM, axes of the link frame). A link with no collision geometry either gets 1 g and the
//   inertia of a 1 cm cube at its origin.
// - A visual mesh that is missing or unreadable is replaced by the link's collision geometry.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/json_util.h"
#include "planner/mesh_io.h"
#include "planner/package_path.h"
#include "planner/primitives.h"
#include "planner/urdf_parse.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kCylinderSegments = 32;      // collision/visual tessellation of URDF cylinders
constexpr int kSphereRings = 12;           // ... and spheres
constexpr int kSphereSegments = 24;
constexpr double kDefaultFallbackDensity = 1000.0;  // kg/m^3, a nominal plastic-like density
constexpr double kEmptyLinkMass = 1e-3;    // kg, links with neither inertial nor geometry
constexpr double kEmptyLinkBox = 0.01;     // m, cube whose inertia such a link gets
constexpr double kUnitTol = 1e-9;          // |axis| must be within this of a non-zero vector
constexpr const char* kMillimetreWarning = "looks like millimetres";  // planner/mesh_io.cpp's units guess

std::string Join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

// ---------------------------------------------------------------------------------------
// URIs: package://NAME/rest, file:///abs, absolute and relative (to `base_dir`) paths.

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// Resolves `uri`; on failure returns "" and fills *why.
std::string ResolveUri(const std::string& uri, const std::string& base_dir,
                       const std::vector<std::string>& package_paths, std::string* why) {
  const std::string kPackage = "package://", kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    if (package.empty()) {
      *why = "malformed package URI '" + uri + "'";
      return "";
    }
    // The path inside the package may not climb out of it ("package://pkg/../../etc/x").
    const fs::path rel = fs::path(inside).lexically_normal();
    if (fs::path(inside).is_absolute() || (!rel.empty() && *rel.begin() == "..")) {
      *why = "package URI '" + uri + "' leaves its package '" + package + "' (a path inside a package may not climb out of it)";
      return "";
    }
    auto folder = FindPackage(package, MakePackageSearchPath(package_paths));
    if (!folder) {
      *why = "cannot resolve '" + uri + "': " + folder.error().message;
      return "";
    }
    const fs::path candidate = fs::path(*folder) / rel;
    if (Exists(candidate)) return candidate.lexically_normal().string();
    *why = "cannot resolve '" + uri + "': package '" + package + "' is " + *folder + ", which holds no '" + inside + "'";
    return "";
  }
  std::string path = uri;
  if (uri.rfind(kFile, 0) == 0) path = uri.substr(kFile.size());
  fs::path p(path);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  p = p.lexically_normal();
  if (!Exists(p)) {
    *why = "file '" + p.string() + "' (from '" + uri + "') does not exist";
    return "";
  }
  return p.string();
}

// ---------------------------------------------------------------------------------------
// Profile JSON.

struct ProfileFile {
  GripperProfile profile;
  std::string urdf_uri;
  double fallback_density = kDefaultFallbackDensity;
  // Independent finger joints closed synchronously, as the gripper's controller does (the
  // WSG-50's two jaws): applied at load by CoupleFingers (docs/gripper_profile.md).
  bool coupled_fingers = false;
  // Effort limits that replace the URDF's <limit effort> of the named joints (N or N m): for a
  // URDF whose effort is not the hardware's (docs/gripper_profile.md).
  std::map<std::string, double> joint_effort;
};

Error ProfileError(const std::string& path, const std::string& what) {
  return MakeError(ErrorCode::kInvalidProfile, "gripper profile '" + path + "': " + what);
}

Expected<Eigen::Vector3d> ReadUnitVector(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_array() || j.size() != 3) return ProfileError(path, "'" + key + "' must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return ProfileError(path, "'" + key + "' must be an array of 3 numbers");
    v[k] = j[k].get<double>();
  }
  if (!v.allFinite()) return MakeError(ErrorCode::kNonFiniteValue, "gripper profile '" + path + "': '" + key + "' is not finite");
  if (v.norm() < kUnitTol) return ProfileError(path, "'" + key + "' is the zero vector");
  return Eigen::Vector3d(v.normalized());
}

Expected<ProfileFile> ParseProfile(const std::string& path) {
  auto text = ReadFile(path);
  if (!text.ok()) {
    return MakeError(text.error().code, "gripper profile '" + path + "' cannot be read: " + text.error().message);
  }
  // A URDF (XML) given where the profile (JSON) belongs: name it, and say how to get a profile.
  {
    const std::string& t = text.value();
    size_t i = t.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a UTF-8 byte order mark
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (i < t.size() && t[i] == '<')
      return MakeError(ErrorCode::kUrdfNotProfile,
                       "'" + path + "' is XML (a URDF?), not a gripper profile: a profile is a JSON file that names its URDF "
                       "(docs/gripper_profile.md); write one with `graspcheck gripper init " + path + "`");
  }
  Expected<json> parsed = ParseJsonText(text.value(), "gripper profile '" + path + "'", ErrorCode::kInvalidProfile);
  if (!parsed.ok()) return parsed.error();
  const json& j = *parsed;
  if (!j.is_object()) return ProfileError(path, "the top level must be a JSON object");
  static const std::set<std::string> kKnown = {
      "name", "urdf", "package_paths", "palm_link", "fingers", "approach_axis", "closing_axis",
      "max_grip_force", "friction", "pregrasp_distance", "max_opening", "fallback_density", "coupled_fingers",
      "joint_effort", "comment"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!kKnown.count(it.key())) return ProfileError(path, "unknown key '" + it.key() + "'");
  }
  ProfileFile out;
  GripperProfile& p = out.profile;
  const fs::path profile_dir = fs::path(path).parent_path();
  auto get_string = [&](const char* key, std::string* value, bool required) -> Status {
    if (!j.contains(key)) {
      if (required) return ProfileError(path, std::string("missing required key '") + key + "'");
      return Ok{};
    }
    if (!j[key].is_string() || j[key].get<std::string>().empty())
      return ProfileError(path, std::string("'") + key + "' must be a non-empty string");
    *value = j[key].get<std::string>();
    return Ok{};
  };
  auto get_number = [&](const char* key, double* value, double min, bool allow_equal_min) -> Status {
    if (!j.contains(key)) return Ok{};
    if (!j[key].is_number()) return ProfileError(path, std::string("'") + key + "' must be a number");
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) return MakeError(ErrorCode::kNonFiniteValue, "gripper profile '" + path + "': '" + key + "' is not finite");
    if (v < min || (!allow_equal_min && v == min))
      return ProfileError(path, std::string("'") + key + "' must be " + (allow_equal_min ? ">= " : "> ") + std::to_string(min));
    *value = v;
    return Ok{};
  };
  std::string stem = fs::path(path).filename().string();
  for (const std::string suffix : {".json", ".profile"}) {
    if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
      stem.resize(stem.size() - suffix.size());
  }
  p.name = stem;
  for (const Status& st : {get_string("name", &p.name, false), get_string("urdf", &out.urdf_uri, true),
                           get_string("palm_link", &p.palm_link, true),
                           get_number("max_grip_force", &p.max_grip_force, 0, false),
                           get_number("friction", &p.friction, 0, true),
                           get_number("pregrasp_distance", &p.pregrasp_distance, 0, true),
                           get_number("max_opening", &p.max_opening, 0, false),
                           get_number("fallback_density", &out.fallback_density, 0, false)}) {
    if (!st.ok()) return st.error();
  }
  if (j.contains("coupled_fingers")) {
    if (!j["coupled_fingers"].is_boolean()) return ProfileError(path, "'coupled_fingers' must be true or false");
    out.coupled_fingers = j["coupled_fingers"].get<bool>();
  }
  if (j.contains("joint_effort")) {
    if (!j["joint_effort"].is_object()) return ProfileError(path, "'joint_effort' must be an object of joint name: effort");
    for (auto it = j["joint_effort"].begin(); it != j["joint_effort"].end(); ++it) {
      if (!it.value().is_number() || !std::isfinite(it.value().get<double>()) || !(it.value().get<double>() > 0))
        return ProfileError(path, "'joint_effort' of '" + it.key() + "' must be a number > 0 (N or N m)");
      out.joint_effort[it.key()] = it.value().get<double>();
    }
  }
  if (j.contains("package_paths")) {
    if (!j["package_paths"].is_array()) return ProfileError(path, "'package_paths' must be an array of strings");
    for (const auto& e : j["package_paths"]) {
      if (!e.is_string()) return ProfileError(path, "'package_paths' must be an array of strings");
      fs::path root(e.get<std::string>());
      if (root.is_relative()) root = profile_dir / root;
      p.package_paths.push_back(root.lexically_normal().string());
    }
  }
  if (j.contains("approach_axis")) {
    auto v = ReadUnitVector(j["approach_axis"], "approach_axis", path);
    if (!v.ok()) return v.error();
    p.approach_G = *v;
  }
  if (j.contains("closing_axis")) {
    auto v = ReadUnitVector(j["closing_axis"], "closing_axis", path);
    if (!v.ok()) return v.error();
    p.closing_G = *v;
  }
  if (!j.contains("fingers") || !j["fingers"].is_array() || j["fingers"].empty())
    return ProfileError(path, "'fingers' must be a non-empty array");
  for (size_t i = 0; i < j["fingers"].size(); ++i) {
    const json& f = j["fingers"][i];
    const std::string where = "fingers[" + std::to_string(i) + "]";
    if (!f.is_object()) return ProfileError(path, where + " must be an object");
    for (auto it = f.begin(); it != f.end(); ++it) {
      if (it.key() != "joint" && it.key() != "close_direction" && it.key() != "pad_links")
        return ProfileError(path, where + ": unknown key '" + it.key() + "'");
    }
    FingerSpec spec;
    if (!f.contains("joint") || !f["joint"].is_string()) return ProfileError(path, where + ".joint must be a string");
    spec.joint = f["joint"].get<std::string>();
    if (!f.contains("close_direction") || !f["close_direction"].is_number() ||
        std::fabs(f["close_direction"].get<double>()) != 1.0)
      return ProfileError(path, where + ".close_direction must be +1 or -1");
    spec.close_sign = f["close_direction"].get<double>();
    if (!f.contains("pad_links") || !f["pad_links"].is_array() || f["pad_links"].empty())
      return ProfileError(path, where + ".pad_links must be a non-empty array of link names");
    for (const auto& l : f["pad_links"]) {
      if (!l.is_string()) return ProfileError(path, where + ".pad_links must hold strings");
      spec.pad_links.push_back(l.get<std::string>());
    }
    p.fingers.push_back(spec);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Geometry.

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

struct MeshCache {
  std::map<std::string, Expected<LoadedMesh>> loaded;
  const Expected<LoadedMesh>& Get(const std::string& path) {
    auto it = loaded.find(path);
    if (it == loaded.end()) it = loaded.emplace(path, LoadMesh(path)).first;
    return it->second;
  }
};

struct GeometryContext {
  std::string urdf_dir;
  const std::vector<std::string>* package_paths;
  MeshCache* cache;
  std::vector<std::string>* warnings;  // the model's warnings
};

// Fills a LinkGeometry from a urdfdom geometry; errors name the link.
Status BuildGeometry(const urdf::Geometry& geometry, const urdf::Pose& origin, const std::string& what,
                     const GeometryContext& ctx, bool collision, LinkGeometry* out) {
  out->X_LGeo = ToIsometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      out->type = LinkGeometry::Type::kBox;
      out->box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      out->mesh_Geo = MakeBoxMesh(out->box_size);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(geometry);
      out->type = LinkGeometry::Type::kCylinder;
      out->radius = cyl.radius;
      out->length = cyl.length;
      out->mesh_Geo = MakeCylinderMesh(cyl.radius, cyl.length, kCylinderSegments);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sph = static_cast<const urdf::Sphere&>(geometry);
      out->type = LinkGeometry::Type::kSphere;
      out->radius = sph.radius;
      out->mesh_Geo = MakeSphereMesh(sph.radius, kSphereRings, kSphereSegments);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      out->type = LinkGeometry::Type::kMesh;
      out->mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      if (!out->mesh_scale.allFinite() || (out->mesh_scale.array() == 0).any())
        return MakeError(ErrorCode::kInvalidUrdf, what + ": mesh scale must be finite and non-zero");
      std::string why;
      out->mesh_path = ResolveUri(m.filename, ctx.urdf_dir, *ctx.package_paths, &why);
      if (out->mesh_path.empty()) return MakeError(ErrorCode::kFileNotFound, what + ": " + why);
      const Expected<LoadedMesh>& loaded = ctx.cache->Get(out->mesh_path);
      if (!loaded.ok()) return MakeError(loaded.error().code, what + ": " + loaded.error().message);
      // Open or repaired collision meshes matter (contacts, fallback volume); visuals do not.
      // The loader's units guess is about the file alone; a URDF that scales the mesh has said
      // what its units are (the Robotiq's millimetre meshes at scale 0.001).
      const bool scaled = (out->mesh_scale.array() != 1.0).any();
      if (collision) {
        for (const std::string& w : loaded->report.warnings) {
          if (scaled && w.rfind(kMillimetreWarning, 0) == 0) continue;
          ctx.warnings->push_back(what + " (" + m.filename + "): " + w);
        }
      }
      if (collision && !loaded->report.closed)
        ctx.warnings->push_back(what + " (" + m.filename + ") is not closed: its volume (fallback inertia) is approximate");
      TriangleMesh mesh = loaded->mesh;
      for (auto& v : mesh.vertices) v = v.cwiseProduct(out->mesh_scale);
      if (out->mesh_scale.prod() < 0) {  // a mirroring scale turns the surface inside out
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
      }
      out->mesh_Geo = std::move(mesh);
      break;
    }
  }
  if (out->mesh_Geo.empty())
    return MakeError(ErrorCode::kInvalidUrdf, what + ": primitive has a non-positive or non-finite dimension");
  return Ok{};
}

// Volume, centroid and bounds of a link's collision geometry in the link frame.
struct GeometryVolume {
  double volume = 0;
  Eigen::Vector3d centroid_L = Eigen::Vector3d::Zero();
  Aabb box_L;
};

GeometryVolume CollisionVolume(const GripperLink& link) {
  GeometryVolume out;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const LinkGeometry& g : link.collisions) {
    const TriangleMesh m = TransformMesh(g.mesh_Geo, g.X_LGeo);
    double v = 0;
    Eigen::Vector3d mom = Eigen::Vector3d::Zero();
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d& b = m.vertices[t[1]];
      const Eigen::Vector3d& c = m.vertices[t[2]];
      const double dv = a.dot(b.cross(c)) / 6.0;
      v += dv;
      mom += dv * (a + b + c) / 4.0;
    }
    // An open or inverted mesh can give a negative or tiny volume; count its magnitude.
    if (v < 0) { v = -v; mom = -mom; }
    out.volume += v;
    moment += mom;
    out.box_L.Extend(ComputeAabb(m));
  }
  out.centroid_L = out.volume > 0 ? Eigen::Vector3d(moment / out.volume) : out.box_L.center();
  return out;
}

Eigen::Matrix3d BoxInertia(double mass, const Eigen::Vector3d& size) {
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  return (mass / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())).asDiagonal();
}

std::string Fmt(const char* fmt, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

// The profile's `coupled_fingers`: the driver of every finger that does not already follow the first
// finger's driver becomes a mimic follower of it, q_k = M q_0 + O, with M and O chosen so that
// the two fingers' open ends coincide and so do their closed ends (the ranges FingerJointRange
// gives, expressed as driver values). The finger joints' own chains then compose through it.
Status CoupleFingers(GripperModel* model, const std::string& path) {
  const std::vector<FingerSpec>& fingers = model->profile.fingers;
  if (fingers.size() < 2) return ProfileError(path, "'coupled_fingers' needs at least two fingers");
  // A finger's open and closed ends as values of its driver.
  auto driver_ends = [&](int f, int* driver, double* open, double* closed) {
    const MimicDriver d = DriverOf(*model, fingers[f].joint_index);
    double lower = 0, upper = 0;
    FingerJointRange(*model, f, &lower, &upper);
    const double open_q = fingers[f].close_sign > 0 ? lower : upper, closed_q = fingers[f].close_sign > 0 ? upper : lower;
    *driver = d.joint;
    *open = (open_q - d.offset) / d.multiplier;
    *closed = (closed_q - d.offset) / d.multiplier;
  };
  int d0 = -1;
  double open0 = 0, closed0 = 0;
  driver_ends(0, &d0, &open0, &closed0);
  constexpr double kMinRange = 1e-9;  // m or rad: a finger that cannot move cannot be coupled
  auto has_range = [&](double open, double closed) {
    return std::isfinite(open) && std::isfinite(closed) && std::fabs(closed - open) > kMinRange;
  };
  if (!has_range(open0, closed0))
    return ProfileError(path, "'coupled_fingers': finger 0 ('" + fingers[0].joint + "') has no range to close over");
  for (size_t f = 1; f < fingers.size(); ++f) {
    int dk = -1;
    double openk = 0, closedk = 0;
    driver_ends(static_cast<int>(f), &dk, &openk, &closedk);
    if (dk == d0) continue;  // already moves with finger 0 (a URDF mimic)
    if (!has_range(openk, closedk))
      return ProfileError(path, "'coupled_fingers': finger " + std::to_string(f) + " ('" + fingers[f].joint +
                                    "') has no range to close over");
    GripperJoint& jk = model->joints[dk];
    jk.mimic_of = d0;
    jk.mimic_multiplier = (closedk - openk) / (closed0 - open0);
    jk.mimic_offset = openk - jk.mimic_multiplier * open0;
  }
  return Ok{};
}

}  // namespace

Expected<GripperModel> LoadGripper(const std::string& name_or_path) {
  if (name_or_path.empty()) return MakeError(ErrorCode::kInvalidArgument, "empty gripper name");
  // A bare name (no folder, no extension) is a bundled gripper.
  std::string profile_path = name_or_path;
  const bool bare = name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos;
  if (bare) {
    profile_path = (fs::path(AssetDirectory()) / "grippers" / (name_or_path + ".profile.json")).string();
    if (!Exists(profile_path)) {
      std::vector<std::string> names;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(fs::path(AssetDirectory()) / "grippers", ec)) {
        const std::string f = e.path().filename().string();
        const std::string suffix = ".profile.json";
        if (f.size() > suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0)
          names.push_back(f.substr(0, f.size() - suffix.size()));
      }
      std::sort(names.begin(), names.end());
      return MakeError(ErrorCode::kFileNotFound, "no bundled gripper named '" + name_or_path + "' (looked for " +
                                                     profile_path + "; bundled: " + Join(names, ", ") + ")");
    }
  } else if (!Exists(profile_path)) {
    return MakeError(ErrorCode::kFileNotFound, "gripper profile '" + profile_path + "' does not exist");
  }

  auto parsed = ParseProfile(profile_path);
  if (!parsed.ok()) return parsed.error();
  GripperModel model;
  model.profile = parsed->profile;
  GripperProfile& profile = model.profile;

  std::string why;
  profile.urdf_path = ResolveUri(parsed->urdf_uri, fs::path(profile_path).parent_path().string(), profile.package_paths, &why);
  if (profile.urdf_path.empty())
    return MakeError(ErrorCode::kFileNotFound, "gripper profile '" + profile_path + "': URDF " + why);
  auto xml = ReadFile(profile.urdf_path);
  if (!xml.ok()) return MakeError(xml.error().code, "URDF '" + profile.urdf_path + "': " + xml.error().message);

  if (Status text_ok = CheckUrdfText(xml.value(), profile.urdf_path); !text_ok.ok()) return text_ok.error();
  const UrdfParseResult parsed_urdf = ParseUrdfCaptured(xml.value());
  const urdf::ModelInterfaceSharedPtr& urdf = parsed_urdf.model;
  for (const std::string& w : parsed_urdf.warnings) model.warnings.push_back("urdfdom: " + w);
  if (!urdf || !urdf->getRoot()) {
    return MakeError(ErrorCode::kInvalidUrdf, "urdfdom rejected '" + profile.urdf_path + "': " + parsed_urdf.Reason());
  }

  // Names in the profile are checked before any mesh is loaded (a typo fails fast).
  std::vector<std::string> urdf_link_names, urdf_joint_names;
  for (const auto& [name, link] : urdf->links_) urdf_link_names.push_back(name);
  for (const auto& [name, joint] : urdf->joints_) urdf_joint_names.push_back(name);
  if (!urdf->getLink(profile.palm_link))
    return ProfileError(profile_path, "palm_link '" + profile.palm_link + "' is not a link of " + profile.urdf_path +
                                          " (links: " + Join(urdf_link_names, ", ") + ")");
  for (const FingerSpec& f : profile.fingers) {
    if (!urdf->getJoint(f.joint))
      return ProfileError(profile_path, "finger joint '" + f.joint + "' is not a joint of " + profile.urdf_path +
                                            " (joints: " + Join(urdf_joint_names, ", ") + ")");
    for (const std::string& pad : f.pad_links) {
      if (!urdf->getLink(pad))
        return ProfileError(profile_path, "pad link '" + pad + "' is not a link of " + profile.urdf_path +
                                              " (links: " + Join(urdf_link_names, ", ") + ")");
    }
  }

  // Links in depth-first order from the root, so every joint's parent precedes its child.
  std::vector<urdf::LinkConstSharedPtr> order;
  std::vector<urdf::JointConstSharedPtr> joint_order;
  // An explicit stack, not recursion: a chain of 100,000 links must not overflow the call stack.
  std::vector<std::pair<urdf::LinkConstSharedPtr, urdf::JointConstSharedPtr>> pending = {{urdf->getRoot(), nullptr}};
  while (!pending.empty()) {
    auto [link, via] = pending.back();
    pending.pop_back();
    if (via) joint_order.push_back(via);
    order.push_back(link);
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      urdf::LinkConstSharedPtr child = urdf->getLink((*it)->child_link_name);
      if (child) pending.emplace_back(child, *it);
    }
  }
  std::map<std::string, int> link_index;
  for (size_t i = 0; i < order.size(); ++i) link_index[order[i]->name] = static_cast<int>(i);
  model.root_link = 0;

  const std::string urdf_dir = fs::path(profile.urdf_path).parent_path().string();
  MeshCache cache;
  GeometryContext ctx{urdf_dir, &profile.package_paths, &cache, &model.warnings};
  for (const auto& ulink : order) {
    GripperLink link;
    link.name = ulink->name;
    for (size_t c = 0; c < ulink->collision_array.size(); ++c) {
      const auto& col = ulink->collision_array[c];
      if (!col || !col->geometry) continue;
      LinkGeometry g;
      const std::string what = "link '" + link.name + "' collision " + std::to_string(c);
      if (auto st = BuildGeometry(*col->geometry, col->origin, what, ctx, true, &g); !st.ok()) return st.error();
      link.collisions.push_back(std::move(g));
    }
    bool visual_fallback = false;
    for (size_t v = 0; v < ulink->visual_array.size(); ++v) {
      const auto& vis = ulink->visual_array[v];
      if (!vis || !vis->geometry) continue;
      LinkGeometry g;
      const std::string what = "link '" + link.name + "' visual " + std::to_string(v);
      if (auto st = BuildGeometry(*vis->geometry, vis->origin, what, ctx, false, &g); !st.ok()) {
        model.warnings.push_back(st.error().message + "; drawing its collision geometry instead");
        visual_fallback = true;
        continue;
      }
      if (vis->material) {
        const auto& c = vis->material->color;
        g.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      link.visuals.push_back(std::move(g));
    }
    if (visual_fallback) {
      for (const LinkGeometry& c : link.collisions) link.visuals.push_back(c);
    }

    if (ulink->inertial) {
      const urdf::Inertial& in = *ulink->inertial;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!std::isfinite(in.mass) || in.mass < 0 || !I_I.allFinite())
        return MakeError(ErrorCode::kInvalidUrdf, "link '" + link.name + "': inertial mass must be finite and >= 0");
      link.mass = in.mass;
      link.p_LLcm_L = X_LI.translation();
      link.I_Lcm_L = X_LI.linear() * I_I * X_LI.linear().transpose();
      link.inertial_from_urdf = true;
    } else {
      const GeometryVolume gv = CollisionVolume(link);
      if (gv.volume > 0) {
        link.mass = parsed->fallback_density * gv.volume;
        link.p_LLcm_L = gv.centroid_L;
        link.I_Lcm_L = BoxInertia(link.mass, gv.box_L.size());
        model.warnings.push_back("link '" + link.name + "' has no <inertial>: fallback mass " +
                                 Fmt("%.4g kg (collision volume %.4g m^3", link.mass, gv.volume) +
                                 Fmt(" at %.4g kg/m^3), inertia of its bounding box", parsed->fallback_density));
      } else {
        link.mass = kEmptyLinkMass;
        link.I_Lcm_L = BoxInertia(kEmptyLinkMass, Eigen::Vector3d::Constant(kEmptyLinkBox));
        model.warnings.push_back("link '" + link.name + "' has neither <inertial> nor collision volume: fallback mass " +
                                 Fmt("%.4g kg, inertia of a %.4g m cube", kEmptyLinkMass, kEmptyLinkBox));
      }
    }
    model.links.push_back(std::move(link));
  }

  for (const auto& ujoint : joint_order) {
    GripperJoint joint;
    joint.name = ujoint->name;
    joint.parent_link = link_index.at(ujoint->parent_link_name);
    joint.child_link = link_index.at(ujoint->child_link_name);
    joint.X_PJ = ToIsometry(ujoint->parent_to_joint_origin_transform);
    const std::string what = "joint '" + joint.name + "'";
    switch (ujoint->type) {
      case urdf::Joint::FIXED: joint.type = GripperJoint::Type::kFixed; break;
      case urdf::Joint::REVOLUTE: joint.type = GripperJoint::Type::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = GripperJoint::Type::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = GripperJoint::Type::kPrismatic; break;
      default:
        return MakeError(ErrorCode::kInvalidUrdf, what + ": floating and planar joints are not supported in a gripper");
    }
    if (joint.type != GripperJoint::Type::kFixed) {
      const Eigen::Vector3d axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
      if (!axis.allFinite() || axis.norm() < kUnitTol) return MakeError(ErrorCode::kInvalidUrdf, what + ": zero or non-finite axis");
      joint.axis_J = axis.normalized();
    }
    if (ujoint->limits) {
      joint.lower = ujoint->limits->lower;
      joint.upper = ujoint->limits->upper;
      joint.effort = ujoint->limits->effort;
      joint.velocity = ujoint->limits->velocity;
    }
    if (joint.type == GripperJoint::Type::kContinuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    } else if (joint.type != GripperJoint::Type::kFixed) {
      if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper) || joint.lower > joint.upper)
        return MakeError(ErrorCode::kInvalidUrdf, what + Fmt(": limits [%g, %g] are not an interval", joint.lower, joint.upper));
    }
    if (!std::isfinite(joint.effort) || joint.effort < 0 || !std::isfinite(joint.velocity) || joint.velocity < 0)
      return MakeError(ErrorCode::kInvalidUrdf, what + ": effort and velocity limits must be finite and >= 0");
    model.joints.push_back(joint);
  }
  for (size_t i = 0; i < joint_order.size(); ++i) {
    const auto& mimic = joint_order[i]->mimic;
    if (!mimic) continue;
    GripperJoint& joint = model.joints[i];
    joint.mimic_of = model.FindJoint(mimic->joint_name);
    if (joint.mimic_of < 0)
      return MakeError(ErrorCode::kInvalidUrdf, "joint '" + joint.name + "' mimics unknown joint '" + mimic->joint_name + "'");
    if (joint.mimic_of == static_cast<int>(i))
      return MakeError(ErrorCode::kInvalidUrdf, "joint '" + joint.name + "' mimics itself");
    joint.mimic_multiplier = mimic->multiplier;
    joint.mimic_offset = mimic->offset;
    if (!std::isfinite(joint.mimic_multiplier) || !std::isfinite(joint.mimic_offset))
      return MakeError(ErrorCode::kInvalidUrdf, "joint '" + joint.name + "': non-finite mimic multiplier or offset");
  }
  for (const auto& [name, effort] : parsed->joint_effort) {
    const int ji = model.FindJoint(name);
    if (ji < 0) return ProfileError(profile_path, "joint_effort names '" + name + "', not a joint of " + profile.urdf_path);
    model.joints[ji].effort = effort;
  }
  for (int i = 0; i < model.num_joints(); ++i) {  // no mimic cycles
    int k = i;
    for (int steps = 0; k >= 0; ++steps) {
      if (steps > model.num_joints())
        return MakeError(ErrorCode::kInvalidUrdf, "joint '" + model.joints[i].name + "' is in a mimic cycle");
      k = model.joints[k].mimic_of;
    }
  }

  // Resolve the profile's names against the model.
  auto link_names = [&]() {
    std::vector<std::string> names;
    for (const auto& l : model.links) names.push_back(l.name);
    return Join(names, ", ");
  };
  model.palm_link = model.FindLink(profile.palm_link);
  if (model.palm_link < 0)
    return ProfileError(profile_path, "palm_link '" + profile.palm_link + "' is not a link of " + profile.urdf_path +
                                          " (links: " + link_names() + ")");
  for (FingerSpec& f : profile.fingers) {
    f.joint_index = model.FindJoint(f.joint);
    if (f.joint_index < 0) {
      std::vector<std::string> names;
      for (const auto& jt : model.joints) names.push_back(jt.name);
      return ProfileError(profile_path, "finger joint '" + f.joint + "' is not a joint of " + profile.urdf_path +
                                            " (joints: " + Join(names, ", ") + ")");
    }
    const GripperJoint& jt = model.joints[f.joint_index];
    if (jt.type != GripperJoint::Type::kPrismatic && jt.type != GripperJoint::Type::kRevolute)
      return ProfileError(profile_path, "finger joint '" + f.joint + "' must be prismatic or revolute");
    for (const std::string& pad : f.pad_links) {
      const int idx = model.FindLink(pad);
      if (idx < 0) return ProfileError(profile_path, "pad link '" + pad + "' is not a link (links: " + link_names() + ")");
      if (model.links[idx].collisions.empty())
        return ProfileError(profile_path, "pad link '" + pad + "' has no collision geometry to touch with");
      f.pad_link_indices.push_back(idx);
    }
  }
  if (parsed->coupled_fingers) {
    if (auto st = CoupleFingers(&model, profile_path); !st.ok()) return st.error();
  }
  // Mimic followers whose target, over the driver's range, leaves their own limits (the
  // Robotiq's inner fingers: limits [0, 0.8757], multiplier -1). The kinematics win: planner
  // and simulator both derive the follower from its driver and ignore its limits.
  for (GripperJoint& jt : model.joints) {
    if (jt.mimic_of < 0 || jt.type == GripperJoint::Type::kFixed || jt.type == GripperJoint::Type::kContinuous) continue;
    const MimicDriver d = DriverOf(model, static_cast<int>(&jt - model.joints.data()));
    const GripperJoint& dj = model.joints[d.joint];
    const double a = d.multiplier * dj.lower + d.offset, b = d.multiplier * dj.upper + d.offset;
    constexpr double kLimitSlack = 1e-9;  // m or rad: rounding of the URDF's decimals
    if (std::min(a, b) < jt.lower - kLimitSlack || std::max(a, b) > jt.upper + kLimitSlack) {
      jt.limits_ignored = true;
      model.warnings.push_back("joint '" + jt.name + "' mimics '" + dj.name + Fmt("' with target range [%g, %g]", std::min(a, b), std::max(a, b)) +
                               Fmt(" outside its limits [%g, %g]: the mimic kinematics are honoured, its limits ignored", jt.lower, jt.upper));
    }
  }
  ResolveFingerChains(&model);
  // The grip force each finger must give, against what its joint's effort limit can give.
  for (int f = 0; f < static_cast<int>(profile.fingers.size()); ++f) {
    std::string joint;
    const double limit = PadForceFromEffort(model, f, &joint);
    constexpr double kRounding = 1e-9;  // relative: the profile's and the URDF's decimals
    if (profile.max_grip_force > limit * (1 + kRounding)) {
      const GripperJoint& jt = model.joints[model.FindJoint(joint)];
      const bool prismatic = jt.type == GripperJoint::Type::kPrismatic;
      return MakeError(ErrorCode::kGripForceAboveEffort,
                       "gripper profile '" + profile_path + Fmt("': max_grip_force %g N is more than finger ", profile.max_grip_force) +
                           std::to_string(f + 1) + "'s joint '" + joint + Fmt("' can give: %.4g N at its pads, from an effort limit of %g", limit, jt.effort) +
                           (prismatic ? " N" : " N m") +
                           (parsed->joint_effort.count(joint) ? " (the profile's joint_effort)" : " (the URDF's <limit effort>)") +
                           "; lower max_grip_force, or give the hardware's limit in the profile's joint_effort "
                           "(docs/gripper_profile.md)");
    }
  }
  if (std::fabs(profile.approach_G.dot(profile.closing_G)) > 1e-6)
    model.warnings.push_back("profile: approach_axis and closing_axis are not perpendicular");
  return model;
}

}  // namespace graspcheck
