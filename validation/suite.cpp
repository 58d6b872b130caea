#include "validation/suite.h"
#include "validation/bundled_objects.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "planner/file_io.h"
#include "sim/simulate.h"
#include "validation/preset_files.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

std::string Hex64(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool IsMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".dae" || ext == ".gltf" || ext == ".glb" ||
         ext == ".off";
}

std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out;
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// Reads one object entry: {"name", "mesh"|"file"|"path"|"scene", "scale", "root"}.
Expected<SuiteObject> ObjectFromJson(const nlohmann::json& e, std::string base_dir, const std::string& asset_dir) {
  SuiteObject o;
  if (e.is_object() && e.contains("root")) {
    const nlohmann::json root = e["root"];
    if (root == "assets") base_dir = asset_dir;
    else if (root != "suite" && root != "")
      return MakeError(ErrorCode::kInvalidArgument, "suite object \"root\" must be \"assets\" or \"suite\": " + e.dump());
  }
  if (e.is_string()) {
    o.mesh_path = Resolve(base_dir, e.get<std::string>());
    o.name = fs::path(o.mesh_path).stem().string();
    return o;
  }
  if (!e.is_object()) return MakeError(ErrorCode::kInvalidArgument, "suite object entry must be a string or an object");
  for (const char* key : {"mesh", "file", "path"})
    if (e.contains(key) && e[key].is_string()) o.mesh_path = Resolve(base_dir, e[key].get<std::string>());
  if (e.contains("scene") && e["scene"].is_string()) o.scene_path = Resolve(base_dir, e["scene"].get<std::string>());
  if (o.mesh_path.empty() && o.scene_path.empty())
    return MakeError(ErrorCode::kInvalidArgument, "suite object entry needs \"mesh\" or \"scene\": " + e.dump());
  o.name = e.value("name", fs::path(o.mesh_path.empty() ? o.scene_path : o.mesh_path).stem().string());
  if (e.contains("scale")) {
    if (!e["scale"].is_number() || !(e["scale"].get<double>() > 0))
      return MakeError(ErrorCode::kInvalidArgument, "object '" + o.name + "': scale must be a positive number");
    o.scale = e["scale"].get<double>();
  }
  if (e.contains("units")) {
    const std::string u = e.value("units", "m");
    if (u == "mm") o.scale = 0.001;
    else if (u == "cm") o.scale = 0.01;
    else if (u == "m") o.scale = 1.0;
    else return MakeError(ErrorCode::kInvalidArgument, "object '" + o.name + "': units must be mm, cm or m");
  }
  return o;
}

Expected<std::vector<SuiteObject>> BundledObjects(const std::string& asset_dir) {
  const fs::path dir = fs::path(asset_dir) / "objects";
  std::vector<SuiteObject> objects;
  const fs::path index = dir / "objects.json";
  std::error_code ec;
  if (fs::exists(index, ec)) {
    auto text = ReadFile(index.string());
    if (!text) return text.error();
    nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_discarded()) return MakeError(ErrorCode::kUnreadableFormat, index.string() + ": not valid JSON");
    const nlohmann::json list = j.is_object() && j.contains("objects") ? j["objects"] : j;
    if (list.is_array()) {
      for (const auto& e : list) {
        auto o = ObjectFromJson(e, dir.string(), asset_dir);
        if (!o) return o.error();
        objects.push_back(*o);
      }
    } else if (list.is_object()) {  // {"name": {...}} form
      for (const auto& [name, e] : list.items()) {
        auto o = ObjectFromJson(e, dir.string(), asset_dir);
        if (!o) return o.error();
        o->name = name;
        objects.push_back(*o);
      }
    } else {
      return MakeError(ErrorCode::kUnreadableFormat, index.string() + ": expected a list of objects");
    }
  } else if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file() && IsMeshFile(entry.path()))
        objects.push_back({entry.path().stem().string(), entry.path().string(), "", 1.0, ""});
    std::sort(objects.begin(), objects.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  }
  if (objects.empty())
    return MakeError(ErrorCode::kFileNotFound, "no bundled objects in " + dir.string() +
                                                   " (run `graspcheck make-assets` to generate them)");
  return objects;
}

}  // namespace

Expected<std::vector<SuiteObject>> ReadBundledObjects(const std::string& asset_dir) { return BundledObjects(asset_dir); }

uint64_t HashString64(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string HashStringHex(const std::string& text) { return Hex64(HashString64(text)); }

std::string HashFileHex(const std::string& path) {
  auto text = ReadFile(path);
  return text ? HashStringHex(*text) : "";
}

Expected<Shard> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto bad = [&] { return MakeError(ErrorCode::kInvalidArgument, "--shard expects K/N with 0 <= K < N, got '" + text + "'"); };
  if (slash == std::string::npos) return bad();
  try {
    size_t a = 0, b = 0;
    const std::string ks = text.substr(0, slash), ns = text.substr(slash + 1);
    Shard s{std::stoi(ks, &a), std::stoi(ns, &b)};
    if (a != ks.size() || b != ns.size() || s.count < 1 || s.index < 0 || s.index >= s.count) return bad();
    return s;
  } catch (...) {
    return bad();
  }
}

Expected<Suite> DefaultSuite(const std::string& asset_dir) {
  Suite suite;
  auto objects = BundledObjects(asset_dir);
  if (!objects) return objects.error();
  suite.objects = *objects;
  suite.asset_dir = asset_dir;
  for (auto& o : suite.objects) o.file_hash = HashFileHex(o.mesh_path);
  return suite;
}

Expected<Suite> SuiteFromJson(const nlohmann::json& j, const std::string& base_dir, const std::string& asset_dir) {
  if (!j.is_object()) return MakeError(ErrorCode::kUnreadableFormat, "a suite must be a JSON object");
  static const std::set<std::string> kKnown = {
      "name", "objects", "grippers", "grasps_per_object", "candidates", "strategy", "planner", "protocols", "presets",
      "sim", "seed", "snapshots", "figures", "image_width", "image_height", "bootstrap_samples",
      "reliability_bins", "description", "source", "source_root"};
  for (const auto& [k, v] : j.items())
    if (!kKnown.count(k)) return MakeError(ErrorCode::kInvalidArgument, "unknown suite key '" + k + "' (see docs/suite.md)");
  Suite s;
  try {
    s.name = j.value("name", s.name);
    const nlohmann::json objects = j.value("objects", nlohmann::json("bundled"));
    if (objects.is_string() && objects.get<std::string>() == "bundled") {
      auto b = BundledObjects(asset_dir);
      if (!b) return b.error();
      s.objects = *b;
    } else if (objects.is_array()) {
      for (const auto& e : objects) {
        if (e.is_string() && e.get<std::string>() == "bundled") {
          auto b = BundledObjects(asset_dir);
          if (!b) return b.error();
          s.objects.insert(s.objects.end(), b->begin(), b->end());
          continue;
        }
        auto o = ObjectFromJson(e, base_dir, asset_dir);
        if (!o) return o.error();
        s.objects.push_back(*o);
      }
    } else {
      return MakeError(ErrorCode::kInvalidArgument, "suite \"objects\" must be \"bundled\" or a list");
    }
    if (j.contains("grippers")) s.grippers = j["grippers"].get<std::vector<std::string>>();
    for (auto& g : s.grippers)  // a profile path (not a bundled name) resolves against the suite
      if (g.find('/') != std::string::npos || (g.size() > 5 && g.substr(g.size() - 5) == ".json")) g = Resolve(base_dir, g);
    s.grasps_per_object = j.value("grasps_per_object", s.grasps_per_object);
    s.candidates = j.value("candidates", s.candidates);
    s.strategy = j.value("strategy", s.strategy);
    s.planner = j.value("planner", s.planner);
    if (j.contains("protocols")) s.protocols = j["protocols"].get<std::vector<std::string>>();
    s.sim = j.value("sim", s.sim);
    if (j.contains("presets")) {
      s.presets = j["presets"].get<std::vector<std::string>>();
      for (auto& p : s.presets)  // a preset file (not a bundled name) resolves against the suite
        if (p.find('/') != std::string::npos || (p.size() > 5 && p.substr(p.size() - 5) == ".json")) p = Resolve(base_dir, p);
      if (auto r = ResolvePresets(s.presets, asset_dir); !r) return MakeError(r.error().code, "suite presets: " + r.error().message);
    }
    s.seed = j.value("seed", s.seed);
    s.snapshots = j.value("snapshots", s.snapshots);
    s.figures = j.value("figures", s.figures);
    s.image_width = j.value("image_width", s.image_width);
    s.image_height = j.value("image_height", s.image_height);
    s.bootstrap_samples = j.value("bootstrap_samples", s.bootstrap_samples);
    s.reliability_bins = j.value("reliability_bins", s.reliability_bins);
  } catch (const nlohmann::json::exception& e) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("suite has a value of the wrong type: ") + e.what());
  }
  if (auto st = CheckProtocols(s.protocols); !st.ok()) return MakeError(st.error().code, "suite protocols: " + st.error().message);
  if (s.objects.empty()) return MakeError(ErrorCode::kInvalidArgument, "suite lists no objects");
  if (s.grippers.empty()) return MakeError(ErrorCode::kInvalidArgument, "suite lists no grippers");
  if (s.grasps_per_object < 1) return MakeError(ErrorCode::kInvalidArgument, "grasps_per_object must be >= 1");
  if (s.candidates < 1) return MakeError(ErrorCode::kInvalidArgument, "candidates must be >= 1");
  if (s.bootstrap_samples < 0) return MakeError(ErrorCode::kInvalidArgument, "bootstrap_samples must be >= 0");
  if (s.reliability_bins < 1) return MakeError(ErrorCode::kInvalidArgument, "reliability_bins must be >= 1");
  if (s.image_width < 16 || s.image_height < 16 || s.image_width > 4096 || s.image_height > 4096)
    return MakeError(ErrorCode::kInvalidArgument, "image size must be within 16..4096 px");
  s.asset_dir = asset_dir;
  for (auto& o : s.objects) o.file_hash = HashFileHex(o.mesh_path.empty() ? o.scene_path : o.mesh_path);
  std::set<std::string> names;
  for (const auto& o : s.objects)
    if (!names.insert(o.name).second) return MakeError(ErrorCode::kInvalidArgument, "duplicate object name '" + o.name + "'");
  return s;
}

Expected<Suite> LoadSuite(const std::string& path, const std::string& asset_dir) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return MakeError(ErrorCode::kUnreadableFormat, path + ": not valid JSON");
  auto s = SuiteFromJson(j, fs::path(path).parent_path().string(), asset_dir);
  if (!s) return MakeError(s.error().code, path + ": " + s.error().message);
  s->source = path;
  return s;
}

namespace {

// `path` relative to `dir` when inside it ("" otherwise).
std::string RelativeInside(const std::string& path, const std::string& dir) {
  if (dir.empty() || path.empty()) return "";
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) return "";
  const fs::path rel = p.lexically_relative(d);
  if (rel.empty() || *rel.begin() == "..") return "";
  return rel.generic_string();
}

std::string SuiteFolder(const Suite& s) {
  return s.source.empty() ? "" : fs::path(s.source).parent_path().string();
}

}  // namespace

RecordedPath RecordPath(const std::string& path, const Suite& suite) {
  if (auto rel = RelativeInside(path, suite.asset_dir); !rel.empty()) return {rel, "assets"};
  const std::string folder = SuiteFolder(suite);
  if (auto rel = RelativeInside(path, folder.empty() ? "." : folder); !rel.empty() && !folder.empty())
    return {rel, "suite"};
  return {path, ""};
}

std::string RecordedSuiteFolder(const nlohmann::json& j, const std::string& asset_dir) {
  const std::string source = j.value("source", "");
  if (source.empty()) return "";
  const fs::path p = j.value("source_root", "") == "assets" ? fs::path(asset_dir) / source : fs::path(source);
  return p.parent_path().string();
}

nlohmann::json ToJson(const Suite& s) {
  nlohmann::json j;
  j["name"] = s.name;
  // The suite file itself: relative to the assets when bundled.
  if (auto rel = RelativeInside(s.source, s.asset_dir); !rel.empty()) {
    j["source"] = rel;
    j["source_root"] = "assets";
  } else {
    std::error_code ec;
    j["source"] = s.source.empty() ? "" : fs::absolute(s.source, ec).lexically_normal().string();
  }
  j["objects"] = nlohmann::json::array();
  for (const auto& o : s.objects) {
    nlohmann::json e = {{"name", o.name}, {"scale", o.scale}};
    const RecordedPath rp = RecordPath(o.mesh_path.empty() ? o.scene_path : o.mesh_path, s);
    e[o.mesh_path.empty() ? "scene" : "mesh"] = rp.path;
    if (!rp.root.empty()) e["root"] = rp.root;
    e["file_hash"] = o.file_hash;
    j["objects"].push_back(e);
  }
  // Gripper profile paths (not bundled names) as recorded paths relative to the suite.
  j["grippers"] = nlohmann::json::array();
  for (const auto& g : s.grippers) {
    const bool is_path = g.find('/') != std::string::npos;
    const std::string rel = is_path ? RelativeInside(g, SuiteFolder(s)) : "";
    std::error_code ec;
    j["grippers"].push_back(!is_path ? g : !rel.empty() ? rel : fs::absolute(g, ec).lexically_normal().string());
  }
  j["grasps_per_object"] = s.grasps_per_object;
  j["candidates"] = s.candidates;
  j["strategy"] = s.strategy;
  j["planner"] = s.planner;
  j["protocols"] = s.protocols;
  j["sim"] = s.sim;
  if (!s.presets.empty()) j["presets"] = s.presets;  // absent: suites without presets record as before
  j["seed"] = s.seed;
  j["snapshots"] = s.snapshots;
  j["figures"] = s.figures;
  j["image_width"] = s.image_width;
  j["image_height"] = s.image_height;
  j["bootstrap_samples"] = s.bootstrap_samples;
  j["reliability_bins"] = s.reliability_bins;
  return j;
}

std::string GripperStem(const std::string& g) {
  std::string stem = fs::path(g).stem().string();
  constexpr const char* kProfile = ".profile";
  const size_t n = std::char_traits<char>::length(kProfile);
  if (stem.size() > n && stem.compare(stem.size() - n, n, kProfile) == 0) stem.resize(stem.size() - n);
  return stem;
}

std::vector<SuiteUnit> SuiteUnits(const Suite& suite) {
  std::vector<SuiteUnit> units;
  for (const auto& o : suite.objects)
    for (const auto& g : suite.grippers) {
      SuiteUnit u;
      u.index = static_cast<int>(units.size());
      u.object = o;
      u.gripper = g;
      u.key = SafeName(o.name) + "__" + SafeName(GripperStem(g));
      // Seed from the key alone: a unit gives the same trials in any shard or order.
      u.seed = suite.seed ^ HashString64(u.key);
      units.push_back(u);
    }
  return units;
}

std::vector<SuiteUnit> ShardUnits(const std::vector<SuiteUnit>& units, const Shard& shard) {
  std::vector<SuiteUnit> out;
  for (const auto& u : units)
    if (u.index % shard.count == shard.index) out.push_back(u);
  return out;
}

}  // namespace graspcheck
