// Simulation snapshots: pictures of a trial's object and gripper poses at recorded times,
// with the outcome shown by colour (green held, amber slipped, red dropped, grey otherwise).
//
// Use from validate (one SnapshotScene per object, shared read-only by every worker thread):
//   auto shots = MakeSnapshotScene(object_O, X_WO, gripper, &scene, SnapshotParams{});
//   ...per trial, after closing and after each protocol, record a SnapshotFrame...
//   auto paths = RenderTrialSnapshots(*shots, frames, results_dir, "mug_g0007");
//   if (paths) record.snapshots = *paths; else record.snapshot_error = paths.error().ToString();
// Each thread creates its OSMesa context once (ThreadRenderer) and reuses it across trials;
// nothing is created when snapshots are off. A failed snapshot returns an error, never aborts.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/error.h"
#include "planner/gripper.h"
#include "planner/mesh.h"
#include "planner/scene.h"
#include "render/camera.h"
#include "render/figures.h"
#include "render/image.h"
#include "render/renderer.h"

namespace graspcheck {

struct SnapshotParams {
  int width = 240;               // one contact-sheet cell (SheetParams::cell_width); 400x300 costs ~2x more
  int height = 180;
  // 1: no anti-aliasing. At 240x180 on llvmpipe 4x MSAA triples the render (1.2 vs 0.4 ms) and its
  // resolve blit JIT-compiles a shader per process; edges step by one pixel, colours are exact.
  int msaa_samples = 1;
  bool shadows = true;
  int shadow_map_size = 512;      // texels per side of the key light's shadow map (1024: ~5 ms more at 640x480, alike to the eye)
  std::string view = "iso";      // named view for the per-object camera
  int png_compression = 1;       // libdeflate level (1..12): 1 is fast and still small for flat-shaded pictures
  int frame_thickness = 0;       // px of the outcome frame; 0 = auto (1.2% of the smaller side)
  bool label = true;             // "close: held" in the top-left corner (stb_truetype)
  bool per_vertex_lighting = true;  // RenderOptions::per_vertex_lighting: ~3x cheaper, no grid; false: figure quality
  bool backdrop_ground = true;   // GroundPlane::backdrop: the floor fills the background (with per-vertex lighting)
};

// Everything fixed for one object: meshes (kept on the GPU across trials), the obstacles and
// table, and ONE camera, so that every snapshot of the object can be compared.
struct SnapshotScene {
  std::shared_ptr<const TriangleMesh> object_O;
  GripperVisual gripper;
  std::vector<DrawItem> static_items;  // obstacles, in W
  GroundPlane ground;
  Camera camera;
  SnapshotParams params;
};

// `planning_scene` may be null (no table, no obstacles: a ground plane under the object).
// X_WO is the object's starting pose; the camera frames the object and the gripper's reach.
// Errors: kInvalidArgument (empty mesh, bad view or size).
Expected<SnapshotScene> MakeSnapshotScene(const TriangleMesh& object_O, const Eigen::Isometry3d& X_WO,
                                          const GripperModel& gripper, const Scene* planning_scene,
                                          const SnapshotParams& params = {});

// One recorded simulation state.
struct SnapshotFrame {
  std::string label;                    // e.g. "close", "gravity6"; used in the file name
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object pose
  std::vector<Eigen::Isometry3d> X_WL;  // gripper link poses in W, one per GripperModel link
  std::string outcome;                  // OutcomeName(): "held", "slipped", "dropped", ...
};

// A frame from the palm pose and joint values instead of link poses.
SnapshotFrame MakeSnapshotFrame(const std::string& label, const Eigen::Isometry3d& X_WO, const GripperModel& gripper,
                                const Eigen::Isometry3d& X_WG, const GripperConfiguration& q, const std::string& outcome);

// sRGB colour for an outcome name: held green, slipped amber, dropped red, others grey.
Rgba8 OutcomeColor(const std::string& outcome);

// How RenderTrialSnapshots encodes a snapshot: RGB, no filter, libdeflate at
// params.png_compression, renamed into place without fsync.
PngOptions SnapshotPngOptions(const SnapshotParams& params);

// Renders one frame (picture plus outcome frame and label) without writing it.
Expected<Image> RenderSnapshot(Renderer& renderer, const SnapshotScene& scene, const SnapshotFrame& frame);

// Renders every frame with the calling thread's renderer and writes
// results_dir/snapshots/<stem>_<index>_<label>.png. Returns the paths relative to results_dir,
// in frame order. Errors: kRenderFailed (no context), kIoError (cannot write).
Expected<std::vector<std::string>> RenderTrialSnapshots(const SnapshotScene& scene,
                                                        const std::vector<SnapshotFrame>& frames,
                                                        const std::string& results_dir, const std::string& stem);

// Starts warming a renderer up for snapshots drawn with `params` on another thread
// (PrewarmThreadRenderer): one picture of a box held by a box, drawn as RenderSnapshot draws,
// so that llvmpipe's shader variants for snapshots are compiled before the first real one. Call
// it first thing when snapshots will be drawn; the first thread to draw one adopts the renderer.
void PrewarmSnapshotRenderer(const SnapshotParams& params = {});

}  // namespace graspcheck
