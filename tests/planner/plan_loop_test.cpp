// The decomposition-planning loop and the seed paper's three outcomes (section 5), each run for
// real on a bundled object standing on a table (assets/scenes/paper_*.scene.json) with the
// seed's frame sampling (SeedFramePlanParams: grasp centres around the target's inertial frame,
// and only where the open hand can get to). Conditions and measured numbers:
// docs/paper_outcomes.md.
#include "planner/plan_loop.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "planner/collision.h"
#include "planner/contacts.h"
#include "planner/file_io.h"
#include "planner/scene_io.h"
#include "tests/cli_run.h"

namespace graspcheck {
namespace {

using Eigen::Vector3d;

// Contacts are points of the touched mesh: rounding at centimetre coordinates is ~1e-17 m.
constexpr double kOnMesh = 1e-9;
// Gripper vertices may sit on the table plane, never below it (rounding only).
constexpr double kTableRounding = 1e-12;

std::string Asset(const std::string& rel) { return std::string(GRASPCHECK_SOURCE_DIR) + "/assets/" + rel; }

Expected<PlanningProblem> SceneProblem(const std::string& scene_name, const std::string& gripper) {
  auto scene = LoadScene(Asset("scenes/" + scene_name + ".scene.json"));
  if (!scene) return scene.error();
  scene->gripper = gripper;
  return MakePlanningProblem(*scene, LoadOptions{});
}

// The paper's setting, 300 frames per target (seed 1).
PlanParams PaperParams() {
  PlanParams p = SeedFramePlanParams();
  p.candidates = 300;
  p.seed = 1;
  return p;
}

double DistanceToMesh(const TriangleMesh& mesh, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    // Closest point on the triangle (Ericson's region test), written out for the test's own use.
    const Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    Vector3d q;
    if (d1 <= 0 && d2 <= 0) {
      q = a;
    } else {
      const Vector3d bp = p - b;
      const double d3 = ab.dot(bp), d4 = ac.dot(bp);
      const Vector3d cp = p - c;
      const double d5 = ab.dot(cp), d6 = ac.dot(cp);
      const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
      if (d3 >= 0 && d4 <= d3) q = b;
      else if (d6 >= 0 && d5 <= d6) q = c;
      else if (vc <= 0 && d1 >= 0 && d3 <= 0) q = a + ab * (d1 / (d1 - d3));
      else if (vb <= 0 && d2 >= 0 && d6 <= 0) q = a + ac * (d2 / (d2 - d6));
      else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) q = b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
      else {
        const double den = 1.0 / (va + vb + vc);
        q = a + ab * (vb * den) + ac * (vc * den);
      }
    }
    best = std::min(best, (p - q).norm());
  }
  return best;
}

// Runs the loop and checks the seed's outcome: nothing feasible on the whole object, a feasible
// grasp on a component after decomposition, its contacts on that component, and its hand clear
// of the WHOLE object and above the table. Returns the result for case-specific checks.
std::optional<PlanLoopResult> ExpectFailsWholeSucceedsOnComponent(const PlanningProblem& problem,
                                                                  const PlanLoopParams& lp) {
  auto r = PlanWithDecomposition(problem, PaperParams(), lp);
  if (!r) {
    ADD_FAILURE() << r.error().ToString();
    return std::nullopt;
  }
  EXPECT_GE(r->steps.size(), 2u);
  EXPECT_EQ(r->steps[0].node, -1);
  EXPECT_EQ(r->steps[0].feasible, 0) << "the whole object should have no feasible grasp";
  EXPECT_EQ(r->results[0].counts.feasible, 0);
  EXPECT_TRUE(r->found_feasible) << "no component gave a feasible grasp";
  EXPECT_TRUE(r->decomposition.has_value());
  if (!r->found_feasible || !r->decomposition) return std::move(r).value();
  EXPECT_GT(r->first_feasible_step, 0);
  // First-feasible stops at the first target with a feasible grasp.
  EXPECT_EQ(r->first_feasible_step, static_cast<int>(r->steps.size()) - 1);
  const GraspCandidate& best = r->ranked.front();
  EXPECT_EQ(best.rank, 0);
  EXPECT_TRUE(best.filters.feasible());
  EXPECT_GE(best.component, 1);  // a decomposition node, not the whole object
  const TriangleMesh& component = r->decomposition->nodes[best.component].mesh_O;
  const GripperCollision gc = BuildGripperCollision(*problem.gripper);
  const MeshBvh whole = BuildBvh(problem.object_O);
  for (const auto& g : r->ranked) {
    if (!g.filters.feasible()) continue;
    for (const auto& c : g.contacts) {
      EXPECT_LT(DistanceToMesh(r->decomposition->nodes[g.component].mesh_O, c.p_OC_O), kOnMesh) << "grasp " << g.id;
    }
    // Collision is against the whole object: palm and finger bodies (not the pads, which rest on
    // it) keep clear of every part of it, and nothing dips below the table.
    const auto X_GL = ComputeLinkPoses(*problem.gripper, g.q_grasp);
    for (const auto& el : gc.elements) {
      const Eigen::Isometry3d X_OGeo = g.X_OG * X_GL[el.link] * el.X_LGeo;
      if (gc.link_finger[el.link] < 0) {
        EXPECT_FALSE(MeshesWithin(whole, el.bvh_Geo, X_OGeo, 0.0, true))
            << problem.gripper->links[el.link].name << " of grasp " << g.id << " meets the whole object";
      }
      for (const auto& v : el.bvh_Geo.mesh.vertices) EXPECT_GE((X_OGeo * v).z(), -kTableRounding) << "grasp " << g.id;
    }
  }
  for (const auto& c : best.contacts) EXPECT_LT(DistanceToMesh(component, c.p_OC_O), kOnMesh);
  return std::move(r).value();
}

TEST(PlanLoopTest, MugFailsWholeAndIsGraspedByItsHandleAfterDecomposition) {
  // Seed outcome 1, parallel jaw (80 mm) on the 88 mm mug: the mug's COM lies in its cavity, where
  // no hand can be; after decomposition the handle component's frame is reachable.
  auto problem = SceneProblem("paper_mug", "parallel_jaw");
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  auto r = ExpectFailsWholeSucceedsOnComponent(*problem, PlanLoopParams{});
  ASSERT_TRUE(r && r->found_feasible);
  // The handle stands out of the 44 mm-radius wall along +x: every contact is out there.
  constexpr double kWallRadius = 0.044;
  for (const auto& g : r->ranked) {
    if (!g.filters.feasible()) continue;
    for (const auto& c : g.contacts) EXPECT_GT(c.p_OC_O.x(), kWallRadius) << "grasp " << g.id << " is not on the handle";
  }
}

TEST(PlanLoopTest, BottleTooBigForTheGripperIsGraspedOnItsNeck) {
  // Seed outcome 3 with the bundled bottle and gripper: the body is 85 mm across its flats, more
  // than the 80 mm opening; the loop splits off the neck and grasps it there.
  auto problem = SceneProblem("paper_bottle", "parallel_jaw");
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  constexpr double kBodyAcrossFlats = 0.085, kNeckBottom = 0.195;  // planner/shapes.h
  ASSERT_GT(kBodyAcrossFlats, problem->gripper->profile.max_opening);
  auto r = ExpectFailsWholeSucceedsOnComponent(*problem, PlanLoopParams{});
  ASSERT_TRUE(r && r->found_feasible);
  int feasible = 0;
  for (const auto& g : r->ranked) {
    if (!g.filters.feasible()) continue;
    ++feasible;
    for (const auto& c : g.contacts) EXPECT_GT(c.p_OC_O.z(), kNeckBottom) << "grasp " << g.id << " is below the neck";
  }
  EXPECT_GT(feasible, 0);
}

TEST(PlanLoopTest, GlassGetsAFeasibleGraspAfterDecomposition) {
  // Seed outcome 2 with the seed's own two-finger three-contact gripper: nothing feasible around
  // the goblet's inertial frame, a grasp on a component after decomposition.
  auto problem = SceneProblem("paper_glass", "three_contact");
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  auto r = ExpectFailsWholeSucceedsOnComponent(*problem, PlanLoopParams{});
  ASSERT_TRUE(r && r->found_feasible);
  EXPECT_GT(r->steps.back().feasible, 0);
}

TEST(PlanLoopTest, TheGlassOutcomeComesFromTheSeedsFrames) {
  // The goblet with the three-contact gripper, whole object only. Frames spread over the whole
  // extent (the default) find bowl grasps; so do frames around the COM when the hand may stop
  // wherever it first nears the glass (it stops on the bowl, far from the frame). Only the seed's
  // setting, where the frame must be where the hand ends up, leaves nothing to grasp.
  auto problem = SceneProblem("paper_glass", "three_contact");
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  const PlanTarget whole{&problem->object_O, problem->object_mass, -1};
  PlanParams extent;
  extent.candidates = 300;
  PlanParams stop_anywhere = PaperParams();
  stop_anywhere.max_stop_short = -1;
  const PlanResult r_extent = PlanGrasps(*problem, whole, extent);
  const PlanResult r_anywhere = PlanGrasps(*problem, whole, stop_anywhere);
  const PlanResult r_seed = PlanGrasps(*problem, whole, PaperParams());
  EXPECT_GT(r_extent.counts.feasible, 0);
  EXPECT_GT(r_anywhere.counts.feasible, 0);
  EXPECT_EQ(r_seed.counts.feasible, 0);
  int short_of_frame = 0;
  for (const auto& c : r_seed.candidates) short_of_frame += c.filters.reason.find("short of the sampled grasp centre") != std::string::npos;
  EXPECT_GT(short_of_frame, 0);
}

TEST(PlanLoopTest, ExhaustiveRanksEverythingAndIsDeterministic) {
  auto problem = SceneProblem("paper_bottle", "parallel_jaw");
  ASSERT_TRUE(problem.ok()) << problem.error().ToString();
  PlanLoopParams lp;
  lp.strategy = LoopStrategy::kExhaustive;
  lp.max_targets = 6;
  PlanParams params = PaperParams();
  params.candidates = 100;
  auto a = PlanWithDecomposition(*problem, params, lp);
  auto b = PlanWithDecomposition(*problem, params, lp);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->ranked.size(), b->ranked.size());
  for (size_t i = 0; i < a->ranked.size(); ++i) {
    EXPECT_EQ(a->ranked[i].component, b->ranked[i].component);
    EXPECT_EQ(a->ranked[i].score, b->ranked[i].score);
  }
  // Feasible grasps come first, ranked by score.
  for (size_t i = 1; i < a->ranked.size(); ++i) {
    if (a->ranked[i].filters.feasible()) {
      EXPECT_TRUE(a->ranked[i - 1].filters.feasible());
      EXPECT_GE(a->ranked[i - 1].score, a->ranked[i].score);
    }
  }
  EXPECT_GT(a->steps.size(), 2u);
}

// From the command line: the scene's planning block gives the seed's setting and the loop, and
// --compare-orders runs the loop once per ordering and records each.
TEST(PlanLoopCliTest, SceneSettingsAndCompareOrders) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "graspcheck_plan_loop_cli";
  std::filesystem::remove_all(out);
  const std::string scene = Asset("scenes/paper_bottle.scene.json");
  const auto plan = testing::RunGraspcheck("plan " + scene + " --candidates 150 --out " + (out / "plan").string());
  ASSERT_EQ(plan.code, 0) << plan.out;
  auto text = ReadFile((out / "plan" / "grasps.json").string());
  ASSERT_TRUE(text.ok());
  const auto doc = nlohmann::json::parse(*text);
  ASSERT_TRUE(doc.contains("decomposition_loop"));
  const auto& steps = doc["decomposition_loop"]["steps"];
  ASSERT_GE(steps.size(), 2u);
  EXPECT_EQ(steps[0]["feasible"].get<int>(), 0);
  EXPECT_GT(steps.back()["feasible"].get<int>(), 0);
  EXPECT_EQ(doc["params"]["max_stop_short"].get<double>(), 0.005);

  const auto cmp = testing::RunGraspcheck("plan " + scene + " --compare-orders --candidates 60 --out " + (out / "cmp").string());
  ASSERT_EQ(cmp.code, 0) << cmp.out;
  EXPECT_NE(cmp.out.find("summary"), std::string::npos) << cmp.out;
  auto rows_text = ReadFile((out / "cmp" / "compare_orders.json").string());
  ASSERT_TRUE(rows_text.ok());
  const auto rows = nlohmann::json::parse(*rows_text)["rows"];
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    EXPECT_EQ(r["whole_feasible"].get<int>(), 0);
    EXPECT_GE(r["components_planned"].get<int>(), 1);
  }
  EXPECT_EQ(testing::RunGraspcheck("plan " + scene + " --compare-orders --seeds 0 --out " + out.string()).code, 2);
}

TEST(PlanLoopTest, NamesParse) {
  EXPECT_EQ(*ParseLoopStrategy("exhaustive"), LoopStrategy::kExhaustive);
  EXPECT_EQ(*ParseComponentOrder("com"), ComponentOrder::kClosestToComFirst);
  EXPECT_FALSE(ParseComponentOrder("random").ok());
}

}  // namespace
}  // namespace graspcheck
