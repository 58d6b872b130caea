// The dependency order of the libraries, checked on every source file's #include lines:
// planner <- sim <- validation and planner <- render <- validation (a library includes only its
// own folder and the folders below it); Bullet headers only in sim/, GL headers only in render/
// (STYLE.md, "Layout"). The rules are checked on synthetic files first, so the test is known to
// fail when a rule is broken.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

// What each library may include from the project (its own folder is always allowed).
const std::map<std::string, std::set<std::string>>& AllowedBelow() {
  static const std::map<std::string, std::set<std::string>> below = {
      {"planner", {}},
      {"sim", {"planner"}},
      {"render", {"planner"}},
      {"validation", {"planner", "sim", "render"}},
  };
  return below;
}

bool IsBulletHeader(const std::string& h) {
  static const std::regex bullet(R"(^(Bullet[A-Za-z]*/|LinearMath/|bullet/|bt[A-Z]\w*\.h$))");
  return std::regex_search(h, bullet);
}

bool IsGlHeader(const std::string& h) {
  static const std::regex gl(R"(^(GL/|GLES\d*/|EGL/|KHR/|osmesa\.h$|GL\.h$|gl\.h$))");
  return std::regex_search(h, gl);
}

// The library a repository path belongs to ("" for none): its first folder.
std::string LibraryOf(const std::string& repo_path) {
  const std::string first = repo_path.substr(0, repo_path.find('/'));
  return AllowedBelow().count(first) ? first : "";
}

// The rule broken by each #include of `text`, a file at `repo_path` (e.g. "planner/plan.cpp").
std::vector<std::string> Violations(const std::string& repo_path, const std::string& text) {
  std::vector<std::string> found;
  const std::string lib = LibraryOf(repo_path);
  if (lib.empty()) return found;
  static const std::regex include_line(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (!std::regex_search(line, m, include_line)) continue;
    const bool angled = m[1] == "<";
    const std::string header = m[2];
    const std::string where = repo_path + ":" + std::to_string(n) + ": #include " + (angled ? "<" : "\"") + header +
                              (angled ? ">" : "\"");
    if (IsBulletHeader(header) && lib != "sim") found.push_back(where + ": Bullet outside sim/");
    if (IsGlHeader(header) && lib != "render") found.push_back(where + ": GL outside render/");
    if (angled) continue;
    // A quoted include names a project header from the source root, or relative to the file.
    std::string target = fs::path(header).lexically_normal().generic_string();
    if (target.rfind("../", 0) == 0 || target.rfind("./", 0) == 0)
      target = (fs::path(repo_path).parent_path() / header).lexically_normal().generic_string();
    const std::string target_lib = LibraryOf(target);
    if (target_lib.empty() || target_lib == lib) continue;
    if (!AllowedBelow().at(lib).count(target_lib))
      found.push_back(where + ": " + lib + " includes " + target_lib + ", which is not below it");
  }
  return found;
}

TEST(LayersTest, TheRulesCatchEachKindOfViolation) {
  EXPECT_TRUE(Violations("planner/plan.cpp", "#include \"planner/quality.h\"\n#include <Eigen/Core>\n").empty());
  EXPECT_TRUE(Violations("validation/run.cpp", "#include \"sim/simulate.h\"\n#include \"render/figures.h\"\n").empty());
  EXPECT_TRUE(Violations("sim/world.cpp", "#include <btBulletDynamicsCommon.h>\n#include <LinearMath/btScalar.h>\n").empty());
  EXPECT_TRUE(Violations("render/gl.cpp", "#include <GL/osmesa.h>\n#include \"planner/mesh.h\"\n").empty());
  EXPECT_EQ(Violations("planner/plan.cpp", "#include \"sim/simulate.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("planner/plan.cpp", "  #  include \"validation/run.h\"  // why\n").size(), 1u);
  EXPECT_EQ(Violations("sim/simulate.cpp", "#include \"render/figures.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("render/figures.cpp", "#include \"sim/trial.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("sim/trial.cpp", "#include \"../validation/run.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("validation/cli/main.cpp", "#include <BulletCollision/btBox.h>\n").size(), 1u);
  EXPECT_EQ(Violations("planner/x.h", "#include <btBulletDynamicsCommon.h>\n").size(), 1u);
  EXPECT_EQ(Violations("validation/python/m.cpp", "#include <GL/gl.h>\n").size(), 1u);
  EXPECT_EQ(Violations("sim/x.cpp", "#include <GL/glext.h>\n").size(), 1u);
  const std::vector<std::string> v = Violations("planner/a.cpp", "\n\n#include \"render/image.h\"\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "planner/a.cpp:3: #include \"render/image.h\": planner includes render, which is not below it");
}

TEST(LayersTest, EveryLibrarySourceKeepsTheOrder) {
  const fs::path root = GRASPCHECK_SOURCE_DIR;
  int files = 0;
  std::vector<std::string> found;
  for (const auto& [lib, below] : AllowedBelow()) {
    ASSERT_TRUE(fs::is_directory(root / lib)) << (root / lib);
    for (const auto& entry : fs::recursive_directory_iterator(root / lib)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".hpp" && ext != ".cpp" && ext != ".cc" && ext != ".inl"))
        continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      for (auto& v : Violations(fs::relative(entry.path(), root).generic_string(), text.str())) found.push_back(v);
      ++files;
    }
  }
  EXPECT_GT(files, 100) << "the scan found too few sources under " << root;
  std::string all;
  for (const auto& v : found) all += v + "\n";
  EXPECT_TRUE(found.empty()) << found.size() << " include(s) break the layering:\n" << all;
}

}  // namespace
}  // namespace graspcheck
