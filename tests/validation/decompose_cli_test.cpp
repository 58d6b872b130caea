// The decompose command run as a user would: real files, real exit codes.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planner/acd.h"
#include "planner/mesh_io.h"
#include "tests/planner/acd_test_shapes.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

// Volumes written as %.17g OBJ reload exactly; the sum matches the object within the 1e-9.
constexpr double kVolumeRelTol = 1e-9;

using testing::CliRun;

CliRun Graspcheck(const std::string& args) { return testing::RunGraspcheck(args); }

std::string TempDir(const std::string& name) {
  char tmpl[] = "/tmp/graspcheck_decompose_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return std::string(d ? d : "/tmp") + "/" + name;
}

std::string WriteU() {
  const std::string dir = TempDir("");
  const std::string path = dir + "u.obj";
  EXPECT_TRUE(SaveMeshObj(testing::UBlock(), path).ok());
  return path;
}

TEST(DecomposeCliTest, UBlockWritesThreeClosedComponentsAndTheTree) {
  const std::string mesh = WriteU();
  const std::string out = TempDir("out");
  const CliRun r = Graspcheck("decompose " + mesh + " --lambda 0 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(out + "/decomposition.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["leaves"].size(), 3u);
  EXPECT_EQ(j["iterations"].size(), 2u);
  EXPECT_TRUE(j["converged"].get<bool>());
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/component_%03d.obj", k);
    auto part = LoadMesh(out + name);
    ASSERT_TRUE(part.ok()) << part.error().ToString();
    EXPECT_TRUE(part->report.closed);
    sum += MeshVolume(part->mesh);
    std::snprintf(name, sizeof name, "/component_%03d_hull.obj", k);
    EXPECT_TRUE(LoadMesh(out + name).ok());
  }
  EXPECT_NEAR(sum, j["object_volume"].get<double>(), kVolumeRelTol * sum);
  for (const auto& it : j["iterations"]) EXPECT_GE(it["seconds"].get<double>(), 0.0);
}

TEST(DecomposeCliTest, RecordsEveryDecompositionParameter) {
  const std::string mesh = WriteU();
  const std::string out = TempDir("params");
  const CliRun r = Graspcheck("decompose " + mesh +
                              " --lambda 0 --family axes --criterion lookahead --lookahead 5 --concavity shortest-path"
                              " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(out + "/decomposition.json");
  ASSERT_TRUE(f.good());
  const auto p = nlohmann::json::parse(f)["parameters"];
  EXPECT_EQ(p["cut_family"], "axes");
  EXPECT_EQ(p["cut_criterion"], "lookahead");
  EXPECT_EQ(p["lookahead_candidates"], 5);
  EXPECT_EQ(p["concavity_measure"], "shortest-path");
  EXPECT_DOUBLE_EQ(p["lambda"].get<double>(), 0.0);
  for (const char* key : {"min_part_share", "principal_planes", "concavity_at_endpoints", "bridge_protrusion"})
    EXPECT_TRUE(p.contains(key)) << key;
}

TEST(DecomposeCliTest, EvaluateScoresTheParts) {
  const std::string mesh = WriteU();
  const std::string out = TempDir("out");
  ASSERT_EQ(Graspcheck("decompose " + mesh + " --lambda 0 --out " + out).code, 0);
  const CliRun r = Graspcheck("decompose --evaluate " + mesh + " " + out + "/component_000_hull.obj " + out +
                           "/component_001_hull.obj " + out + "/component_002_hull.obj --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parts"].get<int>(), 3);
  EXPECT_LT(j["hausdorff_mm"].get<double>(), 1e-6);
  EXPECT_GT(j["iou"].get<double>(), 0.999);
}

TEST(DecomposeCliTest, BadInputGivesCleanErrors) {
  EXPECT_EQ(Graspcheck("decompose /nonexistent/mesh.obj --out /tmp/x").code, 3);
  EXPECT_EQ(Graspcheck("decompose").code, 2);
  const std::string mesh = WriteU();
  EXPECT_EQ(Graspcheck("decompose " + mesh).code, 2);  // no --out
  EXPECT_EQ(Graspcheck("decompose " + mesh + " --lambda abc --out /tmp/x").code, 2);
  // An open mesh is rejected naming the defect.
  TriangleMesh open = testing::Box(0.1, 0.1, 0.1);
  open.triangles.pop_back();
  const std::string open_path = TempDir("") + "open.obj";
  ASSERT_TRUE(SaveMeshObj(open, open_path).ok());
  const CliRun r = Graspcheck("decompose " + open_path + " --out " + TempDir("o"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("boundary edges"), std::string::npos) << r.out;
}

TEST(DecomposeCliTest, BenchMeshesWhenPresent) {
  const std::string mug = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/bench/acd/mug.obj";
  if (access(mug.c_str(), R_OK) != 0) GTEST_SKIP() << "../shared/bench/acd/mug.obj absent";
  const std::string out = TempDir("mug");
  const CliRun r = Graspcheck("decompose " + mug + " --lambda 0.003 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(out + "/decomposition.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_GT(j["leaves"].size(), 4u);  // hollow with a handle: far from convex
  EXPECT_NEAR(j["components_volume"].get<double>(), j["object_volume"].get<double>(), kVolumeRelTol * j["object_volume"].get<double>());
}

}  // namespace
}  // namespace graspcheck
