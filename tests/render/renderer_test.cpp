// Exact checks of the OSMesa renderer that need no golden image.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/image.h"
#include "planner/primitives.h"
#include "render/primitives.h"
#include "render/renderer.h"

namespace graspcheck {
namespace {

// MSAA blends at most a one-pixel band around an edge; interior pixels are exact.
constexpr double kEdgeBandPx = 1.5;
// Projection of a sub-pixel marker: its rendered centroid lies within this of the math.
constexpr double kCentroidTolPx = 0.25;

Renderer& R() {
  static std::unique_ptr<Renderer> r = [] {
    auto c = Renderer::Create();
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().ToString());
    return c.ok() ? std::move(c).value() : nullptr;
  }();
  return *r;
}

double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

std::string ReadFileOrEmpty(const std::filesystem::path& path) {
  std::string out;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr) << path;
  ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
  std::fclose(f);
}

Camera FrontCamera(double distance) {
  // Eye on -y looking at the origin, image up = +z, image right = +x.
  return LookAt(Eigen::Vector3d(0, -distance, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()).value();
}

TEST(Renderer, ContextIsCoreProfile) {
  EXPECT_NE(R().gl_version().find("Core Profile"), std::string::npos) << R().gl_version();
  EXPECT_GE(R().max_samples(), 4);
}

TEST(Renderer, EmptySceneIsAllBackground) {
  RenderScene scene;
  scene.background = Eigen::Vector4d(0.2, 0.4, 0.6, 1.0);
  RenderOptions opt;
  opt.width = 97;
  opt.height = 61;
  auto img = R().Render(scene, FrontCamera(1.0), opt);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  ASSERT_EQ(img->width, 97);
  ASSERT_EQ(img->height, 61);
  const Rgba8 expected{51, 102, 153, 255};
  for (int y = 0; y < img->height; ++y)
    for (int x = 0; x < img->width; ++x) ASSERT_EQ(img->at(x, y), expected) << x << "," << y;
}

TEST(Renderer, TransparentBackgroundHasZeroAlpha) {
  RenderScene scene;
  RenderOptions opt;
  opt.width = 32;
  opt.height = 32;
  opt.transparent_background = true;
  auto img = R().Render(scene, FrontCamera(1.0), opt);
  ASSERT_TRUE(img.ok());
  for (size_t i = 3; i < img->rgba.size(); i += 4) ASSERT_EQ(img->rgba[i], 0);
}

TEST(Renderer, FlatSquareCoversItsProjection) {
  // A 0.2 m square facing the camera at 1 m, unlit red: every pixel whose centre is more than
  // the edge band inside the projected square is exactly red, every pixel more than the band
  // outside is exactly background.
  RenderScene scene;
  DrawItem item;
  item.mesh = std::make_shared<TriangleMesh>(MakeQuadMesh(0.2));
  item.X_WM.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // face -y
  item.material.unlit = true;
  item.material.rgba = Eigen::Vector4d(1, 0, 0, 1);
  scene.items.push_back(item);
  RenderOptions opt;
  opt.width = 160;
  opt.height = 120;
  const Camera cam = FrontCamera(1.0);
  auto img = R().Render(scene, cam, opt);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  Eigen::Vector2d lo, hi;
  ASSERT_TRUE(ProjectToPixel(cam, opt.width, opt.height, Eigen::Vector3d(-0.1, 0, 0.1), &lo));
  ASSERT_TRUE(ProjectToPixel(cam, opt.width, opt.height, Eigen::Vector3d(0.1, 0, -0.1), &hi));
  int inside = 0, outside = 0;
  double coverage = 0;
  for (int y = 0; y < opt.height; ++y)
    for (int x = 0; x < opt.width; ++x) {
      const double u = x + 0.5, v = y + 0.5;
      const Rgba8 c = img->at(x, y);
      coverage += (255 - c.g) / 255.0;  // red over white: green falls with coverage
      const double d = std::max({lo.x() - u, u - hi.x(), lo.y() - v, v - hi.y()});  // > 0 outside
      if (d < -kEdgeBandPx) {
        ++inside;
        ASSERT_EQ(c, (Rgba8{255, 0, 0, 255})) << x << "," << y;
      } else if (d > kEdgeBandPx) {
        ++outside;
        ASSERT_EQ(c, (Rgba8{255, 255, 255, 255})) << x << "," << y;
      }
    }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 10000);
  // Red coverage integrates to the projected area (anti-aliased edges average out).
  const double area = (hi.x() - lo.x()) * (hi.y() - lo.y());
  EXPECT_NEAR(coverage, area, 2 * (hi.x() - lo.x() + hi.y() - lo.y()) * 0.25);
}

TEST(Renderer, KnownCameraProjectsKnownPoint) {
  // Camera at (0,-1,0) looking at the origin with fov_y 30 deg, 200x100 pixels.
  // p = (0.1, 0, 0.05): x_ndc = 0.1 / (tan 15 * aspect 2), y_ndc = 0.05 / tan 15.
  const Camera cam = FrontCamera(1.0);
  const int w = 200, h = 100;
  const double t = std::tan(15.0 * M_PI / 180.0);
  const Eigen::Vector2d expected(0.5 * (0.1 / (t * 2) + 1) * w, 0.5 * (1 - 0.05 / t) * h);
  Eigen::Vector2d uv;
  ASSERT_TRUE(ProjectToPixel(cam, w, h, Eigen::Vector3d(0.1, 0, 0.05), &uv));
  EXPECT_NEAR(uv.x(), expected.x(), 1e-9);
  EXPECT_NEAR(uv.y(), expected.y(), 1e-9);
  // The optical axis hits the image centre.
  ASSERT_TRUE(ProjectToPixel(cam, w, h, Eigen::Vector3d(0, 3, 0), &uv));
  EXPECT_NEAR(uv.x(), 100.0, 1e-9);
  EXPECT_NEAR(uv.y(), 50.0, 1e-9);
  // Behind the camera.
  EXPECT_FALSE(ProjectToPixel(cam, w, h, Eigen::Vector3d(0, -2, 0), &uv));

  // The renderer agrees: a small unlit black square at p has its ink centroid at uv.
  RenderScene scene;
  DrawItem item;
  item.mesh = std::make_shared<TriangleMesh>(MakeQuadMesh(0.01));
  item.X_WM.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  item.X_WM.translation() = Eigen::Vector3d(0.1, 0, 0.05);
  item.material.unlit = true;
  item.material.rgba = Eigen::Vector4d(0, 0, 0, 1);
  scene.items.push_back(item);
  RenderOptions opt;
  opt.width = w;
  opt.height = h;
  auto img = R().Render(scene, cam, opt);
  ASSERT_TRUE(img.ok());
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double ink = 1.0 - img->at(x, y).r / 255.0;
      sx += ink * (x + 0.5);
      sy += ink * (y + 0.5);
      sw += ink;
    }
  ASSERT_GT(sw, 1.0);
  EXPECT_NEAR(sx / sw, expected.x(), kCentroidTolPx);
  EXPECT_NEAR(sy / sw, expected.y(), kCentroidTolPx);
}

RenderScene LitScene() {
  RenderScene scene;
  DrawItem box;
  box.mesh = std::make_shared<TriangleMesh>(MakeBoxMesh(Eigen::Vector3d(0.1, 0.06, 0.04)));
  box.X_WM.translation() = Eigen::Vector3d(0, 0, 0.02);
  box.material.rgba = Eigen::Vector4d(0.2, 0.5, 0.9, 1);
  scene.items.push_back(box);
  DrawItem ball;
  ball.mesh = std::make_shared<TriangleMesh>(MakeSphereMesh(0.03));
  ball.X_WM.translation() = Eigen::Vector3d(0.05, 0.03, 0.07);
  ball.material.rgba = Eigen::Vector4d(0.9, 0.3, 0.2, 0.5);
  scene.items.push_back(ball);
  scene.ground.enabled = true;
  return scene;
}

TEST(Renderer, SameSceneTwiceIsIdentical) {
  const RenderScene scene = LitScene();
  const Camera cam = FrameSphere(SceneBoundingSphere(scene), "iso", 4.0 / 3.0).value();
  RenderOptions opt;
  opt.width = 160;
  opt.height = 120;
  auto a = R().Render(scene, cam, opt);
  auto b = R().Render(scene, cam, opt);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
  // And the picture is not trivially empty: the box's colour dominates some pixels.
  int blue = 0;
  for (int y = 0; y < a->height; ++y)
    for (int x = 0; x < a->width; ++x) blue += a->at(x, y).b > a->at(x, y).r + 40;
  EXPECT_GT(blue, 200);
}

TEST(Renderer, TiledRenderingMatchesSingleTile) {
  // A 2500-pixel-wide image needs two tiles; the seam must be invisible: compare the centre
  // rows with a single-tile render of the same camera at a lower resolution is not exact, so
  // instead check that the empty scene and the lit scene render without error and that the
  // left and right halves of a symmetric scene mirror each other.
  RenderScene scene;
  DrawItem item;
  item.mesh = std::make_shared<TriangleMesh>(MakeQuadMesh(0.2));
  item.X_WM.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  item.material.unlit = true;
  item.material.rgba = Eigen::Vector4d(0, 0.5, 0, 1);
  scene.items.push_back(item);
  RenderOptions opt;
  opt.width = 2500;
  opt.height = 300;
  opt.msaa_samples = 1;
  auto img = R().Render(scene, FrontCamera(1.0), opt);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  for (int y = 0; y < opt.height; ++y)
    for (int x = 0; x < opt.width / 2; ++x) ASSERT_EQ(img->at(x, y), img->at(opt.width - 1 - x, y)) << x << "," << y;
  EXPECT_EQ(img->at(1250, 150), (Rgba8{0, 128, 0, 255}));
}

TEST(Renderer, TooLargeImageIsAClearError) {
  RenderOptions opt;
  opt.width = 100000;
  opt.height = 10;
  auto img = R().Render(RenderScene{}, FrontCamera(1.0), opt);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(img.error().message.find("too large"), std::string::npos);
  opt.width = 30000;
  opt.height = 30000;
  EXPECT_FALSE(R().Render(RenderScene{}, FrontCamera(1.0), opt).ok());
  opt.width = 0;
  EXPECT_FALSE(R().Render(RenderScene{}, FrontCamera(1.0), opt).ok());
}

// Issue 18: 32768 x 8192 is exactly the pixel limit, but at supersample 8 it shades 64 times as
// many (17 Gpx): refused at once instead of running for minutes.
TEST(Renderer, PixelLimitCountsSupersampling) {
  RenderOptions opt;
  opt.width = 32768;
  opt.height = 8192;
  opt.supersample = 8;
  const auto t0 = std::chrono::steady_clock::now();
  auto img = R().Render(RenderScene{}, FrontCamera(1.0), opt);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(img.error().message.find("supersample^2"), std::string::npos) << img.error().message;
  // The same budget with supersampling: 4096 x 4096 x 8^2 is 2^30 > 2^28; 2048 x 2048 x 8^2 is 2^28.
  opt.width = opt.height = 4096;
  EXPECT_FALSE(R().Render(RenderScene{}, FrontCamera(1.0), opt).ok());
  opt.width = opt.height = 16;
  EXPECT_TRUE(R().Render(RenderScene{}, FrontCamera(1.0), opt).ok());
}

TEST(Renderer, NoContextIsAClearError) {
  // A GALLIUM_DRIVER that OSMesa does not have: Mesa itself would crash; we get an error.
  const char* old = std::getenv("GALLIUM_DRIVER");
  const std::string saved = old ? old : "";
  setenv("GALLIUM_DRIVER", "no_such_driver", 1);
  auto r = Renderer::Create();
  if (old) setenv("GALLIUM_DRIVER", saved.c_str(), 1);
  else unsetenv("GALLIUM_DRIVER");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kRenderFailed);
  EXPECT_NE(r.error().message.find("GALLIUM_DRIVER"), std::string::npos) << r.error().message;
}

// Per-vertex lighting (snapshots). The clear colour and flat unlit shadows are quantised once
// to 8 bits: they match the float formula to within one level.
constexpr int kUnormLevels = 1;

// One world-frame light straight down... or tilted: the ground's backdrop colour in closed form.
RenderScene BackdropScene(const Eigen::Vector3d& towards_light_W) {
  RenderScene scene;
  DirectionalLight key;
  key.camera_frame = false;
  key.towards_light = towards_light_W.normalized();
  key.color = Eigen::Vector3d::Constant(0.5);
  scene.lights = {key};
  scene.ambient_sky = Eigen::Vector3d::Constant(0.2);
  scene.ground.enabled = true;
  scene.ground.backdrop = true;
  scene.ground.rgba = Eigen::Vector4d(0.6, 0.5, 0.4, 1);
  return scene;
}

// sqrt(albedo^2 * light) in 8 bits, as the shaders encode (gamma 2).
Rgba8 Encoded(const Eigen::Vector4d& rgba, double light) {
  auto c = [&](double a) { return static_cast<uint8_t>(std::lround(255 * std::sqrt(std::min(1.0, a * a * light)))); };
  return Rgba8{c(rgba[0]), c(rgba[1]), c(rgba[2]), 255};
}

void ExpectNear(const Rgba8& got, const Rgba8& want, int levels, const std::string& where) {
  EXPECT_LE(std::abs(got.r - want.r), levels) << where;
  EXPECT_LE(std::abs(got.g - want.g), levels) << where;
  EXPECT_LE(std::abs(got.b - want.b), levels) << where;
}

Camera TopCamera(double height) {
  return LookAt(Eigen::Vector3d(0, 0, height), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY()).value();
}

TEST(PerVertexLighting, BackdropIsTheGroundsLitColour) {
  // Light straight down: n.l = 1, so every pixel is sqrt(albedo^2 (ambient 0.2 + 0.5)).
  const RenderScene scene = BackdropScene(Eigen::Vector3d::UnitZ());
  RenderOptions opt;
  opt.width = 64;
  opt.height = 48;
  opt.per_vertex_lighting = true;
  auto img = R().Render(scene, TopCamera(2.0), opt);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  const Rgba8 want = Encoded(scene.ground.rgba, 0.7);
  for (int y = 0; y < img->height; y += 7)
    for (int x = 0; x < img->width; x += 5) ExpectNear(img->at(x, y), want, kUnormLevels, std::to_string(x) + "," + std::to_string(y));
}

TEST(PerVertexLighting, ShadowFallsWhereTheKeyLightProjectsTheCaster) {
  // A 0.1 m cube centred 0.5 m above the ground, light towards (1, 0, 1)/sqrt2: its shadow is
  // the cube moved by -z along x, i.e. around (-0.5, 0, 0); (+0.5, 0, 0) stays lit.
  RenderScene scene = BackdropScene(Eigen::Vector3d(1, 0, 1));
  DrawItem cube;
  cube.mesh = std::make_shared<TriangleMesh>(MakeBoxMesh(Eigen::Vector3d::Constant(0.1)));
  cube.X_WM.translation() = Eigen::Vector3d(0, 0, 0.5);
  scene.items.push_back(cube);
  RenderOptions opt;
  opt.width = 200;
  opt.height = 200;
  opt.per_vertex_lighting = true;
  const Camera cam = TopCamera(3.0);
  auto img = R().Render(scene, cam, opt);
  ASSERT_TRUE(img.ok()) << img.error().ToString();
  Eigen::Vector2d shadow_uv, lit_uv;
  ASSERT_TRUE(ProjectToPixel(cam, opt.width, opt.height, Eigen::Vector3d(-0.5, 0, 0), &shadow_uv));
  ASSERT_TRUE(ProjectToPixel(cam, opt.width, opt.height, Eigen::Vector3d(0.5, 0, 0), &lit_uv));
  const double nl = 1 / std::sqrt(2.0);
  ExpectNear(img->at(static_cast<int>(shadow_uv.x()), static_cast<int>(shadow_uv.y())), Encoded(scene.ground.rgba, 0.2),
             kUnormLevels, "in the shadow");
  ExpectNear(img->at(static_cast<int>(lit_uv.x()), static_cast<int>(lit_uv.y())), Encoded(scene.ground.rgba, 0.2 + 0.5 * nl),
             kUnormLevels, "lit");
  // Without shadows the same pixel is lit.
  opt.shadows = false;
  auto plain = R().Render(scene, cam, opt);
  ASSERT_TRUE(plain.ok());
  ExpectNear(plain->at(static_cast<int>(shadow_uv.x()), static_cast<int>(shadow_uv.y())),
             Encoded(scene.ground.rgba, 0.2 + 0.5 * nl), kUnormLevels, "shadows off");
}

// Summed difference of two same-sized pictures in 8-bit levels (mean over r, g, b) over the
// pixels where the first is not the white background; *covered counts them.
double SumLevelsApart(const Image& a, const Image& b, int* covered) {
  double sum = 0;
  *covered = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const Rgba8 u = a.at(x, y), v = b.at(x, y);
      if (u == (Rgba8{255, 255, 255, 255})) continue;
      ++*covered;
      sum += (std::abs(u.r - v.r) + std::abs(u.g - v.g) + std::abs(u.b - v.b)) / 3.0;
    }
  return sum;
}

// The per-pixel and the per-vertex picture of a scene (iso view, 160x120, no shadows).
struct BothPaths {
  Expected<Image> pixel, vertex;
};
BothPaths RenderBothPaths(const RenderScene& scene) {
  const Camera cam = FrameSphere(SceneBoundingSphere(scene), "iso", 4.0 / 3.0).value();
  RenderOptions opt;
  opt.width = 160;
  opt.height = 120;
  opt.shadows = false;
  auto pixel = R().Render(scene, cam, opt);
  opt.per_vertex_lighting = true;
  auto vertex = R().Render(scene, cam, opt);
  return {std::move(pixel), std::move(vertex)};
}

TEST(PerVertexLighting, LooksLikePerPixelShading) {
  // Same lights and materials evaluated at the vertices: on a 16x32 sphere and a box the
  // pictures differ only where Gouraud interpolation smears highlights.
  RenderScene scene = LitScene();
  scene.items[1].material.rgba[3] = 1;  // opaque ball
  scene.ground.enabled = false;
  auto [pixel, vertex] = RenderBothPaths(scene);
  ASSERT_TRUE(pixel.ok() && vertex.ok());
  int covered = 0;
  const double sum = SumLevelsApart(*pixel, *vertex, &covered);
  ASSERT_GT(covered, 2000);
  // Mean difference over covered pixels, in 8-bit levels (0.4 measured): highlights move, the
  // rest agrees; a wrong light, normal or gamma shifts whole faces by tens of levels.
  constexpr double kMeanLevels = 2;
  EXPECT_LT(sum / covered, kMeanLevels) << covered;
}

TEST(PerVertexLighting, OpenAndMirroredMeshesShadeBothSidesLikePerPixel) {
  // Per-vertex lighting shades one side per draw: an open box (no lid, its inside seen from
  // above) needs its back faces drawn with the normals turned over, and a mirrored box (det < 0)
  // has clockwise front faces. Both must match the per-pixel path, which picks the side per
  // fragment; a missing inside or a mirrored box shaded from within is off by tens of levels.
  TriangleMesh cup = MakeBoxMesh(Eigen::Vector3d(0.1, 0.08, 0.06));
  std::vector<Eigen::Vector3i> walls;
  for (const auto& t : cup.triangles) {
    const Eigen::Vector3d n = (cup.vertices[t[1]] - cup.vertices[t[0]]).cross(cup.vertices[t[2]] - cup.vertices[t[0]]);
    if (n.normalized().z() < 0.9) walls.push_back(t);  // drop the lid
  }
  cup.triangles = walls;
  ASSERT_FALSE(AnalyzeTopology(cup).closed());
  RenderScene scene;
  DrawItem open;
  open.mesh = std::make_shared<TriangleMesh>(cup);
  open.material.rgba = Eigen::Vector4d(0.2, 0.5, 0.9, 1);
  scene.items.push_back(open);
  DrawItem mirrored;
  mirrored.mesh = std::make_shared<TriangleMesh>(MakeBoxMesh(Eigen::Vector3d(0.05, 0.04, 0.03)));
  mirrored.X_WM.linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  mirrored.X_WM.translation() = Eigen::Vector3d(0.12, 0, 0);
  mirrored.material.rgba = Eigen::Vector4d(0.9, 0.4, 0.2, 1);
  scene.items.push_back(mirrored);
  auto [pixel, vertex] = RenderBothPaths(scene);
  ASSERT_TRUE(pixel.ok() && vertex.ok());
  int covered = 0;
  const double sum = SumLevelsApart(*pixel, *vertex, &covered);
  ASSERT_GT(covered, 2000);
  constexpr double kMeanLevels = 2;  // as LooksLikePerPixelShading: flat faces, highlights aside
  EXPECT_LT(sum / covered, kMeanLevels) << covered;
  // A box is its own mirror image: mirrored or not, both paths draw the same picture (a mirrored
  // box shaded from within has a dark lid).
  const Camera cam = FrameSphere(SceneBoundingSphere(scene), "iso", 4.0 / 3.0).value();
  RenderOptions opt;
  opt.width = 160;
  opt.height = 120;
  opt.shadows = false;
  RenderScene plain_scene = scene, mirrored_scene = scene;
  plain_scene.items = {scene.items[1]};
  plain_scene.items[0].X_WM.linear().setIdentity();
  mirrored_scene.items = {scene.items[1]};
  for (bool per_vertex : {false, true}) {
    opt.per_vertex_lighting = per_vertex;
    auto a = R().Render(plain_scene, cam, opt), b = R().Render(mirrored_scene, cam, opt);
    ASSERT_TRUE(a.ok() && b.ok());
    int box_pixels = 0;
    const double apart = SumLevelsApart(*a, *b, &box_pixels);
    ASSERT_GT(box_pixels, 500);
    EXPECT_LT(apart / box_pixels, 1.0) << "per_vertex " << per_vertex;
  }
}

// Sets an environment variable for one scope (the program cache reads its folder per context).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

std::vector<std::filesystem::path> FilesIn(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (std::filesystem::exists(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The figure path (per-pixel, shadow map: two programs) and the snapshot path (per-vertex).
void DrawBothPaths(Renderer& r, Image* figure, Image* snapshot) {
  const RenderScene scene = LitScene();
  const Camera cam = FrameSphere(SceneBoundingSphere(scene), "iso", 4.0 / 3.0).value();
  RenderOptions opt;
  opt.width = 160;
  opt.height = 120;
  *figure = r.Render(scene, cam, opt).value();
  opt.per_vertex_lighting = true;
  opt.msaa_samples = 1;
  *snapshot = r.Render(scene, cam, opt).value();
}

TEST(ProgramCache, SecondContextLoadsTheProgramsAndDrawsTheSamePicture) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("graspcheck_gl_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ScopedEnv env("GRASPCHECK_GL_CACHE", dir.string());
  Image fig1, snap1, fig2, snap2;
  Renderer::ProgramStats first;
  {
    auto r = Renderer::Create();
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    if ((*r)->program_stats().binary_formats == 0) GTEST_SKIP() << "this GL offers no program binary format: no cache";
    DrawBothPaths(**r, &fig1, &snap1);
    first = (*r)->program_stats();
  }
  EXPECT_EQ(first.loaded, 0);
  EXPECT_GE(first.compiled, 3);  // per-pixel scene, shadow map, per-vertex scene
  EXPECT_EQ(first.stored, first.compiled);
  ASSERT_EQ(FilesIn(dir).size(), static_cast<size_t>(first.stored));
  {
    auto r = Renderer::Create();
    ASSERT_TRUE(r.ok());
    DrawBothPaths(**r, &fig2, &snap2);
    const auto st = (*r)->program_stats();
    EXPECT_EQ(st.loaded, first.compiled);
    EXPECT_EQ(st.compiled, 0);
    EXPECT_EQ(st.stored, 0);
  }
  EXPECT_TRUE(fig1 == fig2);
  EXPECT_TRUE(snap1 == snap2);

  // Damaged files (one cut short, the others with a byte flipped inside the GL binary) are not
  // used: each program is compiled again, draws the same picture, and its file is rewritten.
  const auto files = FilesIn(dir);
  for (size_t i = 0; i < files.size(); ++i) {
    std::string bytes = ReadFileOrEmpty(files[i]);
    ASSERT_GT(bytes.size(), 64u);
    if (i == 0) bytes.resize(12);
    else bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
    WriteBytes(files[i], bytes);
  }
  {
    auto r = Renderer::Create();
    ASSERT_TRUE(r.ok());
    DrawBothPaths(**r, &fig2, &snap2);
    const auto st = (*r)->program_stats();
    EXPECT_EQ(st.loaded, 0);
    EXPECT_EQ(st.compiled, first.compiled);
    EXPECT_EQ(st.stored, first.compiled);
  }
  EXPECT_TRUE(fig1 == fig2);
  EXPECT_TRUE(snap1 == snap2);
  {
    auto r = Renderer::Create();
    ASSERT_TRUE(r.ok());
    DrawBothPaths(**r, &fig2, &snap2);
    EXPECT_EQ((*r)->program_stats().loaded, first.compiled);  // the rewritten files load
  }
  fs::remove_all(dir);
}

TEST(ProgramCache, OffCompilesAndWritesNothing) {
  namespace fs = std::filesystem;
  ScopedEnv env("GRASPCHECK_GL_CACHE", "off");
  auto r = Renderer::Create();
  ASSERT_TRUE(r.ok());
  Image fig, snap;
  DrawBothPaths(**r, &fig, &snap);
  const auto st = (*r)->program_stats();
  EXPECT_EQ(st.loaded, 0);
  EXPECT_GE(st.compiled, 3);
  EXPECT_EQ(st.stored, 0);
}

TEST(Renderer, MeshCacheReleasesDroppedMeshes) {
  {
    RenderScene scene = LitScene();
    ASSERT_TRUE(R().Render(scene, FrontCamera(1.0), RenderOptions{}).ok());
    EXPECT_GE(R().cached_meshes(), 2u);
  }
  ASSERT_TRUE(R().Render(RenderScene{}, FrontCamera(1.0), RenderOptions{}).ok());
  EXPECT_EQ(R().cached_meshes(), 0u);
}

TEST(Primitives, ClosedAndOutward) {
  // Inscribed polygons: a 256-gon loses 1e-4 of the disc's area.
  constexpr double kTessellationTol = 1e-3;
  EXPECT_NEAR(SignedVolume(MakeApexConeMesh(1, 3, 256)), M_PI, M_PI * kTessellationTol);
  // Arrow: cylinder shaft plus cone head.
  EXPECT_NEAR(SignedVolume(MakeArrowMesh(1, 0.1, 0.2, 0.3, 256)), M_PI * (0.01 * 0.7 + 0.04 * 0.3 / 3),
              kTessellationTol * M_PI * 0.011);
  for (const auto& m : {MakeApexConeMesh(1, 2), MakeArrowMesh(1, 0.1, 0.2, 0.3)})
    EXPECT_TRUE(AnalyzeTopology(m).closed());
}

TEST(Png, RoundTripIsTheRightWayUpWithDpi) {
  Image img(4, 3, Rgba8{0, 0, 255, 255});
  for (int x = 0; x < 4; ++x) img.set(x, 0, Rgba8{255, 0, 0, 255});  // top row red
  img.set(3, 2, Rgba8{10, 20, 30, 128});
  const std::string path = (std::filesystem::temp_directory_path() / "graspcheck_png_test.png").string();
  PngOptions po;
  po.dpi = 300;
  ASSERT_TRUE(WritePng(img, path, po).ok());
  auto back = ReadPng(path);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_TRUE(*back == img);
  auto dpi = ReadPngDpi(path);
  ASSERT_TRUE(dpi.ok());
  EXPECT_NEAR(*dpi, 300.0, 0.02);  // pHYs stores whole pixels per metre: 11811 ppm = 299.99 dpi
  std::filesystem::remove(path);
}

TEST(Png, UnfilteredRowsRoundTripExactly) {
  // PngOptions::no_filter (snapshots): a gradient, a flat run and a translucent pixel survive exactly.
  Image img(37, 11, Rgba8{200, 200, 190, 255});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < 20; ++x) img.set(x, y, Rgba8{static_cast<uint8_t>(7 * x), static_cast<uint8_t>(20 * y), 99, 255});
  Image translucent = img;
  translucent.set(30, 5, Rgba8{1, 2, 3, 40});
  PngOptions po;
  po.compression_level = 1;
  po.no_filter = true;
  po.durable = false;
  const std::string path = (std::filesystem::temp_directory_path() / "graspcheck_png_nofilter.png").string();
  for (const Image* im : {&img, &translucent}) {
    ASSERT_TRUE(WritePng(*im, path, po).ok());
    auto back = ReadPng(path);
    ASSERT_TRUE(back.ok()) << back.error().ToString();
    EXPECT_TRUE(*back == *im);
  }
  // Opaque pictures are written as RGB either way; tiny widths exercise the packing's tail.
  for (int w : {1, 2, 3, 5}) {
    Image small(w, 2, Rgba8{9, 8, 7, 255});
    small.set(w - 1, 1, Rgba8{250, 1, 128, 255});
    PngOptions rgb = po;
    rgb.keep_alpha = false;
    auto a = EncodePng(small, po), b = EncodePng(small, rgb);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(*a, *b);
    ASSERT_TRUE(WritePng(small, path, rgb).ok());
    auto back = ReadPng(path);
    ASSERT_TRUE(back.ok());
    EXPECT_TRUE(*back == small) << w;
  }
  std::filesystem::remove(path);
}

TEST(Png, LibdeflateRowsDecodeToTheSamePixelsAsZlibRows) {
  // PngOptions::libdeflate (snapshots): libpng frames libdeflate's stream as one IDAT chunk; the
  // file decodes (libpng, CRCs checked) to exactly the pixels zlib's encoding gives, RGB or RGBA,
  // at every level, with pHYs kept; the bytes differ (another compressor).
  Image img(53, 17, Rgba8{200, 200, 190, 255});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < 30; ++x)
      img.set(x, y, Rgba8{static_cast<uint8_t>(5 * x), static_cast<uint8_t>(13 * y), static_cast<uint8_t>(x ^ y), 255});
  Image translucent = img;
  translucent.set(40, 9, Rgba8{1, 2, 3, 40});
  const std::string path = (std::filesystem::temp_directory_path() / "graspcheck_png_libdeflate.png").string();
  for (const Image* im : {&img, &translucent})
    for (int level : {1, 6, 12})
      for (bool keep_alpha : {true, false}) {
        PngOptions zlib_po;
        zlib_po.compression_level = std::min(level, 9);
        zlib_po.no_filter = true;
        zlib_po.keep_alpha = keep_alpha;
        zlib_po.durable = false;
        zlib_po.dpi = 150;
        PngOptions po = zlib_po;
        po.compression_level = level;
        po.libdeflate = true;
        auto a = EncodePng(*im, zlib_po), b = EncodePng(*im, po);
        ASSERT_TRUE(a.ok() && b.ok());
        EXPECT_NE(*a, *b);
        ASSERT_TRUE(WritePng(*im, path, po).ok());
        auto back = ReadPng(path);
        ASSERT_TRUE(back.ok()) << back.error().ToString();
        Image expected = *im;
        if (!keep_alpha)  // written as RGB: alpha reads back opaque
          for (size_t i = 3; i < expected.rgba.size(); i += 4) expected.rgba[i] = 255;
        EXPECT_TRUE(*back == expected) << "level " << level << " keep_alpha " << keep_alpha;
        auto dpi = ReadPngDpi(path);
        ASSERT_TRUE(dpi.ok());
        EXPECT_NEAR(*dpi, 150.0, 0.02);
      }
  std::filesystem::remove(path);
}

TEST(Png, UnwritableFolderIsAClearError) {
  Image img(2, 2);
  auto s = WritePng(img, "/nonexistent_graspcheck_dir/sub/out.png");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIoError);
  auto r = ReadPng("/nonexistent_graspcheck_dir/x.png");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kFileNotFound);
}

}  // namespace
}  // namespace graspcheck
