// The seed's decomposition-planning loop (section 5): plan on the whole object; when no grasp is
// feasible, run one decomposition iteration and plan on one component, then the other, and
// decompose further only when neither yields a feasible grasp. Contacts are computed on a
// component; collision is always checked against the whole object and the scene (PlanGrasps).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/acd.h"
#include "planner/error.h"
#include "planner/plan.h"

namespace graspcheck {

enum class LoopStrategy {
  kFirstFeasible,  // seed: stop at the first target with a feasible grasp
  kExhaustive,     // decompose completely, plan on every component, rank all grasps together
};
enum class ComponentOrder {
  kLargerVolumeFirst,   // the larger child is planned first
  kClosestToComFirst,   // the child whose centre of mass is nearest the object's is planned first
  kTreeOrder,           // the decomposition's own order (below the cut, then above): the seed's
};
const char* LoopStrategyName(LoopStrategy s);
const char* ComponentOrderName(ComponentOrder o);
// Parse "first-feasible" / "exhaustive" and "volume" / "com" / "tree". kInvalidArgument otherwise.
Expected<LoopStrategy> ParseLoopStrategy(const std::string& name);
Expected<ComponentOrder> ParseComponentOrder(const std::string& name);

struct PlanLoopParams {
  LoopStrategy strategy = LoopStrategy::kFirstFeasible;
  ComponentOrder order = ComponentOrder::kLargerVolumeFirst;
  AcdParams acd = DefaultLoopAcdParams();
  int max_targets = 64;  // planning calls at most (the whole object included)
  static AcdParams DefaultLoopAcdParams() {
    AcdParams p;
    p.lambda_rel = 0.01;  // components within 1 % of the object's size of convex are not split
    p.max_parts = 32;
    return p;
  }
};

// One planning call of the loop.
struct PlanLoopStep {
  int node = -1;          // decomposition node planned on; -1 = the whole object (before any split)
  int depth = 0;
  double volume = 0;      // m^3 of the target
  int feasible = 0;       // feasible candidates found on it
  double seconds = 0;     // planning time
  int decomposition_iterations = 0;  // iterations done before this step
};

struct PlanLoopResult {
  std::vector<PlanResult> results;          // one per step, in planning order
  std::vector<PlanLoopStep> steps;
  // Every candidate of every step, ranked together: feasible first by score; `component` is the
  // decomposition node (-1 = whole object); ids renumbered 0..n-1 in planning order.
  std::vector<GraspCandidate> ranked;
  std::optional<Decomposition> decomposition;  // absent when the whole object sufficed
  bool found_feasible = false;
  int first_feasible_step = -1;
  double seconds = 0;
  std::vector<std::string> notes;
};

// Errors: decomposition failures (e.g. an open mesh that needs splitting: kOpenMesh), kInvalidArgument.
// A target with no feasible grasp is data, not an error.
Expected<PlanLoopResult> PlanWithDecomposition(const PlanningProblem& problem, const PlanParams& params,
                                               const PlanLoopParams& loop_params);

// Summary of the loop (steps, strategy, order, decomposition tree without meshes) for grasps.json.
nlohmann::json PlanLoopToJson(const PlanLoopResult& result, const PlanLoopParams& loop_params);

}  // namespace graspcheck

namespace graspcheck {

// One PlanResult for grasps.json from a loop: every step's candidates ranked together (the
// loop's `ranked`), filter counts summed over the steps, the first step's parameters, and
// gripper_too_small only when the whole object was too wide and nothing was found.
PlanResult MergeLoopResult(const PlanLoopResult& looped);

}  // namespace graspcheck
