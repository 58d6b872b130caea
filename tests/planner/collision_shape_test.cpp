#include "planner/collision_shape.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <stdlib.h>

#include "planner/acd.h"
#include "planner/acd_evaluate.h"
#include "planner/acd_internal.h"
#include "planner/decomposition_io.h"
#include "planner/file_io.h"
#include "planner/mesh_io.h"
#include "tests/planner/acd_test_shapes.h"

namespace graspcheck {
namespace {

using testing::Box;
using testing::Prism;
using testing::UBlock;

// Union volumes come from a 192-column grid: about 1 % on these shapes (cell/size ~ 0.5 %).
constexpr double kUnionVolumeTol = 0.01;

TEST(CollisionShapeTest, SingleHullOfUBlockAddsTheSlot) {
  auto shape = MakeHullCollisionShape(UBlock());
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  ASSERT_EQ(shape->pieces.size(), 1u);
  // Hull = 90x90x30 mm box, mesh = that minus the 30x60 slot: added = 1800/6300.
  EXPECT_NEAR(shape->pieces[0].volume, 0.09 * 0.09 * 0.03, 1e-15);
  EXPECT_NEAR(shape->added_volume_fraction, 1800.0 / 6300.0, kUnionVolumeTol);
}

TEST(CollisionShapeTest, DecompositionOfUBlockAddsNothing) {
  auto d = DecomposeConvex(UBlock(), AcdParams{});
  ASSERT_TRUE(d.ok());
  auto shape = MakeCollisionShape(*d);
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  EXPECT_EQ(shape->pieces.size(), 3u);
  EXPECT_NEAR(shape->pieces_volume, shape->mesh_volume, 1e-9 * shape->mesh_volume);
  EXPECT_NEAR(shape->added_volume_fraction, 0.0, kUnionVolumeTol);
  for (const auto& p : shape->pieces) EXPECT_GE(p.component, 0);
}

TEST(CollisionShapeTest, PieceCapMergesIntoOneHull) {
  auto d = DecomposeConvex(UBlock(), AcdParams{});
  ASSERT_TRUE(d.ok());
  CollisionShapeParams params;
  params.max_pieces = 1;
  auto shape = MakeCollisionShape(*d, params);
  ASSERT_TRUE(shape.ok());
  ASSERT_EQ(shape->pieces.size(), 1u);
  EXPECT_NEAR(shape->pieces[0].volume, 0.09 * 0.09 * 0.03, 1e-12);
}

TEST(CollisionShapeTest, VertexCapIsHonouredAndStaysInsideTheHull) {
  const TriangleMesh cyl = Prism(64, 0.04, 0.1);  // 128 hull vertices
  CollisionShapeParams params;
  params.max_vertices_per_piece = 32;
  auto shape = MakeHullCollisionShape(cyl, params);
  ASSERT_TRUE(shape.ok());
  EXPECT_LE(static_cast<int>(shape->pieces[0].hull_O.vertices.size()), 32);
  EXPECT_LE(shape->pieces[0].volume, MeshVolume(cyl) * (1 + 1e-12));
  EXPECT_GT(shape->pieces[0].volume, 0.8 * MeshVolume(cyl));
}

TEST(CollisionShapeTest, BadParametersAreRejected) {
  CollisionShapeParams params;
  params.max_vertices_per_piece = 3;
  auto shape = MakeHullCollisionShape(Box(1, 1, 1), params);
  ASSERT_FALSE(shape.ok());
  EXPECT_EQ(shape.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(MakeHullCollisionShape(TriangleMesh{}).ok());
}

TEST(AcdEvaluateTest, ExactDecompositionScoresPerfect) {
  auto d = DecomposeConvex(UBlock(), AcdParams{});
  ASSERT_TRUE(d.ok());
  std::vector<TriangleMesh> hulls;
  for (int l : d->leaves) hulls.push_back(d->nodes[l].hull_O);
  auto s = EvaluateDecomposition(UBlock(), hulls, EvaluateParams{20000, 128, 1});
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->parts, 3);
  EXPECT_LT(s->hausdorff, 1e-9);
  EXPECT_NEAR(s->iou, 1.0, 1e-9);
  EXPECT_NEAR(s->object_volume, 0.09 * 0.09 * 0.03 - 0.03 * 0.06 * 0.03, kUnionVolumeTol * 1.89e-4);
}

TEST(AcdEvaluateTest, SingleHullOfUBlockMissesTheSlot) {
  auto hull = MakeHullCollisionShape(UBlock());
  ASSERT_TRUE(hull.ok());
  auto s = EvaluateDecomposition(UBlock(), {hull->pieces[0].hull_O}, EvaluateParams{20000, 128, 1});
  ASSERT_TRUE(s.ok());
  // The hull's lid over the 30 mm wide, 60 mm deep slot: its centre line is 15 mm from the
  // slot walls; the slot bottom is 15 mm (at its centre line) from the walls, 60 mm from the lid.
  EXPECT_NEAR(s->protrude, 0.015, 5e-4);  // sampled: within the sample spacing
  EXPECT_NEAR(s->missed, 0.015, 5e-4);
  EXPECT_NEAR(s->iou, 6300.0 / 8100.0, 0.01);
  EXPECT_NEAR(s->excess_fraction, 1800.0 / 6300.0, 0.01);
  EXPECT_NEAR(s->missing_fraction, 0.0, 1e-9);
}

}  // namespace
}  // namespace graspcheck

namespace graspcheck {
namespace {

// --- The fidelity budget (issue 13) ---

std::string Source(const std::string& rel) { return std::string(GRASPCHECK_SOURCE_DIR) + "/" + rel; }

// Does the segment a-b cross the closed convex hull (clipped against its facet planes)?
bool SegmentHitsHull(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const TriangleMesh& hull) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = b - a;
  for (size_t f = 0; f < hull.triangles.size(); ++f) {
    const Eigen::Vector3d n = TriangleNormal(hull, static_cast<int>(f));
    if (n.squaredNorm() == 0) continue;
    const double off = n.dot(hull.vertices[hull.triangles[f][0]]);
    const double num = off - n.dot(a), den = n.dot(d);
    if (std::abs(den) < 1e-15) {
      if (num < 0) return false;
      continue;
    }
    const double t = num / den;
    if (den < 0) t0 = std::max(t0, t); else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

// Does the segment a-b cross any triangle of the mesh (Moller-Trumbore)?
bool SegmentHitsMesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const TriangleMesh& m) {
  const Eigen::Vector3d d = b - a;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d e1 = m.vertices[t[1]] - m.vertices[t[0]], e2 = m.vertices[t[2]] - m.vertices[t[0]];
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = a - m.vertices[t[0]];
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double w = e2.dot(q) / det;
    if (w >= 0 && w <= 1) return true;
  }
  return false;
}

// A ray through a hole or a cavity: it must miss the mesh (the premise) and every hull.
void ExpectOpen(const CollisionShape& shape, const TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const std::string& what) {
  ASSERT_FALSE(SegmentHitsMesh(a, b, mesh)) << what << ": the test ray itself touches the mesh";
  for (size_t k = 0; k < shape.pieces.size(); ++k) {
    EXPECT_FALSE(SegmentHitsHull(a, b, shape.pieces[k].hull_O)) << what << ": hull " << k << " spans it";
  }
}

void ExpectWithinBudget(const CollisionShape& shape, const TriangleMesh& mesh, const std::string& what) {
  const double hb = FidelityBudget{}.Hausdorff(ComputeAabb(mesh).diagonal());
  EXPECT_TRUE(shape.budget_met) << what;
  EXPECT_LE(shape.hausdorff, hb) << what;
  EXPECT_NEAR(shape.budget_hausdorff, hb, 1e-15) << what;
  EXPECT_LE(shape.volume_ratio, 1.10) << what;
  EXPECT_GE(shape.volume_ratio, 0.98) << what;  // hulls cover the mesh (grid volume, ~1 %)
  // Independently, by sampling: the compound's boundary stays within the budget (plus the
  // sampling's own spacing) of the mesh.
  std::vector<TriangleMesh> hulls;
  for (const auto& p : shape.pieces) hulls.push_back(p.hull_O);
  auto s = EvaluateDecomposition(mesh, hulls, EvaluateParams{20000, 128, 1});
  ASSERT_TRUE(s.ok());
  EXPECT_LE(s->protrude, hb) << what;
  EXPECT_LE(s->union_volume / s->object_volume, 1.10 * 1.02) << what;
}

// Highest point where the vertical line through (x, y) meets the mesh, below z_from.
double FloorBelow(const TriangleMesh& m, double x, double y, double z_from) {
  double lo = 0, hi = z_from;
  const Eigen::Vector3d top(x, y, z_from);
  if (!SegmentHitsMesh(top, Eigen::Vector3d(x, y, -1), m)) return -1;
  for (int i = 0; i < 40; ++i) {  // bisection on "the segment from the top down to z hits"
    const double mid = 0.5 * (lo + hi);
    if (SegmentHitsMesh(top, Eigen::Vector3d(x, y, mid), m)) lo = mid; else hi = mid;
  }
  return lo;
}

// The union-to-mesh distance on boxes, where it is known exactly. Box(a, b, c) spans [0, a] x
// [0, b] x [0, c].
constexpr double kDistanceTol = 1e-5;  // m, the search's own tolerance in these tests

TEST(UnionDistanceTest, AHullThatOvershootsByThreeMillimetresStraysThreeMillimetres) {
  const TriangleMesh box = Box(0.1, 0.05, 0.05);
  const TriangleMesh longer = Box(0.103, 0.05, 0.05);
  const auto d = acd_internal::UnionToSurfaceDistance({longer}, nullptr, box, kDistanceTol);
  EXPECT_NEAR(d.lower, 0.003, 1e-9);
  EXPECT_GE(d.upper, 0.003);
  EXPECT_LE(d.upper, 0.003 + 2 * kDistanceTol);
}

TEST(UnionDistanceTest, SeamsInsideTheObjectDoNotCount) {
  // Two overlapping halves and two touching halves: either union is the box itself; the cut faces
  // lie inside the box (up to 5 cm from its surface) and inside the other hull.
  const TriangleMesh box = Box(0.1, 0.05, 0.05);
  const TriangleMesh left = Box(0.06, 0.05, 0.05);
  const TriangleMesh right = TransformMesh(Box(0.06, 0.05, 0.05), Eigen::Isometry3d(Eigen::Translation3d(0.04, 0, 0)));
  const auto overlap = acd_internal::UnionToSurfaceDistance({left, right}, nullptr, box, kDistanceTol);
  EXPECT_LE(overlap.upper, kDistanceTol);
  const TriangleMesh half = Box(0.05, 0.05, 0.05);
  const TriangleMesh other = TransformMesh(half, Eigen::Isometry3d(Eigen::Translation3d(0.05, 0, 0)));
  const auto touching = acd_internal::UnionToSurfaceDistance({half, other}, nullptr, box, kDistanceTol);
  EXPECT_LE(touching.upper, kDistanceTol);
}

TEST(UnionDistanceTest, AHullInsideAClosedMeshDoesNotStray) {
  // A closed mesh bounds a solid: a hull 5 mm inside it strays nowhere (what it misses is the
  // other side of the Hausdorff distance, EvaluateDecomposition's `missed`). An open mesh bounds
  // nothing: the hull's face under the missing one is 5 cm from the four side walls at its centre.
  const TriangleMesh box = Box(0.1, 0.1, 0.1);
  const TriangleMesh inner = TransformMesh(Box(0.09, 0.09, 0.09), Eigen::Isometry3d(Eigen::Translation3d(0.005, 0.005, 0.005)));
  EXPECT_LE(acd_internal::UnionToSurfaceDistance({inner}, nullptr, box, kDistanceTol).upper, kDistanceTol);
  TriangleMesh open = box;
  open.triangles.pop_back();
  open.triangles.pop_back();  // one face of the box gone
  ASSERT_GT(AnalyzeTopology(open).boundary_edges, 0u);
  const auto d = acd_internal::UnionToSurfaceDistance({inner}, nullptr, open, kDistanceTol);
  EXPECT_NEAR(d.lower, 0.05, 1e-9);
  EXPECT_LE(d.upper, 0.05 + 2 * kDistanceTol);
}

TEST(FidelityBudgetTest, BundledMugKeepsItsHandleLoopAndItsOpeningOpen) {
  auto loaded = LoadMesh(Source("assets/objects/mug.obj"));
  if (!loaded) GTEST_SKIP() << "bundled mug absent";
  auto shape = MakeSimulationShape(loaded->mesh);
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  ExpectWithinBudget(*shape, loaded->mesh, "mug");
  EXPECT_EQ(shape->source, "acd");
  // The handle spans x 43.6..78.4 mm, the loop's hole is around x 61 mm, z 47.5 mm (axis y).
  ExpectOpen(*shape, loaded->mesh, {0.061, -0.06, 0.0475}, {0.061, 0.06, 0.0475}, "handle loop");
  // The cup's opening: down the axis from above the rim to 2 budgets above the inside bottom.
  const double floor_z = FloorBelow(loaded->mesh, 0.0, 0.0, 0.2);
  ASSERT_GT(floor_z, 0.0);
  const double hb = shape->budget_hausdorff;
  ExpectOpen(*shape, loaded->mesh, {0, 0, 0.2}, {0, 0, floor_z + 2 * hb}, "cup opening");
  ExpectOpen(*shape, loaded->mesh, {0.03, 0, 0.2}, {0.03, 0, floor_z + 2 * hb}, "cup opening off axis");
}

TEST(FidelityBudgetTest, TorusKeepsItsHoleOpen) {
  auto loaded = LoadMesh(Source("assets/objects/torus.obj"));
  if (!loaded) GTEST_SKIP() << "bundled torus absent";
  auto shape = MakeSimulationShape(loaded->mesh);
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  ExpectWithinBudget(*shape, loaded->mesh, "torus");
  ExpectOpen(*shape, loaded->mesh, {0, 0, -0.05}, {0, 0, 0.07}, "hole on the axis");
  ExpectOpen(*shape, loaded->mesh, {0.02, 0.01, -0.05}, {0.02, 0.01, 0.07}, "hole off the axis");
}

TEST(FidelityBudgetTest, ConvexMeshIsOnePieceAtOnce) {
  const TriangleMesh cyl = Prism(256, 0.04, 0.1);
  auto d = DecomposeWithinBudget(cyl);
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_EQ(d->leaves.size(), 1u);
  EXPECT_TRUE(d->iterations.empty());
  EXPECT_TRUE(d->budget_met);
  auto shape = MakeSimulationShape(cyl);
  ASSERT_TRUE(shape.ok());
  EXPECT_EQ(shape->pieces.size(), 1u);
}

TEST(FidelityBudgetTest, HullCapIsASafetyLimitWithANamedWarning) {
  auto loaded = LoadMesh(Source("assets/objects/mug.obj"));
  if (!loaded) GTEST_SKIP() << "bundled mug absent";
  FidelityBudget budget;
  budget.max_hulls = 4;
  auto d = DecomposeWithinBudget(loaded->mesh, budget);
  ASSERT_TRUE(d.ok());
  EXPECT_LE(d->leaves.size(), 4u);
  EXPECT_FALSE(d->budget_met);
  ASSERT_FALSE(d->warnings.empty());
  EXPECT_EQ(d->warnings.back().rfind(kHullCapWarning, 0), 0u) << d->warnings.back();
}

TEST(FidelityBudgetTest, MergingNeverBreaksTheBudget) {
  // The U-block's three parts: any joint hull fills part of the slot, far beyond 1 mm.
  auto d = DecomposeWithinBudget(UBlock());
  ASSERT_TRUE(d.ok());
  auto shape = MakeCollisionShape(*d);
  ASSERT_TRUE(shape.ok());
  EXPECT_EQ(shape->pieces.size(), 3u);
  EXPECT_TRUE(shape->budget_met);
  // A box cut in two: the halves' joint hull is the box, so they merge back into one piece.
  TriangleMesh box = Box(0.1, 0.05, 0.05);
  Decomposition two;
  auto split = SplitByPlane(box, CutPlane{Eigen::Vector3d::UnitX(), 0.01});
  ASSERT_TRUE(split.ok());
  two.object_volume = MeshVolume(box);
  two.diagonal = ComputeAabb(box).diagonal();
  AcdNode root;
  root.mesh_O = box;
  two.nodes.push_back(root);
  for (const auto* side : {&split->below, &split->above}) {
    AcdNode n;
    n.mesh_O = side->front();
    n.hull_O = side->front();
    n.volume = n.hull_volume = MeshVolume(n.mesh_O);
    n.parent = 0;
    two.leaves.push_back(static_cast<int>(two.nodes.size()));
    two.nodes.push_back(n);
  }
  auto merged = MakeCollisionShape(two);
  ASSERT_TRUE(merged.ok()) << merged.error().ToString();
  EXPECT_EQ(merged->pieces.size(), 1u);
  EXPECT_NEAR(merged->volume_ratio, 1.0, 0.01);
}

TEST(FidelityBudgetTest, OpenScanIsRepairedNotSimulatedAsOneHull) {
  auto loaded = LoadMesh(Source("assets/objects/mug.obj"));
  if (!loaded) GTEST_SKIP() << "bundled mug absent";
  TriangleMesh open = loaded->mesh;
  open.triangles.erase(open.triangles.begin() + 7);  // a hole of one triangle
  ASSERT_GT(AnalyzeTopology(open).boundary_edges, 0u);
  auto shape = MakeSimulationShape(open);
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  EXPECT_EQ(shape->source, "acd");
  EXPECT_GT(shape->pieces.size(), 1u);
  bool repaired = false;
  for (const auto& w : shape->warnings) {
    if (w.find("repair: capped 1 holes") != std::string::npos) repaired = true;
    EXPECT_EQ(w.find("decomposition-failed"), std::string::npos) << w;
  }
  EXPECT_TRUE(repaired);
}

TEST(FidelityBudgetTest, HullsFromAnotherToolAreReadOnePerObject) {
  char dir[] = "/tmp/hulls_objXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/two.obj";
  // Two unit-less boxes as CoACD writes them: "o" per hull, global 1-based indices.
  std::string text;
  for (int k = 0; k < 2; ++k) {
    const TriangleMesh b = TransformMesh(Box(1, 1, 1), Eigen::Isometry3d(Eigen::Translation3d(2.0 * k, 0, 0)));
    text += "o convex_" + std::to_string(k) + "\n";
    for (const auto& v : b.vertices) text += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    for (const auto& t : b.triangles) {
      text += "f " + std::to_string(t[0] + 1 + 8 * k) + " " + std::to_string(t[1] + 1 + 8 * k) + " " + std::to_string(t[2] + 1 + 8 * k) + "\n";
    }
  }
  ASSERT_TRUE(WriteFileAtomic(path, text).ok());
  auto hulls = ReadHullsObj(path, 0.01);  // in cm
  ASSERT_TRUE(hulls.ok()) << hulls.error().ToString();
  ASSERT_EQ(hulls->size(), 2u);
  EXPECT_NEAR(MeshVolume((*hulls)[1]), 1e-6, 1e-12);
  EXPECT_NEAR(ComputeAabb((*hulls)[1]).center().x(), 0.025, 1e-9);  // Box spans [0, 1]: centre 2.5 cm
  // Scored against the object they were made for (the two boxes as one mesh): exact.
  TriangleMesh object = (*hulls)[0];
  const int off = static_cast<int>(object.vertices.size());
  for (const auto& v : (*hulls)[1].vertices) object.vertices.push_back(v);
  for (const auto& t : (*hulls)[1].triangles) object.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  auto shape = CollisionShapeFromHulls(*hulls, object, path);
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  EXPECT_EQ(shape->pieces.size(), 2u);
  EXPECT_NEAR(shape->volume_ratio, 1.0, 0.02);
  EXPECT_LT(shape->hausdorff, shape->budget_hausdorff);
  EXPECT_TRUE(shape->budget_met);
  EXPECT_EQ(std::system(("rm -rf " + std::string(dir)).c_str()), 0);
}

TEST(FidelityBudgetTest, VhacdDuckFromTheCorpusIsScored) {
  auto duck = LoadMesh(Source("../shared/corpus/objects/bullet_duck/duck.obj"));
  auto hulls = ReadHullsObj(Source("../shared/corpus/objects/bullet_duck/duck_vhacd.obj"));
  if (!duck || !hulls) GTEST_SKIP() << "bullet duck absent (../shared/corpus)";
  EXPECT_GT(hulls->size(), 1u);
  auto shape = CollisionShapeFromHulls(*hulls, duck->mesh, "duck_vhacd.obj");
  ASSERT_TRUE(shape.ok()) << shape.error().ToString();
  EXPECT_EQ(shape->pieces.size(), hulls->size());
  EXPECT_GT(shape->volume_ratio, 0.5);
  EXPECT_GT(shape->hausdorff, 0.0);
}

}  // namespace
}  // namespace graspcheck

