// An imported grasp from each dataset format, rendered with the project's OSMesa renderer: a
// planned grasp on the box is written in each format's own layout (by this test), read back,
// closed with the planner's contact computation and drawn; the renderer's own pixels show the two
// fingers on either side of the object, and the contacts agree.
#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "planner/plan.h"
#include "planner/scene_io.h"
#include "render/camera.h"
#include "render/figures.h"
#include "render/image.h"
#include "render/renderer.h"
#include "tests/validation/dataset_files.h"
#include "validation/dataset_export.h"
#include "validation/dataset_grasps.h"
#include "validation/grasp_frames.h"
#include "validation/npy_io.h"

namespace graspcheck {
namespace {
namespace fs = std::filesystem;
using namespace graspcheck::testing;

const std::string kBox = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/box.obj";
// Through each file's text or binary and the frame registry: the planned pose to this.
constexpr double kImportTolerance = 1e-9;
// Unlit flat colours, classified exactly away from the (multisampled) edges.
const Eigen::Vector4d kObjectColor(1, 0, 0, 1), kFinger0Color(0, 1, 0, 1), kFinger1Color(0, 0, 1, 1),
    kHandColor(0.5, 0.5, 0.5, 1);
constexpr int kSide = 160;          // pixels
constexpr int kMinPixels = 40;      // a finger or the object seen at all in a 160 x 160 picture

struct Format {
  std::string file;   // name written, its extension picks the reader
  std::string frame;  // the frame the reader reports for it
};

// Writes one grasp, the palm pose X_OG of `model`, in `f`'s layout.
void WriteGrasp(const Format& f, const fs::path& path, const Eigen::Isometry3d& X_OG, const GripperModel& model) {
  const Eigen::Isometry3d X_OA = X_OG * *DatasetFrameInPalm(f.frame, model);
  const std::string ext = path.extension().string();
  if (f.file == "g.h5" || f.file == "p.npy") {
    GraspExport e;
    e.X_OG = {X_OG};
    e.ids = {0};
    e.held = {1};
    e.epsilon = {0.1};
    e.width = {std::nan("")};
    e.gripper = model.profile.name;
    ASSERT_TRUE((f.file == "g.h5" ? WriteAcronymGrasps(path.string(), e, model) : WritePoseNpy(path.string(), e)).ok());
  } else if (ext == ".yaml") {
    WriteText(path, IsaacGraspYaml({X_OA}, {1.0}));
  } else if (ext == ".npy") {
    ASSERT_TRUE(WriteNpy(path.string(), GraspNetGroup({X_OA}, {0.9}, {0.08}, {0.02})).ok());
  } else if (ext == ".npz") {
    ASSERT_TRUE(WriteNpz(path.string(), {{"grasp_group", GraspNetGroup({X_OA}, {0.9}, {0.08}, {0.02})}}).ok());
  } else if (ext == ".csv") {
    WriteText(path, PosesCsv({X_OA}, {1.0}));
  } else {
    WriteText(path, MultiGripperGraspJson(model.profile.name, {X_OA}, {1}, {3.0}).dump());
  }
}

// Pixels of one flat colour: count and mean (u right, v down).
struct Blob {
  int count = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
};
Blob Pixels(const Image& img, const Eigen::Vector4d& rgba) {
  Blob b;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const uint8_t* p = img.pixel(u, v);
      bool same = true;
      for (int c = 0; c < 3; ++c) same = same && std::abs(p[c] - 255.0 * rgba[c]) <= 2;
      if (!same) continue;
      ++b.count;
      b.mean += Eigen::Vector2d(u + 0.5, v + 0.5);
    }
  if (b.count) b.mean /= b.count;
  return b;
}

// Where the object's pixels lie along the line from finger 0's to finger 1's: 0 at finger 0,
// 1 at finger 1. Straddling is well inside (0, 1).
constexpr double kBetweenLo = 0.2, kBetweenHi = 0.8;

struct Picture {
  Image image;
  Camera camera;
  Blob object, finger[2];
};

// The object at O and the hand at X_OG with joints q, in flat colours, framed from view_O.
Picture Draw(Renderer& renderer, const std::shared_ptr<const TriangleMesh>& object, const GripperModel& model,
             const GripperVisual& visual, const Eigen::Isometry3d& X_OG, const GripperConfiguration& q,
             const Eigen::Vector3d& view_O) {
  RenderScene rs;
  Material flat;
  flat.rgba = kObjectColor;
  AddMesh(&rs, object, Eigen::Isometry3d::Identity(), flat);
  const auto X_OL = GripperLinkPosesInWorld(model, X_OG, q);
  for (const auto& part : visual.parts) {
    Eigen::Vector4d color = kHandColor;
    for (int k = 0; k < 2; ++k) {  // a finger: its joint's moving link and its pads
      const FingerSpec& finger = model.profile.fingers[k];
      bool mine = model.joints[finger.joint_index].child_link == part.link;
      for (int link : finger.pad_link_indices) mine = mine || link == part.link;
      if (mine) color = k == 0 ? kFinger0Color : kFinger1Color;
    }
    DrawItem item;
    item.mesh = part.mesh_Geo;
    item.X_WM = X_OL[part.link] * part.X_LGeo;
    item.material.rgba = color;
    rs.items.push_back(item);
  }
  for (auto& item : rs.items) {
    item.material.unlit = true;
    item.material.cast_shadow = false;
  }
  Picture p;
  p.camera = FrameSphere(SceneBoundingSphere(rs), view_O, 1.0);
  RenderOptions ro;
  ro.width = ro.height = kSide;
  ro.shadows = false;
  auto img = renderer.Render(rs, p.camera, ro);
  EXPECT_TRUE(img.ok()) << img.error().ToString();
  if (!img.ok()) return p;
  p.image = std::move(*img);
  p.object = Pixels(p.image, kObjectColor);
  p.finger[0] = Pixels(p.image, kFinger0Color);
  p.finger[1] = Pixels(p.image, kFinger1Color);
  return p;
}

double Between(const Picture& p) {
  const Eigen::Vector2d across = p.finger[1].mean - p.finger[0].mean;
  return (p.object.mean - p.finger[0].mean).dot(across) / std::max(across.squaredNorm(), 1e-12);
}

TEST(DatasetRender, AnImportedGraspFromEachFormatHasTheFingersEitherSideOfTheObject) {
  auto renderer = ThreadRenderer();
  if (!renderer.ok()) GTEST_SKIP() << "no OSMesa context: " << renderer.error().ToString();
  const fs::path d = fs::temp_directory_path() / ("graspcheck_dataset_render_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  Scene scene = SceneFromMesh(kBox);
  scene.gripper = "parallel_jaw";
  auto problem = MakePlanningProblem(scene, LoadOptions{});
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  const GripperModel& model = *problem->gripper;
  PlanParams pp;
  pp.candidates = 40;
  const PlanResult plan = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, pp);
  ASSERT_FALSE(plan.candidates.empty());
  ASSERT_EQ(plan.candidates[0].rank, 0) << "no feasible grasp on the box";
  const Eigen::Isometry3d X_OG = plan.candidates[0].X_OG;
  const Eigen::Vector3d center_O = problem->object_mass.p_OScm_O;

  const std::vector<Format> formats = {{"g.h5", "acronym"},  {"g.yaml", "palm"},    {"g.npy", "graspnet"},
                                       {"g.npz", "graspnet"}, {"p.npy", "palm"},     {"p.csv", "palm"},
                                       {"g.json", "palm"}};
  auto object = std::make_shared<const TriangleMesh>(problem->object_O);
  const GripperVisual visual = BuildGripperVisual(model);
  for (const Format& f : formats) {
    SCOPED_TRACE(f.file);
    const fs::path path = d / f.file;
    WriteGrasp(f, path, X_OG, model);
    auto data = ReadDatasetGrasps(path.string());
    ASSERT_TRUE(data.ok()) << data.error().ToString();
    EXPECT_EQ(data->frame, f.frame);
    auto imported = ImportedCandidates(*data, model);
    ASSERT_TRUE(imported.ok()) << imported.error().ToString();
    ASSERT_EQ(imported->size(), 1u);
    EXPECT_LE(((*imported)[0].X_OG.matrix() - X_OG.matrix()).cwiseAbs().maxCoeff(), kImportTolerance);
    const GraspCandidate g = ScoreGraspsAtPoses(*problem, {(*imported)[0].X_OG}, PlanParams{})[0];
    ASSERT_EQ(g.filters.contacts, Verdict::kPass) << g.filters.reason;

    // The contacts: each finger touches, on opposite sides of the object's centre.
    Eigen::Vector3d mean[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    int n[2] = {0, 0};
    for (const Contact& c : g.contacts)
      if (c.finger == 0 || c.finger == 1) {
        mean[c.finger] += c.p_OC_O;
        ++n[c.finger];
      }
    ASSERT_GT(n[0], 0);
    ASSERT_GT(n[1], 0);
    mean[0] /= n[0];
    mean[1] /= n[1];
    const Eigen::Vector3d close_O = (mean[1] - mean[0]).normalized();
    EXPECT_LT((mean[0] - center_O).dot(close_O), 0.0);
    EXPECT_GT((mean[1] - center_O).dot(close_O), 0.0);

    // The picture: object, finger 0, finger 1 and the rest of the hand in flat colours, seen
    // across the closing direction and the approach, so the fingers stand left and right of it.
    const Eigen::Vector3d approach_O = g.X_OG.linear() * model.profile.approach_G;
    const Eigen::Vector3d view_O = close_O.cross(approach_O).normalized();
    const Picture pic = Draw(**renderer, object, model, visual, g.X_OG, g.q_grasp, view_O);
    ASSERT_FALSE(pic.image.empty());
    if (const char* dump = std::getenv("GRASPCHECK_TEST_IMAGES"))
      (void)WritePng(pic.image, (fs::path(dump) / ("dataset_render_" + path.stem().string() + path.extension().string().substr(1) + ".png")).string());
    ASSERT_GE(pic.object.count, kMinPixels);
    ASSERT_GE(pic.finger[0].count, kMinPixels);
    ASSERT_GE(pic.finger[1].count, kMinPixels);
    // Along the line from finger 0's pixels to finger 1's, the object's lie between.
    const double t = Between(pic);
    EXPECT_GT(t, kBetweenLo) << "object centroid not between the fingers";
    EXPECT_LT(t, kBetweenHi) << "object centroid not between the fingers";
    // And that line is the closing direction as the camera sees it (finger 0 -> finger 1).
    Eigen::Vector2d u0, u1;
    ASSERT_TRUE(ProjectToPixel(pic.camera, kSide, kSide, mean[0], &u0));
    ASSERT_TRUE(ProjectToPixel(pic.camera, kSide, kSide, mean[1], &u1));
    EXPECT_GT((pic.finger[1].mean - pic.finger[0].mean).normalized().dot((u1 - u0).normalized()), 0.9);
    if (&f == &formats.front()) {
      // The check fails for a hand beside the object: the same pose moved 6 cm along the closing
      // direction, fingers held where they closed.
      Eigen::Isometry3d X_beside = g.X_OG;
      X_beside.translation() += 0.06 * close_O;
      const Picture beside = Draw(**renderer, object, model, visual, X_beside, g.q_grasp, view_O);
      ASSERT_GE(beside.finger[0].count, kMinPixels);
      ASSERT_GE(beside.finger[1].count, kMinPixels);
      ASSERT_GE(beside.object.count, kMinPixels);
      const double tb = Between(beside);
      EXPECT_TRUE(tb < kBetweenLo || tb > kBetweenHi) << "a hand beside the box passed as straddling it: " << tb;
    }
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace graspcheck
