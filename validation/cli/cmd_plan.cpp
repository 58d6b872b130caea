// graspcheck plan MESH|SCENE -o DIR: plans grasps and writes DIR/grasps.json
// (docs/grasps_format.md); --compare-orders compares the decomposition loop's orderings.
#include <cstdio>
#include <filesystem>

#include "planner/file_io.h"
#include "planner/mesh_io.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/plan_job.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kAbout =
    "Plans grasps (seed framework: inertial-frame sampling, closing contacts, collision, reachability,\n"
    "force closure, quality) on MESH or SCENE and writes DIR/grasps.json, which records the object\n"
    "(mesh, hash, scale, units) so that validate and render need no unit flags.\n"
    "G is a bundled gripper name or a profile path (default parallel_jaw; a scene's gripper is used\n"
    "when --gripper is not given). --mu defaults to the gripper's friction.\n"
    "--sampling seed: the seed paper's frames (Gaussian around the target's COM, sigma 3 % of its extent;\n"
    "the open hand must reach the frame within 5 mm); docs/paper_outcomes.md.\n"
    "--decompose runs the seed's loop: plan on the whole object, and when no grasp is feasible split it\n"
    "(approximate convex decomposition) and plan on the components; grasps.json then also holds\n"
    "\"decomposition_loop\". A scene may carry \"planning\": {sampling, decompose, strategy, order}; flags win.\n"
    "--compare-orders runs the first-feasible loop with every component ordering (volume, com, tree) on\n"
    "every input x gripper x seed (INPUT bundled: every bundled object with both bundled grippers) and\n"
    "writes DIR/compare_orders.json.\n"
    "Exit codes: 0 done, 1 gripper too small for the object, 2 usage, 3 bad input, 4 cannot write output.";

// A bad input file is exit 3, except where docs/errors.md gives the code its own exit: a value
// against the file's schema and a limit are exit 2, an unwritable output exit 4.
int ExitFor(const Error& e) {
  if (e.code == ErrorCode::kSchemaViolation || e.code == ErrorCode::kLimitExceeded || e.code == ErrorCode::kIoError)
    return ExitCodeFor(e.code);
  return kExitInputError;
}

int PrintCompareOrders(const PlanRequest& request, int seeds) {
  auto report = CompareOrders(request, seeds);
  if (!report) return Fail(ExitFor(report.error()), report.error().ToString());
  std::printf("%-10s %-13s %4s | %-6s %5s %6s %9s %9s %8s\n", "object", "gripper", "seed", "order", "whole", "comps",
              "time_s", "best_eps", "feasible");
  for (const auto& r : report->rows)
    std::printf("%-10s %-13s %4llu | %-6s %5d %6d %9.3f %9.4f %8d%s\n", r.object.c_str(), r.gripper.c_str(),
                static_cast<unsigned long long>(r.seed), r.order.c_str(), r.whole_feasible, r.components_planned,
                r.seconds, r.best_score, r.feasible, r.found_feasible ? "" : "  (none found)");
  for (const auto& f : report->failures) std::fprintf(stderr, "graspcheck: %s\n", f.c_str());
  std::printf("\nsummary over the cases where the whole object had no feasible grasp (the loop decomposed):\n");
  std::printf("%-6s %5s %5s %11s %9s %13s %8s %4s\n", "order", "cases", "found", "components", "time_s", "mean_best_eps",
              "feasible", "wins");
  for (const auto& t : report->totals)
    std::printf("%-6s %5d %5d %11d %9.3f %13.4f %8d %4d\n", t.order.c_str(), t.cases, t.found, t.components, t.seconds,
                t.mean_best_score, t.feasible, t.wins);
  if (auto st = MakeDirectories(request.out_dir); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  const std::string out_path = (std::filesystem::path(request.out_dir) / "compare_orders.json").string();
  if (auto st = WriteFileAtomic(out_path, report->ToJson(request.params, seeds).dump(1) + "\n"); !st.ok())
    return Fail(kExitIoError, st.error().ToString());
  std::printf("-> %s\n", out_path.c_str());
  return report->failures.empty() ? kExitOk : kExitInputError;
}

int RunPlanCommand(const std::vector<std::string>& argv) {
  PlanRequest r;
  std::string contact_model, units;
  bool compare_orders = false;
  int seeds = static_cast<int>(settings::kSeeds.default_value);
  double position_sigma = 0, position_sigma_rel = 0, max_stop_short = 0;
  Parser p("plan", kAbout);
  p.Positional("INPUT", &r.input, "mesh or scene file (bundled with --compare-orders)");
  p.Text("-o,--out", &r.out_dir, "output folder (required)", "DIR");
  p.Text("-g,--gripper", &r.gripper, "bundled gripper name or profile path", "G");
  p.Int("-n,--candidates", settings::kCandidates, &r.params.candidates);
  p.Int("-s,--seed", settings::kSeed, &r.params.seed);
  p.Real("--mu", settings::kMu, &r.params.quality.mu);
  p.Int("--edges", settings::kEdges, &r.params.quality.edges);
  p.Choice("--contact-model", settings::kContactModel, &contact_model);
  p.Choice("--units", settings::kUnits, &units);
  p.Real("--scale", settings::kScale, &r.scale);
  p.Int("-t,--threads", settings::kThreads, &r.params.threads);
  p.Flag("--decompose", &r.decompose, "plan on components when the whole object has no feasible grasp");
  p.Text("--strategy", &r.strategy, "decomposition loop: first-feasible or exhaustive", "first-feasible|exhaustive");
  p.Text("--order", &r.order, "component order: volume, com or tree", "volume|com|tree");
  p.Real("--lambda-rel", settings::kLambdaRel, &r.loop.acd.lambda_rel);
  p.Int("--max-parts", settings::kMaxParts, &r.loop.acd.max_parts);
  p.Text("--sampling", &r.sampling, "frame sampling: extent or seed", "extent|seed");
  p.Real("--position-sigma", settings::kPositionSigma, &position_sigma);
  p.Real("--position-sigma-rel", settings::kPositionSigmaRel, &position_sigma_rel);
  p.Real("--max-stop-short", settings::kMaxStopShort, &max_stop_short);
  p.Real("--duplicate-distance", settings::kDuplicateDistance, &r.params.duplicate_distance);
  p.Real("--duplicate-angle", settings::kDuplicateAngle, &r.params.duplicate_angle);
  p.Flag("--compare-orders", &compare_orders, "compare the loop's component orderings");
  p.Int("--seeds", settings::kSeeds, &seeds);
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (r.out_dir.empty()) return Fail(kExitUsage, "missing_argument: plan needs --out DIR");
  if (p.Given("--position-sigma")) r.position_sigma = position_sigma;
  if (p.Given("--position-sigma-rel")) r.position_sigma_rel = position_sigma_rel;
  if (p.Given("--max-stop-short")) r.max_stop_short = max_stop_short;
  if (!contact_model.empty()) r.params.quality.model = *ParseContactModel(contact_model);
  if (!units.empty()) {
    r.units = units;
    r.scale *= *UnitScale(units);
  }
  auto block = ReadPlanningBlock(r.input);
  if (!block) return Fail(block.error());
  if (auto st = ApplyPlanningBlock(*block, &r); !st) return Fail(kExitUsage, "bad_value: " + st.error().message);
  if (compare_orders) return PrintCompareOrders(r, seeds);

  auto out = RunPlan(r);
  if (!out) return Fail(ExitFor(out.error()), out.error().ToString());
  for (const auto& w : out->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  if (!out->loop.is_null())
    std::printf("plan: decomposition loop: %zu planning step(s), %s\n",
                out->loop.value("steps", nlohmann::json::array()).size(),
                out->loop.value("found_feasible", false) ? "feasible grasp found" : "no feasible grasp");
  const GraspFileInfo& info = out->file.info;
  const FilterCounts& c = info.counts;
  const std::string reach = c.reachability_skipped > 0 && c.reachability_failed == 0
                                ? "reachability skipped (no arm)"
                                : "reachability failed " + std::to_string(c.reachability_failed);
  double best = 0;
  for (const auto& g : out->file.candidates)
    if (g.rank == 0) best = g.score;
  std::printf("plan: %s with %s: %d candidates, contacts failed %d, collision failed %d, %s, force closure failed %d, "
              "duplicates removed %d, feasible %d; best %s %.6g; %.3f s -> %s\n",
              info.object.name.c_str(), out->gripper_name.c_str(), c.generated, c.contacts_failed, c.collision_failed,
              reach.c_str(), c.force_closure_failed, c.duplicates, c.feasible, MetricName(r.params.ranking_metric), best, info.seconds,
              out->out_path.c_str());
  if (out->gripper_too_small)
    return Fail(kExitFailure, "gripper_too_small: " + out->gripper_name + " cannot close on " + info.object.name +
                                  ": it is wider than the full opening along every principal axis and no grasp is "
                                  "feasible (" + std::to_string(out->max_opening * 1000.0) +
                                  " mm); grasps.json records the failures");
  if (c.feasible == 0) std::printf("plan: no feasible grasp on the whole object (see filters in grasps.json)\n");
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("plan", "plan grasps on a mesh or scene and write grasps.json", RunPlanCommand);

}  // namespace graspcheck::cli
