#include "validation/suite.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "planner/file_io.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
const std::string kAssets = std::string(GRASPCHECK_SOURCE_DIR) + "/assets";

TEST(Suite, BundledDefaultListsEveryObjectWithBothGrippers) {
  auto s = LoadSuite(kAssets + "/suites/default.json", kAssets);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  auto index = DefaultSuite(kAssets);
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(s->objects.size(), index->objects.size());
  EXPECT_GE(s->objects.size(), 4u);
  for (const auto& o : s->objects) EXPECT_TRUE(fs::exists(o.mesh_path)) << o.mesh_path;
  EXPECT_EQ(s->grippers, (std::vector<std::string>{"parallel_jaw", "three_contact"}));
  const auto units = SuiteUnits(*s);
  EXPECT_EQ(units.size(), 2 * s->objects.size());
  EXPECT_EQ(units[1].key, s->objects[0].name + "__three_contact");
}

TEST(Suite, SmallSuiteResolvesPathsAgainstItsFolder) {
  auto s = LoadSuite(kAssets + "/suites/small.json", kAssets);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  ASSERT_EQ(s->objects.size(), 3u);
  EXPECT_TRUE(fs::exists(s->objects[0].mesh_path)) << s->objects[0].mesh_path;
  EXPECT_EQ(s->protocols, (std::vector<std::string>{"close", "gravity6"}));
}

TEST(Suite, BadSuitesGetNamedErrors) {
  const std::string dir = (fs::temp_directory_path() / ("suite_test_" + std::to_string(::getpid()))).string();
  ASSERT_TRUE(MakeDirectories(dir).ok());
  auto write = [&](const std::string& text) {
    WriteFileAtomic(dir + "/s.json", text);
    return LoadSuite(dir + "/s.json", kAssets);
  };
  EXPECT_EQ(write("{\"objcts\": []}").error().code, ErrorCode::kSchemaViolation);   // typo
  EXPECT_EQ(write("{not json").error().code, ErrorCode::kUnreadableFormat);
  EXPECT_EQ(write("{\"objects\": [{\"name\": \"a\"}]}").error().code, ErrorCode::kSchemaViolation);
  EXPECT_EQ(write("{\"objects\": [\"a.obj\", \"b/a.obj\"]}").error().code, ErrorCode::kSchemaViolation);  // dup
  EXPECT_EQ(write("{\"grasps_per_object\": 0}").error().code, ErrorCode::kSchemaViolation);
  EXPECT_EQ(write("{\"seed\": \"x\"}").error().code, ErrorCode::kSchemaViolation);
  EXPECT_EQ(LoadSuite(dir + "/missing.json", kAssets).error().code, ErrorCode::kFileNotFound);
  // Protocol names are the registry's (sim/protocol_registry.h); the error names the known ones,
  // as a schema error with the value's JSON pointer (issue 18).
  auto protocol = write("{\"protocols\": [\"close\", \"gravity\"]}");
  ASSERT_FALSE(protocol.ok());
  EXPECT_EQ(protocol.error().code, ErrorCode::kSchemaViolation);
  EXPECT_NE(protocol.error().message.find("s.json: /protocols/1: unknown protocol 'gravity' (known: close, gravity6, shake, "
                                          "wrench, lift)"),
            std::string::npos)
      << protocol.error().message;
  EXPECT_TRUE(write("{\"protocols\": [\"lift\", \"close\"]}").ok());
  auto ok = write("{\"objects\": [{\"mesh\": \"m.stl\", \"units\": \"mm\"}], \"grippers\": [\"parallel_jaw\"]}");
  ASSERT_TRUE(ok.ok());
  EXPECT_DOUBLE_EQ(ok->objects[0].scale, 0.001);
  EXPECT_EQ(ok->objects[0].name, "m");
  EXPECT_EQ(ok->objects[0].mesh_path, dir + "/m.stl");
  fs::remove_all(dir);
}

// Results must reproduce from another clone: the recorded suite holds no path of this
// clone, and it reads back against another asset folder to the same suite and hashes.
TEST(Suite, RecordedSuiteIsRelativeToTheAssetsAndReadsBackInAnotherClone) {
  auto s = LoadSuite(kAssets + "/suites/default.json", kAssets);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  const nlohmann::json recorded = ToJson(*s);
  EXPECT_EQ(recorded.dump().find(GRASPCHECK_SOURCE_DIR), std::string::npos) << recorded.dump(1);
  EXPECT_EQ(recorded["source"], "suites/default.json");
  EXPECT_EQ(recorded["source_root"], "assets");
  for (const auto& o : recorded["objects"]) {
    EXPECT_EQ(o["root"], "assets") << o.dump();
    EXPECT_EQ(o["mesh"].get<std::string>().rfind("objects/", 0), 0u) << o.dump();
    EXPECT_EQ(o["file_hash"].get<std::string>().size(), 16u) << o.dump();
  }
  // "Another clone": a copy of the assets elsewhere.
  const fs::path clone = fs::temp_directory_path() / ("suite_clone_" + std::to_string(::getpid()));
  fs::remove_all(clone);
  fs::create_directories(clone / "assets");
  fs::copy(kAssets + "/objects", clone / "assets" / "objects", fs::copy_options::recursive);
  fs::copy(kAssets + "/suites", clone / "assets" / "suites", fs::copy_options::recursive);
  const std::string other_assets = (clone / "assets").string();
  auto back = SuiteFromJson(recorded, RecordedSuiteFolder(recorded, other_assets), other_assets);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  ASSERT_EQ(back->objects.size(), s->objects.size());
  for (size_t k = 0; k < s->objects.size(); ++k) {
    EXPECT_EQ(back->objects[k].mesh_path.rfind(other_assets, 0), 0u) << back->objects[k].mesh_path;
    EXPECT_TRUE(fs::exists(back->objects[k].mesh_path));
    EXPECT_EQ(back->objects[k].file_hash, s->objects[k].file_hash);
  }
  back->source = other_assets + "/suites/default.json";
  EXPECT_EQ(ToJson(*back).dump(), recorded.dump());
  // A changed mesh changes the recorded suite (so resume and merge refuse to mix them).
  WriteFileAtomic(back->objects[0].mesh_path, ReadFile(back->objects[0].mesh_path).value() + "# edited\n");
  auto edited = SuiteFromJson(recorded, RecordedSuiteFolder(recorded, other_assets), other_assets);
  ASSERT_TRUE(edited.ok());
  edited->source = back->source;
  EXPECT_NE(ToJson(*edited).dump(), recorded.dump());
  fs::remove_all(clone);
}

// A user's suite records its meshes relative to the suite file.
TEST(Suite, UserMeshesAreRecordedRelativeToTheSuiteFile) {
  const fs::path dir = fs::temp_directory_path() / ("suite_user_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  fs::copy_file(kAssets + "/objects/box.obj", dir / "meshes" / "box.obj");
  WriteFileAtomic((dir / "s.json").string(), "{\"objects\": [\"meshes/box.obj\"], \"grippers\": [\"parallel_jaw\"]}");
  auto s = LoadSuite((dir / "s.json").string(), kAssets);
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  const nlohmann::json recorded = ToJson(*s);
  EXPECT_EQ(recorded["objects"][0]["mesh"], "meshes/box.obj");
  EXPECT_EQ(recorded["objects"][0]["root"], "suite");
  EXPECT_EQ(recorded["objects"][0]["file_hash"], HashFileHex(kAssets + "/objects/box.obj"));
  auto back = SuiteFromJson(recorded, RecordedSuiteFolder(recorded, kAssets), kAssets);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_TRUE(fs::equivalent(back->objects[0].mesh_path, dir / "meshes" / "box.obj"));
  fs::remove_all(dir);
}

TEST(Suite, UnitSeedsDependOnTheKeyNotTheOrder) {
  Suite a;
  a.objects = {{"box", "box.obj", "", 1, ""}, {"mug", "mug.obj", "", 1, ""}};
  Suite b = a;
  std::swap(b.objects[0], b.objects[1]);
  const auto ua = SuiteUnits(a), ub = SuiteUnits(b);
  for (const auto& u : ua)
    for (const auto& v : ub)
      if (u.key == v.key) {
        EXPECT_EQ(u.seed, v.seed);
      }
}

}  // namespace
}  // namespace graspcheck

namespace graspcheck {
namespace {

TEST(GripperStem, OneNameForAGripperHoweverTheSuiteNamesIt) {
  EXPECT_EQ(GripperStem("parallel_jaw"), "parallel_jaw");
  EXPECT_EQ(GripperStem("grippers/parallel_jaw.urdf"), "parallel_jaw");
  EXPECT_EQ(GripperStem("/home/me/my_franka.profile.json"), "my_franka");
  EXPECT_EQ(GripperStem("my_franka.json"), "my_franka");
  EXPECT_EQ(GripperStem(".profile.json"), ".profile") << "a name that is only the suffix keeps it";
  // The unit key uses the same name, so that the folder, the CSV and the report agree.
  Suite s;
  s.objects.resize(1);
  s.objects[0].name = "mug";
  s.grippers = {"/home/me/my_franka.profile.json"};
  const auto units = SuiteUnits(s);
  ASSERT_EQ(units.size(), 1u);
  EXPECT_EQ(units[0].key, "mug__my_franka");
}

}  // namespace
}  // namespace graspcheck
