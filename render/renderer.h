// Offscreen renderer on OSMesa (Mesa's software GL; no X server, no EGL).
// Shaded meshes with directional lights and Blinn-Phong, an optional shadow map from the key
// light, a ground plane, 4x MSAA through a framebuffer object (and optional supersampling),
// translucent items sorted back to front, any image size (tiled), transparent background.
// GL headers are included only in render/*.cpp; this header is GL-free.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/error.h"
#include "planner/mesh.h"
#include "render/camera.h"
#include "render/image.h"

namespace graspcheck {

struct Material {
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  // sRGB colour, straight alpha; a < 1 is translucent
  double specular = 0.25;   // Blinn-Phong specular strength, 0..1
  double shininess = 48;    // Blinn-Phong exponent
  bool unlit = false;       // true: every fragment is exactly rgba (flat colour; for tests and markers)
  bool cast_shadow = true;  // opaque items only; translucent items never cast shadows
};

// One mesh placed in the world. The mesh is shared so the renderer can keep it on the GPU
// for as long as the caller holds it (reuse the same shared_ptr across frames to avoid uploads).
struct DrawItem {
  std::shared_ptr<const TriangleMesh> mesh;           // in its own frame M
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  Material material;
  double crease_angle = 35.0 * 3.14159265358979323846 / 180.0;  // rad: smooth normals below, sharp edges above; 0 = flat
};

struct DirectionalLight {
  Eigen::Vector3d towards_light = Eigen::Vector3d(0, 0, 1);  // unit direction from the scene to the light
  Eigen::Vector3d color = Eigen::Vector3d::Ones();          // linear intensity per channel
  bool camera_frame = true;   // true: towards_light is in the camera frame C (a rig that follows the view)
};

struct GroundPlane {
  bool enabled = false;
  double z = 0;                  // m, plane z = const in W, normal +z
  double radius = 0;             // m, fades out towards this distance from the scene centre; 0 = auto
  Eigen::Vector4d rgba = Eigen::Vector4d(0.86, 0.86, 0.84, 1.0);
  double grid_spacing = 0;       // m, grid line spacing; 0 = auto, < 0 = no grid
  // With RenderOptions::per_vertex_lighting over an opaque background: the plane is not drawn
  // but fills the whole background with its lit colour (no fade, grid or horizon), and shadows
  // fall on it; nearly free, where a plane across the picture costs most of a small snapshot.
  bool backdrop = false;
};

struct RenderScene {
  std::vector<DrawItem> items;
  std::vector<DirectionalLight> lights;  // empty: DefaultLights()
  Eigen::Vector3d ambient_sky = Eigen::Vector3d::Constant(0.22);     // hemisphere ambient, linear
  Eigen::Vector3d ambient_ground = Eigen::Vector3d::Constant(0.10);
  GroundPlane ground;
  Eigen::Vector4d background = Eigen::Vector4d(1, 1, 1, 1);  // sRGB
};

// Key (casts the shadow), fill and rim lights, in the camera frame.
std::vector<DirectionalLight> DefaultLights();

// Bounding sphere of every item (ground excluded), for framing cameras.
BoundingSphere SceneBoundingSphere(const RenderScene& scene);

struct RenderOptions {
  int width = 640;                  // pixels of the output image
  int height = 480;
  int msaa_samples = 4;             // 0 or 1: off; clamped to what the context supports (4 here)
  int supersample = 1;              // integer factor, box-filtered down (on top of MSAA)
  bool transparent_background = false;  // alpha 0 where nothing is drawn (ground excluded)
  bool shadows = true;              // shadow map from the first light
  int shadow_map_size = 2048;       // texels per side
  bool soft_shadows = true;         // 4 filtered taps (figures); false: 1 tap (snapshots, faster)
  // Cheap shading for many small pictures (snapshots): Blinn-Phong evaluated at the vertices
  // (same lights and materials), the ground as a disc without grid lines, and shadows as the
  // opaque casters flattened onto the ground along the key light (no shadow map; none over a
  // transparent background). About 3x cheaper per pixel on llvmpipe.
  bool per_vertex_lighting = false;
};

// Largest image: each side, and the pixels shaded (width x height x supersample^2; the output
// and the tiles must fit in memory, and the time is linear in them).
constexpr int kMaxImageSide = 32768;
constexpr long long kMaxImagePixels = 1LL << 28;

class Renderer {
 public:
  // Creates an OSMesa core-profile context (4.5, else 3.3). Errors: kRenderFailed.
  // A Renderer belongs to the thread that uses it; create one per thread.
  static Expected<std::unique_ptr<Renderer>> Create();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the scene. Errors: kInvalidArgument (size out of range, bad options, empty mesh
  // pointers), kRenderFailed (GL or framebuffer failure).
  Expected<Image> Render(const RenderScene& scene, const Camera& camera, const RenderOptions& options);

  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version() const;   // e.g. "4.5 (Core Profile) Mesa 22.3.6"
  int max_samples() const;
  size_t cached_meshes() const;     // meshes currently held on the GPU

  // Linked shader programs of this renderer: loaded from the on-disk program cache (see
  // renderer.cpp, GRASPCHECK_GL_CACHE), compiled from GLSL, and compiled ones stored to the cache.
  struct ProgramStats {
    int binary_formats = 0;  // GL_NUM_PROGRAM_BINARY_FORMATS; 0: no cache
    int loaded = 0;
    int compiled = 0;
    int stored = 0;
  };
  ProgramStats program_stats() const;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The calling thread's renderer, created on first use and kept until the thread exits.
// Lets a worker render many trials with one context. Errors: as Renderer::Create. A thread
// without one first adopts a renderer that PrewarmThreadRenderer made, if there is one.
Expected<Renderer*> ThreadRenderer();

// Creates a renderer on a new thread and runs `warm_up` with it there (e.g. one picture drawn
// as snapshots draw them, so that llvmpipe compiles that drawing's shader variants). A process
// pays this once: the OSMesa context (~10 ms of CPU here) and the JIT of the first draw (~20 ms).
// Started before other start-up work (loading, decomposing), it runs alongside it on another core:
// the CPU time is the same, the wait for it is gone. The next ThreadRenderer() call on a thread
// without a renderer adopts this one, waiting for the warm-up to end if need be; if creating it
// failed, that thread creates its own (and gets the error). At most one is waiting at a time: a
// second call while one is waiting does nothing. A renderer nobody adopts is left to the process's
// exit (not destroyed during static destruction).
void PrewarmThreadRenderer(std::function<void(Renderer&)> warm_up);

// Waits until a warm-up that PrewarmThreadRenderer started has ended (its renderer, if any, is
// still there to adopt). Call it before leaving main when one may still be running: a warm-up
// still drawing while static objects are destroyed could use one that is gone.
void WaitForPrewarm();

}  // namespace graspcheck
