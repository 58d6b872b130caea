// Snapshot throughput: 640x480, 4x MSAA, shadows, a ~30,000-triangle scene (the YCB mug from
// the corpus, the Franka hand's visual meshes, a table, an obstacle), PNG encoding included.
// Target (issue 5): >= 40 snapshots/s on the 2-core machine. Falls back to generated meshes
// of the same size when ../shared/corpus is absent.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <algorithm>
#include <time.h>
#include <filesystem>
#include <memory>

#include "planner/gripper.h"
#include "planner/mesh_io.h"
#include "planner/primitives.h"
#include "render/figures.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/snapshots.h"

namespace graspcheck {
namespace {

struct BenchScene {
  std::unique_ptr<SnapshotScene> snapshot;
  std::unique_ptr<GripperModel> gripper;
  size_t triangles = 0;
  std::string what;
};

BenchScene& Bench() {
  static BenchScene s = [] {
    BenchScene b;
    const std::string corpus = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus";
    TriangleMesh object;
    auto mug = LoadMesh(corpus + "/objects/ycb_025_mug/nontextured.ply");
    if (mug) {
      object = mug->mesh;
      b.what = "YCB mug";
    } else {
      object = MakeCylinderMesh(0.04, 0.1, 4000);
      b.what = "generated cylinder (corpus absent)";
    }
    auto franka = LoadGripper(corpus + "/grippers/franka_hand/franka_hand.profile.json");
    if (!franka) franka = LoadGripper("franka_hand");
    if (!franka) franka = LoadGripper("parallel_jaw");
    b.gripper = std::make_unique<GripperModel>(franka.value());
    Scene ps;
    ps.has_table = true;
    Obstacle ball;
    ball.type = Obstacle::Type::kMesh;
    ball.mesh_B = MakeSphereMesh(0.03, 60, 50);  // fills the scene up to ~30k triangles
    ball.X_WB.translation() = Eigen::Vector3d(0.12, 0.05, 0.03);
    ps.obstacles.push_back(ball);
    Obstacle box;
    box.type = Obstacle::Type::kBox;
    box.box_size = Eigen::Vector3d(0.05, 0.05, 0.12);
    box.mesh_B = MakeBoxMesh(box.box_size);
    box.X_WB.translation() = Eigen::Vector3d(-0.1, 0.08, 0.06);
    ps.obstacles.push_back(box);
    const Aabb bb = ComputeAabb(object);
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.translation() = Eigen::Vector3d(0, 0, -bb.min.z());
    SnapshotParams params;  // the benchmark size (validate's default is smaller)
    params.width = 640;
    params.height = 480;
    params.msaa_samples = 4;
    params.shadows = true;
    b.snapshot = std::make_unique<SnapshotScene>(MakeSnapshotScene(object, X_WO, *b.gripper, &ps, params).value());
    b.triangles = object.num_triangles() + ball.mesh_B.num_triangles() + box.mesh_B.num_triangles();
    for (const auto& p : b.snapshot->gripper.parts) b.triangles += p.mesh_Geo->num_triangles();
    return b;
  }();
  return s;
}

// Frame i of a bench scene: the open hand `height` above the world origin, pointing down and
// turning a little each frame (as different trials would); every third frame has `other` as its
// outcome, the rest "held".
SnapshotFrame TurningHandFrame(const GripperModel& gripper, const Eigen::Isometry3d& X_WO, double height, int i,
                               const char* other) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = (Eigen::AngleAxisd(0.05 * (i % 20), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
  X_WG.translation() = Eigen::Vector3d(0, 0, height);
  return MakeSnapshotFrame("close", X_WO, gripper, X_WG, OpenConfiguration(gripper), i % 3 ? "held" : other);
}

SnapshotFrame Frame(int i) {
  const BenchScene& b = Bench();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0, 0, -ComputeAabb(*b.snapshot->object_O).min.z());
  return TurningHandFrame(*b.gripper, X_WO, 0.2, i, "slipped");
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_SnapshotRenderOnly(benchmark::State& state) {
  Renderer* r = ThreadRenderer().value();
  int i = 0;
  for (auto _ : state) {
    auto img = RenderSnapshot(*r, *Bench().snapshot, Frame(i++));
    benchmark::DoNotOptimize(img.value().rgba.data());
  }
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(Bench().triangles);
}

void BM_SnapshotWithPng(benchmark::State& state) {
  Renderer* r = ThreadRenderer().value();
  SnapshotScene scene = *Bench().snapshot;
  scene.params.shadows = state.range(0) != 0;
  // 1: the snapshot default (per-vertex lighting, backdrop floor, projected shadows);
  // 0: figure quality (per-pixel lighting, shadow map, ground plane with grid and fade).
  scene.params.per_vertex_lighting = scene.params.backdrop_ground = state.range(1) != 0;
  const std::clock_t c0 = std::clock();  // process CPU time: includes llvmpipe's worker threads
  const PngOptions po = SnapshotPngOptions(Bench().snapshot->params);  // as RenderTrialSnapshots writes them
  int i = 0;
  size_t bytes = 0;
  double png_s = 0;
  const double t0 = ThreadCpuSeconds();
  for (auto _ : state) {
    auto img = RenderSnapshot(*r, scene, Frame(i++));
    const double p0 = ThreadCpuSeconds();
    auto png = EncodePng(img.value(), po);
    png_s += ThreadCpuSeconds() - p0;
    bytes = png.value().size();
  }
  // Share of this thread's CPU spent encoding PNGs (rendering runs on it too: LP_NUM_THREADS=0).
  state.counters["png_%"] = benchmark::Counter(100 * png_s / std::max(1e-9, ThreadCpuSeconds() - t0), benchmark::Counter::kAvgThreads);
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["png_kB"] = benchmark::Counter(bytes / 1024.0, benchmark::Counter::kAvgThreads);
  state.counters["triangles"] = benchmark::Counter(static_cast<double>(Bench().triangles), benchmark::Counter::kAvgThreads);
  // What an idle 2-core machine would reach: llvmpipe spreads the frame over both cores (or,
  // in the 2-thread variant, each thread renders its own frames with its own context). The
  // process CPU time is shared by the threads, so divide by every thread's images.
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  state.counters["cpu_ms/image"] =
      benchmark::Counter(1e3 * cpu_s / (static_cast<double>(state.iterations()) * state.threads()), benchmark::Counter::kAvgThreads);
}

// What validate --snapshots pays per trial frame: render, encode and write (rename, no fsync).
void BM_SnapshotWritten(benchmark::State& state) {
  SnapshotScene scene = *Bench().snapshot;
  scene.params.width = static_cast<int>(state.range(0));
  scene.params.height = static_cast<int>(state.range(1));
  const std::string dir = (std::filesystem::temp_directory_path() / "graspcheck_render_bench").string();
  int i = 0;
  for (auto _ : state) {
    auto paths = RenderTrialSnapshots(scene, {Frame(i++)}, dir, "bench");
    benchmark::DoNotOptimize(paths.value().size());
  }
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}

// A validate --snapshots frame: the bundled mug (assets/objects/mug.obj) and the parallel-jaw
// gripper, no table, with the validate hook's scene; args width, height, msaa, shadows, png
// (0: render only; 1: encode; 2: encode and write atomically as RenderTrialSnapshots does).
struct ValidateScene {
  std::unique_ptr<GripperModel> gripper;
  std::unique_ptr<SnapshotScene> scene;
  TriangleMesh object;
};
ValidateScene& Validate() {
  static ValidateScene v = [] {
    ValidateScene s;
    s.object = LoadMesh(std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/mug.obj").value().mesh;
    s.gripper = std::make_unique<GripperModel>(LoadGripper("parallel_jaw").value());
    s.scene = std::make_unique<SnapshotScene>(MakeSnapshotScene(s.object, Eigen::Isometry3d::Identity(), *s.gripper, nullptr).value());
    return s;
  }();
  return v;
}
SnapshotFrame ValidateFrame(int i) {
  return TurningHandFrame(*Validate().gripper, Eigen::Isometry3d::Identity(), 0.15, i, "dropped");
}
void BM_ValidateSnapshot(benchmark::State& state) {
  SnapshotScene scene = *Validate().scene;
  scene.params.width = static_cast<int>(state.range(0));
  scene.params.height = static_cast<int>(state.range(1));
  scene.params.msaa_samples = static_cast<int>(state.range(2));
  scene.params.shadows = state.range(3) != 0;
  const int png = static_cast<int>(state.range(4));
  Renderer* r = ThreadRenderer().value();
  const std::string dir = (std::filesystem::temp_directory_path() / "graspcheck_render_bench_v").string();
  const PngOptions po = SnapshotPngOptions(scene.params);  // as RenderTrialSnapshots writes them
  int i = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    if (png == 2) {
      auto paths = RenderTrialSnapshots(scene, {ValidateFrame(i++)}, dir, "bench");
      benchmark::DoNotOptimize(paths.value().size());
      continue;
    }
    auto img = RenderSnapshot(*r, scene, ValidateFrame(i++));
    if (png == 1) bytes = EncodePng(img.value(), po).value().size();
    benchmark::DoNotOptimize(img.value().rgba.data());
  }
  state.counters["png_kB"] = bytes / 1024.0;
  std::filesystem::remove_all(dir);
}

// Args: zlib level, filter (0 adaptive, 1 SUB only, 2 none), Z_RLE, picture (0: the 640x480 bench snapshot; 1: a
// validate snapshot at its default size).
void BM_PngEncode(benchmark::State& state) {
  Renderer* r = ThreadRenderer().value();
  const Image img = state.range(3) ? RenderSnapshot(*r, *Validate().scene, ValidateFrame(0)).value()
                                   : RenderSnapshot(*r, *Bench().snapshot, Frame(0)).value();
  PngOptions po;
  po.compression_level = static_cast<int>(state.range(0));
  po.fast_filters = state.range(1) == 1;
  po.no_filter = state.range(1) == 2;
  po.rle = state.range(2) != 0;
  size_t bytes = 0;
  for (auto _ : state) bytes = EncodePng(img, po).value().size();
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["png_kB"] = bytes / 1024.0;
}

BENCHMARK(BM_SnapshotRenderOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_SnapshotWithPng)->ArgNames({"shadows", "per_vertex"})->Args({1, 1})->Args({1, 0})->Args({0, 1})->Args({0, 0})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
// Two threads, one OSMesa context each (ThreadRenderer), as validate --snapshots renders from
// its workers; images/s is the sum over both. Run with LP_NUM_THREADS=0 (or 1, as `run` sets
// it) so that llvmpipe does not add rasteriser threads of its own to each context.
BENCHMARK(BM_SnapshotWithPng)->ArgNames({"shadows", "per_vertex"})->Args({1, 1})->Args({1, 0})->Threads(2)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
// 640x480 as in the issue; 240x180 is validate --snapshots' default.
BENCHMARK(BM_SnapshotWritten)->Args({640, 480})->Args({240, 180})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ValidateSnapshot)->ArgNames({"w", "h", "msaa", "shadows", "png"})
    ->Args({400, 300, 4, 1, 0})->Args({400, 300, 4, 1, 1})->Args({400, 300, 4, 1, 2})
    ->Args({400, 300, 4, 0, 0})->Args({400, 300, 1, 1, 0})->Args({400, 300, 1, 0, 0})
    ->Args({240, 180, 4, 1, 0})->Args({240, 180, 4, 1, 1})->Args({240, 180, 4, 1, 2})->Args({240, 180, 1, 1, 0})->Args({240, 180, 1, 1, 2})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PngEncode)->ArgNames({"level", "filter", "rle", "small"})
    ->Args({1, 1, 0, 0})->Args({1, 2, 0, 0})->Args({1, 1, 1, 0})->Args({1, 0, 1, 0})->Args({3, 1, 0, 0})->Args({6, 0, 0, 0})->Args({9, 0, 0, 0})
    ->Args({1, 1, 0, 1})->Args({1, 2, 0, 1})->Args({1, 1, 1, 1})->Args({1, 0, 1, 1})->Args({1, 0, 0, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace graspcheck

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  // Cold start, as the first snapshot of a validate run pays it: context, shader compilation.
  {
    using C = std::chrono::steady_clock;
    const auto& v = graspcheck::Validate();
    const auto t0 = C::now();
    const std::clock_t c0 = std::clock();
    auto r0 = graspcheck::ThreadRenderer();
    const auto t1 = C::now();
    const std::clock_t c1 = std::clock();
    auto i0 = graspcheck::RenderSnapshot(*r0.value(), *v.scene, graspcheck::ValidateFrame(0));
    const auto t2 = C::now();
    const std::clock_t c2 = std::clock();
    auto i1 = graspcheck::RenderSnapshot(*r0.value(), *v.scene, graspcheck::ValidateFrame(1));
    const auto t3 = C::now();
    const std::clock_t c3 = std::clock();
    auto ms = [](C::duration d) { return 1e3 * std::chrono::duration<double>(d).count(); };
    auto cms = [](std::clock_t a, std::clock_t b) { return 1e3 * static_cast<double>(b - a) / CLOCKS_PER_SEC; };
    std::printf("cold start (validate scene %dx%d): context %.1f ms (cpu %.1f), first snapshot %.1f ms (cpu %.1f), second %.1f ms (cpu %.1f)\n",
                v.scene->params.width, v.scene->params.height, ms(t1 - t0), cms(c0, c1), ms(t2 - t1), cms(c1, c2), ms(t3 - t2), cms(c2, c3));
  }
  const auto& b = graspcheck::Bench();
  auto r = graspcheck::ThreadRenderer();
  std::printf("render_bench: %zu triangles (%s + %s), 640x480, 4x MSAA; %s\n", b.triangles, b.what.c_str(),
              b.gripper->profile.name.c_str(), r ? (*r)->gl_renderer().c_str() : r.error().ToString().c_str());
  if (const char* out = std::getenv("RENDER_BENCH_SAVE")) {
    auto img = graspcheck::RenderSnapshot(*r.value(), *b.snapshot, graspcheck::Frame(1));
    if (img) (void)graspcheck::WritePng(*img, out);
  }
  std::printf("target: >= 40 snapshots/s including PNG encoding (BM_SnapshotWithPng images/s); cpu_ms/image is the\n"
              "process CPU time per image (llvmpipe threads included): 2000 / cpu_ms is the rate an idle 2-core machine allows\n");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
