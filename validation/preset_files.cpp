#include "validation/preset_files.h"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace graspcheck {
namespace {

bool IsPath(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".json");
}

}  // namespace

std::vector<std::string> BundledPresetNames(const std::string& asset_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(asset_dir) / "protocols", ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Expected<Preset> ResolvePreset(const std::string& name_or_path, const std::string& asset_dir) {
  if (IsPath(name_or_path)) return LoadPresetFile(name_or_path);
  const std::vector<std::string> bundled = BundledPresetNames(asset_dir);
  if (std::find(bundled.begin(), bundled.end(), name_or_path) == bundled.end()) {
    std::string list;
    for (const auto& b : bundled) list += (list.empty() ? "" : ", ") + b;
    return MakeError(ErrorCode::kInvalidArgument,
                     "unknown preset '" + name_or_path + "' (bundled: " + list + "; or give a preset file path)");
  }
  auto p = LoadPresetFile((fs::path(asset_dir) / "protocols" / (name_or_path + ".json")).string());
  if (p && p->name != name_or_path)
    return MakeError(ErrorCode::kInvalidPreset, "bundled preset file " + name_or_path + ".json names itself '" + p->name + "'");
  return p;
}

Expected<std::vector<Preset>> ResolvePresets(const std::vector<std::string>& names, const std::string& asset_dir) {
  std::vector<Preset> out;
  for (const auto& n : names) {
    auto p = ResolvePreset(n, asset_dir);
    if (!p) return p.error();
    for (const auto& q : out)
      if (q.name == p->name) return MakeError(ErrorCode::kInvalidArgument, "preset '" + p->name + "' is given twice");
    out.push_back(*p);
  }
  return out;
}

std::vector<std::string> SplitPresetList(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace graspcheck
