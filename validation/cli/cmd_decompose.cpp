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

namespace graspcheck::cli {
namespace {

constexpr const char* kUsage =
    "usage: graspcheck decompose MESH [--lambda L] [--lambda-rel R] [--max-parts K] --out DIR\n"
    "                            [--concavity midpoint|shortest-path] [--measure hull-depth|bridge-distance|shortest-path]\n"
    "                            [--criterion smallest-cut|balanced|lookahead]\n"
    "                            [--family notch|axes] [--lookahead N]\n"
    "                            [--planes N] [--min-part-share F] [--units mm|cm|m | --scale S] [--score]\n"
    "       graspcheck decompose --evaluate MESH PARTS.obj... [--units ...] [--samples N] [--grid N] [--json]\n"
    "Approximate convex decomposition (Lien & Amato, as in the seed paper): cuts the notch of highest\n"
    "concavity by the plane of smallest cut surface until every component's concavity <= lambda (m;\n"
    "--lambda-rel is a fraction of the bbox diagonal; the larger applies; default lambda-rel 0.01).\n"
    "Writes DIR/decomposition.json, DIR/component_NNN.obj and DIR/component_NNN_hull.obj.\n"
    "Thin-walled shells (a glass): --family axes --criterion lookahead --lookahead 16 cuts them into staves.\n"
    "--evaluate scores convex parts against MESH: parts, Hausdorff H (mm, % of diagonal), IoU, time.\n";

Expected<LoadedMesh> Load(const std::string& path, Args& args) {
  LoadOptions options;
  if (args.Has("units")) {
    auto s = UnitScale(args.Get("units"));
    if (!s) return s.error();
    options.scale = *s;
  }
  options.scale *= args.GetDouble("scale", 1.0);
  return LoadMesh(path, options);
}

int ExitFor(const Error& e) { return e.code == ErrorCode::kIoError ? kExitIoError : kExitInputError; }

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

int RunEvaluate(Args& args) {
  const auto& pos = args.positional();
  if (pos.size() < 2) return Fail(kExitUsage, "decompose --evaluate needs MESH and at least one PARTS.obj");
  auto object = Load(pos[0], args);
  if (!object) return Fail(ExitFor(object.error()), pos[0] + ": " + object.error().ToString());
  std::vector<TriangleMesh> hulls;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 1; i < pos.size(); ++i) {
    LoadOptions options;  // parts are in the object's units: same scale
    auto part = Load(pos[i], args);
    if (!part) return Fail(ExitFor(part.error()), pos[i] + ": " + part.error().ToString());
    // A file may hold several hulls (one OBJ with many objects): split into connected pieces.
    for (auto& c : ConnectedComponents(part->mesh)) hulls.push_back(std::move(c));
  }
  EvaluateParams ep;
  ep.surface_samples = static_cast<int>(args.GetInt("samples", ep.surface_samples));
  ep.grid_resolution = static_cast<int>(args.GetInt("grid", ep.grid_resolution));
  if (!args.ok()) return Fail(kExitUsage, args.error());
  auto score = EvaluateDecomposition(object->mesh, hulls, ep);
  if (!score) return Fail(kExitInputError, score.error().ToString());
  (void)t0;
  if (args.Has("json")) {
    std::printf("%s\n", ScoreJson(*score).dump(2).c_str());
  } else {
    PrintScore(pos[0], *score);
  }
  return kExitOk;
}

int RunDecompose(const std::vector<std::string>& argv) {
  Args args(argv, {"help", "evaluate", "json", "score"});
  if (args.Has("help")) { std::printf("%s", kUsage); return kExitOk; }
  if (!args.ok()) return Fail(kExitUsage, args.error());
  if (auto u = args.Unknown({"help", "evaluate", "json", "score", "lambda", "lambda-rel", "max-parts", "out", "measure",
                             "criterion", "concavity", "family", "lookahead", "planes", "min-part-share", "units", "scale", "samples", "grid"});
      !u.empty()) {
    return Fail(kExitUsage, u);
  }
  if (args.Has("evaluate")) return RunEvaluate(args);
  if (args.positional().size() != 1) return Fail(kExitUsage, std::string("decompose needs exactly one MESH\n") + kUsage);
  if (!args.Has("out")) return Fail(kExitUsage, "decompose needs --out DIR");
  AcdParams params;
  params.lambda = args.GetDouble("lambda", 0.0);
  params.lambda_rel = args.GetDouble("lambda-rel", args.Has("lambda") ? 0.0 : 0.01);
  params.max_parts = static_cast<int>(args.GetInt("max-parts", params.max_parts));
  params.planes_per_notch = static_cast<int>(args.GetInt("planes", params.planes_per_notch));
  params.min_part_share = args.GetDouble("min-part-share", params.min_part_share);
  if (!args.ok()) return Fail(kExitUsage, args.error());
  // --concavity midpoint|shortest-path (the names) or --measure (all of them).
  std::string measure = args.Get("measure", ConcavityMeasureName(params.measure));
  if (args.Has("concavity")) {
    const std::string c = args.Get("concavity");
    if (c == "midpoint") measure = "bridge-distance";
    else if (c == "shortest-path") measure = "shortest-path";
    else return Fail(kExitUsage, "--concavity must be midpoint or shortest-path");
  }
  if (measure == "hull-depth") params.measure = ConcavityMeasure::kHullDepth;
  else if (measure == "bridge-distance") params.measure = ConcavityMeasure::kBridgeDistance;
  else if (measure == "shortest-path") params.measure = ConcavityMeasure::kShortestPath;
  else return Fail(kExitUsage, "--measure must be hull-depth, bridge-distance or shortest-path");
  const std::string criterion = args.Get("criterion", CutCriterionName(params.criterion));
  if (criterion == "smallest-cut") params.criterion = CutCriterion::kSmallestCut;
  else if (criterion == "balanced") params.criterion = CutCriterion::kBalanced;
  else if (criterion == "lookahead") params.criterion = CutCriterion::kLookahead;
  else return Fail(kExitUsage, "--criterion must be smallest-cut, balanced or lookahead");
  const std::string family = args.Get("family", CutFamilyName(params.family));
  if (family == "notch") params.family = CutFamily::kNotch;
  else if (family == "axes") params.family = CutFamily::kAxes;
  else return Fail(kExitUsage, "--family must be notch or axes");
  params.lookahead_candidates = static_cast<int>(args.GetInt("lookahead", params.lookahead_candidates));
  if (!args.ok()) return Fail(kExitUsage, args.error());
  if (params.lookahead_candidates < 1) return Fail(kExitUsage, "--lookahead must be >= 1");

  const std::string path = args.positional()[0];
  auto loaded = Load(path, args);
  if (!loaded) return Fail(ExitFor(loaded.error()), path + ": " + loaded.error().ToString());
  for (const auto& w : loaded->report.warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  auto d = DecomposeConvex(loaded->mesh, params);
  if (!d) return Fail(ExitFor(d.error()), path + ": " + d.error().ToString());
  const std::string out = args.Get("out");
  if (auto st = WriteDecomposition(*d, out, path, HashMesh(loaded->mesh)); !st) return Fail(kExitIoError, st.error().ToString());
  double worst = 0;
  for (int l : d->leaves) worst = std::max(worst, d->nodes[l].concavity);
  std::printf("decompose: %s -> %zu components in %d iterations, %.4f s (lambda %.3g mm, max concavity %.3g mm%s); wrote %s\n",
              path.c_str(), d->leaves.size(), static_cast<int>(d->iterations.size()), d->seconds, d->lambda_used * 1e3,
              worst * 1e3, d->converged ? "" : ", NOT converged (max-parts or no valid cut)", out.c_str());
  for (const auto& w : d->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  if (args.Has("score")) {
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
