// docs/errors.md is the one table of named errors and exit codes: every code of planner/error.h
// has a row, every row a code, each row's exit code is ExitCodeFor's, and every row names a
// test that exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "planner/error.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Row {
  int exit_code = -1;
  std::string test;
};

// Rows "| `code` | exit | meaning | `Suite.Test` |" of the named-errors table.
std::map<std::string, Row> TableRows() {
  std::map<std::string, Row> rows;
  std::istringstream doc(Slurp(fs::path(GRASPCHECK_SOURCE_DIR) / "docs" / "errors.md"));
  const std::regex row(R"(^\| `([a-z_]+)` \| (\d+) \| .* \| (?:`([A-Za-z0-9_]+\.[A-Za-z0-9_]+)`|none yet) \|$)");
  std::string line;
  std::smatch m;
  while (std::getline(doc, line))
    if (std::regex_match(line, m, row)) rows[m[1]] = {std::stoi(m[2]), m[3]};
  return rows;
}

TEST(ErrorsTable, EveryCodeHasARowWithItsExitCode) {
  const auto rows = TableRows();
  // The enum itself, read from the header: a code added there without AllErrorCodes is caught too.
  const std::string header = Slurp(fs::path(GRASPCHECK_SOURCE_DIR) / "planner" / "error.h");
  const std::regex enumerator(R"(\n\s+(k[A-Z][A-Za-z]+),)");
  std::set<std::string> declared;
  for (auto it = std::sregex_iterator(header.begin(), header.end(), enumerator); it != std::sregex_iterator(); ++it)
    declared.insert((*it)[1]);
  EXPECT_EQ(declared.size(), AllErrorCodes().size()) << "AllErrorCodes() misses a code of planner/error.h";
  std::set<std::string> names;
  for (ErrorCode c : AllErrorCodes()) {
    const std::string name = ErrorCodeName(c);
    names.insert(name);
    ASSERT_TRUE(rows.count(name)) << name << " has no row in docs/errors.md";
    EXPECT_EQ(rows.at(name).exit_code, ExitCodeFor(c)) << name;
  }
  for (const auto& [name, row] : rows) EXPECT_TRUE(names.count(name)) << "docs/errors.md lists unknown code " << name;
}

TEST(ErrorsTable, EveryNamedTestExists) {
  std::string sources;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(GRASPCHECK_SOURCE_DIR) / "tests"))
    if (e.path().extension() == ".cpp") sources += Slurp(e.path());
  const auto rows = TableRows();
  EXPECT_EQ(rows.size(), AllErrorCodes().size());
  for (const auto& [name, row] : rows) {
    EXPECT_FALSE(row.test.empty()) << name << ": docs/errors.md names no test that produces it";
    if (row.test.empty()) continue;
    const size_t dot = row.test.find('.');
    const std::string suite = row.test.substr(0, dot), test = row.test.substr(dot + 1);
    const std::regex decl("TEST(_F)?\\(" + suite + ",\\s*" + test + "\\)");
    EXPECT_TRUE(std::regex_search(sources, decl)) << name << ": no test " << row.test;
  }
}

}  // namespace
}  // namespace graspcheck
