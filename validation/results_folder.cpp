#include "planner/json_util.h"
#include "validation/results_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/version.h"
#include "validation/results_writers.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "owned.txt";
constexpr const char* kLock = "run.lock";

// The files a run writes by name (for folders without a manifest).
const std::vector<std::string>& FixedRunFiles() {
  static const std::vector<std::string> kFiles = {"run.json", "trials.jsonl", "timing.json", "summary.json",
                                                  "trials.csv", "junit.xml",    "report.html"};
  return kFiles;
}

// A manifest entry stays inside the folder: relative, no "..".
bool InsideFolder(const std::string& rel) {
  const fs::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

struct OwnedEntry {
  std::string kind;  // "file", "tree" (a folder owned as a whole), "folder" (removed when empty)
  std::string rel;
};

// owned.txt; like trials.jsonl, an unterminated last line (a kill mid-append) is not an entry.
std::vector<OwnedEntry> ReadManifest(const std::string& path) {
  std::vector<OwnedEntry> out;
  auto text = ReadFile(path);
  if (!text) return out;
  std::istringstream in(*text);
  std::string line;
  size_t consumed = 0;
  while (std::getline(in, line)) {
    consumed += line.size() + 1;
    if (consumed > text->size()) break;  // no '\n': torn
    const size_t sp = line.find(' ');
    if (sp == std::string::npos) continue;
    OwnedEntry e{line.substr(0, sp), line.substr(sp + 1)};
    if ((e.kind == "file" || e.kind == "tree" || e.kind == "folder") && InsideFolder(e.rel)) out.push_back(e);
  }
  return out;
}

bool IsTemporaryName(const std::string& name) {
  static const std::regex kTemp(R"(^(\..+\.tmp[A-Za-z0-9]{6}|.+\.tmp[0-9]+_[0-9]+|.+\.tmp-merge)$)");
  return std::regex_match(name, kTemp);
}

}  // namespace

nlohmann::json RunManifest(const Suite& suite, const Shard& shard) {
  return {{"graspcheck_version", Version()},
          {"suite", ToJson(suite)},
          {"suite_hash", HashStringHex(ToJson(suite).dump())},
          {"shard", {{"index", shard.index}, {"count", shard.count}}}};
}

namespace {

Status ReadRunJson(const std::string& dir, RunResults* r) {
  const std::string manifest_path = (fs::path(dir) / "run.json").string();
  auto text = ReadFile(manifest_path);
  if (!text) return MakeError(ErrorCode::kFileNotFound, dir + " is not a results folder (no run.json)");
  auto parsed = ParseJsonText(*text, manifest_path);
  if (!parsed) return parsed.error();
  nlohmann::json m = std::move(*parsed);
  if (!m.is_object() || !m.contains("suite"))
    return MakeError(ErrorCode::kUnreadableFormat, manifest_path + ": not a run manifest");
  // Recorded paths resolve against this clone's assets and the suite file's folder.
  const std::string asset_dir = AssetDirectory();
  const std::string suite_dir = RecordedSuiteFolder(m["suite"], asset_dir);
  auto suite = SuiteFromJson(m["suite"], suite_dir, asset_dir);
  if (!suite) return MakeError(suite.error().code, manifest_path + ": " + suite.error().message);
  r->suite = *suite;
  const nlohmann::json& sj = m["suite"];
  const std::string source = sj.contains("source") && sj["source"].is_string() ? sj["source"].get<std::string>() : "";
  const bool in_assets = sj.contains("source_root") && sj["source_root"] == "assets";
  r->suite.source = in_assets ? (fs::path(asset_dir) / source).string() : source;
  if (m.contains("shard")) {
    const nlohmann::json& s = m["shard"];
    auto integer = [&](const char* k) { return s.contains(k) && s[k].is_number_integer(); };
    if (!s.is_object() || !integer("index") || !integer("count"))
      return MakeError(ErrorCode::kUnreadableFormat, manifest_path + ": \"shard\" must be {\"index\": integer, \"count\": integer}");
    r->shard.index = s["index"].get<int>();
    r->shard.count = s["count"].get<int>();
  }
  return Ok{};
}

Status ReadUnitFiles(const std::string& dir, RunResults* r) {
  std::error_code ec;
  const fs::path units_dir = fs::path(dir) / "units";
  if (!fs::is_directory(units_dir, ec)) return Ok{};
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(units_dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    auto j = ReadJsonFile(f.string());
    if (!j) return j.error();
    auto u = UnitResultFromJson(*j, f.string());
    if (!u) return u.error();
    r->units.push_back(std::move(*u));
  }
  return Ok{};
}

}  // namespace

Expected<RunResults> LoadResultsFolder(const std::string& dir) {
  RunResults r;
  if (auto s = ReadRunJson(dir, &r); !s) return s.error();
  if (auto s = ReadUnitFiles(dir, &r); !s) return s.error();
  auto trials = ReadTrialsJsonl((fs::path(dir) / "trials.jsonl").string(), &r.warnings);
  if (!trials) return trials.error();
  r.trials = std::move(*trials);
  const std::string timing_path = (fs::path(dir) / "timing.json").string();
  std::error_code ec;
  if (fs::exists(timing_path, ec)) {
    auto j = ReadJsonFile(timing_path);
    if (!j) return j.error();
    auto t = RunTimingFromJson(*j, timing_path);
    if (!t) return t.error();
    r.timing = *t;
  }
  const std::string gate_path = (fs::path(dir) / kCalibrationGateFile).string();
  if (fs::exists(gate_path, ec)) {
    auto j = ReadJsonFile(gate_path);
    if (!j) return j.error();
    if (!j->is_object()) return MakeError(ErrorCode::kUnreadableFormat, gate_path + ": must be a JSON object");
    r.calibration_gate = *j;
  }
  NormalizeResults(&r);
  return r;
}

Expected<std::unique_ptr<RunFolder>> RunFolder::Open(const std::string& dir) {
  if (auto s = MakeDirectories(dir); !s) return s.error();
  const std::string lock_path = (fs::path(dir) / kLock).string();
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return MakeError(ErrorCode::kIoError, "cannot open " + lock_path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      return MakeError(ErrorCode::kInvalidArgument,
                       dir + " is being written by another run (" + lock_path + " is locked); wait for it or choose another --out");
    return MakeError(ErrorCode::kIoError, "cannot lock " + lock_path + ": " + std::strerror(err));
  }
  return std::unique_ptr<RunFolder>(new RunFolder(dir, fd));
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

Status RunFolder::Claim(const std::string& rel) {
  std::lock_guard<std::mutex> lock(mutex_);
  return AppendLine((fs::path(dir_) / kManifest).string(), "file " + rel);
}

Status RunFolder::ClaimFolder(const std::string& rel, bool whole) {
  std::lock_guard<std::mutex> lock(mutex_);
  return AppendLine((fs::path(dir_) / kManifest).string(), std::string(whole ? "tree " : "folder ") + rel);
}

Status RunFolder::ClearOwned() {
  std::lock_guard<std::mutex> lock(mutex_);
  const fs::path root(dir_);
  const fs::path manifest = root / kManifest;
  std::error_code ec;
  std::vector<OwnedEntry> entries;
  if (fs::exists(manifest, ec)) {
    entries = ReadManifest(manifest.string());
  } else {
    // Written before manifests: the fixed outputs, and the units its unit files name.
    for (const auto& f : FixedRunFiles()) entries.push_back({"file", f});
    for (const auto& e : fs::directory_iterator(root / "units", ec)) {
      if (!e.is_regular_file() || e.path().extension() != ".json") continue;
      auto j = ReadJsonFile(e.path().string());
      auto u = j ? UnitResultFromJson(*j) : Expected<UnitResult>(j.error());
      if (!u || u->key.empty() || !InsideFolder(u->key) || e.path().stem() != u->key) continue;
      entries.push_back({"file", "units/" + u->key + ".json"});
      entries.push_back({"tree", "units/" + u->key});
    }
  }
  for (const auto& e : entries) {
    const fs::path p = root / e.rel;
    if (e.kind == "file" && !fs::is_directory(p, ec)) fs::remove(p, ec);
    if (e.kind == "tree") fs::remove_all(p, ec);
    if (ec) return MakeError(ErrorCode::kIoError, "cannot remove " + p.string() + ": " + ec.message());
  }
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (it->kind == "folder" && fs::is_directory(root / it->rel, ec) && fs::is_empty(root / it->rel, ec))
      fs::remove(root / it->rel, ec);
  fs::remove(manifest, ec);
  if (ec) return MakeError(ErrorCode::kIoError, "cannot remove " + manifest.string() + ": " + ec.message());
  return Ok{};
}

int RunFolder::RemoveOrphanTemporaries() {
  std::lock_guard<std::mutex> lock(mutex_);
  const fs::path root(dir_);
  std::vector<fs::path> folders = {root, root / "units"};
  for (const auto& e : ReadManifest((root / kManifest).string()))
    if (e.kind == "tree") folders.push_back(root / e.rel);
  int removed = 0;
  std::error_code ec;
  for (const auto& folder : folders) {
    const bool whole = folder != root && folder != root / "units";
    std::vector<fs::path> temps;
    if (whole) {
      for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
           it.increment(ec))
        if (it->is_regular_file() && IsTemporaryName(it->path().filename().string())) temps.push_back(it->path());
    } else {
      for (const auto& e : fs::directory_iterator(folder, ec))
        if (e.is_regular_file() && IsTemporaryName(e.path().filename().string())) temps.push_back(e.path());
    }
    ec.clear();
    for (const auto& t : temps) removed += fs::remove(t, ec) ? 1 : 0;
  }
  return removed;
}

}  // namespace graspcheck
