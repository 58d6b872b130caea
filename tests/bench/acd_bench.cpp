// Decomposition benchmark: the seed's Table 1 (one iteration), HACD and this decomposition on the
// same meshes in the same process (parts, H, IoU, time) next to the peers' published rows, a
// lambda sweep (parts against H), and a 16k-triangle scan decomposed to H <= 1 % of its diagonal.
// Times are thread CPU seconds (median of repetitions), so other jobs on the machine do not
// inflate them.
//
// Run (one core):  taskset -c 0 build/bench/acd_bench
// Google Benchmark flags work as usual (e.g. --benchmark_filter=Iteration); the tables are
// printed after the registered benchmarks. Meshes absent on this machine are skipped.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <sys/stat.h>
#include <time.h>
#include <vector>

#include <benchmark/benchmark.h>

#include "planner/acd.h"
#include "planner/acd_evaluate.h"
#include "planner/mesh_io.h"

#ifdef GRASPCHECK_HAVE_HACD
#include <HACD/hacdHACD.h>
#endif

namespace graspcheck {
namespace {

bool Exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

const std::string kSource = GRASPCHECK_SOURCE_DIR;
const std::string kBench = kSource + "/../shared/bench/acd/";
const std::string kCorpus = kSource + "/../shared/corpus/objects/";

struct TableObject {
  std::string label;
  std::string path;
  double paper_seconds;  // seed Table 1, 500 MHz SunBlade
  double target_seconds;
};

// Bundled Table 1 objects when present, else the shared benchmark meshes of the same shapes.
std::vector<TableObject> Table1Objects() {
  const std::string assets = kSource + "/assets/objects/";
  auto pick = [&](const std::string& bundled, const std::string& shared) {
    return Exists(assets + bundled) ? assets + bundled : kBench + shared;
  };
  return {{"polyhedral (U)", pick("u_bracket.obj", "ushape.obj"), 0.08, 1e-3},
          {"bottle", pick("bottle.obj", "bottle.obj"), 0.12, 1e-3},
          {"mug", pick("mug.obj", "mug.obj"), 0.71, 5e-3},
          {"glass", pick("glass.obj", "glass.obj"), 13.58, 20e-3}};
}

Expected<TriangleMesh> Load(const std::string& path) {
  auto m = LoadMesh(path);
  if (!m) return m.error();
  return m->mesh;
}

// This thread's CPU time: on a machine shared with other jobs, wall time measures the queue,
// not the code; "time on one core" is the CPU time of the one thread doing the work.
double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Median thread CPU time of `fn` over enough repetitions to fill ~0.3 s (at least 3).
double MedianSeconds(const std::function<void()>& fn) {
  std::vector<double> t;
  double total = 0;
  while (t.size() < 3 || (total < 0.3 && t.size() < 200)) {
    const double a = ThreadSeconds();
    fn();
    const double s = ThreadSeconds() - a;
    t.push_back(s);
    total += s;
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// One decomposition iteration: analysis of the object (hull, notches, pockets, bridges,
// concavity), the cut of the worst notch, and the analysis of the two children.
double OneIteration(const TriangleMesh& mesh, const AcdParams& params) {
  auto d = BeginDecomposition(mesh, params);
  if (!d) return -1;
  auto r = SplitComponent(&*d, 0);
  return r ? static_cast<double>(r->size()) : -1;
}

std::vector<TriangleMesh> Hulls(const Decomposition& d) {
  std::vector<TriangleMesh> h;
  for (int l : d.leaves) h.push_back(d.nodes[l].hull_O);
  return h;
}

#ifdef GRASPCHECK_HAVE_HACD
// HACD with the Bullet ConvexDecompositionDemo settings (as the README's peer rows).
std::vector<TriangleMesh> RunHacd(const TriangleMesh& mesh) {
  std::vector<HACD::Vec3<HACD::Real>> pts;
  std::vector<HACD::Vec3<long>> tris;
  for (const auto& v : mesh.vertices) pts.emplace_back(v.x(), v.y(), v.z());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  HACD::HACD hacd;
  hacd.SetPoints(pts.data());
  hacd.SetNPoints(pts.size());
  hacd.SetTriangles(tris.data());
  hacd.SetNTriangles(tris.size());
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(2);
  hacd.SetNVerticesPerCH(100);
  hacd.SetConcavity(100);
  hacd.SetAddExtraDistPoints(false);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(false);
  hacd.Compute();
  std::vector<TriangleMesh> out;
  for (size_t c = 0; c < hacd.GetNClusters(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> p(hacd.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> t(hacd.GetNTrianglesCH(c));
    hacd.GetCH(c, p.data(), t.data());
    TriangleMesh m;
    for (const auto& q : p) m.vertices.emplace_back(q.X(), q.Y(), q.Z());
    for (const auto& q : t) m.triangles.emplace_back(static_cast<int>(q.X()), static_cast<int>(q.Y()), static_cast<int>(q.Z()));
    out.push_back(std::move(m));
  }
  return out;
}
#endif

struct PeerRow { const char* name; int parts; double h_mm; double seconds; };
struct BenchMesh {
  const char* file;
  double lambda;  // m, the setting reported in the comparison
  PeerRow hacd, vhacd, coacd;
  bool thin_walled = false;  // cut by principal-axis planes with lookahead (see ThinWallParams)
};

// The settings for thin-walled shells (the glass): planes from the principal axes through the
// notch (meridian planes cut a bowl into staves, axis-normal planes into bands), each of the 16
// best balanced candidates cut for real, the one whose parts' concavities sum lowest kept. The
// seed's notch planes with the smallest cut slice a 2 mm wall into rings whose hulls fill the bowl.
AcdParams ThinWallParams(double lambda) {
  AcdParams p;
  p.lambda = lambda;
  p.family = CutFamily::kAxes;
  p.criterion = CutCriterion::kLookahead;
  p.lookahead_candidates = 16;
  return p;
}

AcdParams ParamsFor(const BenchMesh& b, double lambda) {
  if (b.thin_walled) return ThinWallParams(lambda);
  AcdParams p;
  p.lambda = lambda;
  return p;
}

// Peers' rows from ../shared/bench/acd/README.md (measured there on this machine, one core).
const BenchMesh kBenchMeshes[] = {
    {"ushape.obj", 0.002, {"HACD", 3, 0.20, 0.02}, {"V-HACD", 34, 1.02, 3.6}, {"CoACD", 3, 0.11, 0.86}},
    {"bottle.obj", 0.002, {"HACD", 2, 0.30, 0.02}, {"V-HACD", 64, 5.75, 4.1}, {"CoACD", 2, 0.24, 0.26}},
    {"mug.obj", 0.0027, {"HACD", 12, 34.8, 0.14}, {"V-HACD", 64, 4.65, 11.2}, {"CoACD", 23, 2.75, 5.5}},
    {"glass.obj", 0.0046, {"HACD", 16, 42.9, 4.0}, {"V-HACD", 64, 6.57, 9.0}, {"CoACD", 41, 4.61, 15.7}, true},
};

void PrintTable1() {
  std::printf("\n== Seed Table 1: one decomposition iteration (thread CPU time, one core) ==\n");
  std::printf("%-16s %8s %12s %12s %10s %9s  %s\n", "object", "facets", "this (ms)", "target (ms)", "paper (s)",
              "speed-up", "mesh");
  AcdParams params;
  for (const auto& o : Table1Objects()) {
    auto mesh = Load(o.path);
    if (!mesh) { std::printf("%-16s skipped: %s\n", o.label.c_str(), mesh.error().ToString().c_str()); continue; }
    const double s = MedianSeconds([&] { benchmark::DoNotOptimize(OneIteration(*mesh, params)); });
    std::printf("%-16s %8zu %12.3f %12.1f %10.2f %8.0fx  %s %s\n", o.label.c_str(), mesh->triangles.size(), s * 1e3,
                o.target_seconds * 1e3, o.paper_seconds, o.paper_seconds / s, s <= o.target_seconds ? "MET " : "MISSED ",
                o.path.c_str());
  }
}

void PrintPeers() {
  std::printf("\n== Side by side with peers (H: two-way Hausdorff surface <-> union of hulls; one core) ==\n");
  std::printf("%-8s %-22s %6s %9s %7s %7s %9s\n", "mesh", "method", "parts", "H (mm)", "H (%)", "IoU", "time (s)");
  EvaluateParams ep;
  for (const auto& b : kBenchMeshes) {
    const std::string path = kBench + b.file;
    if (!Exists(path)) { std::printf("%-8s skipped: %s absent\n", b.file, path.c_str()); continue; }
    auto mesh = Load(path);
    if (!mesh) { std::printf("%-8s skipped: %s\n", b.file, mesh.error().ToString().c_str()); continue; }
    const AcdParams params = ParamsFor(b, b.lambda);
    Expected<Decomposition> d = MakeError(ErrorCode::kInternal, "not run");
    const double ours_s = MedianSeconds([&] { d = DecomposeConvex(*mesh, params); });
    if (!d) { std::printf("%-8s ours failed: %s\n", b.file, d.error().ToString().c_str()); continue; }
    auto s = EvaluateDecomposition(*mesh, Hulls(*d), ep);
    char label[64];
    std::snprintf(label, sizeof label, "graspcheck (l=%.2fmm%s)", b.lambda * 1e3, b.thin_walled ? ",axes" : "");
    if (s) std::printf("%-8s %-22s %6d %9.2f %7.2f %7.3f %9.4f\n", b.file, label, s->parts, s->hausdorff * 1e3, s->hausdorff_pct, s->iou, ours_s);
#ifdef GRASPCHECK_HAVE_HACD
    std::vector<TriangleMesh> hh;
    const double t0 = ThreadSeconds();
    hh = RunHacd(*mesh);
    const double hacd_s = ThreadSeconds() - t0;
    auto hs = EvaluateDecomposition(*mesh, hh, ep);
    if (hs) std::printf("%-8s %-22s %6d %9.2f %7.2f %7.3f %9.4f\n", b.file, "HACD (run here)", hs->parts, hs->hausdorff * 1e3, hs->hausdorff_pct, hs->iou, hacd_s);
#else
    std::printf("%-8s %-22s (HACD not found at build time)\n", b.file, "HACD (run here)");
#endif
    for (const PeerRow* p : {&b.hacd, &b.vhacd, &b.coacd}) {
      std::printf("%-8s %-22s %6d %9.2f %7s %7s %9.2f\n", b.file, (std::string(p->name) + " (README)").c_str(), p->parts, p->h_mm, "", "", p->seconds);
    }
    if (s) {
      const bool acc = s->hausdorff * 1e3 <= b.coacd.h_mm && s->parts <= b.coacd.parts;
      const bool fast = ours_s <= b.hacd.seconds;
      std::printf("%-8s target (CoACD's H with no more parts, in HACD's time): accuracy %s, speed %s (%.0fx faster than CoACD)\n",
                  b.file, acc ? "MET" : "MISSED", fast ? "MET" : "MISSED", b.coacd.seconds / ours_s);
    }
  }
}

void PrintSweep() {
  std::printf("\n== Lambda sweep: parts against H ==\n");
  std::printf("%-8s %10s %6s %9s %7s %9s\n", "mesh", "lambda(mm)", "parts", "H (mm)", "IoU", "time (s)");
  EvaluateParams ep;
  ep.surface_samples = 30000;
  ep.grid_resolution = 160;
  for (const BenchMesh& b : kBenchMeshes) {
    const char* file = b.file;
    if (std::string(file) != "mug.obj" && std::string(file) != "glass.obj") continue;
    const std::string path = kBench + file;
    if (!Exists(path)) continue;
    auto mesh = Load(path);
    if (!mesh) continue;
    for (double l : {0.012, 0.008, 0.006, 0.004, 0.003, 0.0025, 0.002, 0.0015, 0.001}) {
      AcdParams params = ParamsFor(b, l);
      params.max_parts = 128;
      const double t0 = ThreadSeconds();
      auto d = DecomposeConvex(*mesh, params);
      const double sec = ThreadSeconds() - t0;
      if (!d) continue;
      auto s = EvaluateDecomposition(*mesh, Hulls(*d), ep);
      if (s) std::printf("%-8s %10.2f %6d %9.2f %7.3f %9.4f\n", file, l * 1e3, s->parts, s->hausdorff * 1e3, s->iou, sec);
    }
  }
}

void PrintScan() {
  std::printf("\n== 16k-triangle scan to H <= 1 %% of its diagonal (target < 2 s) ==\n");
  const std::string path = kCorpus + "ycb_003_cracker_box/nontextured.ply";
  if (!Exists(path)) { std::printf("skipped: %s absent\n", path.c_str()); return; }
  auto mesh = Load(path);
  if (!mesh) { std::printf("skipped: %s\n", mesh.error().ToString().c_str()); return; }
  AcdParams params;
  params.lambda_rel = 0.005;  // concavity tolerance half the H target
  const double t0 = ThreadSeconds();
  auto d = DecomposeConvex(*mesh, params);
  const double sec = ThreadSeconds() - t0;
  if (!d) { std::printf("decomposition failed: %s\n", d.error().ToString().c_str()); return; }
  auto s = EvaluateDecomposition(*mesh, Hulls(*d));
  if (!s) return;
  std::printf("cracker box: %zu triangles -> %d parts, H %.2f mm = %.2f %% of diagonal, IoU %.3f, %.3f s: %s\n",
              mesh->triangles.size(), s->parts, s->hausdorff * 1e3, s->hausdorff_pct, s->iou, sec,
              (s->hausdorff_pct <= 1.0 && sec < 2.0) ? "MET" : "MISSED");
}

void RegisterIterationBenchmarks() {
  for (const auto& o : Table1Objects()) {
    if (!Exists(o.path)) continue;
    benchmark::RegisterBenchmark(("AcdOneIteration/" + o.label).c_str(), [o](benchmark::State& state) {
      auto mesh = Load(o.path);
      if (!mesh) { state.SkipWithError(mesh.error().message.c_str()); return; }
      AcdParams params;
      for (auto _ : state) benchmark::DoNotOptimize(OneIteration(*mesh, params));
      state.counters["facets"] = static_cast<double>(mesh->triangles.size());
    })->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace graspcheck

int main(int argc, char** argv) {
  graspcheck::RegisterIterationBenchmarks();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  graspcheck::PrintTable1();
  graspcheck::PrintPeers();
  graspcheck::PrintSweep();
  graspcheck::PrintScan();
  benchmark::Shutdown();
  return 0;
}
