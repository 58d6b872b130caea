// Issue 18's hostile inputs as a user meets them: through the graspcheck tool, with the exit
// code and the named error of docs/errors.md. Files are made here, in a temp dir; every command
// stops at its input check, before any work.
#include <gtest/gtest.h>

#include <cstdint>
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
}

TEST_F(HostileCli, SuiteTyposAreSchemaErrorsWithExit2) {
  const std::string out = " --out " + Path("out");
  Expect("run " + Suite("\"candidates\": 10, \"candidates\": 20") + out, 2, {"schema_violation", "/candidates: duplicate key"});
  Expect("run " + Suite("\"candidates\": 4294967297") + out, 2, {"/candidates: must be an integer in [1, 100000]"});
  Expect("run " + Suite("\"protocols\": [\"close\", \"bogus\"]") + out, 2, {"/protocols/1: unknown protocol \"bogus\""});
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

}  // namespace
}  // namespace graspcheck
