#include "planner/json_util.h"
#include "validation/plan_job.h"

#include <filesystem>
#include <limits>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "planner/scene_io.h"
#include "validation/bundled_objects.h"

namespace graspcheck {

namespace fs = std::filesystem;

Expected<PlanningBlock> ReadPlanningBlock(const std::string& input_path) {
  PlanningBlock block;
  if (!IsSceneFile(input_path)) return block;
  auto text = ReadFile(input_path);
  if (!text) return block;  // the scene loader reports it
  auto parsed = ParseJsonText(*text, input_path, ErrorCode::kInvalidScene);
  if (!parsed) return block;  // the scene loader reports it
  const nlohmann::json& doc = *parsed;
  if (!doc.is_object() || !doc.contains("planning")) return block;
  const auto& p = doc["planning"];
  if (!p.is_object()) return MakeError(ErrorCode::kInvalidScene, "planning must be an object");
  for (const char* key : {"sampling", "strategy", "order"})
    if (p.contains(key) && !p[key].is_string())
      return MakeError(ErrorCode::kInvalidScene, std::string("planning.") + key + " must be a string");
  if (p.contains("decompose") && !p["decompose"].is_boolean())
    return MakeError(ErrorCode::kInvalidScene, "planning.decompose must be true or false");
  block.sampling = p.value("sampling", "");
  block.strategy = p.value("strategy", "");
  block.order = p.value("order", "");
  if (p.contains("decompose")) block.decompose = p["decompose"].get<bool>();
  return block;
}

Status ApplyPlanningBlock(const PlanningBlock& block, PlanRequest* r) {
  const std::string sampling = !r->sampling.empty() ? r->sampling : block.sampling;
  if (sampling == "seed") {
    r->params = SeedFramePlanParams(r->params);
  } else if (!sampling.empty() && sampling != "extent") {
    return MakeError(ErrorCode::kInvalidArgument, "sampling must be extent or seed, not '" + sampling + "'");
  }
  if (r->position_sigma) r->params.position_sigma = *r->position_sigma;
  if (r->position_sigma_rel) r->params.position_sigma_rel = *r->position_sigma_rel;
  if (r->max_stop_short) r->params.max_stop_short = *r->max_stop_short;
  r->decompose = r->decompose || block.decompose.value_or(false);
  if (const std::string name = !r->strategy.empty() ? r->strategy : block.strategy; !name.empty()) {
    auto strategy = ParseLoopStrategy(name);
    if (!strategy) return strategy.error();
    r->loop.strategy = *strategy;
  }
  if (const std::string name = !r->order.empty() ? r->order : block.order; !name.empty()) {
    auto order = ParseComponentOrder(name);
    if (!order) return order.error();
    r->loop.order = *order;
  }
  return Ok{};
}

namespace {

// The input as a scene, with the request's units folded into its scale so that grasps.json
// records the scale the mesh was planned at.
Expected<Scene> InputScene(const PlanRequest& r, std::string* scene_path) {
  std::error_code ec;
  if (!fs::exists(r.input, ec)) return MakeError(ErrorCode::kFileNotFound, r.input + " does not exist");
  Scene scene;
  if (IsSceneFile(r.input)) {
    auto s = LoadScene(r.input);
    if (!s) return s.error();
    scene = std::move(s).value();
    if (scene_path) *scene_path = r.input;
  } else {
    scene = SceneFromMesh(r.input);
  }
  scene.object_scale *= r.scale;
  if (!r.gripper.empty()) scene.gripper = r.gripper;
  return scene;
}

}  // namespace

Expected<PlanOutcome> RunPlan(const PlanRequest& r) {
  std::string scene_path;
  auto scene = InputScene(r, &scene_path);
  if (!scene) return scene.error();
  const std::string gripper_arg = scene->gripper;
  auto problem = MakePlanningProblem(*scene, LoadOptions{});
  if (!problem) return problem.error();
  PlanOutcome out;
  out.warnings = problem->warnings;
  PlanResult result;
  if (r.decompose) {
    auto looped = PlanWithDecomposition(*problem, r.params, r.loop);
    if (!looped) return looped.error();
    result = MergeLoopResult(*looped);
    out.loop = PlanLoopToJson(*looped, r.loop);
  } else {
    result = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, r.params);
  }
  if (auto st = MakeDirectories(r.out_dir); !st.ok()) return st.error();
  out.out_path = (fs::path(r.out_dir) / "grasps.json").string();
  out.file = MakeGraspFile(*problem, result, gripper_arg, scene_path);
  out.file.info.object.units = r.units;
  nlohmann::json doc = GraspFileToJson(out.file);
  if (!out.loop.is_null()) doc["decomposition_loop"] = out.loop;
  if (auto st = WriteFileAtomic(out.out_path, doc.dump(1) + "\n"); !st.ok()) return st.error();
  out.gripper_name = problem->gripper->profile.name;
  out.max_opening = problem->gripper->profile.max_opening;
  out.gripper_too_small = result.gripper_too_small;
  return out;
}

nlohmann::json CompareOrdersReport::ToJson(const PlanParams& base, int seeds) const {
  nlohmann::json row_json = nlohmann::json::array(), summary = nlohmann::json::array();
  for (const auto& r : rows)
    row_json.push_back({{"object", r.object}, {"gripper", r.gripper}, {"seed", r.seed}, {"order", r.order},
                        {"whole_feasible", r.whole_feasible}, {"components_planned", r.components_planned},
                        {"found_feasible", r.found_feasible}, {"seconds", r.seconds}, {"best_score", r.best_score},
                        {"feasible", r.feasible}, {"decomposition_iterations", r.decomposition_iterations}});
  for (const auto& t : totals)
    summary.push_back({{"order", t.order}, {"cases", t.cases}, {"found", t.found}, {"components_planned", t.components},
                       {"seconds", t.seconds}, {"mean_best_score", t.mean_best_score}, {"feasible", t.feasible},
                       {"wins", t.wins}});
  return {{"format", "graspcheck-compare-orders"},
          {"ranking_metric", MetricName(base.ranking_metric)},
          {"candidates", base.candidates},
          {"position_sigma_rel", base.position_sigma_rel},
          {"max_stop_short", base.max_stop_short},
          {"seeds", seeds},
          {"rows", row_json},
          {"summary", summary}};
}

Expected<CompareOrdersReport> CompareOrders(const PlanRequest& request, int seeds) {
  std::vector<Scene> scenes;
  std::vector<std::string> grippers;
  if (request.input == "bundled") {
    auto objects = ReadBundledObjects(AssetDirectory());
    if (!objects) return objects.error();
    for (const auto& o : *objects) {
      Scene sc = SceneFromMesh(o.mesh_path, o.scale);
      sc.name = o.name;
      sc.object_scale *= request.scale;
      scenes.push_back(std::move(sc));
    }
    grippers = {"parallel_jaw", "three_contact"};
  } else {
    PlanRequest whole = request;
    whole.gripper.clear();
    auto sc = InputScene(whole, nullptr);
    if (!sc) return sc.error();
    grippers = {sc->gripper.empty() ? std::string("parallel_jaw") : sc->gripper};
    scenes.push_back(std::move(*sc));
  }
  if (!request.gripper.empty()) grippers = {request.gripper};
  const ComponentOrder orders[] = {ComponentOrder::kLargerVolumeFirst, ComponentOrder::kClosestToComFirst,
                                   ComponentOrder::kTreeOrder};
  constexpr int kOrders = 3;
  CompareOrdersReport report;
  std::vector<double> score_sum(kOrders, 0.0);
  for (int o = 0; o < kOrders; ++o) report.totals.push_back({ComponentOrderName(orders[o])});
  for (const Scene& base_scene : scenes) {
    for (const std::string& g : grippers) {
      Scene scene = base_scene;
      scene.gripper = g;
      auto problem = MakePlanningProblem(scene, LoadOptions{});
      if (!problem) {
        report.failures.push_back(scene.name + " with " + g + ": " + problem.error().ToString());
        continue;
      }
      for (int k = 0; k < seeds; ++k) {
        PlanParams params = request.params;
        params.seed = request.params.seed + static_cast<uint64_t>(k);
        int components[kOrders];
        bool decomposed = false;
        for (int o = 0; o < kOrders; ++o) {
          PlanLoopParams lp = request.loop;
          lp.strategy = LoopStrategy::kFirstFeasible;
          lp.order = orders[o];
          auto r = PlanWithDecomposition(*problem, params, lp);
          if (!r) {
            report.failures.push_back(scene.name + " with " + g + ": " + r.error().ToString());
            components[o] = -1;
            continue;
          }
          CompareOrdersRow row;
          row.object = scene.name;
          row.gripper = g;
          row.order = ComponentOrderName(orders[o]);
          row.seed = params.seed;
          row.whole_feasible = r->steps.empty() ? 0 : r->steps.front().feasible;
          // Step 0 is the whole object.
          row.components_planned = r->found_feasible ? r->first_feasible_step : static_cast<int>(r->steps.size()) - 1;
          for (const auto& st : r->steps) row.feasible += st.feasible;
          row.found_feasible = r->found_feasible;
          row.best_score = r->found_feasible ? r->ranked.front().score : 0.0;
          row.seconds = r->seconds;
          row.decomposition_iterations = r->decomposition ? static_cast<int>(r->decomposition->iterations.size()) : 0;
          components[o] = r->found_feasible ? row.components_planned : std::numeric_limits<int>::max();
          decomposed = row.whole_feasible == 0;
          if (decomposed) {
            CompareOrdersTotal& t = report.totals[o];
            t.cases++;
            t.found += row.found_feasible;
            t.components += row.components_planned;
            t.feasible += row.feasible;
            t.seconds += row.seconds;
            score_sum[o] += row.best_score;
          }
          report.rows.push_back(std::move(row));
        }
        if (!decomposed) continue;
        // A win: strictly fewer components to the first feasible grasp than every other ordering.
        for (int o = 0; o < kOrders; ++o) {
          bool strict = components[o] >= 0 && components[o] != std::numeric_limits<int>::max();
          for (int q = 0; q < kOrders && strict; ++q) strict = q == o || components[o] < components[q];
          report.totals[o].wins += strict;
        }
      }
    }
  }
  for (int o = 0; o < kOrders; ++o)
    report.totals[o].mean_best_score = report.totals[o].found > 0 ? score_sum[o] / report.totals[o].found : 0.0;
  return report;
}

}  // namespace graspcheck
