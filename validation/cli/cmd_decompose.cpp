// graspcheck decompose MESH [--lambda L] [--lambda-rel R] [--max-parts K] --out DIR
// graspcheck decompose --evaluate MESH PARTS.obj...
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "planner/acd.h"
#include "planner/acd_evaluate.h"
#include "planner/decomposition_io.h"
#include "planner/file_io.h"
#include "planner/mesh_io.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kAbout =
    "graspcheck decompose MESH -o DIR, or graspcheck decompose --evaluate MESH PARTS.obj...\n"
    "Approximate convex decomposition (Lien & Amato, as in the seed paper). With no concavity flag it\n"
    "decomposes within the fidelity budget the simulator uses: every hull within max(1 mm, 0.5 % of the\n"
    "diagonal) of the surface and the hulls' volume within 1.10 x the mesh's; it picks its cut family\n"
    "itself. With --lambda / --lambda-rel (fraction of the bbox diagonal) or any other cut flag it cuts the\n"
    "notch of highest concavity until every component's concavity <= lambda (lambda-rel 0.01 by default).\n"
    "Writes DIR/decomposition.json, DIR/component_NNN.obj and DIR/component_NNN_hull.obj.\n"
    "--evaluate scores convex parts against MESH: parts, Hausdorff H (mm, % of diagonal), IoU, time.\n"
    "Parts from another tool (one OBJ object or group per hull) take MESH's --units/--scale; parts written\n"
    "by decompose are already in metres and are not scaled again.";

// What the command line gives; the ACD and evaluation parameters are filled in place.
struct DecomposeArgs {
  std::vector<std::string> inputs;  // MESH, then (with --evaluate) PARTS.obj...
  std::string out, measure, concavity, criterion, family, units;
  double scale = 1.0;
  bool evaluate = false, json = false, score = false;
  AcdParams acd;
  EvaluateParams eval;
};

Expected<LoadedMesh> Load(const std::string& path, const DecomposeArgs& a) {
  LoadOptions options;
  if (!a.units.empty()) options.scale = *UnitScale(a.units);
  options.scale *= a.scale;
  return LoadMesh(path, options);
}


void PrintScore(const std::string& label, const DecompositionScore& s) {
  std::printf("%s: parts %d, H %.3f mm (%.3f %% of diagonal; protrude %.3f mm, missed %.3f mm), IoU %.4f "
              "(excess %.4f, missing %.4f), evaluated in %.2f s [samples spacing %.2f mm, grid %.2f mm]\n",
              label.c_str(), s.parts, s.hausdorff * 1e3, s.hausdorff_pct, s.protrude * 1e3, s.missed * 1e3, s.iou,
              s.excess_fraction, s.missing_fraction, s.seconds, s.sample_spacing * 1e3, s.grid_cell * 1e3);
}

nlohmann::json ScoreJson(const DecompositionScore& s) {
  return {{"parts", s.parts}, {"hausdorff_mm", s.hausdorff * 1e3}, {"hausdorff_pct", s.hausdorff_pct},
          {"protrude_mm", s.protrude * 1e3}, {"missed_mm", s.missed * 1e3}, {"iou", s.iou},
          {"excess_fraction", s.excess_fraction}, {"missing_fraction", s.missing_fraction},
          {"object_volume", s.object_volume}, {"union_volume", s.union_volume}, {"grid_cell", s.grid_cell},
          {"sample_spacing", s.sample_spacing}, {"seconds", s.seconds}};
}

int RunEvaluate(const DecomposeArgs& args) {
  const auto& pos = args.inputs;
  if (pos.size() < 2) return Fail(kExitUsage, "decompose --evaluate needs MESH and at least one PARTS.obj");
  auto object = Load(pos[0], args);
  if (!object) return Fail(ExitCodeFor(object.error().code), pos[0] + ": " + object.error().ToString());
  std::vector<TriangleMesh> hulls;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 1; i < pos.size(); ++i) {
    // Parts written by `decompose` are in metres with any --scale applied already; other tools'
    // parts are in the object file's units and get the object's scale.
    double scale = 1.0;
    if (!IsDecompositionPart(pos[i])) scale = (args.units.empty() ? 1.0 : *UnitScale(args.units)) * args.scale;
    auto part = ReadHullsObj(pos[i], scale);  // one OBJ object or group per hull
    if (!part) return Fail(ExitCodeFor(part.error().code), pos[i] + ": " + part.error().ToString());
    for (auto& c : *part) hulls.push_back(std::move(c));
  }
  auto score = EvaluateDecomposition(object->mesh, hulls, args.eval);
  if (!score) return Fail(score.error());
  (void)t0;
  if (args.json) {
    std::printf("%s\n", ScoreJson(*score).dump(2).c_str());
  } else {
    PrintScore(pos[0], *score);
  }
  return kExitOk;
}

int RunDecompose(const std::vector<std::string>& argv) {
  DecomposeArgs a;
  AcdParams& params = a.acd;
  params.lambda_rel = settings::kLambdaRel.default_value;
  Parser p("decompose", kAbout);
  p.Positionals("MESH", &a.inputs, "the mesh (with --evaluate: the mesh, then its convex parts)", 1);
  p.Text("-o,--out", &a.out, "output folder (required unless --evaluate)", "DIR");
  p.Flag("--evaluate", &a.evaluate, "score convex parts against MESH");
  p.Flag("--json", &a.json, "--evaluate: print JSON");
  p.Flag("--score", &a.score, "also evaluate the decomposition written");
  p.Real("--lambda", settings::kLambda, &params.lambda);
  p.Real("--lambda-rel", settings::kLambdaRel, &params.lambda_rel);
  p.Int("--max-parts", settings::kMaxParts, &params.max_parts,
        "components at most [1..4096; default " + std::to_string(params.max_parts) + "]");
  p.Int("--planes", {"planes", params.planes_per_notch, 1, 1000, "", "candidate cut planes per notch"},
        &params.planes_per_notch);
  p.Real("--min-part-share", {"min_part_share", params.min_part_share, 0.0, false, 0.5, "",
                              "smallest share of the volume a cut may leave"},
         &params.min_part_share);
  p.Text("--measure", &a.measure, "concavity measure", "hull-depth|bridge-distance|shortest-path");
  p.Text("--concavity", &a.concavity, "concavity measure (the issue's names)", "midpoint|shortest-path");
  p.Text("--criterion", &a.criterion, "cut criterion", "smallest-cut|balanced|lookahead");
  p.Text("--family", &a.family, "cut plane family", "notch|axes");
  p.Int("--lookahead", {"lookahead", params.lookahead_candidates, 1, 1000, "", "lookahead candidates"},
        &params.lookahead_candidates);
  p.Choice("--units", settings::kUnits, &a.units);
  p.Real("--scale", settings::kScale, &a.scale);
  p.Int("--samples", {"samples", a.eval.surface_samples, 1, 10000000, "", "--evaluate: surface samples"},
        &a.eval.surface_samples);
  p.Int("--grid", {"grid", a.eval.grid_resolution, 4, 1024, "", "--evaluate: voxel grid resolution"},
        &a.eval.grid_resolution);
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (a.evaluate) return RunEvaluate(a);
  if (a.inputs.size() != 1)
    return Fail(kExitUsage, "too_many_arguments: decompose needs exactly one MESH (or --evaluate MESH PARTS...)");
  if (a.out.empty()) return Fail(kExitUsage, "missing_argument: decompose needs --out DIR");
  if (p.Given("--lambda") && !p.Given("--lambda-rel")) params.lambda_rel = 0.0;
  // No concavity setting given: the fidelity budget decides the parts (the simulator's shape).
  bool budget = true;
  for (const char* flag : {"--lambda", "--lambda-rel", "--max-parts", "--measure", "--criterion", "--concavity", "--family",
                           "--lookahead", "--planes", "--min-part-share"})
    if (p.Given(flag)) budget = false;
  // --concavity midpoint|shortest-path (the names) or --measure (all of them).
  std::string measure = a.measure.empty() ? ConcavityMeasureName(params.measure) : a.measure;
  if (!a.concavity.empty()) {
    if (a.concavity == "midpoint") measure = "bridge-distance";
    else if (a.concavity == "shortest-path") measure = "shortest-path";
    else return Fail(kExitUsage, "bad_value: --concavity must be midpoint or shortest-path");
  }
  if (measure == "hull-depth") params.measure = ConcavityMeasure::kHullDepth;
  else if (measure == "bridge-distance") params.measure = ConcavityMeasure::kBridgeDistance;
  else if (measure == "shortest-path") params.measure = ConcavityMeasure::kShortestPath;
  else return Fail(kExitUsage, "bad_value: --measure must be hull-depth, bridge-distance or shortest-path");
  const std::string criterion = a.criterion.empty() ? CutCriterionName(params.criterion) : a.criterion;
  if (criterion == "smallest-cut") params.criterion = CutCriterion::kSmallestCut;
  else if (criterion == "balanced") params.criterion = CutCriterion::kBalanced;
  else if (criterion == "lookahead") params.criterion = CutCriterion::kLookahead;
  else return Fail(kExitUsage, "bad_value: --criterion must be smallest-cut, balanced or lookahead");
  const std::string family = a.family.empty() ? CutFamilyName(params.family) : a.family;
  if (family == "notch") params.family = CutFamily::kNotch;
  else if (family == "axes") params.family = CutFamily::kAxes;
  else return Fail(kExitUsage, "bad_value: --family must be notch or axes");

  const DecomposeArgs& args = a;
  const std::string path = a.inputs[0];
  auto loaded = Load(path, args);
  if (!loaded) return Fail(ExitCodeFor(loaded.error().code), path + ": " + loaded.error().ToString());
  for (const auto& w : loaded->report.warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  auto d = budget ? DecomposeWithinBudget(loaded->mesh) : DecomposeConvex(loaded->mesh, params);
  if (!d) return Fail(ExitCodeFor(d.error().code), path + ": " + d.error().ToString());
  const std::string& out = a.out;
  if (auto st = WriteDecomposition(*d, out, path, HashMesh(loaded->mesh)); !st) return Fail(kExitIoError, st.error().ToString());
  double worst = 0;
  for (int l : d->leaves) worst = std::max(worst, d->nodes[l].concavity);
  std::printf("decompose: %s -> %zu components in %d iterations, %.4f s (lambda %.3g mm, max concavity %.3g mm%s); wrote %s\n",
              path.c_str(), d->leaves.size(), static_cast<int>(d->iterations.size()), d->seconds, d->lambda_used * 1e3,
              worst * 1e3, d->converged ? "" : ", NOT converged (max-parts or no valid cut)", out.c_str());
  if (budget) {
    std::printf("budget: %s cuts; hull excursion %.3g mm (budget %.3g mm), hulls' volume %.3f x the mesh (budget %.2f): %s\n",
                d->strategy.c_str(), d->max_excursion * 1e3, d->budget_hausdorff * 1e3, d->hull_volume_sum / d->object_volume,
                FidelityBudget{}.volume_ratio, d->budget_met ? "met" : "NOT met");
  }
  for (const auto& w : d->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  if (a.score) {
    std::vector<TriangleMesh> hulls;
    for (int l : d->leaves) hulls.push_back(d->nodes[l].hull_O);
    auto score = EvaluateDecomposition(loaded->mesh, hulls, EvaluateParams{});
    if (score) PrintScore("score", *score);
  }
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("decompose", "approximate convex decomposition of a mesh, or score one (--evaluate)", RunDecompose);

}  // namespace graspcheck::cli
