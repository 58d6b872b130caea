// End to end with real physics: plan a box, simulate a few grasps in Bullet, write snapshots
// for one trial through the validate API, then `graspcheck render sheet` lays out every trial
// (rendering the others from their recorded states), ordered by predicted epsilon.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "planner/grasp_io.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "planner/mesh_io.h"
#include "render/image.h"
#include "render/snapshots.h"
#include "sim/simulate.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;

int Shell(const std::string& cmd, std::string* out) {
  const testing::CliRun r = testing::RunShell(cmd);
  out->append(r.out);
  return r.code;
}

TEST(SheetFromTrials, PlannedSimulatedAndLaidOut) {
  const fs::path dir = fs::temp_directory_path() / ("graspcheck_sheet_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string box = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";
  std::string out;
  ASSERT_EQ(Shell(std::string(GRASPCHECK_BINARY) + " plan " + box + " --candidates 60 --seed 3 --out " + dir.string(), &out), 0)
      << out;
  auto file = ReadGraspFile((dir / "grasps.json").string());
  ASSERT_TRUE(file.ok()) << file.error().ToString();
  auto mesh = LoadMesh(box);
  ASSERT_TRUE(mesh.ok());
  auto gripper = LoadGripper("parallel_jaw");
  ASSERT_TRUE(gripper.ok());
  auto shared_gripper = std::make_shared<const GripperModel>(*gripper);
  SimObject object;
  object.name = file->info.object.name;
  object.mass = ComputeMassProperties(mesh->mesh).value();
  object.shape = SingleHullShape(mesh->mesh, object.mass.volume);
  object.rho = file->info.rho;
  auto context = MakeSimContext(shared_gripper, object, SimParams{});
  ASSERT_TRUE(context.ok()) << context.error().ToString();
  auto snapshot_scene = MakeSnapshotScene(mesh->mesh, Eigen::Isometry3d::Identity(), *gripper, nullptr);
  ASSERT_TRUE(snapshot_scene.ok());
  std::ofstream trials(dir / "trials.jsonl");
  int written = 0;
  for (const auto& c : file->candidates) {
    if (!c.filters.geometric_ok() || written == 3) continue;
    std::vector<SimState> states;
    TrialRecord r = RunTrial(**context, c, {"close", "gravity6"}, &states);
    if (r.states.empty()) r.states = states;
    ASSERT_FALSE(r.states.empty()) << "the simulator recorded no states";
    if (written == 0) {  // what validate --snapshots does for each trial
      std::vector<SnapshotFrame> frames;
      for (const auto& s : r.states) frames.push_back(SnapshotFrame{s.label, s.X_WO, s.X_WL, s.outcome});
      auto paths = RenderTrialSnapshots(*snapshot_scene, frames, dir.string(), r.object + "_" + std::to_string(r.grasp_id));
      if (paths) r.snapshots = *paths;
      else r.snapshot_error = paths.error().ToString();
      ASSERT_TRUE(paths.ok()) << paths.error().ToString();
      ASSERT_EQ(paths->size(), r.states.size());
    }
    trials << ToJson(r).dump() << "\n";
    ++written;
  }
  trials.close();
  ASSERT_EQ(written, 3);
  const std::string sheet = (dir / "sheet.png").string();
  out.clear();
  ASSERT_EQ(Shell(std::string(GRASPCHECK_BINARY) + " render sheet " + dir.string() + " --out " + sheet +
                      " --columns 3 --cell-width 160",
                  &out),
            0)
      << out;
  EXPECT_NE(out.find("2 rendered from recorded states, 0 without a picture"), std::string::npos) << out;
  auto img = ReadPng(sheet);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 3 * (160 + 6) + 6);
  if (!std::getenv("GRASPCHECK_KEEP_TEST_OUTPUT")) fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcheck
