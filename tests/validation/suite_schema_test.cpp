// Suite files are validated before any work (issue 18): exact types, documented ranges, unknown
// and duplicate keys, unknown protocols and planner keys, all named with the file and the JSON
// pointer. A typo never silently changes an experiment.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/json_util.h"
#include "planner/settings.h"
#include "validation/suite.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class SuiteSchema : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("suite_schema_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    ASSERT_TRUE(MakeDirectories(dir_).ok());
    ASSERT_TRUE(WriteFileAtomic(dir_ + "/box.obj", ReadFile(AssetDirectory() + "/objects/box.obj").value()).ok());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A valid suite with `extra` ("\"key\": value, ...") added at its top level.
  Expected<Suite> Load(const std::string& extra) {
    const std::string text = "{\"objects\": [{\"name\": \"box\", \"mesh\": \"box.obj\"}], \"grippers\": [\"parallel_jaw\"]" +
                             (extra.empty() ? "" : ", " + extra) + "}";
    const std::string path = dir_ + "/s.json";
    EXPECT_TRUE(WriteFileAtomic(path, text).ok());
    return LoadSuite(path, AssetDirectory());
  }
  void ExpectRefused(const std::string& extra, const std::string& message) {
    const auto s = Load(extra);
    ASSERT_FALSE(s.ok()) << extra;
    EXPECT_EQ(s.error().code, ErrorCode::kSchemaViolation) << extra << " -> " << s.error().ToString();
    EXPECT_TRUE(Contains(s.error().message, dir_ + "/s.json: " + message)) << extra << " -> " << s.error().message;
  }
  std::string dir_;
};

TEST_F(SuiteSchema, TheBaseSuiteLoads) {
  const auto s = Load("\"seed\": 9223372036854775807, \"candidates\": 1e3");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->seed, 9223372036854775807ull);
  EXPECT_EQ(s->candidates, 1000);
}

TEST_F(SuiteSchema, DuplicateKeysAreErrors) {
  ExpectRefused("\"candidates\": 10, \"candidates\": 20", "/candidates: duplicate key");
}

TEST_F(SuiteSchema, NumbersAreNotCoerced) {
  ExpectRefused("\"candidates\": 4294967297", "/candidates: must be an integer in [1, 100000], got 4294967297");
  ExpectRefused("\"grasps_per_object\": 1.9", "/grasps_per_object: must be an integer in [1, 100000], got 1.9");
  ExpectRefused("\"seed\": -1", "/seed: must be an integer in [0, 9223372036854775807], got -1");
  ExpectRefused("\"seed\": 1.5", "/seed: must be an integer in [0, 9223372036854775807], got 1.5");
  // --seed's range: a suite's seed must be one `plan --seed` can repeat.
  ExpectRefused("\"seed\": 18446744073709551615", "/seed: must be an integer in [0, 9223372036854775807]");
  ExpectRefused("\"snapshots\": 1", "/snapshots: must be true or false, got a number 1");
}

TEST_F(SuiteSchema, UnknownNamesAreErrors) {
  ExpectRefused("\"planner\": {\"frobnicate\": 1}", "/planner/frobnicate: unknown key");
  ExpectRefused("\"protocols\": [\"close\", \"bogus\"]", "/protocols/1: unknown protocol 'bogus'");
  ExpectRefused("\"strategy\": \"fastest\"", "/strategy: must be one of exhaustive, first-feasible");
  ExpectRefused("\"objects\": []", "/objects: duplicate key");  // the base suite has its own "objects"
  const std::string path = dir_ + "/o.json";
  ASSERT_TRUE(WriteFileAtomic(path, R"({"objects": [{"mesh": "box.obj", "colour": 1}]})").ok());
  const auto s = LoadSuite(path, AssetDirectory());
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.error().message, path + ": /objects/0/colour: unknown key")) << s.error().message;
}

TEST_F(SuiteSchema, InvalidValuesAreErrors) {
  ExpectRefused("\"sim\": {\"time_step\": 0}", "/sim/time_step: must be a number in (0, 0.1] s, got 0");
  ExpectRefused("\"sim\": {\"time_step\": -1}", "/sim/time_step: must be a number in (0, 0.1] s, got -1");
  ExpectRefused("\"sim\": {\"density\": -1000}", "/sim/density: must be a number in (0, 100000] kg/m^3");
  ExpectRefused("\"sim\": {\"solver_iterations\": 1e12}", "/sim/solver_iterations: must be an integer in [1, 100000]");
  ExpectRefused("\"sim\": {\"wrench_directions\": 0}", "/sim/wrench_directions: must be an integer in [1, 1000]");
  ExpectRefused("\"sim\": {\"shake_duration\": 1e9}", "/sim/shake_duration: must be a number in (0, 60] s");
  ExpectRefused("\"sim\": {\"gravity6_hold_time\": -5}", "/sim/gravity6_hold_time: must be a number in (0, 60] s");
  ExpectRefused("\"planner\": {\"edges\": 0}", "/planner/edges: must be an integer in [3, 64], got 0");
  ExpectRefused("\"planner\": {\"edges\": 1000000}", "/planner/edges: must be an integer in [3, 64], got 1000000");
  ExpectRefused("\"planner\": {\"mu\": -1}", "/planner/mu: must be a number in (0, 10], got -1");
  // 0 would be replaced by the gripper's friction without a word (plan's "not given").
  ExpectRefused("\"planner\": {\"mu\": 0}", "/planner/mu: must be a number in (0, 10], got 0");
  ExpectRefused("\"planner\": {\"order\": \"biggest\"}", "/planner/order: must be one of volume, com, tree");
}

TEST_F(SuiteSchema, MemoryLimitsAreNamed) {
  ExpectRefused("\"bootstrap_samples\": 2e9", "/bootstrap_samples: must be an integer in [0, 100000]");
  ExpectRefused("\"reliability_bins\": 1e9", "/reliability_bins: must be an integer in [1, 1000]");
}

// The suite's numbers are planner/settings.h's rows (the flags' ranges, docs/cli.md): each end of
// every row's range loads, one step beyond it is refused, naming the row's range.
TEST_F(SuiteSchema, RangesAreTheSettingsTable) {
  struct Key {
    const char* block;  // "" top level, else "planner" or "sim"
    const char* key;
  };
  const std::vector<Key> int_keys = {{"", "candidates"},        {"", "grasps_per_object"}, {"", "image_width"},
                                     {"", "image_height"},      {"", "bootstrap_samples"}, {"", "reliability_bins"},
                                     {"planner", "edges"},      {"planner", "max_parts"},  {"sim", "solver_iterations"},
                                     {"sim", "wrench_directions"}};
  const std::vector<Key> real_keys = {{"planner", "mu"},       {"planner", "lambda_rel"}, {"sim", "time_step"},
                                      {"sim", "density"},      {"sim", "friction"},       {"sim", "grip_force"},
                                      {"sim", "gravity6_hold_time"}, {"sim", "shake_duration"}};
  auto row_of = [](const auto& rows, const std::string& key) {
    for (const auto& r : rows)
      if (key == r.key) return r;
    ADD_FAILURE() << key << " is not a row of planner/settings.h";
    return rows.front();
  };
  auto entry = [](const Key& k, const std::string& value) {
    const std::string kv = "\"" + std::string(k.key) + "\": " + value;
    return *k.block ? "\"" + std::string(k.block) + "\": {" + kv + "}" : kv;
  };
  auto pointer = [](const Key& k) { return (*k.block ? "/" + std::string(k.block) : std::string()) + "/" + k.key; };
  for (const Key& k : int_keys) {
    const IntSetting s = row_of(AllIntSettings(), k.key);
    const std::string range = "must be an integer in [" + std::to_string(s.min) + ", " + std::to_string(s.max) + "]";
    for (int64_t ok : {s.min, s.max}) {
      const auto suite = Load(entry(k, std::to_string(ok)));
      EXPECT_TRUE(suite.ok()) << k.key << " " << ok << ": " << (suite ? "" : suite.error().message);
    }
    ExpectRefused(entry(k, std::to_string(s.min - 1)), pointer(k) + ": " + range);
    ExpectRefused(entry(k, std::to_string(s.max + 1)), pointer(k) + ": " + range);
  }
  auto text = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  for (const Key& k : real_keys) {
    const RealSetting s = row_of(AllRealSettings(), k.key);
    const std::string range = "must be a number in " + NumberRange::Of(s).ToString();
    const auto at_max = Load(entry(k, text(s.max)));
    EXPECT_TRUE(at_max.ok()) << k.key << ": " << (at_max ? "" : at_max.error().message);
    if (s.min_open) {
      ExpectRefused(entry(k, text(s.min)), pointer(k) + ": " + range);
    } else {
      const auto at_min = Load(entry(k, text(s.min)));
      EXPECT_TRUE(at_min.ok()) << k.key << ": " << (at_min ? "" : at_min.error().message);
      ExpectRefused(entry(k, text(s.min - 1e-6)), pointer(k) + ": " + range);
    }
    ExpectRefused(entry(k, text(s.max * 1.000001)), pointer(k) + ": " + range);
  }
  // The mesh scale of a suite's object is the --scale row.
  const std::string path = dir_ + "/scaled.json";
  ASSERT_TRUE(WriteFileAtomic(path, "{\"objects\": [{\"mesh\": \"box.obj\", \"scale\": " + text(settings::kScale.max * 1.000001) +
                                        "}], \"grippers\": [\"parallel_jaw\"]}")
                  .ok());
  const auto scaled = LoadSuite(path, AssetDirectory());
  ASSERT_FALSE(scaled.ok());
  EXPECT_TRUE(Contains(scaled.error().message, "/objects/0/scale: must be a number in " + NumberRange::Of(settings::kScale).ToString()))
      << scaled.error().message;
}

TEST_F(SuiteSchema, DeepNestingIsALimit) {
  const auto s = Load("\"planner\": {\"order\": " + std::string(200000, '[') + std::string(200000, ']') + "}");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kLimitExceeded);
}

TEST_F(SuiteSchema, TheRecordedFormReadsBack) {
  const auto s = Load("\"planner\": {\"mu\": 0.4, \"edges\": 6}, \"sim\": {\"time_step\": 0.002}, \"seed\": 3");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  const auto back = SuiteFromJson(ToJson(*s), dir_, AssetDirectory(), "run.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  // The same experiment: objects resolve to the same files, every setting is the same.
  ASSERT_EQ(back->objects.size(), 1u);
  EXPECT_EQ(fs::weakly_canonical(back->objects[0].mesh_path), fs::weakly_canonical(s->objects[0].mesh_path));
  nlohmann::json a = ToJson(*s), b = ToJson(*back);
  for (auto* j : {&a, &b}) {
    j->erase("source");  // where the suite was read from, not what it says
    j->erase("objects");
  }
  EXPECT_EQ(a, b);
}

// Every bundled suite passes the strict reader.
TEST_F(SuiteSchema, BundledSuitesAreValid) {
  for (const auto& e : fs::directory_iterator(AssetDirectory() + "/suites")) {
    if (e.path().extension() != ".json") continue;
    const auto s = LoadSuite(e.path().string(), AssetDirectory());
    EXPECT_TRUE(s.ok()) << e.path() << ": " << s.error().ToString();
  }
}

}  // namespace
}  // namespace graspcheck
