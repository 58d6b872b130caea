#include "planner/acd.h"
#include "planner/acd_evaluate.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planner/mesh.h"
#include "planner/mesh_io.h"
#include "planner/primitives.h"
#include "tests/cli_run.h"
#include "tests/planner/acd_test_shapes.h"

namespace graspcheck {
namespace {

using testing::Box;
using testing::Prism;
using testing::UBlock;

// Volumes must add up to the object's within this (the requirement).
constexpr double kVolumeRelTol = 1e-9;
// A part is convex when no notch exceeds this depth: double rounding on a 90 mm block.
constexpr double kConvexDepth = 1e-9;
// Vertices on a cutting plane are snapped within 1e-10 of the diagonal; allow 1e-9 m.
constexpr double kPlaneSideTol = 1e-9;

bool ClosedOriented(const TriangleMesh& m) {
  const MeshTopology t = AnalyzeTopology(m);
  return t.closed() && t.consistently_oriented;
}

TEST(AcdTest, UBlockHasTwoNotches) {
  const auto notches = FindNotches(UBlock(), 0.5);
  ASSERT_EQ(notches.size(), 2u);
  for (const auto& n : notches) {
    EXPECT_NEAR(n.p_OM_O.y(), 0.030, 1e-12);
    EXPECT_NEAR(n.p_OM_O.z(), 0.015, 1e-12);
  }
}

TEST(AcdTest, ConvexShapesHaveNoNotches) {
  EXPECT_TRUE(FindNotches(Box(0.1, 0.2, 0.3), 0.5).empty());
  EXPECT_TRUE(FindNotches(Prism(32, 0.04, 0.1), 0.5).empty());
}

TEST(AcdTest, SplitBoxInHalvesIsClosedAndConservesVolume) {
  const TriangleMesh box = Box(0.1, 0.2, 0.3);
  auto split = SplitByPlane(box, CutPlane{Eigen::Vector3d(1, 1, 0).normalized(), 0.1});
  ASSERT_TRUE(split.ok()) << split.error().ToString();
  ASSERT_EQ(split->below.size(), 1u);
  ASSERT_EQ(split->above.size(), 1u);
  EXPECT_TRUE(ClosedOriented(split->below[0]));
  EXPECT_TRUE(ClosedOriented(split->above[0]));
  const double total = MeshVolume(split->below[0]) + MeshVolume(split->above[0]);
  EXPECT_NEAR(total, 0.1 * 0.2 * 0.3, kVolumeRelTol * 0.006);
  // The plane x + y = 0.1*sqrt(2) cuts the box's 0.3-high section along a segment of length
  // from (0.1*sqrt2, 0) ... (0, 0.1*sqrt2) clipped to the box: x in [0, 0.1], y = c - x.
  const double c = 0.1 * std::sqrt(2.0);
  const double seg = std::sqrt(2.0) * (std::min(0.1, c) - std::max(0.0, c - 0.2));
  EXPECT_NEAR(split->cap_area, seg * 0.3, 1e-12);
}

TEST(AcdTest, UBlockSplitsIntoThreeConvexParts) {
  const TriangleMesh u = UBlock();
  AcdParams params;
  params.lambda = 0;
  auto d = DecomposeConvex(u, params);
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  ASSERT_EQ(d->leaves.size(), 3u);
  EXPECT_TRUE(d->converged);
  double sum = 0;
  for (int l : d->leaves) {
    const AcdNode& n = d->nodes[l];
    EXPECT_TRUE(ClosedOriented(n.mesh_O));
    EXPECT_LE(n.concavity, kConvexDepth);
    EXPECT_NEAR(n.volume, n.hull_volume, kVolumeRelTol * n.volume);  // convex: it is its own hull
    sum += n.volume;
  }
  EXPECT_NEAR(sum, MeshVolume(u), kVolumeRelTol * MeshVolume(u));
  EXPECT_EQ(d->iterations.size(), 2u);
  // Each part is one of the three 30 mm-wide slabs of the U: 30x90, 30x30 and 30x90 (x 30 mm).
  std::vector<double> vols;
  for (int l : d->leaves) vols.push_back(d->nodes[l].volume);
  std::sort(vols.begin(), vols.end());
  EXPECT_NEAR(vols[0], 0.03 * 0.03 * 0.03, 1e-15);
  EXPECT_NEAR(vols[1], 0.03 * 0.09 * 0.03, 1e-15);
  EXPECT_NEAR(vols[2], 0.03 * 0.09 * 0.03, 1e-15);
}

TEST(AcdTest, ConvexInputIsReturnedUnchanged) {
  const TriangleMesh p = Prism(24, 0.04, 0.1);
  auto d = DecomposeConvex(p, AcdParams{});
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  ASSERT_EQ(d->leaves.size(), 1u);
  EXPECT_EQ(d->leaves[0], 0);
  EXPECT_EQ(d->nodes[0].mesh_O.vertices, p.vertices);
  EXPECT_EQ(d->nodes[0].mesh_O.triangles, p.triangles);
  EXPECT_TRUE(d->iterations.empty());
}

// Issue 18: a convex 1-million-triangle sphere ran for more than 600 s (the pocket and bridge
// analysis is quadratic in the hull's facets). A convex mesh needs no cut: it returns at once.
TEST(AcdTest, FinelyTessellatedConvexSphereReturnsAtOnce) {
  const TriangleMesh sphere = MakeSphereMesh(0.05, 708, 708);  // 2 x 707 x 708 = 1,001,112 triangles
  ASSERT_GT(sphere.triangles.size(), 1000000u);
  const auto t0 = std::chrono::steady_clock::now();
  auto d = DecomposeConvex(sphere, AcdParams{});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_EQ(d->leaves.size(), 1u);
  EXPECT_TRUE(d->iterations.empty());
  EXPECT_TRUE(d->converged);
  EXPECT_EQ(d->nodes[0].concavity, 0.0);
  EXPECT_EQ(d->nodes[0].notches, 0);
  EXPECT_EQ(d->nodes[0].hull_O.triangles.size(), sphere.triangles.size());  // its own hull
  EXPECT_EQ(d->nodes[0].hull_volume, d->nodes[0].volume);
  // 5.7 s on the 2-core machine under load (docs/errors.md), 15 s when four builds share it; it took > 600 s.
  EXPECT_LT(seconds, 60.0) << "the topology checks of 1M triangles";
}

// Issue 18: --evaluate --grid 100000 asked for 160 GB (10^10 columns) and ended as an internal
// error; the library refuses it at once, as the largest samples count.
TEST(AcdTest, EvaluateGridBeyondItsLimitIsRefusedAtOnce) {
  const TriangleMesh box = Box(0.1, 0.1, 0.1);
  const auto t0 = std::chrono::steady_clock::now();
  auto s = EvaluateDecomposition(box, {box}, EvaluateParams{1000, 100000, 1});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kLimitExceeded);
  EXPECT_NE(s.error().message.find("grid resolution 100000 is outside 4..1024"), std::string::npos) << s.error().message;
  s = EvaluateDecomposition(box, {box}, EvaluateParams{kMaxEvaluateSamples + 1, 64, 1});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kLimitExceeded);
  // At the limits it runs (a box is its own decomposition).
  s = EvaluateDecomposition(box, {box}, EvaluateParams{1000, kMinEvaluateGrid, 1});
  ASSERT_TRUE(s.ok()) << s.error().ToString();
}

TEST(AcdTest, SameInputGivesSameTree) {
  AcdParams params;
  auto a = DecomposeConvex(UBlock(), params);
  auto b = DecomposeConvex(UBlock(), params);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->nodes.size(), b->nodes.size());
  for (size_t i = 0; i < a->nodes.size(); ++i) {
    EXPECT_EQ(a->nodes[i].children, b->nodes[i].children);
    EXPECT_EQ(a->nodes[i].mesh_O.vertices, b->nodes[i].mesh_O.vertices);
    EXPECT_EQ(a->nodes[i].mesh_O.triangles, b->nodes[i].mesh_O.triangles);
    EXPECT_EQ(a->nodes[i].concavity, b->nodes[i].concavity);
  }
}

TEST(AcdTest, OpenMeshIsRejectedNamingTheDefect) {
  TriangleMesh open = Box(0.1, 0.1, 0.1);
  open.triangles.pop_back();
  auto d = DecomposeConvex(open, AcdParams{});
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kOpenMesh);
  EXPECT_NE(d.error().message.find("boundary edges"), std::string::npos);
}

TEST(AcdTest, NonManifoldMeshIsRejectedNamingTheDefect) {
  TriangleMesh m = Box(0.1, 0.1, 0.1);
  m.triangles.push_back(m.triangles[0]);  // a third face on three edges
  auto d = DecomposeConvex(m, AcdParams{});
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kNonManifold);
}

TEST(AcdTest, EmptyMeshIsRejected) {
  auto d = DecomposeConvex(TriangleMesh{}, AcdParams{});
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kEmptyMesh);
}

// A box whose top face (two triangles) is missing: a hole bounded by 4 edges.
TriangleMesh BoxWithHole() {
  TriangleMesh m = Box(0.1, 0.1, 0.1);
  std::vector<Eigen::Vector3i> kept;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    if (TriangleNormal(m, static_cast<int>(f)).z() < 0.5) kept.push_back(m.triangles[f]);
  }
  m.triangles = kept;
  return m;
}

// A box with a fin: one extra triangle on a box edge, so that edge has three faces.
TriangleMesh BoxWithFin() {
  TriangleMesh m = Box(0.1, 0.1, 0.1);
  const Eigen::Vector3i t = m.triangles[0];
  m.vertices.emplace_back(-0.05, -0.05, -0.05);
  m.triangles.emplace_back(t[0], t[1], static_cast<int>(m.vertices.size()) - 1);
  return m;
}

TEST(AcdTest, MeshWithAHoleIsRejectedNamingTheDefect) {
  auto d = DecomposeConvex(BoxWithHole(), AcdParams{});
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kOpenMesh);
  EXPECT_NE(d.error().message.find("4 boundary edges"), std::string::npos) << d.error().message;
}

TEST(AcdTest, EdgeSharedByThreeFacesIsRejectedNamingTheDefect) {
  auto d = DecomposeConvex(BoxWithFin(), AcdParams{});
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::kNonManifold);
  EXPECT_NE(d.error().message.find("1 non-manifold edges"), std::string::npos) << d.error().message;
}

// The command names the defect and exits with the input-error code (3); it never crashes.
TEST(AcdTest, DecomposeCommandRejectsBadMeshesWithANamedDefect) {
  char tmpl[] = "/tmp/graspcheck_acd_bad_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  ASSERT_NE(dir, nullptr);
  TriangleMesh open = Box(0.1, 0.1, 0.1);
  open.triangles.pop_back();
  const struct { const char* name; TriangleMesh mesh; const char* defect; } cases[] = {
      {"open.obj", open, "boundary edges"},
      {"hole.obj", BoxWithHole(), "boundary edges"},
      {"fin.obj", BoxWithFin(), "non-manifold"},
  };
  for (const auto& c : cases) {
    const std::string path = std::string(dir) + "/" + c.name;
    ASSERT_TRUE(SaveMeshObj(c.mesh, path).ok());
    const testing::CliRun r = testing::RunGraspcheck("decompose " + path + " --out " + std::string(dir) + "/out");
    EXPECT_EQ(r.code, 3) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.defect), std::string::npos) << c.name << ": " << r.out;
  }
}

// A cut whose part would not be closed is skipped, and the skip is recorded with its reason.
// The analysed U-block is swapped for one with a bottom face missing, so every plane
// through the notch leaves an open part (its boundary leaves the plane).
TEST(AcdTest, InvalidCutsAreSkippedAndRecorded) {
  auto d = BeginDecomposition(UBlock(), AcdParams{});
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  TriangleMesh& m = d->nodes[0].mesh_O;
  m.triangles.erase(m.triangles.begin() + 1);  // a bottom-cap triangle
  auto r = SplitComponent(&*d, 0);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_TRUE(r->empty());
  EXPECT_TRUE(d->nodes[0].final);
  ASSERT_EQ(d->iterations.size(), 1u);
  const auto& skipped = d->iterations[0].skipped;
  ASSERT_GE(skipped.size(), 2u);
  EXPECT_NE(skipped.front().find("notch"), std::string::npos) << skipped.front();
  EXPECT_NE(skipped.front().find("open input"), std::string::npos) << skipped.front();
  EXPECT_EQ(skipped.back(), "no valid cut: component kept whole");
}

// Shortest-path concavity of the U-block's inner corner notches: from the corner along the inner
// face of an arm to the arm's top, on the hull, 60 mm (also the straight distance to the bridge).
TEST(AcdTest, ShortestPathConcavityOfTheUBlockNotchIsTheArmLength) {
  AcdParams params;
  params.measure = ConcavityMeasure::kShortestPath;
  auto d = BeginDecomposition(UBlock(), params);
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_NEAR(d->nodes[0].worst_notch.concavity, 0.060, 1e-12);
  // And it decomposes the U-block into its three slabs like the midpoint measure.
  params.lambda = 0;
  auto full = DecomposeConvex(UBlock(), params);
  ASSERT_TRUE(full.ok()) << full.error().ToString();
  EXPECT_EQ(full->leaves.size(), 3u);
}

// The thin-wall settings (principal-axis planes, lookahead) on the benchmark glass: closed parts,
// volumes conserved, converged, and the same tree twice.
TEST(AcdTest, AxisFamilyWithLookaheadDecomposesTheGlassDeterministically) {
  const std::string path = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/bench/acd/glass.obj";
  auto loaded = LoadMesh(path);
  if (!loaded) GTEST_SKIP() << "benchmark glass absent: " << path;
  AcdParams params;
  params.lambda = 0.0046;
  params.family = CutFamily::kAxes;
  params.criterion = CutCriterion::kLookahead;
  params.lookahead_candidates = 16;
  auto a = DecomposeConvex(loaded->mesh, params);
  auto b = DecomposeConvex(loaded->mesh, params);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a->converged);
  ASSERT_EQ(a->leaves, b->leaves);
  double sum = 0;
  for (int l : a->leaves) {
    EXPECT_TRUE(ClosedOriented(a->nodes[l].mesh_O)) << "leaf " << l;
    EXPECT_LE(a->nodes[l].concavity, params.lambda);
    EXPECT_EQ(a->nodes[l].mesh_O.vertices, b->nodes[l].mesh_O.vertices);
    sum += a->nodes[l].volume;
  }
  const double v = MeshVolume(loaded->mesh);
  EXPECT_NEAR(sum, v, kVolumeRelTol * v);
}

// Every bundled object decomposes into closed, non-overlapping parts whose volumes add up.
TEST(AcdTest, BundledObjectsDecomposeIntoClosedPartsThatConserveVolume) {
  const std::vector<std::string> names = {"u_bracket", "l_bracket", "t_handle", "bottle", "mug", "glass", "torus", "box"};
  int ran = 0;
  for (const auto& name : names) {
    const std::string path = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/" + name + ".obj";
    auto loaded = LoadMesh(path);
    if (!loaded) continue;
    ++ran;
    AcdParams params;
    params.lambda_rel = 0.02;
    auto d = DecomposeConvex(loaded->mesh, params);
    ASSERT_TRUE(d.ok()) << name << ": " << d.error().ToString();
    double sum = 0;
    for (int l : d->leaves) {
      EXPECT_TRUE(ClosedOriented(d->nodes[l].mesh_O)) << name << " leaf " << l;
      sum += d->nodes[l].volume;
    }
    EXPECT_NEAR(sum, MeshVolume(loaded->mesh), kVolumeRelTol * sum) << name;
    // No overlap: parts come from plane cuts, so every pair is separated by the plane of the
    // split at their lowest common ancestor. Check each leaf's vertices lie on its side.
    for (int l : d->leaves) {
      int child = l;
      for (int p = d->nodes[l].parent; p >= 0; child = p, p = d->nodes[p].parent) {
        const AcdNode& parent = d->nodes[p];
        // Which side was `child`? Its centroid's side; every vertex must agree within rounding.
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const auto& v : d->nodes[child].mesh_O.vertices) c += v;
        c /= static_cast<double>(d->nodes[child].mesh_O.vertices.size());
        const double side = parent.cut.normal.dot(c) - parent.cut.offset > 0 ? 1.0 : -1.0;
        for (const auto& v : d->nodes[l].mesh_O.vertices) {
          EXPECT_GE(side * (parent.cut.normal.dot(v) - parent.cut.offset), -kPlaneSideTol) << name;
        }
      }
    }
    if (name == "box") {
      EXPECT_EQ(d->leaves.size(), 1u);
    }
    if (name == "mug" || name == "glass") {
      EXPECT_GT(d->leaves.size(), 2u) << name;
    }
  }
  if (ran == 0) GTEST_SKIP() << "no bundled objects in assets/objects (made by graspcheck make-assets)";
}

// decompose --scale S writes parts in metres, already scaled: --evaluate with the same --scale
// scores them against the scaled object without scaling them again (issue 13: IoU 0, H 63 %).
TEST(AcdTest, EvaluateScoresADecompositionMadeWithScale) {
  const std::string path = std::string(GRASPCHECK_SOURCE_DIR) + "/assets/objects/mug.obj";
  if (!LoadMesh(path)) GTEST_SKIP() << "bundled mug absent";
  char dir[] = "/tmp/acd_scaleXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string out = std::string(dir) + "/out";
  const testing::CliRun made = testing::RunGraspcheck("decompose " + path + " --scale 2 --out " + out);
  ASSERT_EQ(made.code, 0) << made.out;
  const testing::CliRun scored = testing::RunGraspcheck("decompose --evaluate " + path + " " + out + "/component_*_hull.obj --scale 2 --json");
  ASSERT_EQ(scored.code, 0) << scored.out;
  const auto j = nlohmann::json::parse(scored.out.substr(scored.out.find('{')));
  EXPECT_GT(j.at("iou").get<double>(), 0.97) << scored.out;
  // Within the budget distance of the scaled mug (1 mm or 0.5 % of its 2x diagonal), sampled.
  EXPECT_LT(j.at("protrude_mm").get<double>(), 2.0) << scored.out;
  // And the object really was scaled: twice the bundled mug's diagonal, 8x its volume.
  auto mug = LoadMesh(path);
  EXPECT_NEAR(j.at("object_volume").get<double>(), 8 * MeshVolume(mug->mesh), 0.02 * 8 * MeshVolume(mug->mesh));
  EXPECT_EQ(std::system(("rm -rf " + std::string(dir)).c_str()), 0);
}

}  // namespace
}  // namespace graspcheck
