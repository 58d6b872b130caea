#include "planner/plan_loop.h"

#include <algorithm>
#include <chrono>
#include <deque>

#include "planner/decomposition_io.h"
#include "planner/mass_properties.h"

namespace graspcheck {
namespace {

int CountFeasible(const PlanResult& r) {
  int n = 0;
  for (const auto& c : r.candidates) n += c.filters.feasible() ? 1 : 0;
  return n;
}

}  // namespace

const char* LoopStrategyName(LoopStrategy s) {
  return s == LoopStrategy::kFirstFeasible ? "first-feasible" : "exhaustive";
}

const char* ComponentOrderName(ComponentOrder o) {
  switch (o) {
    case ComponentOrder::kLargerVolumeFirst: return "volume";
    case ComponentOrder::kClosestToComFirst: return "com";
    case ComponentOrder::kTreeOrder: return "tree";
  }
  return "unknown";
}

Expected<LoopStrategy> ParseLoopStrategy(const std::string& name) {
  if (name == "first-feasible") return LoopStrategy::kFirstFeasible;
  if (name == "exhaustive") return LoopStrategy::kExhaustive;
  return MakeError(ErrorCode::kInvalidArgument, "strategy must be first-feasible or exhaustive, not '" + name + "'");
}

Expected<ComponentOrder> ParseComponentOrder(const std::string& name) {
  if (name == "volume") return ComponentOrder::kLargerVolumeFirst;
  if (name == "com") return ComponentOrder::kClosestToComFirst;
  if (name == "tree") return ComponentOrder::kTreeOrder;
  return MakeError(ErrorCode::kInvalidArgument, "order must be volume, com or tree, not '" + name + "'");
}

Expected<PlanLoopResult> PlanWithDecomposition(const PlanningProblem& problem, const PlanParams& params,
                                               const PlanLoopParams& lp) {
  const auto t0 = std::chrono::steady_clock::now();
  if (lp.max_targets < 1) return MakeError(ErrorCode::kInvalidArgument, "plan loop: max_targets >= 1");
  PlanLoopResult out;
  const bool first = lp.strategy == LoopStrategy::kFirstFeasible;
  auto plan = [&](const TriangleMesh* mesh, const MassProperties& mass, int node, int depth, double volume) {
    PlanTarget target;
    target.target_mesh_O = mesh;
    target.target_mass = mass;
    target.component = node;
    const auto a = std::chrono::steady_clock::now();
    PlanResult r = PlanGrasps(problem, target, params);
    PlanLoopStep step;
    step.node = node;
    step.depth = depth;
    step.volume = volume;
    step.feasible = CountFeasible(r);
    step.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    step.decomposition_iterations = out.decomposition ? static_cast<int>(out.decomposition->iterations.size()) : 0;
    for (auto& c : r.candidates) c.component = node;
    if (step.feasible > 0 && out.first_feasible_step < 0) out.first_feasible_step = static_cast<int>(out.steps.size());
    out.steps.push_back(step);
    out.results.push_back(std::move(r));
    return step.feasible > 0;
  };

  bool done = plan(&problem.object_O, problem.object_mass, -1, 0, problem.object_mass.volume) && first;
  if (!done) {
    auto begun = BeginDecomposition(problem.object_O, lp.acd);
    if (!begun) return begun.error();
    out.decomposition = std::move(*begun);
    Decomposition& d = *out.decomposition;
    std::deque<int> frontier = {0};  // nodes whose children are still to be made and planned on
    while (!done && !frontier.empty() && static_cast<int>(out.steps.size()) < lp.max_targets) {
      const int node = frontier.front();
      frontier.pop_front();
      if (static_cast<int>(d.leaves.size()) >= lp.acd.max_parts) {
        out.notes.push_back("decomposition stopped at max_parts = " + std::to_string(lp.acd.max_parts));
        break;
      }
      auto children = SplitComponent(&d, node);
      if (!children) return children.error();
      if (children->empty()) continue;  // within tolerance (or no valid cut): nothing smaller to try
      struct Child { int node; double volume; double com_distance; MassProperties mass; };
      std::vector<Child> kids;
      for (int c : *children) {
        auto mp = ComputeMassProperties(d.nodes[c].mesh_O);
        if (!mp) { out.notes.push_back("component " + std::to_string(c) + ": " + mp.error().message); continue; }
        kids.push_back({c, d.nodes[c].volume, (mp->p_OScm_O - problem.object_mass.p_OScm_O).norm(), *mp});
      }
      if (lp.order == ComponentOrder::kLargerVolumeFirst) {
        std::stable_sort(kids.begin(), kids.end(), [](const Child& a, const Child& b) { return a.volume > b.volume; });
      } else if (lp.order == ComponentOrder::kClosestToComFirst) {
        std::stable_sort(kids.begin(), kids.end(), [](const Child& a, const Child& b) { return a.com_distance < b.com_distance; });
      }
      bool any = false;
      for (const Child& k : kids) {
        if (static_cast<int>(out.steps.size()) >= lp.max_targets) break;
        const bool ok = plan(&d.nodes[k.node].mesh_O, k.mass, k.node, d.nodes[k.node].depth, k.volume);
        any = any || ok;
        if (ok && first) { done = true; break; }
      }
      // Decompose further only when no child yielded a grasp (always, when exhaustive).
      if (!any || !first) for (const Child& k : kids) frontier.push_back(k.node);
    }
    if (!frontier.empty() && static_cast<int>(out.steps.size()) >= lp.max_targets) {
      out.notes.push_back("stopped at max_targets = " + std::to_string(lp.max_targets));
    }
  }
  out.found_feasible = out.first_feasible_step >= 0;
  // Rank everything together: feasible first, then by score, then planning order.
  for (const auto& r : out.results) for (const auto& c : r.candidates) out.ranked.push_back(c);
  for (size_t i = 0; i < out.ranked.size(); ++i) out.ranked[i].id = static_cast<int>(i);
  std::stable_sort(out.ranked.begin(), out.ranked.end(), [](const GraspCandidate& a, const GraspCandidate& b) {
    const bool fa = a.filters.feasible(), fb = b.filters.feasible();
    if (fa != fb) return fa;
    if (fa && a.score != b.score) return a.score > b.score;
    return a.id < b.id;
  });
  int rank = 0;
  for (auto& c : out.ranked) c.rank = c.filters.feasible() ? rank++ : -1;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

nlohmann::json PlanLoopToJson(const PlanLoopResult& r, const PlanLoopParams& lp) {
  nlohmann::json j;
  j["strategy"] = LoopStrategyName(lp.strategy);
  j["order"] = ComponentOrderName(lp.order);
  j["max_targets"] = lp.max_targets;
  j["found_feasible"] = r.found_feasible;
  j["first_feasible_step"] = r.first_feasible_step;
  j["seconds"] = r.seconds;
  j["notes"] = r.notes;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) {
    steps.push_back({{"node", s.node}, {"depth", s.depth}, {"volume", s.volume}, {"feasible", s.feasible},
                     {"seconds", s.seconds}, {"decomposition_iterations", s.decomposition_iterations}});
  }
  j["steps"] = std::move(steps);
  if (r.decomposition) j["decomposition"] = DecompositionToJson(*r.decomposition);
  return j;
}

}  // namespace graspcheck

namespace graspcheck {

PlanResult MergeLoopResult(const PlanLoopResult& looped) {
  PlanResult result;
  result.candidates = looped.ranked;
  result.seconds = looped.seconds;
  result.params = looped.results.empty() ? nlohmann::json::object() : looped.results.front().params;
  for (const auto& step : looped.results) {
    result.counts.generated += step.counts.generated;
    result.counts.contacts_failed += step.counts.contacts_failed;
    result.counts.collision_failed += step.counts.collision_failed;
    result.counts.reachability_failed += step.counts.reachability_failed;
    result.counts.reachability_skipped += step.counts.reachability_skipped;
    result.counts.force_closure_failed += step.counts.force_closure_failed;
    result.counts.duplicates += step.counts.duplicates;
    result.counts.feasible += step.counts.feasible;
  }
  if (!looped.results.empty()) result.gripper_too_small = looped.results.front().gripper_too_small && !looped.found_feasible;
  return result;
}

}  // namespace graspcheck
