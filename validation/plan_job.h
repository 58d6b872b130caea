// `graspcheck plan` as library calls: the scene's "planning" block, one plan of a mesh or scene
// into grasps.json, and the component-ordering comparison (--compare-orders).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp_io.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"

namespace graspcheck {

// The planner settings a scene file may carry for its experiment: "planning": {"sampling":
// "extent"|"seed", "decompose": bool, "strategy", "order"}. Empty strings / nullopt: not given.
struct PlanningBlock {
  std::string sampling;
  std::optional<bool> decompose;
  std::string strategy;
  std::string order;
};

// Reads the block of a scene file ({} for a mesh or a scene without one).
// Errors: kInvalidScene (the block or a field has the wrong type).
Expected<PlanningBlock> ReadPlanningBlock(const std::string& input_path);

// What the command line says, before the scene's block fills what it leaves out.
struct PlanRequest {
  std::string input;                 // mesh or scene file
  std::string gripper;               // "" = the scene's, else parallel_jaw
  double scale = 1.0;                // loader scale to metres (units x scale)
  std::string units = "m";           // as given; recorded in grasps.json
  PlanParams params;
  // Sampling flags given on the command line; they win over --sampling seed's values.
  std::optional<double> position_sigma, position_sigma_rel, max_stop_short;
  PlanLoopParams loop;
  std::string sampling, strategy, order;  // "" = the scene's (else extent / the loop's defaults)
  bool decompose = false;            // or the scene's "decompose": true
  std::string out_dir;
};

// Applies `block` under the request's own choices: flags win.
// Errors: kInvalidArgument (an unknown sampling, strategy or order name).
Status ApplyPlanningBlock(const PlanningBlock& block, PlanRequest* request);

struct PlanOutcome {
  GraspFile file;                    // as written
  std::string out_path;              // DIR/grasps.json
  std::string gripper_name;          // the profile's name
  double max_opening = 0;            // m, of the gripper (for the too-small message)
  bool gripper_too_small = false;    // wider than the full opening and nothing feasible
  nlohmann::json loop;               // the decomposition loop summary (null without --decompose)
  std::vector<std::string> warnings; // loader repairs and unit warnings
};

// Plans `request.input` (after ApplyPlanningBlock) and writes out_dir/grasps.json.
// Errors: kFileNotFound, loader and planner errors, kIoError.
Expected<PlanOutcome> RunPlan(const PlanRequest& request);

// --compare-orders: the first-feasible loop once per component ordering (volume, com, tree) on
// every input x gripper x seed ("bundled": every bundled object with both bundled grippers).
struct CompareOrdersRow {
  std::string object, gripper, order;
  uint64_t seed = 0;
  int whole_feasible = 0;            // feasible grasps on the whole object
  int components_planned = 0;        // up to and including the first feasible one (all when none)
  bool found_feasible = false;
  double seconds = 0;
  double best_score = 0;
  int feasible = 0;                  // over every step
  int decomposition_iterations = 0;
};
struct CompareOrdersTotal {
  std::string order;
  int cases = 0, found = 0, components = 0, feasible = 0, wins = 0;  // over decomposed cases only
  double seconds = 0, mean_best_score = 0;
};
struct CompareOrdersReport {
  std::vector<CompareOrdersRow> rows;
  std::vector<CompareOrdersTotal> totals;   // one per ordering
  std::vector<std::string> failures;        // "object with gripper: error", one per failed case
  nlohmann::json ToJson(const PlanParams& params, int seeds) const;
};
// Errors: kFileNotFound / kInvalidScene / kUnreadableFormat for the input; per-case failures
// are listed in the report instead.
Expected<CompareOrdersReport> CompareOrders(const PlanRequest& request, int seeds);

}  // namespace graspcheck
