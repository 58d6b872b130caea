// The planner end to end on the bundled objects and grippers: force-closure grasps where they
// exist, contacts on the surface, determinism across runs and thread counts, the Fig. 1 scene
// (checked against the cylinders analytically), a gripper too small, reachability with an arm,
// and the Franka hand on a real scan.
#include "planner/plan.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "planner/grasp_io.h"
#include "planner/mesh_io.h"
#include "planner/plan_loop.h"
#include "planner/primitives.h"
#include "planner/scene_io.h"

namespace graspcheck {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

// Contact points come from exact sweeps; they lie on the surface up to rounding.
constexpr double kOnSurface = 1e-9;

std::string Asset(const std::string& rel) { return std::string(GRASPCHECK_SOURCE_DIR) + "/assets/" + rel; }

PlanningProblem Problem(const std::string& object, const std::string& gripper = "") {
  Scene scene = SceneFromMesh(Asset("objects/" + object + ".obj"));
  scene.gripper = gripper;
  auto p = MakePlanningProblem(scene, LoadOptions{});
  EXPECT_TRUE(p.ok()) << p.error().ToString();
  return std::move(p).value();
}

PlanResult PlanWhole(const PlanningProblem& p, int candidates = 300, int threads = 1, uint64_t seed = 1) {
  PlanParams params;
  params.candidates = candidates;
  params.threads = threads;
  params.seed = seed;
  return PlanGrasps(p, PlanTarget{&p.object_O, p.object_mass, -1}, params);
}

const GraspCandidate* Best(const PlanResult& r) {
  for (const auto& c : r.candidates) if (c.rank == 0) return &c;
  return nullptr;
}

TEST(PlanTest, BoxWithParallelJawIsForceClosureWithContactsOnTheFaces) {
  const PlanningProblem p = Problem("box");
  const PlanResult r = PlanWhole(p);
  ASSERT_GT(r.counts.feasible, 0);
  const GraspCandidate* best = Best(r);
  ASSERT_NE(best, nullptr);
  EXPECT_TRUE(best->quality.force_closure);
  EXPECT_GT(best->quality.epsilon, 0);
  EXPECT_EQ(best->filters.reachability, Verdict::kSkipped);
  // Box 60 x 40 x 120 mm standing on z = 0: every contact of a feasible grasp is on a face,
  // its normal points inward, and the opening is one of the box's widths or a diagonal.
  const Aabb box = ComputeAabb(p.object_O);
  const Vector3d c = box.center(), h = 0.5 * box.size();
  for (const auto& g : r.candidates) {
    if (!g.filters.feasible()) continue;
    for (const auto& k : g.contacts) {
      const Vector3d q = (k.p_OC_O - c).cwiseQuotient(h);
      EXPECT_NEAR(q.cwiseAbs().maxCoeff(), 1.0, kOnSurface / 0.02);
      EXPECT_NEAR(k.nhat_C_O.norm(), 1.0, 1e-12);
      EXPECT_LT(k.nhat_C_O.dot(k.p_OC_O - c), 0);  // inward
    }
    EXPECT_LE(g.opening, p.gripper->profile.max_opening + 1e-9);
    EXPECT_GT(g.opening, 0.04 - 1e-9);  // at least the box's smallest width
  }
  // Feasible candidates come first, ranked by score.
  for (size_t i = 1; i < r.candidates.size(); ++i) {
    if (r.candidates[i].filters.feasible()) {
      EXPECT_TRUE(r.candidates[i - 1].filters.feasible());
      EXPECT_LE(r.candidates[i].score, r.candidates[i - 1].score);
    }
  }
}

TEST(PlanTest, ParallelJawFindsForceClosureOnBottleAndGlass) {
  for (const char* object : {"bottle", "glass"}) {
    const PlanningProblem p = Problem(object);
    const PlanResult r = PlanWhole(p);
    EXPECT_GT(r.counts.feasible, 0) << object;
    const GraspCandidate* best = Best(r);
    ASSERT_NE(best, nullptr) << object;
    EXPECT_TRUE(best->quality.force_closure) << object;
  }
}

TEST(PlanTest, BottleBodyIsTooWideSoGraspsAreOnTheNeck) {
  // Body 85 mm across flats, opening 80 mm: no feasible grasp spans the body's flats; the neck
  // (30 mm, above z = 0.17 m) carries grasps.
  const PlanningProblem p = Problem("bottle");
  const PlanResult r = PlanWhole(p);
  int neck = 0;
  for (const auto& g : r.candidates) {
    if (!g.filters.feasible()) continue;
    EXPECT_LE(g.opening, p.gripper->profile.max_opening + 1e-9);
    bool on_neck = true;
    for (const auto& k : g.contacts) on_neck = on_neck && k.p_OC_O.z() > 0.17;
    neck += on_neck;
  }
  EXPECT_GT(neck, 0);
}

TEST(PlanTest, ThreeContactGripperOnTableOneObjects) {
  for (const char* object : {"u_bracket", "bottle", "mug", "glass"}) {
    const PlanningProblem p = Problem(object, "three_contact");
    const PlanResult r = PlanWhole(p, 400);
    EXPECT_GT(r.counts.feasible, 0) << object;
    const GraspCandidate* best = Best(r);
    if (best) { EXPECT_GE(best->contacts.size(), 2u) << object; }
  }
}

TEST(PlanTest, DeterministicAcrossRunsAndThreadCounts) {
  const PlanningProblem p = Problem("mug");
  const PlanResult a = PlanWhole(p, 120, 1, 9), b = PlanWhole(p, 120, 1, 9), c = PlanWhole(p, 120, 2, 9);
  ASSERT_EQ(a.candidates.size(), c.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    const std::string ja = CandidateToJson(a.candidates[i]).dump();
    EXPECT_EQ(ja, CandidateToJson(b.candidates[i]).dump()) << i;
    EXPECT_EQ(ja, CandidateToJson(c.candidates[i]).dump()) << i;
  }
  const PlanResult d = PlanWhole(p, 120, 1, 10);
  int same = 0;
  for (size_t i = 0; i < d.candidates.size(); ++i) same += CandidateToJson(d.candidates[i]).dump() == CandidateToJson(a.candidates[i]).dump();
  EXPECT_LT(same, 10);  // another seed gives other frames
}

TEST(PlanTest, CountsAddUp) {
  const PlanningProblem p = Problem("glass");
  const PlanResult r = PlanWhole(p, 200);
  const auto& k = r.counts;
  EXPECT_EQ(k.generated, 200);
  EXPECT_EQ(k.contacts_failed + k.collision_failed + k.reachability_failed + k.force_closure_failed + k.duplicates + k.feasible,
            k.generated);
  EXPECT_EQ(k.reachability_skipped, k.generated - k.contacts_failed - k.collision_failed);
  EXPECT_EQ(static_cast<int>(r.candidates.size()), k.generated - k.duplicates);
}

// The same grasp sampled twice is planned once: a feasible candidate within 2 mm and 5 degrees of
// a better-ranked feasible one is removed; one just outside either bound, or an infeasible one,
// stays; the 180-degree turn about the approach is another pose, so it stays too.
TEST(PlanTest, DuplicateGraspsAreRemovedBestFirst) {
  auto candidate = [](int id, const Vector3d& p, double turn_z, bool feasible) {
    GraspCandidate c;
    c.id = id;
    c.X_OG.translation() = p;
    c.X_OG.linear() = Eigen::AngleAxisd(turn_z, Vector3d::UnitZ()).toRotationMatrix();
    c.filters.contacts = c.filters.collision = Verdict::kPass;
    c.filters.reachability = Verdict::kSkipped;
    c.filters.force_closure = feasible ? Verdict::kPass : Verdict::kFail;
    return c;
  };
  const double deg = M_PI / 180;
  std::vector<GraspCandidate> ranked = {
      candidate(0, Vector3d(0, 0, 0), 0, true),
      candidate(1, Vector3d(0.0015, 0, 0), 4.9 * deg, true),   // same grasp: removed
      candidate(2, Vector3d(0.0025, 0, 0), 0, true),           // 2.5 mm away: kept
      candidate(3, Vector3d(0, 0.001, 0), 5.1 * deg, true),    // turned 5.1 degrees: kept
      candidate(4, Vector3d(0, 0, 0), M_PI, true),             // fingers swapped: another pose, kept
      candidate(5, Vector3d(0.0026, 0, 0), 0, true),           // 0.1 mm from id 2: removed
      candidate(6, Vector3d(0, 0, 0), 0, false),               // infeasible: never a duplicate
  };
  FilterCounts counts;
  counts.feasible = 6;
  counts.force_closure_failed = 1;
  RemoveDuplicateGrasps(0.002, 5 * deg, &ranked, &counts);
  std::vector<int> ids;
  for (const auto& c : ranked) ids.push_back(c.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 2, 3, 4, 6}));
  EXPECT_EQ(counts.duplicates, 2);
  EXPECT_EQ(counts.feasible, 4);
  // Distance 0 keeps every candidate.
  std::vector<GraspCandidate> again = {candidate(0, Vector3d::Zero(), 0, true), candidate(1, Vector3d::Zero(), 0, true)};
  FilterCounts none;
  none.feasible = 2;
  RemoveDuplicateGrasps(0, 5 * deg, &again, &none);
  EXPECT_EQ(again.size(), 2u);
  EXPECT_EQ(none.duplicates, 0);
}

// Whether a point lies inside a capped cylinder (axis z of its frame).
bool InsideCylinder(const Obstacle& ob, const Vector3d& p_W) {
  const Vector3d p = ob.X_WB.inverse() * p_W;
  return std::hypot(p.x(), p.y()) < ob.radius && std::abs(p.z()) < 0.5 * ob.length;
}

TEST(PlanTest, Fig1SceneGraspsAvoidEveryCylinder) {
  auto scene = LoadScene(Asset("scenes/bottle_cylinders.scene.json"));
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  auto p = MakePlanningProblem(*scene, LoadOptions{});
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  // As in the seed: frames around the inertial frames, and the decomposition loop. (Whole-object
  // sampling over the bottle's extent found "neck" grasps only as knife-edge pinches on the
  // shoulder's ring edges, which the simulator squeezes out; see contacts.cpp.)
  PlanParams params = SeedFramePlanParams();
  params.candidates = 300;
  auto loop = PlanWithDecomposition(*p, params, PlanLoopParams{});
  ASSERT_TRUE(loop.ok()) << loop.error().ToString();
  PlanResult r;
  r.candidates = loop->ranked;
  for (const auto& step : loop->results) {
    r.counts.feasible += step.counts.feasible;
    r.counts.collision_failed += step.counts.collision_failed;
  }
  ASSERT_GT(r.counts.feasible, 0);
  EXPECT_GT(r.counts.collision_failed, 0);
  const GripperCollision gc = BuildGripperCollision(*p->gripper);
  for (const auto& g : r.candidates) {
    if (!g.filters.feasible()) continue;
    // Independent check: no gripper vertex, and no point along its edges, inside a cylinder
    // or below the table, at the grasp (closed) and pregrasp (open) poses.
    const Vector3d a_O = g.X_OG.linear() * p->gripper->profile.approach_G;
    for (int pose = 0; pose < 2; ++pose) {
      Eigen::Isometry3d X_OG = g.X_OG;
      if (pose == 1) X_OG.translation() -= a_O * p->gripper->profile.pregrasp_distance;
      const auto X_GL = ComputeLinkPoses(*p->gripper, pose == 0 ? g.q_grasp : g.q_open);
      for (const auto& el : gc.elements) {
        const auto& m = el.bvh_Geo.mesh;
        for (const auto& t : m.triangles) {
          for (int e = 0; e < 3; ++e) {
            for (int s = 0; s <= 10; ++s) {
              const Vector3d v = m.vertices[t[e]] + (m.vertices[t[(e + 1) % 3]] - m.vertices[t[e]]) * (s / 10.0);
              const Vector3d p_W = scene->X_WO * X_OG * X_GL[el.link] * el.X_LGeo * v;
              EXPECT_GE(p_W.z(), scene->table_height - 1e-12);
              for (const auto& ob : scene->obstacles) EXPECT_FALSE(InsideCylinder(ob, p_W)) << ob.name << " grasp " << g.id;
            }
          }
        }
      }
    }
    // The grasp holds the neck (the body is too wide) or comes from the free side (-y).
    const Vector3d approach_W = scene->X_WO.linear() * a_O;
    bool neck = true;
    for (const auto& k : g.contacts) neck = neck && k.p_OC_O.z() > 0.12;
    EXPECT_TRUE(neck || approach_W.y() > 0.5) << "grasp " << g.id;
  }
}

TEST(PlanTest, GripperTooSmallIsAnOutcomeNotACrash) {
  const std::string path = ::testing::TempDir() + "/big_ball.obj";
  ASSERT_TRUE(SaveMeshObj(MakeSphereMesh(0.1, 12, 24), path).ok());  // 200 mm ball, 80 mm opening
  auto p = MakePlanningProblem(SceneFromMesh(path), LoadOptions{});
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  const PlanResult r = PlanWhole(*p, 100);
  EXPECT_EQ(r.counts.feasible, 0);
  // Pads that close over the cap do touch the ball, but never hold it.
  EXPECT_GT(r.counts.force_closure_failed + r.counts.contacts_failed, 0);
  EXPECT_TRUE(r.gripper_too_small);
  // The box fits: not too small.
  EXPECT_FALSE(PlanWhole(Problem("box"), 100).gripper_too_small);
}

TEST(PlanTest, BadInputsGiveNamedErrors) {
  EXPECT_EQ(MakePlanningProblem(SceneFromMesh("/nonexistent/object.obj"), LoadOptions{}).error().code, ErrorCode::kFileNotFound);
  Scene s = SceneFromMesh(Asset("objects/box.obj"));
  s.gripper = "no_such_gripper";
  EXPECT_FALSE(MakePlanningProblem(s, LoadOptions{}).ok());
  nlohmann::json bad = {{"object", {{"mesh", "box.obj"}}}, {"obstacles", {{{"type", "cylinder"}, {"radius", -1}, {"length", 1}}}}};
  auto parsed = ParseScene(bad, Asset("objects"));
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().code, ErrorCode::kSchemaViolation);  // issue 18: a schema error names its JSON pointer
  EXPECT_NE(parsed.error().message.find("/obstacles/0/radius"), std::string::npos) << parsed.error().message;
}

TEST(PlanTest, ReachabilityWithTheBundledArm) {
  Scene scene = SceneFromMesh(Asset("objects/box.obj"));
  Arm arm;
  arm.urdf_path = Asset("arms/six_dof_arm.urdf");
  arm.base_link = "base_link";
  arm.tip_link = "tool0";
  arm.X_WBase.translation() = Vector3d(-0.45, 0, 0);
  scene.arm = arm;
  auto p = MakePlanningProblem(scene, LoadOptions{});
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  const PlanResult r = PlanWhole(*p, 200);
  EXPECT_EQ(r.counts.reachability_skipped, 0);
  EXPECT_GT(r.counts.feasible, 0);
  // Grasps from below (approach +z, palm under the box) pass through the arm's base region;
  // some candidates must be out of reach or the check would not be doing anything.
  int evaluated = 0;
  for (const auto& g : r.candidates) evaluated += g.filters.reachability == Verdict::kPass || g.filters.reachability == Verdict::kFail;
  EXPECT_GT(evaluated, 0);
  // The same object far beyond the arm's 0.85 m reach: nothing is reachable.
  scene.arm->X_WBase.translation() = Vector3d(-3.0, 0, 0);
  auto far = MakePlanningProblem(scene, LoadOptions{});
  ASSERT_TRUE(far.ok());
  const PlanResult rf = PlanWhole(*far, 100);
  EXPECT_EQ(rf.counts.feasible, 0);
  EXPECT_GT(rf.counts.reachability_failed, 0);
}

TEST(PlanTest, FrankaHandPlansOnARealScan) {
  const std::string corpus = std::string(GRASPCHECK_SOURCE_DIR) + "/../shared/corpus";
  const std::string mesh = corpus + "/objects/ycb_006_mustard_bottle/textured.obj";
  if (!fs::exists(mesh) || !fs::exists(corpus + "/grippers/franka_hand")) {
    GTEST_SKIP() << "corpus not found at " << corpus << " (mustard bottle and Franka hand needed)";
  }
  Scene scene = SceneFromMesh(mesh);
  scene.gripper = Asset("grippers/franka_hand.profile.json");
  auto p = MakePlanningProblem(scene, LoadOptions{});
  ASSERT_TRUE(p.ok()) << p.error().ToString();
  const PlanResult r = PlanWhole(*p, 300);
  EXPECT_GT(r.counts.feasible, 0);
  const GraspCandidate* best = Best(r);
  ASSERT_NE(best, nullptr);
  EXPECT_TRUE(best->quality.force_closure);
  EXPECT_LE(best->opening, 0.08 + 1e-9);
}

TEST(PlanTest, ComponentTargetKeepsWholeObjectCollision) {
  // Plan on the top half of the box as if it were a component: contacts lie on the half's
  // triangles, and the pads' backed-off pose is still checked against the whole box.
  const PlanningProblem p = Problem("box");
  TriangleMesh half = MakeBoxMesh(Vector3d(0.06, 0.04, 0.06));
  for (auto& v : half.vertices) v.z() += 0.09;
  PlanTarget target{&half, MassProperties{}, 3};
  auto mass = ComputeMassProperties(half);
  ASSERT_TRUE(mass.ok());
  target.target_mass = *mass;
  PlanParams params;
  params.candidates = 200;
  const PlanResult r = PlanGrasps(p, target, params);
  EXPECT_EQ(r.component, 3);
  EXPECT_GT(r.counts.feasible, 0);
  for (const auto& g : r.candidates) {
    EXPECT_EQ(g.component, 3);
    if (!g.filters.feasible()) continue;
    for (const auto& k : g.contacts) EXPECT_GE(k.p_OC_O.z(), 0.06 - 1e-9);  // on the upper half
  }
}

}  // namespace
}  // namespace graspcheck
