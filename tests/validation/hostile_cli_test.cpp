// Issue 18's hostile inputs as a user meets them: through the graspcheck tool, with the exit
// code and the named error of docs/errors.md. Files are made here, in a temp dir; every command
// stops at its input check, before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using testing::CliRun;
using testing::RunGraspcheck;

class HostileCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hostile_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string File(const std::string& name, const std::string& contents) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << contents;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // `graspcheck ARGS`, expecting exit `code` and every one of `parts` in the output.
  void Expect(const std::string& args, int code, const std::vector<std::string>& parts) {
    const CliRun r = RunGraspcheck(args);
    EXPECT_EQ(r.code, code) << args << "\n" << r.out;
    for (const auto& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << args << ": no '" << p << "' in\n" << r.out;
  }
  // A one-object suite with `extra` at its top level.
  std::string Suite(const std::string& extra) {
    const std::string box = ReadFile(AssetDirectory() + "/objects/box.obj").value();
    File("box.obj", box);
    return File("s.json", "{\"objects\": [{\"name\": \"box\", \"mesh\": \"box.obj\"}], \"grippers\": [\"parallel_jaw\"], "
                          "\"snapshots\": false, \"figures\": false, " +
                              extra + "}");
  }
  fs::path dir_;
};

TEST_F(HostileCli, TruncatedBinaryPlyExits3) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 50\nproperty list uchar int vertex_indices\nend_header\n";
  s += std::string(64, '\x01');
  Expect("inspect " + File("trunc.ply", s), 3, {"unreadable_format", "truncated"});
}

TEST_F(HostileCli, PlyClaimingABillionVerticesExits2) {
  const std::string s = "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n";
  Expect("inspect " + File("claims.ply", s), 2, {"limit_exceeded", "1000000000 vertices"});
}

TEST_F(HostileCli, HugeBoxIsCalledHuge) {
  std::string obj;
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::string(i & 1 ? "1e300" : "0") + " " + (i & 2 ? "1e300" : "0") + " " + (i & 4 ? "1e300" : "0") + "\n";
  obj += "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
  Expect("inspect " + File("huge.obj", obj), 2, {"limit_exceeded", "1e+300 m"});
  // Every command gives an error the exit code of docs/errors.md's table (render mapped it by hand).
  Expect("render object " + Path("huge.obj") + " -o " + Path("huge.png"), 2, {"limit_exceeded", "1e+300 m"});
}

TEST_F(HostileCli, SuiteTyposAreSchemaErrorsWithExit2) {
  const std::string out = " --out " + Path("out");
  Expect("run " + Suite("\"candidates\": 10, \"candidates\": 20") + out, 2, {"schema_violation", "/candidates: duplicate key"});
  Expect("run " + Suite("\"candidates\": 4294967297") + out, 2, {"/candidates: must be an integer in [1, 100000]"});
  Expect("run " + Suite("\"protocols\": [\"close\", \"bogus\"]") + out, 2, {"/protocols/1: unknown protocol 'bogus'"});
  Expect("run " + Suite("\"planner\": {\"edgess\": 8}") + out, 2, {"/planner/edgess: unknown key"});
  Expect("run " + Suite("\"sim\": {\"time_step\": 0}") + out, 2, {"/sim/time_step: must be a number in (0, 0.1] s"});
  Expect("run " + Suite("\"sim\": {\"solver_iterations\": 1e12}") + out, 2, {"/sim/solver_iterations:"});
  Expect("run " + Suite("\"planner\": {\"order\": " + std::string(200000, '[') + std::string(200000, ']') + "}") + out, 2,
         {"limit_exceeded", "deeper than 64"});
  EXPECT_FALSE(fs::exists(Path("out/run.json")));  // refused before any work
}

TEST_F(HostileCli, SceneErrorsExit2WithThePointer) {
  File("box.obj", ReadFile(AssetDirectory() + "/objects/box.obj").value());
  Expect("plan " + File("deep.scene.json", "{\"object\": {\"mesh\": \"box.obj\", \"pose\": " + std::string(200000, '[') +
                                               std::string(200000, ']') + "}}") +
             " --out " + Path("out"),
         2, {"limit_exceeded"});
  Expect("plan " + File("neg.scene.json", R"({"object": {"mesh": "box.obj"}, "obstacles": [{"type": "cylinder", "radius": -1, "length": 1}]})") +
             " --out " + Path("out"),
         2, {"schema_violation", "/obstacles/0/radius: must be a number in (0, 100000] m, got -1"});
}

TEST_F(HostileCli, XacroGripperSaysXacro) {
  File("g.urdf",
       "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"g\"><xacro:include filename=\"x.xacro\"/></robot>");
  nlohmann::json profile = nlohmann::json::parse(ReadFile(AssetDirectory() + "/grippers/parallel_jaw.profile.json").value());
  profile["urdf"] = "g.urdf";
  Expect("gripper " + File("g.profile.json", profile.dump()), 3, {"invalid_urdf", "is a xacro file", "xacro "});
}


// Every command reading a JSON file refuses one nested 200,000 deep at once, with exit 2, naming
// the file: a grasps.json (validate), a contacts file (quality), a decompose folder's
// decomposition.json (render decomposition: its walk recursed), a preset file (validate --preset).
TEST_F(HostileCli, DeepJsonIsALimitAtEveryCommand) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const std::string grasps = File("grasps.json", "{\"format\": \"graspcheck.grasps\", \"object\": " + deep + "}");
  Expect("validate " + grasps + " --out " + Path("v"), 2, {"limit_exceeded", grasps, "nested deeper than"});
  const std::string contacts = File("contacts.json", "{\"mu\": 0.5, \"contacts\": " + deep + "}");
  Expect("quality " + contacts, 2, {"limit_exceeded", contacts, "nested deeper than"});
  fs::create_directories(dir_ / "dec");
  File("dec/decomposition.json", "{\"components\": " + deep + "}");
  File("dec/component_a.obj", ReadFile(AssetDirectory() + "/objects/box.obj").value());
  Expect("render decomposition " + Path("dec") + " -o " + Path("d.png"), 2, {"limit_exceeded", "decomposition.json", "nested deeper than"});
  const std::string preset = File("deep_preset.json", "{\"name\": \"x\", \"sources\": " + deep + "}");
  const std::string plan = Path("plan");
  ASSERT_EQ(RunGraspcheck("plan " + AssetDirectory() + "/objects/box.obj --candidates 20 --out " + plan).code, 0);
  Expect("validate " + plan + "/grasps.json --grasps 1 --preset " + preset + " --out " + Path("p"), 2,
         {"limit_exceeded", "deep_preset.json", "nested deeper than"});
}

// The results files graspcheck reads back (run.json, units/KEY.json, timing.json, trials.jsonl)
// pass through the same bounded parser: a copy of results/baseline with one of them nested
// 200,000 deep is a limit error naming that file, as baseline or as current of `regress`.
TEST_F(HostileCli, DeepJsonInAResultsFolderIsALimit) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const fs::path baseline = fs::path(GRASPCHECK_SOURCE_DIR) / "results" / "baseline";
  const std::string unit = "box__parallel_jaw.json";
  ASSERT_TRUE(fs::exists(baseline / "units" / unit));
  struct Case {
    std::string file, contents;
  };
  const std::string first_trial = ReadFile((baseline / "trials.jsonl").string()).value();
  const std::vector<Case> cases = {
      {"run.json", "{\"suite\": " + deep + "}"},
      {"units/" + unit, "{\"key\": " + deep + "}"},
      {"timing.json", "{\"units\": " + deep + "}"},
      // a deep record that is not the last line: not a torn tail, a limit
      {"trials.jsonl", "{\"object\": " + deep + "}\n" + first_trial},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path copy = dir_ / ("r_" + fs::path(c.file).filename().string());
    fs::copy(baseline, copy, fs::copy_options::recursive);
    File(fs::relative(copy / c.file, dir_).string(), c.contents);
    const std::string out = " --out " + Path("regress_out");
    Expect("regress " + baseline.string() + " " + copy.string() + out, 2, {"limit_exceeded", c.file, "nested deeper than"});
    Expect("regress " + copy.string() + " " + baseline.string() + out, 2, {"limit_exceeded", c.file, "nested deeper than"});
  }
}

// `n` contacts on a sphere (a Fibonacci lattice), each its own finger, as a contacts file.
std::string SphereContactsJson(int n) {
  nlohmann::json cs = nlohmann::json::array();
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, s = std::sqrt(1 - z * z), t = golden * i;
    const double p[3] = {0.05 * s * std::cos(t), 0.05 * s * std::sin(t), 0.05 * z};
    cs.push_back({{"position", {p[0], p[1], p[2]}}, {"normal", {-p[0], -p[1], -p[2]}}, {"finger", i}});
  }
  return nlohmann::json{{"mu", 0.5}, {"edges", 8}, {"com", {0, 0, 0}}, {"rho", 0.05}, {"model", "point"}, {"contacts", cs}}
      .dump();
}

// Issue 18: `quality` with 1,000 contacts was still running after 120 s. Now it answers, with
// the metrics it skipped as null and a note naming the limit; 1,001 contacts is a limit error.
TEST_F(HostileCli, QualityWithAThousandContactsAnswersAndSaysWhatItSkipped) {
  const CliRun r = RunGraspcheck("quality " + File("c1000.json", SphereContactsJson(1000)));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"volume\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"epsilon_inf\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"force_closure\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volume not computed: 8000 primitive wrenches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("epsilon_inf not computed: more than 8 fingers"), std::string::npos) << r.out;
  Expect("quality " + File("c1001.json", SphereContactsJson(1001)), 2, {"limit_exceeded", "1001 contacts, more than the limit of 1000"});
  // A 51 MB contacts file reached 2.2 GB: a file beyond 16 MiB is refused before it is parsed.
  std::string big = SphereContactsJson(2);
  big.insert(big.size() - 1, ", \"padding\": \"" + std::string(17 << 20, 'x') + "\"");
  Expect("quality " + File("big.json", big), 2, {"limit_exceeded", "a contacts file may have at most 16777216"});
}

// Issue 18: `decompose` of a convex sphere ran for more than 600 s at 1M triangles (the library
// test takes that size; here a 20,000-triangle one through the tool): a convex mesh needs no cut.
TEST_F(HostileCli, DecomposeOfAConvexSphereIsOnePart) {
  std::string obj;
  const int rings = 100, segments = 100;
  char line[96];
  obj += "v 0 0 -0.05\n";
  for (int k = 1; k < rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * k / rings, ph = 2 * M_PI * j / segments;
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", 0.05 * std::sin(th) * std::cos(ph), 0.05 * std::sin(th) * std::sin(ph),
                    -0.05 * std::cos(th));
      obj += line;
    }
  obj += "v 0 0 0.05\n";
  auto ring = [&](int k, int j) { return 2 + (k - 1) * segments + (j % segments); };  // 1-based OBJ index
  const int top = 2 + (rings - 1) * segments;
  for (int j = 0; j < segments; ++j) {
    obj += "f 1 " + std::to_string(ring(1, j + 1)) + " " + std::to_string(ring(1, j)) + "\n";
    for (int k = 1; k + 1 < rings; ++k) {
      const int a = ring(k, j), b = ring(k, j + 1), c = ring(k + 1, j + 1), d = ring(k + 1, j);
      obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      obj += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
    obj += "f " + std::to_string(ring(rings - 1, j)) + " " + std::to_string(ring(rings - 1, j + 1)) + " " + std::to_string(top) + "\n";
  }
  const CliRun r = RunGraspcheck("decompose " + File("sphere.obj", obj) + " --out " + Path("parts"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("-> 1 components in 0 iterations"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace graspcheck
