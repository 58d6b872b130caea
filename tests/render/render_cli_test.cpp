// graspcheck render from the command line: figures from bundled files, and clear errors.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "render/image.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;

CliRun Graspcheck(const std::string& args) { return testing::RunGraspcheck(args); }

std::string Asset(const std::string& rel) { return std::string(GRASPCHECK_SOURCE_DIR) + "/assets/" + rel; }

std::string Out(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("graspcheck_render_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(RenderCli, AxesFigureWithDpi) {
  const std::string out = Out("axes.png");
  const CliRun r = Graspcheck("render axes " + Asset("objects/mug.obj") + " --out " + out +
                           " --width 320 --height 240 --dpi 200 --supersample 1");
  ASSERT_EQ(r.code, 0) << r.out;
  auto img = ReadPng(out);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  EXPECT_EQ(img->width, 320);
  EXPECT_EQ(img->height, 240);
  EXPECT_NEAR(ReadPngDpi(out).value(), 200.0, 0.02);  // pHYs holds whole pixels per metre
}

TEST(RenderCli, DecompositionFromAMeshAndGripper) {
  CliRun r = Graspcheck("render decomposition " + Asset("objects/u_bracket.obj") + " --out " + Out("dec.png") +
                     " --width 200 --height 150 --supersample 1 --view front");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("components"), std::string::npos);
  // The same decomposition as `decompose` with its concavity defaults (one table:
  // planner/settings.h): the same concavity limit ("lambda 0.00131 m" against "lambda 1.31 mm";
  // 0.0026 m before). A concavity flag selects that mode: with none, decompose cuts within the
  // simulator's fidelity budget instead (issue 13, docs/acd.md).
  const CliRun d = Graspcheck("decompose " + Asset("objects/u_bracket.obj") + " --concavity midpoint --out " + Out("dec_parts"));
  ASSERT_EQ(d.code, 0) << d.out;
  const auto number_after = [](const std::string& text, const std::string& key) {
    const size_t at = text.find(key);
    return at == std::string::npos ? -1.0 : std::atof(text.c_str() + at + key.size());
  };
  const double lambda_m = number_after(r.out, "components (lambda "), lambda_mm = number_after(d.out, "(lambda ");
  ASSERT_GT(lambda_m, 0) << r.out;
  ASSERT_GT(lambda_mm, 0) << d.out;
  EXPECT_NEAR(lambda_m * 1000, lambda_mm, 0.01) << r.out << "\n" << d.out;
  r = Graspcheck("render gripper parallel_jaw --opening closed --out " + Out("g.png") + " --width 200 --height 150 --supersample 1");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(RenderCli, ExplicitCamera) {
  const CliRun r = Graspcheck("render object " + Asset("objects/box.obj") + " --out " + Out("cam.png") +
                           " --width 100 --height 100 --supersample 1 --camera 0.5,-0.5,0.4,0,0,0.02");
  EXPECT_EQ(r.code, 0) << r.out;
  const CliRun bad = Graspcheck("render object " + Asset("objects/box.obj") + " --out " + Out("cam2.png") + " --camera 1,2");
  EXPECT_EQ(bad.code, 2) << bad.out;
}

TEST(RenderCli, BadInputGivesClearErrors) {
  CliRun r = Graspcheck("render axes " + Asset("objects/mug.obj") + " --out /nonexistent_graspcheck/dir/x.png --width 64 --height 48");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("io_error"), std::string::npos) << r.out;
  r = Graspcheck("render axes " + Asset("objects/mug.obj") + " --out " + Out("big.png") + " --width 100000 --height 100000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("too large"), std::string::npos) << r.out;
  r = Graspcheck("render axes /nonexistent.obj --out " + Out("x.png"));
  EXPECT_EQ(r.code, 3) << r.out;
  r = Graspcheck("render teapot --out " + Out("x.png"));
  EXPECT_EQ(r.code, 2) << r.out;
  r = Graspcheck("render axes " + Asset("objects/mug.obj") + " --out " + Out("x.png") + " --view diagonal");
  EXPECT_EQ(r.code, 2) << r.out;
  r = Graspcheck("render axes " + Asset("objects/mug.obj"));
  EXPECT_EQ(r.code, 2) << r.out;
}

}  // namespace
}  // namespace graspcheck
