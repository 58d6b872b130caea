#include "validation/suite.h"
#include "validation/bundled_objects.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "planner/file_io.h"
#include "planner/json_util.h"
#include "sim/sim_params.h"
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

// Reads one object entry: a path, or {"name", "mesh"|"file"|"path"|"scene", "scale", "units",
// "root", "file_hash"} (file_hash is what ToJson records; it is recomputed).
Expected<SuiteObject> ObjectFromJson(const nlohmann::json& e, std::string base_dir, const std::string& asset_dir,
                                     const std::string& file, const std::string& pointer) {
  SuiteObject o;
  if (e.is_string()) {
    if (e.get<std::string>().empty()) return SchemaError(file, pointer, "must be a non-empty path");
    o.mesh_path = Resolve(base_dir, e.get<std::string>());
    o.name = fs::path(o.mesh_path).stem().string();
    return o;
  }
  if (!e.is_object()) return SchemaError(file, pointer, "must be a mesh path or an object {\"mesh\" or \"scene\", ...}");
  JsonFields f(e, file, pointer);
  std::string root, mesh, scene, units = "m", hash;
  f.Enum("root", &root, {"assets", "suite", ""});
  int paths = 0;
  for (const char* key : {"mesh", "file", "path"}) {
    if (f.Has(key)) ++paths;
    f.String(key, &mesh);
  }
  f.String("scene", &scene).String("name", &o.name).String("file_hash", &hash, true);
  f.Setting(settings::kScale, &o.scale).Enum("units", &units, {"mm", "cm", "m"});
  if (paths + (f.Has("scene") ? 1 : 0) != 1) f.Fail("mesh", "give exactly one of \"mesh\" (or \"file\", \"path\") and \"scene\"");
  if (f.Has("scale") && f.Has("units")) f.Fail("units", "give units or scale, not both");
  if (Status st = f.Finish(); !st.ok()) return st.error();
  if (root == "assets") base_dir = asset_dir;
  if (!mesh.empty()) o.mesh_path = Resolve(base_dir, mesh);
  if (!scene.empty()) o.scene_path = Resolve(base_dir, scene);
  if (o.name.empty()) o.name = fs::path(o.mesh_path.empty() ? o.scene_path : o.mesh_path).stem().string();
  if (f.Has("units")) o.scale = units == "mm" ? 0.001 : units == "cm" ? 0.01 : 1.0;
  return o;
}

// The suite's "planner" block: the keys the pipeline reads, each in its range.
Status CheckPlannerBlock(const nlohmann::json& j, const std::string& file) {
  JsonFields f(j, file, "/planner");
  double mu = 0, lambda_rel = 0;
  int edges = 0, max_parts = 0;
  std::string order;
  f.Setting(settings::kMu, &mu).Setting(settings::kEdges, &edges);
  f.Enum("order", &order, {"volume", "com", "tree"});
  f.Setting(settings::kLambdaRel, &lambda_rel).Setting(settings::kMaxParts, &max_parts);
  return f.Finish();
}

// The fields of a catalogue entry (objects.json also describes each object) a suite entry has.
nlohmann::json CatalogueEntry(const nlohmann::json& e) {
  if (!e.is_object()) return e;
  nlohmann::json out = nlohmann::json::object();
  for (const char* key : {"name", "file", "mesh", "path", "scene", "scale", "units", "root"})
    if (e.contains(key)) out[key] = e[key];
  return out;
}

Expected<std::vector<SuiteObject>> BundledObjects(const std::string& asset_dir) {
  const fs::path dir = fs::path(asset_dir) / "objects";
  std::vector<SuiteObject> objects;
  const fs::path index = dir / "objects.json";
  std::error_code ec;
  if (fs::exists(index, ec)) {
    auto parsed = ReadJsonFile(index.string());
    if (!parsed) return parsed.error();
    const nlohmann::json& j = *parsed;
    const nlohmann::json list = j.is_object() && j.contains("objects") ? j["objects"] : j;
    if (list.is_array()) {
      for (const auto& e : list) {
        auto o = ObjectFromJson(CatalogueEntry(e), dir.string(), asset_dir, index.string(), "/objects/" + std::to_string(objects.size()));
        if (!o) return o.error();
        objects.push_back(*o);
      }
    } else if (list.is_object()) {  // {"name": {...}} form
      for (const auto& [name, e] : list.items()) {
        auto o = ObjectFromJson(CatalogueEntry(e), dir.string(), asset_dir, index.string(), JsonPointerChild("/objects", name));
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

Expected<Suite> SuiteFromJson(const nlohmann::json& j, const std::string& base_dir, const std::string& asset_dir,
                              const std::string& file) {
  if (!j.is_object()) return SchemaError(file, "", "a suite must be a JSON object");
  Suite s;
  JsonFields f(j, file, "");
  std::string description, source, source_root;
  f.String("name", &s.name).String("description", &description, true);
  f.String("source", &source, true).String("source_root", &source_root, true);
  f.StringList("grippers", &s.grippers);
  f.Setting(settings::kGraspsPerObject, &s.grasps_per_object).Setting(settings::kCandidates, &s.candidates);
  f.Enum("strategy", &s.strategy, {"exhaustive", "first-feasible"});
  f.StringList("protocols", &s.protocols).StringList("presets", &s.presets);
  f.Setting(settings::kSeed, &s.seed).Bool("snapshots", &s.snapshots).Bool("figures", &s.figures);
  f.Setting(settings::kImageWidth, &s.image_width).Setting(settings::kImageHeight, &s.image_height);
  f.Setting(settings::kBootstrapSamples, &s.bootstrap_samples).Setting(settings::kReliabilityBins, &s.reliability_bins);
  f.Setting(settings::kPerturb, &s.perturb.samples)
      .Setting(settings::kPerturbSigmaTranslation, &s.perturb.sigma_translation)
      .Setting(settings::kPerturbSigmaRotation, &s.perturb.sigma_rotation)
      .Setting(settings::kPerturbSigmaFriction, &s.perturb.sigma_friction)
      .Setting(settings::kPerturbSigmaMass, &s.perturb.sigma_mass)
      .Setting(settings::kPerturbSigmaCom, &s.perturb.sigma_com);
  f.Known("objects").Known("planner").Known("sim");
  if (Status st = f.Finish(); !st.ok()) return st.error();
  for (size_t i = 0; i < s.protocols.size(); ++i)  // the registry's names (sim/protocol_registry.h)
    if (Status st = CheckProtocols({s.protocols[i]}); !st.ok())
      return SchemaError(file, JsonPointerChild("/protocols", i), st.error().message);
  for (auto& p : s.presets)  // a preset file (not a bundled name) resolves against the suite
    if (p.find('/') != std::string::npos || (p.size() > 5 && p.substr(p.size() - 5) == ".json")) p = Resolve(base_dir, p);
  if (!s.presets.empty())
    if (auto r = ResolvePresets(s.presets, asset_dir); !r) return MakeError(r.error().code, file + ": /presets: " + r.error().message);
  if (j.contains("planner")) {
    if (Status st = CheckPlannerBlock(j["planner"], file); !st.ok()) return st.error();
    s.planner = j["planner"];
  }
  if (j.contains("sim")) {
    SimParams scratch;
    if (Status st = ApplySimOverrides(j["sim"], file, "/sim", &scratch); !st.ok()) return st.error();
    s.sim = j["sim"];
  }
  const nlohmann::json objects = j.value("objects", nlohmann::json("bundled"));
  if (objects.is_string() && objects.get<std::string>() == "bundled") {
    auto b = BundledObjects(asset_dir);
    if (!b) return b.error();
    s.objects = *b;
  } else if (objects.is_array()) {
    for (size_t i = 0; i < objects.size(); ++i) {
      const nlohmann::json& e = objects[i];
      if (e.is_string() && e.get<std::string>() == "bundled") {
        auto b = BundledObjects(asset_dir);
        if (!b) return b.error();
        s.objects.insert(s.objects.end(), b->begin(), b->end());
        continue;
      }
      auto o = ObjectFromJson(e, base_dir, asset_dir, file, JsonPointerChild("/objects", i));
      if (!o) return o.error();
      s.objects.push_back(*o);
    }
  } else {
    return SchemaError(file, "/objects", "must be \"bundled\" or a list of objects");
  }
  for (auto& g : s.grippers)  // a profile path (not a bundled name) resolves against the suite
    if (g.find('/') != std::string::npos || (g.size() > 5 && g.substr(g.size() - 5) == ".json")) g = Resolve(base_dir, g);
  if (s.objects.empty()) return SchemaError(file, "/objects", "the suite lists no objects");
  s.asset_dir = asset_dir;
  for (auto& o : s.objects) o.file_hash = HashFileHex(o.mesh_path.empty() ? o.scene_path : o.mesh_path);
  std::set<std::string> names;
  for (const auto& o : s.objects)
    if (!names.insert(o.name).second) return SchemaError(file, "/objects", "duplicate object name '" + o.name + "'");
  return s;
}

Expected<Suite> LoadSuite(const std::string& path, const std::string& asset_dir) {
  auto j = ReadJsonFile(path);
  if (!j) return j.error();
  auto s = SuiteFromJson(*j, fs::path(path).parent_path().string(), asset_dir, path);
  if (!s) return s.error();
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
  if (s.perturb.samples > 0) {  // absent: suites without soft labels record as before
    j["perturb"] = s.perturb.samples;
    j["perturb_sigma_translation"] = s.perturb.sigma_translation;
    j["perturb_sigma_rotation"] = s.perturb.sigma_rotation;
    j["perturb_sigma_friction"] = s.perturb.sigma_friction;
    j["perturb_sigma_mass"] = s.perturb.sigma_mass;
    j["perturb_sigma_com"] = s.perturb.sigma_com;
  }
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
