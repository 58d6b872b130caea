// A results folder on hostile bytes, read through LoadResultsFolder (resume, merge, regress,
// --report-only). The input holds the folder's files separated by NUL bytes, in this order:
// run.json, units/unit.json, trials.jsonl, timing.json; a file not given is absent.
#include <filesystem>
#include <string>

#include "tests/fuzz/fuzz_util.h"
#include "validation/results_folder.h"

GRASPCHECK_FUZZ_TARGET(results) {
  using namespace graspcheck;
  namespace fs = std::filesystem;
  static const char* const kFiles[] = {"run/run.json", "run/units/unit.json", "run/trials.jsonl", "run/timing.json"};
  const std::string dir = fuzz::WorkDir() + "/run";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir + "/units");
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  size_t begin = 0;
  for (const char* name : kFiles) {
    if (begin > bytes.size()) break;
    size_t end = bytes.find('\0', begin);
    if (end == std::string::npos) end = bytes.size();
    fuzz::WriteInput(name, bytes.substr(begin, end - begin));
    begin = end + 1;
  }
  const Expected<RunResults> results = LoadResultsFolder(dir);
  if (!results) fuzz::RequireNamedError(results.error(), "LoadResultsFolder");
  return 0;
}
