#include "planner/json_util.h"
#include "validation/trials_jsonl.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "planner/file_io.h"

namespace graspcheck {
namespace fs = std::filesystem;

Expected<TrialsJournal> ReadTrialsJournal(const std::string& path) {
  TrialsJournal journal;
  std::error_code ec;
  if (!fs::exists(path, ec)) return journal;
  auto text = ReadFile(path);
  if (!text) return text.error();
  const std::string& s = *text;
  size_t pos = 0;
  int line_no = 0;
  while (pos < s.size()) {
    ++line_no;
    const size_t nl = s.find('\n', pos);
    const bool terminated = nl != std::string::npos;
    const size_t end = terminated ? nl : s.size();
    const std::string line = s.substr(pos, end - pos);
    const bool last = !terminated || end + 1 == s.size();
    const std::string where = path + ":" + std::to_string(line_no);
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      pos = end + 1;
      if (terminated) journal.valid_bytes = pos;
      continue;
    }
    auto parsed = ParseJsonText(line, where);
    if (!terminated || (last && !parsed && parsed.error().code == ErrorCode::kUnreadableFormat)) {
      journal.torn_tail = true;
      journal.warnings.push_back(where + ": torn last line (an interrupted write) ignored; its trial runs again on --resume");
      break;
    }
    if (!parsed && parsed.error().code != ErrorCode::kUnreadableFormat) return parsed.error();
    const nlohmann::json j = parsed ? std::move(*parsed) : nlohmann::json();
    if (!j.is_object())
      return MakeError(ErrorCode::kUnreadableFormat,
                       where + ": not a JSON trial record (only the last line of a journal may be torn)");
    try {
      journal.records.push_back(TrialRecordFromJson(j));
    } catch (const std::exception& e) {  // nlohmann type errors, IntFieldOr's domain_error
      return MakeError(ErrorCode::kUnreadableFormat, where + ": a trial record field has the wrong type (" +
                                                         std::string(e.what()) + ")");
    }
    journal.lines.push_back(line);
    pos = end + 1;
    journal.valid_bytes = pos;
  }
  return journal;
}

Expected<std::vector<TrialRecord>> ReadTrialsJsonl(const std::string& path, std::vector<std::string>* warnings) {
  auto j = ReadTrialsJournal(path);
  if (!j) return j.error();
  if (warnings) warnings->insert(warnings->end(), j->warnings.begin(), j->warnings.end());
  return std::move(j->records);
}

Status TruncateTornTail(const std::string& path, const TrialsJournal& journal) {
  if (!journal.torn_tail) return Ok{};
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) return MakeError(ErrorCode::kIoError, "cannot open " + path + ": " + std::strerror(errno));
  Status st = Ok{};
  if (::ftruncate(fd, static_cast<off_t>(journal.valid_bytes)) != 0 || ::fsync(fd) != 0)
    st = MakeError(ErrorCode::kIoError, "cannot cut the torn last line off " + path + ": " + std::strerror(errno));
  ::close(fd);
  return st;
}

std::string TrialLine(const TrialRecord& record) { return ToJson(record).dump(); }

Status AppendTrial(const std::string& path, const TrialRecord& record) { return AppendLine(path, TrialLine(record)); }

Status WriteTrialLines(const std::string& path, const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return WriteFileAtomic(path, text);
}

Status WriteTrials(const std::string& path, const std::vector<TrialRecord>& records) {
  std::vector<std::string> lines;
  lines.reserve(records.size());
  for (const auto& r : records) lines.push_back(TrialLine(r));
  return WriteTrialLines(path, lines);
}

}  // namespace graspcheck
