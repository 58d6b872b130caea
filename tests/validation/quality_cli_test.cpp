// `graspcheck quality` end to end: the closed-form soft pinch, the default contact model (soft), the
// reference flag, and bad inputs giving clear errors with non-zero exit codes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace graspcheck {
namespace {
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
// JSON prints doubles with 17 significant digits (round trip), so values survive exactly; the
// closed form itself is met to roundoff of the hull facets.
constexpr double kClosedFormTol = 1e-12;

struct ToolRun {
  int exit_code;
  std::string out;
  std::string err;
};

class QualityCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("graspcheck_quality_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  ToolRun Run(const std::string& args) {
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    const int status = std::system((std::string(GRASPCHECK_BINARY) + " quality " + args + " >" + out + " 2>" + err).c_str());
    auto slurp = [](const std::string& p) {
      std::ifstream f(p);
      std::stringstream ss;
      ss << f.rdbuf();
      return ss.str();
    };
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  fs::path dir_;
};

// Two contacts pinching through the COM along x at +-a.
std::string Pinch(double a, const std::string& extra) {
  std::ostringstream s;
  s.precision(17);
  s << "{\"mu\": 0.5, \"edges\": 8, \"com\": [0, 0, 0], \"rho\": " << a << extra
    << ", \"contacts\": [{\"position\": [" << a << ", 0, 0], \"normal\": [-1, 0, 0]},"
    << " {\"position\": [" << -a << ", 0, 0], \"normal\": [1, 0, 0]}]}";
  return s.str();
}

TEST_F(QualityCli, SoftPinchMatchesTheClosedForm) {
  const double a = 0.04, gamma = 0.01, mu = 0.5;
  const ToolRun r = Run(Write("soft.json", Pinch(a, ", \"model\": \"soft\", \"torsional\": 0.01")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double c = std::cos(kPi / 8), s2 = 1 + mu * mu;
  const double expected = 1 / std::sqrt(s2 * (1 + 2 / (mu * mu * c * c)) + (a / gamma) * (a / gamma));
  EXPECT_TRUE(j["force_closure"].get<bool>());
  EXPECT_NEAR(j["epsilon"].get<double>(), expected, kClosedFormTol);
  EXPECT_GE(j["epsilon_inf"].get<double>(), j["epsilon"].get<double>());
  EXPECT_GT(j["volume"].get<double>(), 0);
  EXPECT_EQ(j["parameters"]["model"], "soft");
  EXPECT_EQ(j["parameters"]["edges"], 8);
  EXPECT_DOUBLE_EQ(j["parameters"]["torsional"].get<double>(), gamma);
  EXPECT_DOUBLE_EQ(j["parameters"]["rho"].get<double>(), a);
  EXPECT_EQ(j["wrench_count"], 20);
  // The qhull reference prints the same epsilon.
  const ToolRun ref = Run(Write("soft.json", Pinch(a, ", \"model\": \"soft\", \"torsional\": 0.01")) + " --reference");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  EXPECT_NEAR(nlohmann::json::parse(ref.out)["epsilon"].get<double>(), expected, kClosedFormTol);
}

// The hard-point pinch, now named explicitly: the default model is the table's soft finger
// (docs/cli.md), as in plan and the suite (this test used to run with no "model").
TEST_F(QualityCli, HardPointPinchIsNotForceClosure) {
  const ToolRun r = Run(Write("hard.json", Pinch(0.04, ", \"model\": \"point\"")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["model"], "point");
  EXPECT_FALSE(j["force_closure"].get<bool>());  // two hard contacts cannot resist torsion
  EXPECT_EQ(j["epsilon"].get<double>(), 0.0);
  EXPECT_EQ(j["wrench_count"], 16);
}

// No "model": the soft finger, which resists torsion, so the same pinch is force closure.
TEST_F(QualityCli, DefaultModelIsTheTablesSoftFinger) {
  const ToolRun r = Run(Write("default.json", Pinch(0.04, "")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["model"], "soft");
  EXPECT_TRUE(j["force_closure"].get<bool>());
  EXPECT_EQ(j["wrench_count"], 20);  // 8 cone edges + 2 torsion wrenches per contact
}

TEST_F(QualityCli, PatchPinchIsForceClosure) {
  std::string contacts;
  for (int side = 0; side < 2; ++side)
    for (double y : {-0.01, 0.01})
      for (double z : {-0.01, 0.01}) {
        std::ostringstream c;
        c << (contacts.empty() ? "" : ",") << "{\"position\": [" << (side ? -0.03 : 0.03) << ", " << y << ", " << z
          << "], \"normal\": [" << (side ? 1 : -1) << ", 0, 0], \"finger\": " << side << ", \"weight\": 0.25}";
        contacts += c.str();
      }
  const ToolRun r = Run(Write("patch.json", "{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": 0.05, \"model\": \"patch\", "
                                            "\"contacts\": [" + contacts + "]}") + " --no-volume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["force_closure"].get<bool>());
  EXPECT_GT(j["epsilon"].get<double>(), 0);
  EXPECT_TRUE(j["volume"].is_null());
}

TEST_F(QualityCli, BadInputsFailClearly) {
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {"{not json", "not valid JSON"},
      {"{\"com\": [0,0,0], \"rho\": 0.05, \"contacts\": []}", "missing field \"mu\""},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "missing field \"rho\""},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": 0.05, \"contacts\": [{\"normal\": [1,0,0]}]}", "contacts[0].position"},
      {"{\"mu\": 0.5, \"com\": [0,0], \"rho\": 0.05, \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "com must be"},
      {"{\"mu\": NaN, \"com\": [0,0,0], \"rho\": 0.05, \"contacts\": []}", "not valid JSON"},
      {"{\"mu\": 1e999, \"com\": [0,0,0], \"rho\": 0.05, \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "number overflow"},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": -1, \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "rho"},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": 0.05, \"model\": \"glue\", \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "unknown contact model"},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": 0.05, \"contacts\": [{\"position\": [0,0,0], \"normal\": [0,0,0]}]}", "zero length"},
      {"{\"mu\": 0.5, \"com\": [0,0,0], \"rho\": 0.05, \"edges\": 2, \"contacts\": [{\"position\": [0,0,0], \"normal\": [1,0,0]}]}", "edges"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const ToolRun r = Run(Write("bad" + std::to_string(i++) + ".json", c.text));
    EXPECT_NE(r.exit_code, 0) << c.text;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.text;
  }
  const ToolRun missing = Run((dir_ / "absent.json").string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
  EXPECT_EQ(Run("").exit_code, 2);  // usage
}

}  // namespace
}  // namespace graspcheck
