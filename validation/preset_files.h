// Finding presets: a bundled name (assets/protocols/NAME.json) or a preset file of one's own.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "sim/preset.h"

namespace graspcheck {

// Names of the bundled presets (assets/protocols/*.json), sorted.
std::vector<std::string> BundledPresetNames(const std::string& asset_dir);

// `name_or_path`: a path when it contains '/' or ends in ".json", else a bundled name.
// Errors: kInvalidArgument for an unknown name (listing the bundled ones), the loader's errors
// (kFileNotFound, kInvalidPreset) otherwise.
Expected<Preset> ResolvePreset(const std::string& name_or_path, const std::string& asset_dir);
Expected<std::vector<Preset>> ResolvePresets(const std::vector<std::string>& names, const std::string& asset_dir);

// "a,b,c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> SplitPresetList(const std::string& list);

}  // namespace graspcheck
