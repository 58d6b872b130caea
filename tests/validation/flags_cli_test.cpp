// The command line as issue 12 / 18 list it: -h on every command, short flags, typed and
// range-checked values, repeated and unknown flags, boolean values, shell completion. Every
// mistake is a named usage error with exit code 2 (docs/cli.md).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;

const std::string kBox = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";

std::string Temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("graspcheck_flags_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

TEST(FlagsCli, EveryCommandHasHelp) {
  for (const char* command : {"plan", "validate", "run", "render object", "render sheet", "quality", "decompose",
                              "gripper", "inspect", "calibrate", "make-assets", "merge", "regress", "completion"}) {
    for (const char* flag : {"-h", "--help"}) {
      const CliRun r = testing::RunGraspcheck(std::string(command) + " " + flag);
      EXPECT_EQ(r.code, 0) << command << " " << flag << ": " << r.out;
      EXPECT_NE(r.out.find("graspcheck"), std::string::npos) << command << ": " << r.out;
      EXPECT_NE(r.out.find("-h,--help"), std::string::npos) << command << ": " << r.out;
    }
  }
  EXPECT_EQ(testing::RunGraspcheck("-h").code, 0);
}

// The values the issues list, each a named error with exit code 2, and the value it names.
TEST(FlagsCli, BadValuesAreNamedUsageErrors) {
  const std::string out = Temp("bad");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"plan " + kBox + " -o " + out + " --candidates 1e8", "--candidates must be an integer in 1..100000"},
      {"plan " + kBox + " -o " + out + " --candidates 100000000", "--candidates must be an integer in 1..100000, got 100000000"},
      {"plan " + kBox + " -o " + out + " --candidates 4294967297", "got 4294967297"},
      {"plan " + kBox + " -o " + out + " --candidates 1.5", "written without fraction or exponent"},
      {"plan " + kBox + " -o " + out + " --edges 4294967299", "--edges must be an integer in 3..64, got 4294967299"},
      {"plan " + kBox + " -o " + out + " --seed 99999999999999999999", "beyond 64 bits"},
      {"plan " + kBox + " -o " + out + " --seed -1", "--seed must be an integer in 0.."},
      {"plan " + kBox + " -o " + out + " --mu -1", "--mu must be a number in (0, 10]"},
      {"plan " + kBox + " -o " + out + " --contact-model wobbly", "--contact-model must be one of point|soft|patch"},
      {"validate x.json -o " + out + " --time-step 0", "--time-step must be a number in (0, 0.1] s, got 0"},
      {"validate x.json -o " + out + " --density -1000", "--density must be a number in (0, 100000]"},
      {"validate x.json -o " + out + " --iterations 1e12", "--iterations must be an integer in 1..100000"},
      {"validate x.json -o " + out + " --jobs 0", "--jobs must be an integer in 1..256"},
      {"run --jobs 2.5 -o " + out, "--jobs must be an integer"},
      {"run -o " + out + " --progress-period 0", "--progress-period must be a number in (0, 86400]"},
      {"render object " + kBox + " -o " + out + "/a.png --supersample 8 --width 32768 --height 8192", "too large"},
      {"decompose --evaluate " + kBox + " " + kBox + " --grid 100000", "--grid must be an integer in 4..1024"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = testing::RunGraspcheck(c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("bad_value: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  }
}

TEST(FlagsCli, ShortFlagsRepeatedFlagsUnknownFlagsAndMissingValues) {
  const std::string out = Temp("short");
  // Short and long spellings are the same flag (-n is --candidates, -o is --out).
  CliRun r = testing::RunGraspcheck("plan " + kBox + " -n 30 -s 2 -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("30 candidates"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " --candidates=30 --candidates 40 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("flag_repeated: --candidates is given 2 times"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " -n 30 --candidates 40 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("flag_repeated"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " --candidtes 30 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown_flag: unknown flag --candidtes (did you mean --candidates?)"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " --frobnicate 1 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown flag --frobnicate"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("did you mean"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " -o");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing_value: "), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan " + kBox + " " + kBox + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("too_many_arguments"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("plan -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing_argument: plan needs INPUT"), std::string::npos) << r.out;
  // `run -j 2` used to fail with "run takes at most one SUITE".
  r = testing::RunGraspcheck("run -j 2 -o " + out + " --report-only /nonexistent");
  EXPECT_NE(r.code, 2) << r.out;
  EXPECT_EQ(r.out.find("at most one SUITE"), std::string::npos) << r.out;
}

// --overwrite=false does not overwrite; --strict=0 is not strict; a value that is not a
// boolean is an error.
TEST(FlagsCli, BooleanFlagsHonourTheirValue) {
  const std::string out = Temp("unfinished");
  { std::ofstream(out + "/run.json") << "{}"; }  // an unfinished run: run.json without summary.json
  for (const char* flag : {"--overwrite=false", "--overwrite=0", "--overwrite=no"}) {
    const CliRun r = testing::RunGraspcheck(std::string("run small ") + flag + " --progress none -o " + out);
    EXPECT_EQ(r.code, 2) << flag << ": " << r.out;
    EXPECT_NE(r.out.find("holds an unfinished run"), std::string::npos) << flag << ": " << r.out;
    EXPECT_TRUE(fs::exists(out + "/run.json")) << flag;
  }
  CliRun r = testing::RunGraspcheck("run small --overwrite=maybe -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad_value: --overwrite takes no value, or one of true, false"), std::string::npos) << r.out;
  r = testing::RunGraspcheck("run small --strict=2 -o " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  // A bare switch and an explicit true are the same: --json prints JSON either way.
  for (const char* flag : {"--json", "--json=true", "--json=1"}) {
    r = testing::RunGraspcheck(std::string("inspect ") + kBox + " " + flag);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.rfind("{", 0), 0u) << flag << ": " << r.out;
  }
  r = testing::RunGraspcheck(std::string("inspect ") + kBox + " --json=false");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("mesh ", 0), 0u) << r.out;
}

TEST(FlagsCli, BashCompletionListsCommandsAndFlags) {
  const CliRun r = testing::RunGraspcheck("completion bash");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* word : {"complete -o filenames -F _graspcheck graspcheck", "plan) flags=", "--candidates",
                           "--time-step", "--overwrite", "decomposition", "--snapshot"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  // It is valid bash.
  const std::string script = Temp("completion") + "/graspcheck.bash";
  { std::ofstream(script) << r.out; }
  EXPECT_EQ(testing::RunShell("bash -n " + script).code, 0);
  EXPECT_EQ(testing::RunGraspcheck("completion zsh").code, 2);
}

}  // namespace
}  // namespace graspcheck
