#include "planner/json_util.h"
#include "validation/merge.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "planner/file_io.h"
#include "validation/results_writers.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

Status CopyTree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::is_directory(from, ec)) return Ok{};
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path rel = fs::relative(it->path(), from, ec);
    const fs::path dst = to / rel;
    if (it->is_directory()) {
      fs::create_directories(dst, ec);
    } else if (it->is_regular_file()) {
      fs::create_directories(dst.parent_path(), ec);
      // Copy via a temporary name and rename, like every other output.
      const fs::path tmp = dst.string() + ".tmp-merge";
      fs::copy_file(it->path(), tmp, fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(tmp, dst, ec);
    }
    if (ec) return MakeError(ErrorCode::kIoError, "cannot copy " + it->path().string() + ": " + ec.message());
  }
  if (ec) return MakeError(ErrorCode::kIoError, "cannot read " + from.string() + ": " + ec.message());
  return Ok{};
}

}  // namespace

Expected<RunResults> MergeResultFolders(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                        const MergeOptions& options) {
  if (shard_dirs.empty()) return MakeError(ErrorCode::kInvalidArgument, "merge needs at least one shard folder");
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(out_dir, ec);
  std::string suite_hash;
  nlohmann::json suite_json;
  int count = -1;
  std::set<int> seen;
  std::vector<RunResults> shards;
  for (const auto& dir : shard_dirs) {
    if (fs::weakly_canonical(dir, ec) == out_abs)
      return MakeError(ErrorCode::kInvalidArgument, "the merge output " + out_dir + " is also an input");
    auto text = ReadFile((fs::path(dir) / "run.json").string());
    if (!text) return MakeError(ErrorCode::kFileNotFound, dir + " is not a results folder (no run.json)");
    auto parsed = ParseJsonText(*text, dir + "/run.json");
    if (!parsed) return parsed.error();
    const nlohmann::json& m = *parsed;
    if (!m.is_object()) return MakeError(ErrorCode::kUnreadableFormat, dir + "/run.json: not a run manifest");
    const std::string hash = m.value("suite_hash", "");
    if (suite_hash.empty()) {
      suite_hash = hash;
      suite_json = m.value("suite", nlohmann::json());
    } else if (hash != suite_hash) {
      return MakeError(ErrorCode::kInvalidArgument, dir + " ran a different suite than " + shard_dirs.front());
    }
    const int k = m.value("/shard/index"_json_pointer, 0), nshards = m.value("/shard/count"_json_pointer, 1);
    if (count < 0) count = nshards;
    if (nshards != count)
      return MakeError(ErrorCode::kInvalidArgument, dir + " is shard " + std::to_string(k) + "/" +
                                                        std::to_string(nshards) + ", the others are of " +
                                                        std::to_string(count));
    if (!seen.insert(k).second)
      return MakeError(ErrorCode::kInvalidArgument, "shard " + std::to_string(k) + " given twice (" + dir + ")");
    auto r = LoadResultsFolder(dir);
    if (!r) return r.error();
    shards.push_back(std::move(*r));
  }
  if (!options.allow_missing && static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int k = 0; k < count; ++k)
      if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    return MakeError(ErrorCode::kInvalidArgument, "shards missing: " + missing + " of " + std::to_string(count));
  }

  RunResults merged;
  merged.suite = shards.front().suite;
  merged.shard = Shard{0, 1};
  std::set<std::string> keys;
  for (auto& s : shards) {
    for (auto& u : s.units) {
      if (!keys.insert(u.key).second)
        return MakeError(ErrorCode::kInvalidArgument, "unit " + u.key + " appears in more than one shard");
      merged.units.push_back(u);
    }
    for (auto& t : s.trials) merged.trials.push_back(std::move(t));
    merged.timing.wall_seconds = std::max(merged.timing.wall_seconds, s.timing.wall_seconds);
    merged.timing.plan_seconds += s.timing.plan_seconds;
    merged.timing.sim_seconds += s.timing.sim_seconds;
    merged.timing.render_seconds += s.timing.render_seconds;
    merged.timing.report_seconds += s.timing.report_seconds;
    merged.timing.jobs = std::max(merged.timing.jobs, s.timing.jobs);
    merged.timing.calibration_gate_seconds += s.timing.calibration_gate_seconds;
    // The shards' calibration gates ran the same checks in the same world (the same figures): the
    // merged run keeps the first one's, its labels released only when every shard's were.
    if (!s.calibration_gate.empty()) {
      const bool released = s.calibration_gate.value("labels_released", true) &&
                            merged.calibration_gate.value("labels_released", true);
      if (merged.calibration_gate.empty()) merged.calibration_gate = s.calibration_gate;
      merged.calibration_gate["labels_released"] = released;
    }
  }
  // Trials of units that never finished are dropped: the shard was not complete.
  merged.trials.erase(std::remove_if(merged.trials.begin(), merged.trials.end(),
                                     [&](const TrialRecord& t) {
                                       for (const auto& u : merged.units)
                                         if (u.object == t.object && u.gripper == fs::path(t.gripper).stem().string())
                                           return false;
                                       return true;
                                     }),
                      merged.trials.end());
  NormalizeResults(&merged);

  auto folder = RunFolder::Open(out_dir);
  if (!folder) return folder.error();
  if (auto s = MakeDirectories((fs::path(out_dir) / "units").string()); !s) return s.error();
  for (size_t i = 0; i < shards.size(); ++i)
    for (const auto& u : shards[i].units)
      if (auto s = CopyTree(fs::path(shard_dirs[i]) / "units" / u.key, fs::path(out_dir) / "units" / u.key); !s)
        return s.error();
  nlohmann::json manifest = RunManifest(merged.suite, merged.shard);
  manifest["suite"] = suite_json;  // verbatim, so the merged folder's hash equals the shards'
  manifest["suite_hash"] = suite_hash;
  manifest["merged_from"] = shard_dirs;
  if (auto s = WriteFileAtomic((fs::path(out_dir) / "run.json").string(), manifest.dump(2) + "\n"); !s) return s.error();
  for (const auto& u : merged.units)
    if (auto s = WriteFileAtomic((fs::path(out_dir) / "units" / (u.key + ".json")).string(), ToJson(u).dump(2) + "\n");
        !s)
      return s.error();
  if (auto s = WriteTrials((fs::path(out_dir) / "trials.jsonl").string(), merged.trials); !s) return s.error();
  if (!merged.calibration_gate.empty())
    if (auto s = WriteFileAtomic((fs::path(out_dir) / kCalibrationGateFile).string(), merged.calibration_gate.dump(2) + "\n");
        !s)
      return s.error();
  nlohmann::json timing = ToJson(merged.timing);
  timing["shards"] = count;
  if (auto s = WriteFileAtomic((fs::path(out_dir) / "timing.json").string(), timing.dump(2) + "\n"); !s) return s.error();
  if (auto s = WriteResultsFolder(merged, out_dir); !s) return s.error();
  return merged;
}

}  // namespace graspcheck
