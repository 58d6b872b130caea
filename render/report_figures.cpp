#include "render/report_figures.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "render/figures.h"
#include "render/image.h"
#include "render/snapshots.h"

namespace graspcheck {

FigureOptions ReportFigureOptions() {
  FigureOptions o;
  o.render.width = 480;
  o.render.height = 360;
  return o;
}

Expected<Image> RenderFigure(RenderScene scene, const FigureOptions& o) {
  if (o.ground && !scene.ground.enabled) PlaceGroundUnder(&scene);
  Camera camera;
  if (o.camera) {
    camera = *o.camera;
  } else {
    if (o.render.width <= 0 || o.render.height <= 0)
      return MakeError(ErrorCode::kInvalidArgument, "figure size must be positive");
    auto cam = FrameSphere(SceneBoundingSphere(scene), o.view, static_cast<double>(o.render.width) / o.render.height);
    if (!cam) return cam.error();
    camera = *cam;
  }
  auto renderer = ThreadRenderer();
  if (!renderer) return renderer.error();
  return (*renderer)->Render(scene, camera, o.render);
}

Status WriteFigure(RenderScene scene, const FigureOptions& o, const std::string& path) {
  auto img = RenderFigure(std::move(scene), o);
  if (!img) return img.error();
  PngOptions po;
  po.dpi = o.dpi;
  po.compression_level = o.png_compression;
  return WritePng(*img, path, po);
}

RenderScene ObjectFigureScene(const TriangleMesh& mesh_O) {
  RenderScene scene;
  Material m;
  m.rgba = figure_colors::kObject;
  AddMesh(&scene, std::make_shared<TriangleMesh>(mesh_O), Eigen::Isometry3d::Identity(), m);
  return scene;
}

RenderScene AxesFigureScene(const TriangleMesh& mesh_O, const MassProperties& mass) {
  RenderScene scene;
  AddInertialFrame(&scene, mass, mesh_O, Eigen::Isometry3d::Identity());
  Material m;
  m.rgba = figure_colors::kObject;
  m.rgba[3] = 0.45;  // see the axes through the object
  AddMesh(&scene, std::make_shared<TriangleMesh>(mesh_O), Eigen::Isometry3d::Identity(), m);
  return scene;
}

RenderScene DecompositionFigureScene(const std::vector<std::shared_ptr<const TriangleMesh>>& components_O,
                                     const std::vector<std::shared_ptr<const TriangleMesh>>& hulls_O, double hull_alpha) {
  RenderScene scene;
  AddDecomposition(&scene, components_O, hulls_O, Eigen::Isometry3d::Identity(), hull_alpha);
  return scene;
}

RenderScene GripperFigureScene(const GripperModel& model, const GripperConfiguration& q, bool profile_marks,
                               std::vector<std::string>* warnings) {
  const GripperVisual visual = BuildGripperVisual(model);
  if (warnings) warnings->insert(warnings->end(), visual.warnings.begin(), visual.warnings.end());
  RenderScene scene;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::Quaterniond::FromTwoVectors(model.profile.approach_G, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Eigen::Isometry3d> X_WL = GripperLinkPosesInWorld(model, X_WG, q);
  AddGripper(&scene, visual, X_WL, profile_marks ? 0.35 : 1.0);
  if (profile_marks) AddGripperProfileMarks(&scene, model, X_WL, X_WG);
  return scene;
}

namespace {
double MeshRadius(const TriangleMesh& m) {
  double r = 0;
  const Eigen::Vector3d c = ComputeAabb(m).center();
  for (const auto& v : m.vertices) r = std::max(r, (v - c).norm());
  return r;
}

void AddGraspTo(RenderScene* scene, const TriangleMesh& object_O, const Eigen::Isometry3d& X_WO, const GripperModel& gripper,
                const GraspCandidate& g, double mu, double alpha, std::vector<std::string>* warnings) {
  const GripperVisual visual = BuildGripperVisual(gripper);
  if (warnings) warnings->insert(warnings->end(), visual.warnings.begin(), visual.warnings.end());
  const GripperConfiguration q = g.q_grasp.size() == gripper.num_joints() ? g.q_grasp : OpenConfiguration(gripper);
  AddGripper(scene, visual, GripperLinkPosesInWorld(gripper, X_WO * g.X_OG, q), alpha);
  AddContacts(scene, g.contacts, X_WO, mu, MeshRadius(object_O));
}
}  // namespace

RenderScene GraspFigureScene(const TriangleMesh& object_O, const Scene* ps, const GripperModel& gripper,
                             const GraspCandidate& grasp, double mu, double gripper_alpha,
                             std::vector<std::string>* warnings) {
  RenderScene scene;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  if (ps) {
    X_WO = ps->X_WO;
    AddSceneObstacles(&scene, *ps);
  }
  Material om;
  om.rgba = figure_colors::kObject;
  AddMesh(&scene, std::make_shared<TriangleMesh>(object_O), X_WO, om);
  AddGraspTo(&scene, object_O, X_WO, gripper, grasp, mu, gripper_alpha, warnings);
  return scene;
}

RenderScene SceneFigureScene(const Scene& ps, const TriangleMesh& object_O, const GripperModel* gripper,
                             const GraspCandidate* grasp, double mu, double gripper_alpha,
                             std::vector<std::string>* warnings) {
  RenderScene scene;
  AddSceneObstacles(&scene, ps);
  Material om;
  om.rgba = PaletteColor(0);
  AddMesh(&scene, std::make_shared<TriangleMesh>(object_O), ps.X_WO, om);
  if (gripper && grasp) AddGraspTo(&scene, object_O, ps.X_WO, *gripper, *grasp, mu, gripper_alpha, warnings);
  return scene;
}

Status WriteContactSheet(std::vector<SheetEntry> entries, const std::string& root_dir, const SheetParams& params, double dpi,
                         const std::string& png_path, int* missing) {
  if (entries.empty()) return MakeError(ErrorCode::kInvalidArgument, "contact sheet: no trials");
  std::stable_sort(entries.begin(), entries.end(), [](const SheetEntry& a, const SheetEntry& b) {
    if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
    if (a.object != b.object) return a.object < b.object;
    return a.grasp_id < b.grasp_id;
  });
  std::vector<SheetCell> cells;
  int lost = 0;
  for (auto& e : entries) {
    SheetCell cell;
    cell.color = OutcomeColor(e.outcome);
    char buf[200];
    std::snprintf(buf, sizeof(buf), "%s #%d  eps %.3f  %s", e.object.c_str(), e.grasp_id, e.epsilon, e.outcome.c_str());
    cell.caption = buf;
    if (e.image) {
      cell.image = std::move(*e.image);
    } else if (!e.snapshot_png.empty()) {
      const std::filesystem::path p = std::filesystem::path(e.snapshot_png).is_absolute()
                                          ? std::filesystem::path(e.snapshot_png)
                                          : std::filesystem::path(root_dir) / e.snapshot_png;
      auto img = ReadPng(p.string());
      if (img) cell.image = std::move(*img);
      else ++lost;
    } else {
      ++lost;
    }
    cells.push_back(std::move(cell));
  }
  if (missing) *missing = lost;
  auto sheet = MakeContactSheet(cells, params);
  if (!sheet) return sheet.error();
  PngOptions po;
  po.dpi = dpi;
  po.compression_level = 6;
  return WritePng(*sheet, png_path, po);
}

}  // namespace graspcheck
