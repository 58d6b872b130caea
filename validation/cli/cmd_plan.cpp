// graspcheck plan MESH|SCENE [--gripper G] [--candidates N] [--seed S] [--mu M] [--edges E]
//   [--contact-model point|soft|patch] [--units mm|cm|m] [--scale S] [--threads T] --out DIR
// Plans grasps on the whole object and writes DIR/grasps.json (docs/grasps_format.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/gripper.h"
#include "planner/mesh_io.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/scene_io.h"
#include "validation/cli/command.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kUsage =
    "usage: graspcheck plan MESH|SCENE [--gripper G] [--candidates N] [--seed S] [--mu M] [--edges E]\n"
    "         [--contact-model point|soft|patch] [--units mm|cm|m] [--scale S] [--threads T]\n"
    "         [--decompose [--strategy first-feasible|exhaustive] [--order volume|com|tree]\n"
    "          [--lambda-rel R] [--max-parts K]] [--sampling extent|seed] [--position-sigma M]\n"
    "         [--position-sigma-rel R] [--max-stop-short M] --out DIR\n"
    "       graspcheck plan bundled|MESH|SCENE --compare-orders [--seeds K] [--gripper G] [...] --out DIR\n"
    "--sampling seed: the seed paper's frames (Gaussian around the target's COM, sigma 3 % of its extent;\n"
    "the open hand must reach the frame within 5 mm); docs/paper_outcomes.md. --compare-orders runs the\n"
    "first-feasible loop with every component ordering (volume, com, tree) on every input x gripper x seed\n"
    "(bundled: every bundled object with both bundled grippers) and writes DIR/compare_orders.json.\n"
    "--decompose runs the seed's loop: plan on the whole object, and when no grasp is feasible split it\n"
    "(approximate convex decomposition) and plan on the components; grasps.json then also holds\n"
    "\"decomposition_loop\" (steps, tree, which component each grasp is on).\n"
    "Plans grasps (seed framework: inertial-frame sampling, closing contacts, collision, reachability,\n"
    "force closure, quality) and writes DIR/grasps.json. G is a bundled gripper name or a profile path\n"
    "(default parallel_jaw; a scene's gripper is used when --gripper is not given). --mu defaults to the\n"
    "gripper's friction; --contact-model defaults to soft (pads resist torsion). Exit codes: 0 done, 1 gripper too small for the object, 2 usage, 3 bad input,\n"
    "4 cannot write output.\n";

int ExitFor(const Error& e) {
  switch (e.code) {
    case ErrorCode::kIoError: return kExitIoError;
    case ErrorCode::kInvalidArgument: return kExitUsage;
    default: return kExitInputError;
  }
}

// --compare-orders: the loop (first-feasible) once per component ordering on every input x
// gripper x seed; prints one row each and a summary per ordering, writes compare_orders.json.
int CompareOrders(const std::string& input, const std::string& gripper, const LoadOptions& load, const PlanParams& base,
                  const PlanLoopParams& loop_base, int seeds, const std::string& out_dir) {
  std::vector<Scene> scenes;
  std::vector<std::string> grippers;
  if (input == "bundled") {
    const std::string index = AssetDirectory() + "/objects/objects.json";
    auto text = ReadFile(index);
    if (!text) return Fail(kExitInputError, text.error().ToString());
    const auto doc = nlohmann::json::parse(*text, nullptr, false);
    if (doc.is_discarded() || !doc.contains("objects")) return Fail(kExitInputError, "invalid_format: " + index);
    for (const auto& o : doc["objects"]) {
      Scene sc = SceneFromMesh(AssetDirectory() + "/objects/" + o.value("file", std::string()));
      sc.name = o.value("name", std::string("object"));
      scenes.push_back(std::move(sc));
    }
    grippers = {"parallel_jaw", "three_contact"};
  } else {
    std::error_code ec;
    if (!std::filesystem::exists(input, ec)) return Fail(kExitInputError, "file_not_found: " + input + " does not exist");
    if (IsSceneFile(input)) {
      auto sc = LoadScene(input);
      if (!sc) return Fail(kExitInputError, sc.error().ToString());
      scenes.push_back(std::move(sc).value());
    } else {
      scenes.push_back(SceneFromMesh(input));
    }
    grippers = {scenes.front().gripper.empty() ? std::string("parallel_jaw") : scenes.front().gripper};
  }
  if (!gripper.empty()) grippers = {gripper};
  const ComponentOrder orders[] = {ComponentOrder::kLargerVolumeFirst, ComponentOrder::kClosestToComFirst,
                                   ComponentOrder::kTreeOrder};
  constexpr int kOrders = 3;
  struct Total { int cases = 0, found = 0, components = 0, feasible = 0, wins = 0; double seconds = 0, epsilon = 0; };
  Total totals[kOrders];
  nlohmann::json rows = nlohmann::json::array();
  int failures = 0;
  std::printf("%-10s %-13s %4s | %-6s %5s %6s %9s %9s %8s\n", "object", "gripper", "seed", "order", "whole", "comps",
              "time_s", "best_eps", "feasible");
  for (const Scene& base_scene : scenes) {
    for (const std::string& g : grippers) {
      Scene scene = base_scene;
      scene.gripper = g;
      auto problem = MakePlanningProblem(scene, load);
      if (!problem) {
        std::fprintf(stderr, "graspcheck: %s with %s: %s\n", scene.name.c_str(), g.c_str(), problem.error().ToString().c_str());
        ++failures;
        continue;
      }
      for (int k = 0; k < seeds; ++k) {
        PlanParams params = base;
        params.seed = base.seed + static_cast<uint64_t>(k);
        int components[kOrders];
        bool decomposed = false;
        for (int o = 0; o < kOrders; ++o) {
          PlanLoopParams lp = loop_base;
          lp.strategy = LoopStrategy::kFirstFeasible;
          lp.order = orders[o];
          auto r = PlanWithDecomposition(*problem, params, lp);
          if (!r) {
            std::fprintf(stderr, "graspcheck: %s with %s: %s\n", scene.name.c_str(), g.c_str(), r.error().ToString().c_str());
            ++failures;
            components[o] = -1;
            continue;
          }
          const int whole = r->steps.empty() ? 0 : r->steps.front().feasible;
          // Components planned up to and including the first with a feasible grasp (all of
          // them when none had one); step 0 is the whole object.
          const int comps = r->found_feasible ? r->first_feasible_step : static_cast<int>(r->steps.size()) - 1;
          int feasible = 0;
          for (const auto& st : r->steps) feasible += st.feasible;
          const double best = r->found_feasible ? r->ranked.front().score : 0.0;
          components[o] = r->found_feasible ? comps : std::numeric_limits<int>::max();
          decomposed = whole == 0;
          std::printf("%-10s %-13s %4llu | %-6s %5d %6d %9.3f %9.4f %8d%s\n", scene.name.c_str(), g.c_str(),
                      static_cast<unsigned long long>(params.seed), ComponentOrderName(orders[o]), whole, comps, r->seconds, best,
                      feasible, r->found_feasible ? "" : "  (none found)");
          rows.push_back({{"object", scene.name}, {"gripper", g}, {"seed", params.seed}, {"order", ComponentOrderName(orders[o])},
                          {"whole_feasible", whole}, {"components_planned", comps}, {"found_feasible", r->found_feasible},
                          {"seconds", r->seconds}, {"best_score", best}, {"feasible", feasible},
                          {"decomposition_iterations", r->decomposition ? r->decomposition->iterations.size() : 0}});
          if (decomposed) {
            Total& t = totals[o];
            t.cases++;
            t.found += r->found_feasible;
            t.components += comps;
            t.feasible += feasible;
            t.seconds += r->seconds;
            t.epsilon += best;
          }
        }
        if (!decomposed) continue;
        // A win: strictly fewer components to the first feasible grasp than every other ordering.
        for (int o = 0; o < kOrders; ++o) {
          bool strict = components[o] >= 0 && components[o] != std::numeric_limits<int>::max();
          for (int q = 0; q < kOrders && strict; ++q) strict = q == o || components[o] < components[q];
          totals[o].wins += strict;
        }
      }
    }
  }
  std::printf("\nsummary over the cases where the whole object had no feasible grasp (the loop decomposed):\n");
  std::printf("%-6s %5s %5s %11s %9s %13s %8s %4s\n", "order", "cases", "found", "components", "time_s", "mean_best_eps",
              "feasible", "wins");
  nlohmann::json summary = nlohmann::json::array();
  for (int o = 0; o < kOrders; ++o) {
    const Total& t = totals[o];
    const double mean_eps = t.found > 0 ? t.epsilon / t.found : 0.0;
    std::printf("%-6s %5d %5d %11d %9.3f %13.4f %8d %4d\n", ComponentOrderName(orders[o]), t.cases, t.found, t.components,
                t.seconds, mean_eps, t.feasible, t.wins);
    summary.push_back({{"order", ComponentOrderName(orders[o])}, {"cases", t.cases}, {"found", t.found},
                       {"components_planned", t.components}, {"seconds", t.seconds}, {"mean_best_score", mean_eps},
                       {"feasible", t.feasible}, {"wins", t.wins}});
  }
  nlohmann::json doc = {{"format", "graspcheck-compare-orders"},
                        {"ranking_metric", base.ranking_metric},
                        {"candidates", base.candidates},
                        {"position_sigma_rel", base.position_sigma_rel},
                        {"max_stop_short", base.max_stop_short},
                        {"seeds", seeds},
                        {"rows", rows},
                        {"summary", summary}};
  if (auto st = MakeDirectories(out_dir); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  const std::string out_path = (std::filesystem::path(out_dir) / "compare_orders.json").string();
  if (auto st = WriteFileAtomic(out_path, doc.dump(1) + "\n"); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  std::printf("-> %s\n", out_path.c_str());
  return failures > 0 ? kExitInputError : kExitOk;
}

int RunPlan(const std::vector<std::string>& argv) {
  Args args(argv, {"help", "decompose", "compare-orders"});
  if (args.Has("help")) {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  if (!args.ok()) return Fail(kExitUsage, args.error());
  if (auto u = args.Unknown({"gripper", "candidates", "seed", "mu", "edges", "contact-model", "units", "scale", "threads",
                             "out", "help", "decompose", "position-sigma", "position-sigma-rel", "max-stop-short", "sampling", "compare-orders", "seeds", "strategy", "order", "lambda-rel", "max-parts"});
      !u.empty()) {
    return Fail(kExitUsage, u + "\n" + kUsage);
  }
  if (args.positional().size() != 1) return Fail(kExitUsage, std::string("plan needs exactly one MESH or SCENE\n") + kUsage);
  if (!args.Has("out")) return Fail(kExitUsage, std::string("plan needs --out DIR\n") + kUsage);
  const std::string input = args.positional()[0];
  const std::string out_dir = args.Get("out");

  PlanParams params;
  params.candidates = static_cast<int>(args.GetInt("candidates", params.candidates));
  const long seed = args.GetInt("seed", static_cast<long>(params.seed));
  params.quality.mu = args.GetDouble("mu", 0.0);
  params.quality.edges = static_cast<int>(args.GetInt("edges", params.quality.edges));
  params.threads = static_cast<int>(args.GetInt("threads", 1));
  // A scene may carry the planner settings of its experiment ("planning": {"sampling",
  // "decompose", "strategy", "order"}); flags on the command line win.
  nlohmann::json scene_planning = nlohmann::json::object();
  if (IsSceneFile(input)) {
    if (auto text = ReadFile(input); text.ok()) {
      const auto doc = nlohmann::json::parse(*text, nullptr, false);
      if (doc.is_object() && doc.contains("planning")) {
        if (!doc["planning"].is_object()) return Fail(kExitInputError, "invalid_scene: planning must be an object");
        scene_planning = doc["planning"];
      }
    }
  }
  auto setting = [&](const std::string& flag, const char* key) -> std::string {
    if (args.Has(flag)) return args.Get(flag);
    if (scene_planning.contains(key) && scene_planning[key].is_string()) return scene_planning[key].get<std::string>();
    return "";
  };
  for (const char* key : {"sampling", "strategy", "order"}) {
    if (scene_planning.contains(key) && !scene_planning[key].is_string())
      return Fail(kExitInputError, std::string("invalid_scene: planning.") + key + " must be a string");
  }
  if (scene_planning.contains("decompose") && !scene_planning["decompose"].is_boolean())
    return Fail(kExitInputError, "invalid_scene: planning.decompose must be true or false");
  const bool decompose = args.Has("decompose") || scene_planning.value("decompose", false);
  if (const std::string mode = setting("sampling", "sampling"); !mode.empty()) {
    if (mode == "seed") {
      params = SeedFramePlanParams(params);
    } else if (mode != "extent") {
      return Fail(kExitUsage, "sampling must be extent or seed, not '" + mode + "'");
    }
  }
  params.position_sigma = args.GetDouble("position-sigma", params.position_sigma);
  params.position_sigma_rel = args.GetDouble("position-sigma-rel", params.position_sigma_rel);
  params.max_stop_short = args.GetDouble("max-stop-short", params.max_stop_short);
  const double scale_flag = args.GetDouble("scale", 1.0);
  if (!args.ok()) return Fail(kExitUsage, args.error());
  if (params.candidates <= 0) return Fail(kExitUsage, "--candidates must be positive");
  if (seed < 0) return Fail(kExitUsage, "--seed must be non-negative");
  params.seed = static_cast<uint64_t>(seed);
  if (args.Has("mu") && !(std::isfinite(params.quality.mu) && params.quality.mu > 0)) return Fail(kExitUsage, "--mu must be positive");
  if (params.quality.edges < 3) return Fail(kExitUsage, "--edges must be at least 3");
  if (params.threads < 1) return Fail(kExitUsage, "--threads must be at least 1");
  if (!(std::isfinite(params.position_sigma) && params.position_sigma >= 0)) return Fail(kExitUsage, "--position-sigma must be >= 0 (m)");
  if (!(std::isfinite(params.position_sigma_rel) && params.position_sigma_rel >= 0)) return Fail(kExitUsage, "--position-sigma-rel must be >= 0");
  if (!std::isfinite(params.max_stop_short)) return Fail(kExitUsage, "--max-stop-short must be finite (m; < 0 disables)");
  if (!(std::isfinite(scale_flag) && scale_flag > 0)) return Fail(kExitUsage, "--scale must be positive");
  if (args.Has("contact-model")) {
    auto model = ParseContactModel(args.Get("contact-model"));
    if (!model) return Fail(kExitUsage, model.error().message);
    params.quality.model = *model;
  }
  LoadOptions load;
  load.scale = scale_flag;
  if (args.Has("units")) {
    auto s = UnitScale(args.Get("units"));
    if (!s) return Fail(kExitUsage, s.error().message);
    load.scale *= *s;
  }

  PlanLoopParams loop;
  if (const std::string name = setting("strategy", "strategy"); !name.empty()) {
    auto strategy = ParseLoopStrategy(name);
    if (!strategy) return Fail(kExitUsage, strategy.error().message);
    loop.strategy = *strategy;
  }
  if (const std::string name = setting("order", "order"); !name.empty()) {
    auto order = ParseComponentOrder(name);
    if (!order) return Fail(kExitUsage, order.error().message);
    loop.order = *order;
  }
  loop.acd.lambda_rel = args.GetDouble("lambda-rel", loop.acd.lambda_rel);
  loop.acd.max_parts = static_cast<int>(args.GetInt("max-parts", loop.acd.max_parts));
  if (!args.ok()) return Fail(kExitUsage, args.error());
  if (!(loop.acd.lambda_rel >= 0) || loop.acd.max_parts < 1)
    return Fail(kExitUsage, "--lambda-rel must be >= 0 and --max-parts >= 1");
  if (args.Has("compare-orders")) {
    const long seeds = args.GetInt("seeds", 1);
    if (!args.ok() || seeds < 1) return Fail(kExitUsage, "--seeds must be a positive integer");
    return CompareOrders(input, args.Has("gripper") ? args.Get("gripper") : "", load, params, loop, static_cast<int>(seeds),
                         out_dir);
  }

  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) return Fail(kExitInputError, "file_not_found: " + input + " does not exist");
  Scene scene;
  std::string scene_path;
  if (IsSceneFile(input)) {
    auto s = LoadScene(input);
    if (!s) return Fail(ExitFor(s.error()) == kExitUsage ? kExitInputError : ExitFor(s.error()), s.error().ToString());
    scene = std::move(s).value();
    scene_path = input;
  } else {
    scene = SceneFromMesh(input);
  }
  if (args.Has("gripper")) scene.gripper = args.Get("gripper");
  const std::string gripper_arg = scene.gripper;

  auto problem = MakePlanningProblem(scene, load);
  if (!problem) return Fail(ExitFor(problem.error()) == kExitUsage ? kExitInputError : ExitFor(problem.error()),
                            problem.error().ToString());
  for (const auto& w : problem->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());

  PlanResult result;
  nlohmann::json loop_json;
  if (decompose) {
    auto looped = PlanWithDecomposition(*problem, params, loop);
    if (!looped) return Fail(ExitFor(looped.error()), looped.error().ToString());
    // One PlanResult for the file: every step's candidates ranked together, counts summed.
    result.candidates = looped->ranked;
    result.seconds = looped->seconds;
    result.params = looped->results.empty() ? nlohmann::json::object() : looped->results.front().params;
    for (const auto& step : looped->results) {
      result.counts.generated += step.counts.generated;
      result.counts.contacts_failed += step.counts.contacts_failed;
      result.counts.collision_failed += step.counts.collision_failed;
      result.counts.reachability_failed += step.counts.reachability_failed;
      result.counts.reachability_skipped += step.counts.reachability_skipped;
      result.counts.force_closure_failed += step.counts.force_closure_failed;
      result.counts.feasible += step.counts.feasible;
      result.gripper_too_small = result.gripper_too_small || step.gripper_too_small;
    }
    if (!looped->results.empty()) result.gripper_too_small = looped->results.front().gripper_too_small && !looped->found_feasible;
    loop_json = PlanLoopToJson(*looped, loop);
  } else {
    result = PlanGrasps(*problem, PlanTarget{&problem->object_O, problem->object_mass, -1}, params);
  }

  if (auto st = MakeDirectories(out_dir); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  const std::string out_path = (std::filesystem::path(out_dir) / "grasps.json").string();
  const GraspFile file = MakeGraspFile(*problem, result, gripper_arg, scene_path);
  if (loop_json.is_null()) {
    if (auto st = WriteGraspFile(file, out_path); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  } else {
    nlohmann::json doc = GraspFileToJson(file);
    doc["decomposition_loop"] = loop_json;
    if (auto st = WriteFileAtomic(out_path, doc.dump(1) + "\n"); !st.ok()) return Fail(kExitIoError, st.error().ToString());
    std::printf("plan: decomposition loop: %zu planning step(s), %s\n", loop_json.value("steps", nlohmann::json::array()).size(),
                loop_json.value("found_feasible", false) ? "feasible grasp found" : "no feasible grasp");
  }

  const FilterCounts& c = result.counts;
  std::string reach = result.counts.reachability_skipped > 0 && result.counts.reachability_failed == 0
                          ? "reachability skipped (no arm)"
                          : "reachability failed " + std::to_string(c.reachability_failed);
  double best = 0;
  for (const auto& g : result.candidates) {
    if (g.rank == 0) best = g.score;
  }
  std::printf("plan: %s with %s: %d candidates, contacts failed %d, collision failed %d, %s, force closure failed %d, "
              "feasible %d; best %s %.6g; %.3f s -> %s\n",
              problem->object_name.c_str(), problem->gripper->profile.name.c_str(), c.generated, c.contacts_failed,
              c.collision_failed, reach.c_str(), c.force_closure_failed, c.feasible, params.ranking_metric.c_str(), best,
              result.seconds, out_path.c_str());
  if (result.gripper_too_small) {
    return Fail(kExitFailure, "gripper_too_small: " + problem->gripper->profile.name +
                                  " cannot close on " + problem->object_name +
                                  ": it is wider than the full opening along every principal axis and no grasp is feasible (" +
                                  std::to_string(problem->gripper->profile.max_opening * 1000.0) + " mm); grasps.json records the failures");
  }
  if (c.feasible == 0) std::printf("plan: no feasible grasp on the whole object (see filters in grasps.json)\n");
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("plan", "plan grasps on a mesh or scene and write grasps.json", RunPlan);

}  // namespace graspcheck::cli
