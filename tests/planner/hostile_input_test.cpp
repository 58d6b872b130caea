// Hostile inputs of issue 18 against the loaders (mesh, JSON, scene, URDF/profile): each one a
// named error, never a crash, a hang or a silent change. Every file is made here, in a temp dir.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/gripper.h"
#include "planner/json_util.h"
#include "planner/mesh_io.h"
#include "planner/scene_io.h"
#include "planner/urdf_parse.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// "Within a second" (issue 18) with room for a loaded 2-core CI machine.
constexpr double kPromptSeconds = 5.0;

class Dir {
 public:
  Dir() {
    path_ = fs::temp_directory_path() / ("graspcheck_hostile_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string File(const std::string& name, const std::string& contents) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << contents;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <typename T>
void Put(std::string* out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out->append(b, sizeof(T));
}

// A unit cube as a binary little-endian PLY (8 float vertices, 12 uchar/int triangles).
std::string CubeBinaryPly() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) Put(&s, static_cast<float>((i >> k) & 1));
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    s += static_cast<char>(3);
    for (int v : f) Put(&s, static_cast<int32_t>(v));
  }
  return s;
}

std::string CubeObj(double size) {
  std::string s;
  char line[128];
  for (int i = 0; i < 8; ++i) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", size * (i & 1), size * ((i >> 1) & 1), size * ((i >> 2) & 1));
    s += line;
  }
  s += "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
  return s;
}

// ---------------------------------------------------------------------------------------
// Meshes.

TEST(HostileMesh, ValidBinaryPlyStillLoads) {
  Dir dir;
  const auto r = LoadMesh(dir.File("cube.ply", CubeBinaryPly()));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->mesh.triangles.size(), 12u);
  EXPECT_TRUE(r->report.closed);
}

TEST(HostileMesh, TruncatedBinaryPlyIsNamedNotACrash) {
  Dir dir;
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
      "property float z\nelement face 50\nproperty list uchar int vertex_indices\nend_header\n";
  s += std::string(64, '\0');  // 64 bytes of the 1200 the vertices alone need
  const auto r = LoadMesh(dir.File("trunc.ply", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "truncated")) << r.error().message;
  EXPECT_TRUE(Contains(r.error().message, "100 vertex")) << r.error().message;
}

TEST(HostileMesh, BinaryPlyWhoseFaceListsRunPastTheEnd) {
  Dir dir;
  std::string s = CubeBinaryPly();
  s.resize(s.size() - 5);  // the last triangle loses an index: only the list walk sees it
  const auto r = LoadMesh(dir.File("short_faces.ply", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "element 'face' at item 11 of 12")) << r.error().message;
}

// Found by the mesh fuzzer: faces with no vertex indices pass assimp's ValidateDataStructure and
// then abort its Triangulate step (ai_assert). Refused by name before post-processing.
TEST(HostileMesh, BinaryPlyFacesWithoutIndicesAreNamedNotAnAbort) {
  Dir dir;
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float p[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  s.append(reinterpret_cast<const char*>(p), sizeof p);
  s += std::string(4, '\0');  // four faces, each a list of 0 indices
  const auto r = LoadMesh(dir.File("no_indices.ply", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "has no vertex indices")) << r.error().message;
}

TEST(HostileMesh, AsciiPlyClaimingTenMillionVerticesFailsAtOnce) {
  Dir dir;
  std::string s = "ply\nformat ascii 1.0\nelement vertex 10000000\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 100; ++i) s += "0 0 0\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = LoadMesh(dir.File("claims_1e7.ply", s));
  EXPECT_LT(SecondsSince(t0), kPromptSeconds);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "10000000 vertex")) << r.error().message;
}

TEST(HostileMesh, AsciiPlyThatEndsInsideItsData) {
  Dir dir;
  std::string s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                  "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2";
  const auto r = LoadMesh(dir.File("short.ply", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "element 'face' at item 3 of 4")) << r.error().message;
  // The same file complete loads: the check counts exactly.
  EXPECT_TRUE(LoadMesh(dir.File("whole.ply", s + " 3\n")).ok());
}

// Found by the mesh fuzzer (tests/fuzz/regressions/mesh/ply-malformed-property-type-hangs):
// assimp's PLY reader loops forever on a property whose type is not a PLY type.
TEST(HostileMesh, PlyPropertyOfNoPlyTypeIsRefusedBeforeAssimp) {
  Dir dir;
  const std::string s = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 4\nproperty lis000001\nend_header\n"
                        "0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = LoadMesh(dir.File("bad_type.ply", s));
  EXPECT_LT(SecondsSince(t0), kPromptSeconds);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "'lis000001' is not a PLY type")) << r.error().message;
}

// Found by the mesh fuzzer: a header line that is no PLY keyword ("pro\xe3\xe3...perty") sent
// assimp's reader searching on for ever. Only PLY's keywords may appear in the header.
TEST(HostileMesh, PlyHeaderLineThatIsNoKeywordIsRefusedBeforeAssimp) {
  Dir dir;
  const std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\npro\xe3\xe3\xe3perty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const auto r = LoadMesh(dir.File("bad_keyword.ply", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "is not a PLY keyword")) << r.error().message;
}

// Found by the mesh fuzzer: a stray '$' in a COLLADA index list sent assimp's reader into an
// endless loop. Number lists hold numbers only; a valid tetrahedron still loads.
TEST(HostileMesh, ColladaIndexListWithAStrayCharacterIsRefusedBeforeAssimp) {
  Dir dir;
  auto dae = [](const std::string& indices) {
    return "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
           "<asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset><library_geometries>"
           "<geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" count=\"12\">0 0 0 0.05 0 0 0 0.05 0 0 0 "
           "0.05</float_array><technique_common><accessor source=\"#pa\" count=\"4\" stride=\"3\"><param name=\"X\" "
           "type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor>"
           "</technique_common></source><vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
           "<triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" +
           indices +
           "</p></triangles></mesh></geometry></library_geometries><library_visual_scenes><visual_scene id=\"s\">"
           "<node id=\"n\"><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>"
           "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
  };
  const auto good = LoadMesh(dir.File("tetra.dae", dae("0 2 1 0 1 3 0 3 2 1 2 3")));
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_EQ(good->mesh.triangles.size(), 4u);
  const auto r = LoadMesh(dir.File("stray.dae", dae("0 2 1 0$1 3 0 3 2 1 2 3")));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "COLLADA <p> holds '$'")) << r.error().message;
}

// Found by the mesh fuzzer: NUL bytes inside a PLY property name make Debian's assimp 5.2 crash
// (SIGSEGV under ASan) or loop (Release). assimp reads in a child process, so either is one named
// error naming assimp, within the time limit, and this process goes on.
TEST(HostileMesh, AFileThatCrashesOrHangsAssimpIsANamedError) {
  Dir dir;
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 4\nproperty list uchar int vertex_";
  s += std::string(7, '\0') + "\"end_header\n";
  const float p[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  s.append(reinterpret_cast<const char*>(p), sizeof p);
  const unsigned char faces[] = {3, 0, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0, 0, 0, 1, 0, 0, 0, 3, 0, 0, 0,
                                 3, 0, 0, 0, 0, 3, 0, 0, 0, 2, 0, 0, 0, 3, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0};
  s.append(reinterpret_cast<const char*>(faces), sizeof faces);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = LoadMesh(dir.File("nul_name.ply", s));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.error().code == ErrorCode::kUnreadableFormat || r.error().code == ErrorCode::kLimitExceeded)
      << r.error().ToString();
  EXPECT_TRUE(Contains(r.error().message, "assimp")) << r.error().message;
  EXPECT_LT(seconds, kMeshReadSeconds + 5);
  // The process that asked is unharmed: the next file loads.
  EXPECT_TRUE(LoadMesh(AssetDirectory() + "/objects/box.obj").ok());
}

// Found by the mesh fuzzer: assimp reads OFF counts with an unchecked strtoul, so a count of 100
// digits wrapped to an 11 GB allocation. Beyond 19 digits is beyond every limit; "-1" is no count.
TEST(HostileMesh, OffCountsThatOverflowAreALimitAndNegativeOnesAreRefused) {
  Dir dir;
  const std::string body = " 4 0\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const auto huge = LoadMesh(dir.File("huge.off", "OFF\n" + std::string(100, '8') + body));
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().code, ErrorCode::kLimitExceeded) << huge.error().ToString();
  const auto negative = LoadMesh(dir.File("negative.off", "OFF\n-1" + body));
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.error().code, ErrorCode::kUnreadableFormat) << negative.error().ToString();
  EXPECT_TRUE(Contains(negative.error().message, "are not counts")) << negative.error().message;
  const auto good = LoadMesh(dir.File("tetra.off", "OFF\n4" + body));
  ASSERT_TRUE(good.ok()) << good.error().ToString();
  EXPECT_EQ(good->mesh.triangles.size(), 4u);
}

TEST(HostileMesh, PlyHeaderClaimingABillionVerticesIsALimit) {
  Dir dir;
  const std::string s = "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = LoadMesh(dir.File("claims_1e9.ply", s));
  EXPECT_LT(SecondsSince(t0), kPromptSeconds);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(r.error().message, "1000000000 vertices")) << r.error().message;
  EXPECT_TRUE(Contains(r.error().message, std::to_string(kMaxMeshVertices))) << r.error().message;
}

TEST(HostileMesh, TruncatedBinaryStl) {
  Dir dir;
  std::string s(80, ' ');
  Put(&s, static_cast<uint32_t>(1000));
  s += std::string(50, '\0');
  const auto r = LoadMesh(dir.File("trunc.stl", s));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "1000 triangles")) << r.error().message;
  std::string huge(80, ' ');
  Put(&huge, static_cast<uint32_t>(4000000000u));
  const auto big = LoadMesh(dir.File("huge.stl", huge));
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().code, ErrorCode::kLimitExceeded) << big.error().ToString();
}

TEST(HostileMesh, OffHeaderClaimingMoreThanTheFile) {
  Dir dir;
  const auto r = LoadMesh(dir.File("claims.off", "OFF\n5000000 1 0\n0 0 0\n"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(r.error().message, "5000000 vertices")) << r.error().message;
}

// A glTF whose one triangle lives in `uri` (36 bytes: three float vertices).
std::string TriangleGltf(const std::string& uri) {
  return json{{"asset", {{"version", "2.0"}}},
              {"buffers", {{{"uri", uri}, {"byteLength", 36}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
              {"accessors",
               {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"max", {1, 1, 0}}, {"min", {0, 0, 0}}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
              {"nodes", {{{"mesh", 0}}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"scene", 0}}
      .dump();
}

std::string TriangleBuffer() {
  std::string b;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) Put(&b, v);
  return b;
}

TEST(HostileMesh, GltfBufferOutsideTheMeshFolderIsRefused) {
  Dir dir;
  dir.File("outside.bin", TriangleBuffer());
  dir.File("mesh/inside.bin", TriangleBuffer());
  const auto escape = LoadMesh(dir.File("mesh/escape.gltf", TriangleGltf("../outside.bin")));
  ASSERT_FALSE(escape.ok());
  EXPECT_EQ(escape.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(escape.error().message, "outside its folder")) << escape.error().message;
  EXPECT_TRUE(Contains(escape.error().message, "outside.bin")) << escape.error().message;
  // The same file with its buffer beside it loads (an open triangle: a warning, not an error).
  const auto inside = LoadMesh(dir.File("mesh/inside.gltf", TriangleGltf("inside.bin")));
  ASSERT_TRUE(inside.ok()) << inside.error().ToString();
  EXPECT_EQ(inside->mesh.triangles.size(), 1u);
}

TEST(HostileMesh, BoxesTooBigOrTooSmallAreCalledSo) {
  Dir dir;
  const auto big = LoadMesh(dir.File("big.obj", CubeObj(1e300)));
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(big.error().message, "1e+300 m")) << big.error().message;
  EXPECT_TRUE(Contains(big.error().message, "units")) << big.error().message;
  const auto tiny = LoadMesh(dir.File("tiny.obj", CubeObj(1e-300)));
  ASSERT_FALSE(tiny.ok());
  EXPECT_EQ(tiny.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(tiny.error().message, "only 1e-300 m across")) << tiny.error().message;
  // At the ends of the range a cube still loads.
  EXPECT_TRUE(LoadMesh(dir.File("small.obj", CubeObj(1e-5))).ok());
  EXPECT_TRUE(LoadMesh(dir.File("large.obj", CubeObj(1e3))).ok());
}

// ---------------------------------------------------------------------------------------
// JSON.

std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(HostileJson, DeepNestingIsALimitNotAStackOverflow) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = ParseJsonText("{\"pose\": " + Nested(200000) + "}", "deep.json");
  EXPECT_LT(SecondsSince(t0), kPromptSeconds);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(r.error().message, "deep.json")) << r.error().message;
  EXPECT_TRUE(Contains(r.error().message, "deeper than " + std::to_string(kMaxJsonDepth))) << r.error().message;
  // Brackets inside strings do not count; the limit itself parses.
  EXPECT_TRUE(ParseJsonText("{\"s\": \"" + std::string(1000, '[') + "\"}", "s.json").ok());
  EXPECT_TRUE(ParseJsonText(Nested(kMaxJsonDepth), "limit.json").ok());
  EXPECT_FALSE(ParseJsonText(Nested(kMaxJsonDepth + 1), "over.json").ok());
}

// Grasp files (ours and other planners'): a deep value was copied recursively and overflowed
// the stack (SIGSEGV in nlohmann::json's copy); now the one safe parser refuses it at once.
TEST(HostileGrasps, DeepNestingIsALimitNotAStackOverflow) {
  Dir d;
  const std::string ours = d.File("grasps.json", "{\"format\": \"graspcheck.grasps\", \"object\": " + Nested(200000) + "}");
  const std::string theirs = d.File("theirs.json", "{\"grasps\": " + Nested(200000) + "}");
  const auto t0 = std::chrono::steady_clock::now();
  const auto a = ReadGraspFile(ours);
  const auto b = ReadExternalGrasps(theirs);
  const auto c = ReadExternalGrasps(ours);
  EXPECT_LT(SecondsSince(t0), kPromptSeconds);
  for (const Error* e : {a.ok() ? nullptr : &a.error(), b.ok() ? nullptr : &b.error(), c.ok() ? nullptr : &c.error()}) {
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->code, ErrorCode::kLimitExceeded) << e->ToString();
    EXPECT_TRUE(Contains(e->message, "JSON nested deeper than " + std::to_string(kMaxJsonDepth))) << e->message;
  }
  // A duplicate key in a grasp file is named, not last-one-wins.
  const auto dup = ReadExternalGrasps(d.File("dup.json", R"({"grasps": [{"position": [0, 0, 0], "position": [1, 0, 0]}]})"));
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.error().code, ErrorCode::kSchemaViolation);
  EXPECT_TRUE(Contains(dup.error().message, "/grasps/0/position: duplicate key")) << dup.error().message;
  // Not JSON stays unreadable_format.
  const auto broken = ReadGraspFile(d.File("broken.json", "{\"format\": "));
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, ErrorCode::kUnreadableFormat);
}

TEST(HostileJson, DuplicateKeysAreNamedWithTheirPointer) {
  auto r = ParseJsonText(R"({"candidates": 10, "candidates": 20})", "suite.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kSchemaViolation);
  EXPECT_EQ(r.error().message, "suite.json: /candidates: duplicate key (each key may appear once)");
  r = ParseJsonText(R"({"a": [1, {"x": 1}, {"k": 1, "j/~": {"z": 0, "z": 1}}]})", "f.json");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(Contains(r.error().message, "f.json: /a/2/j~1~0/z: duplicate key")) << r.error().message;
  // The same key in sibling objects is fine.
  EXPECT_TRUE(ParseJsonText(R"([{"k": 1}, {"k": 2}, {"o": {"k": 3}}])", "ok.json").ok());
}

TEST(HostileJson, NotJsonKeepsTheCallersCode) {
  const auto r = ParseJsonText("{\"a\": ", "broken.json", ErrorCode::kInvalidScene);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidScene);
  EXPECT_TRUE(Contains(r.error().message, "broken.json: not valid JSON")) << r.error().message;
}

TEST(HostileJson, IntegersAreExact) {
  const json j = json::parse(R"({"a": 1.9, "b": 4294967297, "c": 1e3, "d": -1, "e": 1.5, "f": 7, "g": "7", "h": true})");
  auto int_of = [&](const char* key) {
    int v = -12345;
    JsonFields f(j, "x.json", "");
    f.Int(key, &v, 1, 100000);
    return std::make_pair(f.status(), v);
  };
  EXPECT_FALSE(int_of("a").first.ok());
  EXPECT_TRUE(Contains(int_of("a").first.error().message, "x.json: /a: must be an integer in [1, 100000], got 1.9"))
      << int_of("a").first.error().message;
  EXPECT_FALSE(int_of("b").first.ok());
  EXPECT_TRUE(Contains(int_of("b").first.error().message, "got 4294967297")) << int_of("b").first.error().message;
  EXPECT_TRUE(int_of("c").first.ok());
  EXPECT_EQ(int_of("c").second, 1000);
  EXPECT_FALSE(int_of("g").first.ok());
  EXPECT_FALSE(int_of("h").first.ok());
  EXPECT_EQ(int_of("f").second, 7);
  EXPECT_EQ(int_of("absent").second, -12345);  // absent keeps the default
  // The seed is the settings table's row (0..2^63-1, as --seed): read into a uint64_t.
  auto seed_of = [&](const std::string& text, uint64_t* v) {
    const json s = json::parse("{\"seed\": " + text + "}");
    JsonFields f(s, "x.json", "");
    f.Setting(settings::kSeed, v);
    return f.status();
  };
  uint64_t v = 99;
  EXPECT_FALSE(seed_of("-1", &v).ok());  // -1 is not 18446744073709551615
  EXPECT_FALSE(seed_of("1.5", &v).ok());  // 1.5 is not 1
  EXPECT_FALSE(seed_of("\"1\"", &v).ok());
  EXPECT_FALSE(seed_of("18446744073709551615", &v).ok());  // beyond --seed's range
  EXPECT_EQ(v, 99u);
  EXPECT_TRUE(seed_of("4294967297", &v).ok());
  EXPECT_EQ(v, 4294967297ull);
  EXPECT_TRUE(seed_of("9223372036854775807", &v).ok());
  EXPECT_EQ(v, 9223372036854775807ull);
}

// A record reader's integer field (trials.jsonl, grasps.json, planned.json) is an exact integer
// in range: a float such as 9e55 used to reach a static_cast to int (undefined behaviour, the
// trials fuzzer's finding kept in tests/fuzz/regressions/trials).
TEST(HostileJson, RecordIntegersAreExactOrNamed) {
  const json j = json::parse(R"({"steps": 9e55, "ok": 1e3, "neg": -2, "frac": 2.5, "text": "7",
                                 "counts": [8, 89999999999999999999999999999999999999999999999999999999, 8]})");
  EXPECT_EQ(IntFieldOr(j, "absent", -1), -1);
  EXPECT_EQ(IntFieldOr(j, "ok", 0), 1000);
  EXPECT_EQ(IntFieldOr(j, "neg", 0), -2);
  for (const char* key : {"steps", "frac", "text"}) {
    try {
      IntFieldOr(j, key, 0);
      ADD_FAILURE() << key << " was read as an integer";
    } catch (const std::domain_error& e) {
      EXPECT_TRUE(Contains(e.what(), std::string("\"") + key + "\" must be an integer in")) << e.what();
    }
  }
  EXPECT_THROW(IntFieldOr(j, "neg", 0, 0), std::domain_error);  // below the field's minimum
  EXPECT_THROW(IntArrayFieldOr(j, "counts"), std::domain_error);
  EXPECT_THROW(IntArrayFieldOr(j, "ok"), std::domain_error);  // not an array
  EXPECT_TRUE(IntArrayFieldOr(j, "absent").empty());
  EXPECT_EQ(IntArrayFieldOr(json::parse(R"({"c": [0, 4, 8]})"), "c"), (std::vector<int>{0, 4, 8}));

  // Through the readers: a trial line whose contact count overflows is the line's named error,
  // and so is a grasp whose id does.
  Dir d;
  const auto trials = ReadTrialsJsonl(
      d.File("trials.jsonl", R"({"object": "box", "protocols": [{"protocol": "close", "contact_count": [8, 9e55]}]})"
                             "\n"));
  ASSERT_FALSE(trials.ok());
  EXPECT_EQ(trials.error().code, ErrorCode::kUnreadableFormat);
  EXPECT_TRUE(Contains(trials.error().message, "trials.jsonl:1: a trial record field has the wrong type"))
      << trials.error().message;
  EXPECT_TRUE(Contains(trials.error().message, "\"contact_count\"[1] must be an integer")) << trials.error().message;
  const auto whole = ReadTrialsJsonl(d.File("whole.jsonl", R"({"object": "box", "grasp_id": 3, "protocols": [{"steps": 77}]})"
                                                           "\n"));
  ASSERT_TRUE(whole.ok()) << whole.error().ToString();
  ASSERT_EQ(whole->size(), 1u);
  EXPECT_EQ((*whole)[0].grasp_id, 3);
  EXPECT_EQ((*whole)[0].protocols.at(0).steps, 77);
  const auto grasp = CandidateFromJson(json::parse(R"({"id": 1e300, "X_OG": [0, 0, 0, 1, 0, 0, 0]})"));
  ASSERT_FALSE(grasp.ok());
  EXPECT_TRUE(Contains(grasp.error().message, "\"id\" must be an integer in")) << grasp.error().message;
}

TEST(HostileJson, UnknownKeysAndRangesAreNamed) {
  const json j = json::parse(R"({"time_step": 0, "frobnicate": 1})");
  double dt = 0.004;
  JsonFields f(j, "sim.json", "/sim/world");
  f.Number("time_step", &dt, NumberRange::Positive(0.1), "s");
  const Status st = f.Finish();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kSchemaViolation);
  EXPECT_EQ(st.error().message, "sim.json: /sim/world/time_step: must be a number in (0, 0.1] s, got 0");
  EXPECT_EQ(dt, 0.004);
  JsonFields g(j, "sim.json", "/sim/world");
  g.Number("time_step", &dt, NumberRange::NonNegative(0.1));
  const Status unknown = g.Finish();
  ASSERT_FALSE(unknown.ok());
  EXPECT_TRUE(Contains(unknown.error().message, "sim.json: /sim/world/frobnicate: unknown key")) << unknown.error().message;
}

// ---------------------------------------------------------------------------------------
// Scenes.

TEST(HostileScene, PoseNested200000DeepIsALimit) {
  Dir dir;
  dir.File("box.obj", CubeObj(0.05));
  const auto r = LoadScene(dir.File("deep.scene.json", "{\"object\": {\"mesh\": \"box.obj\", \"pose\": " + Nested(200000) + "}}"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(r.error().message, "deep.scene.json")) << r.error().message;
}

TEST(HostileScene, StrictFieldsWithPointers) {
  Dir dir;
  dir.File("box.obj", CubeObj(0.05));
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {R"({"object": {"mesh": "box.obj"}, "obstacles": [{"type": "cylinder", "radius": -1, "length": 1}]})",
       "/obstacles/0/radius: must be a number in (0, 100000] m, got -1"},
      {R"({"object": {"mesh": 3}})", "/object/mesh: must be a string, got a number 3"},
      {R"({"object": {"mesh": "box.obj", "colour": "red"}})", "/object/colour: unknown key"},
      {R"({"object": {"mesh": "box.obj"}, "tabel": {"height": 0}})", "/tabel: unknown key"},
      {R"({"object": {"mesh": "box.obj", "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}})",
       "/object/pose/orientation: unknown key"},
      {R"({"object": {"mesh": "box.obj", "units": "inch"}})", "/object/units: must be one of mm, cm, m, got \"inch\""},
      {R"({"object": {"mesh": "box.obj"}, "obstacles": [{"type": "box", "size": [1, 0, 1]}]})",
       "/obstacles/0/size: must be an array of 3 numbers in (0, 100000]"},
      {R"({"object": {"mesh": "box.obj"}, "obstacles": [{"type": "pyramid"}]})",
       "/obstacles/0/type: must be one of box, cylinder, mesh"},
      {R"({"object": {"mesh": "box.obj"}, "table": {"height": 0, "height": 1}})", "/table/height: duplicate key"},
      {R"({"name": "x"})", "/object: is required"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.File("s.scene.json", c.text);
    const auto r = LoadScene(path);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().code, ErrorCode::kSchemaViolation) << c.text << " -> " << r.error().ToString();
    EXPECT_TRUE(Contains(r.error().message, path + ": " + c.message)) << c.text << " -> " << r.error().message;
  }
  // The documented form still reads.
  const auto ok = LoadScene(dir.File("ok.scene.json", R"({"name": "n", "comment": "c", "object": {"mesh": "box.obj",
      "units": "mm", "scale": 2, "pose": {"position": [0, 0, 0.1], "rpy": [0, 0, 0.5]}}, "table": {"height": 0},
      "obstacles": [{"type": "box", "name": "b", "size": [0.1, 0.1, 0.1], "pose": {"quaternion_wxyz": [1, 0, 0, 0]}}],
      "gripper": "parallel_jaw", "planning": {"sampling": "seed"}})"));
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_DOUBLE_EQ(ok->object_scale, 0.002);
  EXPECT_EQ(ok->obstacles.size(), 1u);
}

// ---------------------------------------------------------------------------------------
// URDF and gripper profiles.

std::string BundledUrdf() { return ReadFile(AssetDirectory() + "/grippers/parallel_jaw.urdf").value(); }

// A copy of the bundled parallel-jaw gripper in `dir` with `urdf` as its URDF text.
std::string GripperWith(const Dir& dir, const std::string& urdf, const std::string& name = "g") {
  dir.File(name + ".urdf", urdf);
  json profile = json::parse(ReadFile(AssetDirectory() + "/grippers/parallel_jaw.profile.json").value());
  profile["urdf"] = name + ".urdf";
  return dir.File(name + ".profile.json", profile.dump());
}

TEST(HostileUrdf, XmlNested200000DeepIsALimit) {
  const std::string deep = "<robot name=\"r\">" + [] {
    std::string s;
    for (int i = 0; i < 200000; ++i) s += "<a>";
    for (int i = 0; i < 200000; ++i) s += "</a>";
    return s;
  }() + "</robot>";
  const Status st = CheckUrdfText(deep, "deep.urdf");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kLimitExceeded);
  EXPECT_TRUE(Contains(st.error().message, "deeper than " + std::to_string(kMaxUrdfDepth))) << st.error().message;
  EXPECT_FALSE(ParseUrdfCaptured(deep).model);  // every caller is protected, not only LoadGripper
  Dir dir;
  const auto g = LoadGripper(GripperWith(dir, deep));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().code, ErrorCode::kLimitExceeded) << g.error().ToString();
  // Comments, CDATA and quoted '>' do not confuse the scan; the bundled URDF passes.
  EXPECT_TRUE(CheckUrdfText("<robot name=\"a>b\"><!-- <x><x><x> --><![CDATA[<y>]]><link name='l'/></robot>", "x").ok());
  EXPECT_TRUE(CheckUrdfText(BundledUrdf(), "parallel_jaw.urdf").ok());
}

TEST(HostileUrdf, ALongFixedChainAboveThePalmLoads) {
  constexpr int kChain = 100000;
  std::string chain;
  chain.reserve(kChain * 160);
  for (int i = 0; i < kChain; ++i) chain += "<link name=\"c" + std::to_string(i) + "\"/>";
  for (int i = 0; i < kChain; ++i) {
    const std::string child = i + 1 < kChain ? "c" + std::to_string(i + 1) : "palm";
    chain += "<joint name=\"cj" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"c" + std::to_string(i) +
             "\"/><child link=\"" + child + "\"/></joint>";
  }
  std::string urdf = BundledUrdf();
  const std::string open = "<robot name=\"parallel_jaw\">";
  ASSERT_NE(urdf.find(open), std::string::npos);
  urdf.insert(urdf.find(open) + open.size(), chain);
  Dir dir;
  const auto g = LoadGripper(GripperWith(dir, urdf));
  ASSERT_TRUE(g.ok()) << g.error().ToString();
  EXPECT_EQ(g->links.size(), static_cast<size_t>(kChain) + 5);
  EXPECT_EQ(g->links[g->root_link].name, "c0");
}

TEST(HostileUrdf, PackageUriThatClimbsOutIsRefused) {
  Dir dir;
  dir.File("pkgs/pkg/meshes/pad.obj", CubeObj(0.01));
  dir.File("secret.obj", CubeObj(0.01));
  std::string urdf = BundledUrdf();
  // The left pad's collision box becomes a mesh reached through "..".
  const std::string box = "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.02 0.004 0.02\"/></geometry>";
  ASSERT_NE(urdf.find(box), std::string::npos);
  auto with_mesh = [&](const std::string& uri) {
    std::string u = urdf;
    u.replace(u.find(box), box.size(),
              "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><mesh filename=\"" + uri + "\"/></geometry>");
    return u;
  };
  auto load = [&](const std::string& uri, const std::string& name) {
    const std::string profile = GripperWith(dir, with_mesh(uri), name);
    json p = json::parse(ReadFile(profile).value());
    p["package_paths"] = {"pkgs"};
    WriteFileAtomic(profile, p.dump());
    return LoadGripper(profile);
  };
  const auto escape = load("package://pkg/../../secret.obj", "escape");
  ASSERT_FALSE(escape.ok());
  EXPECT_TRUE(Contains(escape.error().message, "leaves its package 'pkg'")) << escape.error().message;
  const auto absolute = load("package://pkg/" + dir.Path("secret.obj"), "absolute");
  ASSERT_FALSE(absolute.ok());
  EXPECT_TRUE(Contains(absolute.error().message, "leaves its package")) << absolute.error().message;
  // Inside the package, ".." that stays inside is fine.
  const auto inside = load("package://pkg/meshes/../meshes/pad.obj", "inside");
  EXPECT_TRUE(inside.ok()) << inside.error().ToString();
}

TEST(HostileUrdf, XacroFileIsCalledXacro) {
  const std::string xacro =
      "<?xml version=\"1.0\"?>\n<!-- a ${comment} is ignored -->\n<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"g\">\n"
      "  <xacro:property name=\"w\" value=\"0.02\"/>\n  <link name=\"palm\"><visual><geometry><box size=\"${w} 0.1 0.1\"/>"
      "</geometry></visual></link>\n</robot>\n";
  Dir dir;
  const auto g = LoadGripper(GripperWith(dir, xacro));
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().code, ErrorCode::kInvalidUrdf);
  EXPECT_TRUE(Contains(g.error().message, "is a xacro file")) << g.error().message;
  EXPECT_TRUE(Contains(g.error().message, "xacro ")) << g.error().message;
  EXPECT_FALSE(Contains(g.error().message, "is not a joint")) << g.error().message;
}

TEST(HostileProfile, DeepAndDuplicateProfileJson) {
  Dir dir;
  std::string text = ReadFile(AssetDirectory() + "/grippers/parallel_jaw.profile.json").value();
  dir.File("parallel_jaw.urdf", BundledUrdf());
  const std::string dup = text.substr(0, text.rfind('}')) + ", \"friction\": 0.9}";
  const auto d = LoadGripper(dir.File("dup.profile.json", dup));
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kSchemaViolation);
  EXPECT_TRUE(Contains(d.error().message, "/friction: duplicate key")) << d.error().message;
  const auto deep = LoadGripper(dir.File("deep.profile.json", "{\"fingers\": " + Nested(200000) + "}"));
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().code, ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace graspcheck
