// Snapshots for validate, contact sheets and text labels.
#include <filesystem>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../cli_run.h"
#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/primitives.h"
#include "render/contact_sheet.h"
#include "render/snapshots.h"
#include "render/text.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("graspcheck_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

struct Fixture {
  GripperModel gripper;
  SnapshotScene scene;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

Fixture& F() {
  static Fixture f = [] {
    Fixture x;
    x.gripper = LoadGripper("parallel_jaw").value();
    SnapshotParams p;
    p.width = 160;
    p.height = 120;
    x.X_WO.translation() = Eigen::Vector3d(0, 0, 0.03);
    x.scene = MakeSnapshotScene(MakeBoxMesh(Eigen::Vector3d(0.05, 0.05, 0.06)), x.X_WO, x.gripper, nullptr, p).value();
    return x;
  }();
  return f;
}

SnapshotFrame Frame(const std::string& label, const std::string& outcome) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // approach down
  X_WG.translation() = Eigen::Vector3d(0, 0, 0.12);
  return MakeSnapshotFrame(label, F().X_WO, F().gripper, X_WG, OpenConfiguration(F().gripper), outcome);
}

TEST(Snapshots, WritesOnePngPerFrameWithTheOutcomeColour) {
  const std::string dir = TempDir("snap");
  auto paths = RenderTrialSnapshots(F().scene, {Frame("close", "held"), Frame("gravity6", "dropped")}, dir, "box g3");
  ASSERT_TRUE(paths.ok()) << paths.error().ToString();
  ASSERT_EQ(paths->size(), 2u);
  EXPECT_EQ((*paths)[0], "snapshots/box_g3_0_close.png");  // relative to the results folder
  auto held = ReadPng(dir + "/" + (*paths)[0]);
  auto dropped = ReadPng(dir + "/" + (*paths)[1]);
  ASSERT_TRUE(held.ok() && dropped.ok());
  EXPECT_EQ(held->width, 160);
  // The frame's outer pixels carry the outcome colour exactly.
  EXPECT_EQ(held->at(0, 119), OutcomeColor("held"));
  EXPECT_EQ(dropped->at(159, 60), OutcomeColor("dropped"));
  EXPECT_NE(OutcomeColor("held"), OutcomeColor("dropped"));
  fs::remove_all(dir);
}

TEST(Snapshots, SameCameraForEveryFrameAndDeterministic) {
  auto r = ThreadRenderer();
  ASSERT_TRUE(r.ok());
  auto a = RenderSnapshot(**r, F().scene, Frame("close", "held"));
  auto b = RenderSnapshot(**r, F().scene, Frame("close", "held"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
  // The object is in view: its colour (lit, warm grey) fills the centre.
  const Rgba8 c = a->at(80, 70);
  EXPECT_GT(c.r, 60);
  EXPECT_NE(c, (Rgba8{255, 255, 255, 255}));
}

// Programs (loaded or compiled) that ThreadRenderer's renderer has in a new thread, before that
// thread draws anything; -1 when it has none.
int ProgramsOfANewThreadsRenderer() {
  int programs = -1;
  std::thread([&] {
    auto r = ThreadRenderer();
    if (r.ok()) programs = (*r)->program_stats().loaded + (*r)->program_stats().compiled;
  }).join();
  return programs;
}

TEST(Snapshots, PrewarmedRendererIsAdoptedByTheNextThreadAndDrawsTheSamePictures) {
  // PrewarmSnapshotRenderer builds a renderer on its own thread and draws one picture with it;
  // the next thread without a renderer adopts it (its programs are already there: nothing is
  // drawn in this thread before the stats are read) and draws exactly what a fresh one draws.
  auto fresh = Renderer::Create();
  ASSERT_TRUE(fresh.ok()) << fresh.error().ToString();
  auto want = RenderSnapshot(**fresh, F().scene, Frame("close", "held"));
  ASSERT_TRUE(want.ok());
  PrewarmSnapshotRenderer(F().scene.params);
  Renderer::ProgramStats before;
  Expected<Image> got = MakeError(ErrorCode::kRenderFailed, "not drawn");
  std::thread([&] {
    auto r = ThreadRenderer();
    if (!r.ok()) return;
    before = (*r)->program_stats();
    got = RenderSnapshot(**r, F().scene, Frame("close", "held"));
  }).join();
  EXPECT_GE(before.loaded + before.compiled, 1) << "the thread did not adopt the warmed-up renderer";
  ASSERT_TRUE(got.ok()) << got.error().ToString();
  EXPECT_TRUE(*got == *want);
  // Nothing is waiting any more: WaitForPrewarm returns at once, and the next new thread makes
  // its own renderer, with no programs yet.
  WaitForPrewarm();
  EXPECT_EQ(ProgramsOfANewThreadsRenderer(), 0);
  // A warm-up waited for (as validate does on every way out) is still there to adopt.
  PrewarmSnapshotRenderer(F().scene.params);
  WaitForPrewarm();
  EXPECT_GE(ProgramsOfANewThreadsRenderer(), 1);
}

TEST(Snapshots, UnwritableFolderIsAnErrorNotACrash) {
  auto paths = RenderTrialSnapshots(F().scene, {Frame("close", "held")}, "/proc/graspcheck_no_such_dir", "x");
  ASSERT_FALSE(paths.ok());
  EXPECT_EQ(paths.error().code, ErrorCode::kIoError);
}

TEST(Snapshots, NoContextIsRecordedOnEveryTrialAndTheRunSucceeds) {
  // validate --snapshots where no OSMesa context can be made: trials run, each records why its
  // snapshots are missing, and the exit code is 0.
  const std::string dir = TempDir("snapshot_no_context");
  const std::string src = GRASPCHECK_SOURCE_DIR;
  auto plan = testing::RunGraspcheck("plan " + src + "/assets/objects/box.obj --candidates 40 --seed 3 --out " + dir + "/plan");
  ASSERT_EQ(plan.code, 0) << plan.out;
  auto run = testing::RunShell("GALLIUM_DRIVER=no_such_driver " + std::string(GRASPCHECK_BINARY) + " validate " + dir +
                               "/plan/grasps.json --out " + dir + "/v --grasps 2 --protocols close --snapshots");
  ASSERT_EQ(run.code, 0) << run.out;
  auto trials = ReadFile(dir + "/v/trials.jsonl");
  ASSERT_TRUE(trials.ok());
  std::istringstream lines(*trials);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    ++n;
    EXPECT_TRUE(j["snapshots"].empty());
    EXPECT_NE(j["snapshot_error"].get<std::string>().find("GALLIUM_DRIVER"), std::string::npos) << line;
  }
  EXPECT_EQ(n, 2);
  fs::remove_all(dir);
}

TEST(Snapshots, BadParametersAreErrors) {
  SnapshotParams p;
  p.view = "diagonal";
  EXPECT_FALSE(MakeSnapshotScene(MakeBoxMesh(Eigen::Vector3d::Ones()), Eigen::Isometry3d::Identity(), F().gripper, nullptr, p).ok());
  EXPECT_FALSE(MakeSnapshotScene(TriangleMesh{}, Eigen::Isometry3d::Identity(), F().gripper, nullptr, {}).ok());
}

TEST(Snapshots, GripperVisualFallsBackToCollisionGeometryWithAWarning) {
  GripperModel m = F().gripper;
  ASSERT_FALSE(m.links.empty());
  int with_visual = -1;
  for (size_t l = 0; l < m.links.size(); ++l)
    if (!m.links[l].visuals.empty() && !m.links[l].collisions.empty()) with_visual = static_cast<int>(l);
  ASSERT_GE(with_visual, 0);
  m.links[with_visual].visuals[0].mesh_Geo = TriangleMesh{};  // a visual mesh that failed to load
  const GripperVisual v = BuildGripperVisual(m);
  bool warned = false;
  for (const auto& w : v.warnings) warned |= w.find(m.links[with_visual].name) != std::string::npos;
  EXPECT_TRUE(warned);
  size_t parts = 0;
  for (const auto& p : v.parts) parts += p.link == with_visual;
  EXPECT_EQ(parts, m.links[with_visual].collisions.size());
}

TEST(Text, RealFontRasterises) {
  TextStyle s;
  s.pixel_height = 20;
  auto one = MeasureText("i", s);
  auto many = MeasureText("graspcheck", s);
  ASSERT_TRUE(one.ok()) << one.error().ToString();
  ASSERT_TRUE(many.ok());
  EXPECT_GT(many->width, 5 * one->width);
  EXPECT_GE(many->height, 20);
  Image img(200, 40, Rgba8{255, 255, 255, 255});
  ASSERT_TRUE(DrawText(&img, 4, 4, "graspcheck", s).ok());
  int ink = 0, grey = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int v = img.at(x, y).r;
      ink += v < 128;
      grey += v > 20 && v < 235;  // anti-aliased glyph edges
    }
  EXPECT_GT(ink, 100);
  EXPECT_GT(grey, 20);
}

TEST(Text, CachedGlyphsDrawTheSamePixelsAsFreshOnes) {
  // Glyph bitmaps are cached per thread: a thread that has drawn a label many times draws the
  // very pixels of a new thread that rasterises it for the first time.
  TextStyle s;
  s.pixel_height = 13.7;  // fractional advances: several subpixel offsets per glyph
  s.color = Rgba8{255, 255, 255, 255};
  auto draw = [&s] {
    Image img(160, 24, Rgba8{40, 170, 70, 255});
    EXPECT_TRUE(DrawText(&img, 3, 2, "gravity6: slipped", s).ok());
    return img;
  };
  Image warm;
  for (int i = 0; i < 3; ++i) warm = draw();
  Image fresh;
  std::thread([&] { fresh = draw(); }).join();
  EXPECT_TRUE(warm == fresh);
  EXPECT_FALSE(warm == Image(160, 24, Rgba8{40, 170, 70, 255}));  // something was drawn
}

TEST(Snapshots, FolderRemovedDuringARunIsMadeAgain) {
  // The snapshots folder is made once per thread; if it disappears, the next trial makes it again.
  const std::string dir = TempDir("snap_gone");
  ASSERT_TRUE(RenderTrialSnapshots(F().scene, {Frame("close", "held")}, dir, "a").ok());
  fs::remove_all(dir);
  auto again = RenderTrialSnapshots(F().scene, {Frame("close", "held")}, dir, "b");
  ASSERT_TRUE(again.ok()) << again.error().ToString();
  EXPECT_TRUE(fs::exists(dir + "/" + again->at(0)));
  fs::remove_all(dir);
}

TEST(ContactSheet, GridOfCellsWithCaptionBars) {
  std::vector<SheetCell> cells(5);
  for (int i = 0; i < 5; ++i) {
    cells[i].image = Image(64, 48, Rgba8{static_cast<uint8_t>(40 * i), 100, 100, 255});
    cells[i].caption = "#" + std::to_string(i);
    cells[i].color = OutcomeColor(i % 2 ? "held" : "slipped");
  }
  SheetParams p;
  p.columns = 3;
  p.cell_width = 64;
  p.padding = 4;
  auto sheet = MakeContactSheet(cells, p);
  ASSERT_TRUE(sheet.ok()) << sheet.error().ToString();
  EXPECT_EQ(sheet->width, 3 * (64 + 4) + 4);
  // Second cell of the first row: the image's colour at its centre.
  EXPECT_EQ(sheet->at(4 + 68 + 32, 4 + 24), (Rgba8{40, 100, 100, 255}));
  EXPECT_FALSE(MakeContactSheet({}, p).ok());
}

}  // namespace
}  // namespace graspcheck
