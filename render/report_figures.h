// Every figure graspcheck draws is built here, with one set of defaults: `graspcheck render`
// (validation/cli/cmd_render.cpp), the run's report figures and contact sheets
// (validation/default_pipeline.cpp) and graspcheck.render (Python) call these builders, then
// WriteFigure or WriteContactSheet. Each builder makes a RenderScene (everything in the object
// frame O unless a Scene gives X_WO); WriteFigure frames it, renders it anti-aliased and writes a
// PNG with its DPI. A new figure kind is one builder here and its entry in cmd_render.cpp.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "planner/mesh.h"
#include "planner/scene.h"
#include "planner/settings.h"
#include "render/camera.h"
#include "render/contact_sheet.h"
#include "render/image.h"
#include "render/renderer.h"

namespace graspcheck {

// The figure defaults: the `render` command's flags (planner/settings.h, docs/cli.md).
inline RenderOptions DefaultFigureRender() {
  RenderOptions o;
  o.width = static_cast<int>(settings::kWidth.default_value);
  o.height = static_cast<int>(settings::kHeight.default_value);
  o.msaa_samples = static_cast<int>(settings::kSamples.default_value);
  o.supersample = static_cast<int>(settings::kSupersample.default_value);
  return o;
}

struct FigureOptions {
  RenderOptions render = DefaultFigureRender();
  double dpi = settings::kDpi.default_value;  // written into the PNG (pHYs)
  std::string view = "iso";                   // named view, unless `camera` is set
  std::optional<Camera> camera;               // explicit camera pose
  bool ground = true;                         // a ground plane under everything (scenes use their table)
  int png_compression = static_cast<int>(settings::kCompression.default_value);  // written once: small files
};

// The report's figures (run: units/<key>/decomposition.png, grasp.png): the defaults at the
// report's thumbnail size, 480 x 360 px.
FigureOptions ReportFigureOptions();

// Opacities the figures share (the render flags' defaults).
constexpr double kHullAlpha = 0.22;          // decomposition hull shells
constexpr double kGraspGripperAlpha = 0.45;  // the gripper of a grasp figure (scene figures: opaque)

// Frames (unless options.camera) and renders with the calling thread's renderer.
// Errors: kInvalidArgument (size, view), kRenderFailed.
Expected<Image> RenderFigure(RenderScene scene, const FigureOptions& options);
// RenderFigure, then writes the PNG. Errors: those of RenderFigure, kIoError.
Status WriteFigure(RenderScene scene, const FigureOptions& options, const std::string& png_path);

// The scene builders, one per figure kind.
// The mesh, shaded.
RenderScene ObjectFigureScene(const TriangleMesh& mesh_O);
// The mesh (translucent) with its inertial frame: COM and principal axes.
RenderScene AxesFigureScene(const TriangleMesh& mesh_O, const MassProperties& mass);
// Components in palette colours, their hulls as translucent shells (none when hulls_O is empty).
RenderScene DecompositionFigureScene(const std::vector<std::shared_ptr<const TriangleMesh>>& components_O,
                                     const std::vector<std::shared_ptr<const TriangleMesh>>& hulls_O,
                                     double hull_alpha = kHullAlpha);
// A gripper at configuration q, approach axis pointing down as when grasping from above;
// `profile_marks` adds the palm frame, approach axis and pads (AddGripperProfileMarks) over a
// translucent hand. The visuals' warnings are appended to *warnings when given.
RenderScene GripperFigureScene(const GripperModel& gripper, const GripperConfiguration& q, bool profile_marks = false,
                               std::vector<std::string>* warnings = nullptr);
// One grasp: object, gripper at q_grasp (open when the grasp has no joint values; translucent
// when gripper_alpha < 1), contacts with friction cones of half-angle atan(mu), sized from the
// object's radius, and inward normals. `scene` (its obstacles and X_WO) may be null.
RenderScene GraspFigureScene(const TriangleMesh& object_O, const Scene* scene, const GripperModel& gripper,
                             const GraspCandidate& grasp, double mu, double gripper_alpha = kGraspGripperAlpha,
                             std::vector<std::string>* warnings = nullptr);
// A scene: table, obstacles and object; optionally one grasp drawn as GraspFigureScene does.
RenderScene SceneFigureScene(const Scene& scene, const TriangleMesh& object_O, const GripperModel* gripper = nullptr,
                             const GraspCandidate* grasp = nullptr, double mu = 0.5, double gripper_alpha = 1.0,
                             std::vector<std::string>* warnings = nullptr);

// One trial on a contact sheet.
struct SheetEntry {
  std::string object;
  int grasp_id = 0;
  double epsilon = 0;          // predicted; the sheet is ordered by it, largest first
  std::string outcome;         // "held", "slipped", "dropped", ... (colours the caption bar)
  std::string snapshot_png;    // path (relative to root_dir unless absolute); "" = missing
  std::optional<Image> image;  // the picture already in memory (then snapshot_png is not read)
};
// Orders by epsilon (descending; ties by object, then grasp id), reads the snapshots, lays
// out the grid and writes it. Missing snapshots leave a grey cell. Errors: kInvalidArgument
// (no entries), kIoError.
Status WriteContactSheet(std::vector<SheetEntry> entries, const std::string& root_dir, const SheetParams& params,
                         double dpi, const std::string& png_path, int* missing = nullptr);

}  // namespace graspcheck
