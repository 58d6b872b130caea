// Trial records: what one simulated grasp did under each protocol. Plain data; written as
// one JSON line per trial (trials.jsonl) by validation, schema in docs/trials.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sim/sim_state.h"

namespace graspcheck {

enum class Outcome {
  kHeld,          // object stayed within the slip thresholds relative to the palm
  kSlipped,       // moved beyond thresholds (default 1 cm, 10 deg) but kept contact
  kDropped,       // the object left the hand: no gripper contact for drop_time and moved away
  kMissed,        // close: the gripper never touched the object (a failed grasp)
  kInvalidStart,  // the exact meshes of object and open hand overlap at the start beyond tolerance
  kUnstable,      // NaN, energy blow-up or explosive velocity: neither success nor failure
  kNotRun,        // protocol skipped (e.g. close failed)
};
// "held", "slipped", "dropped", "missed", "invalid-start", "unstable", "not-run"
const char* OutcomeName(Outcome o);
Outcome ParseOutcome(const std::string& name);  // unknown names: not-run

struct ProtocolResult {
  std::string protocol;              // "close", "gravity6", "shake", "wrench", "lift"
  Outcome outcome = Outcome::kNotRun;
  double max_translation = 0;        // m, object relative to palm, from the settled grasp
  double max_rotation = 0;           // rad
  double time_to_slip = -1;          // s since the protocol started; -1 if it never slipped
  double sim_time = 0;               // simulated seconds spent
  int steps = 0;
  std::vector<int> contact_count;    // finger-object contact points, sampled every sample_period
  double sample_period = 0;          // s
  // wrench protocol only: breaking magnitude per direction (N for the force part, scaled like
  // the epsilon metric), -1 where it never broke up to the cap.
  std::vector<double> breaking_wrench;
  std::vector<std::string> sub_outcomes;  // per phase (e.g. the 6 gravity directions)
  nlohmann::json params;             // every parameter this protocol used
  std::string detail;                // human-readable note (why unstable, etc.)
  // close only (written for close): how far the object moved relative to the palm while the
  // fingers closed, from its planned pose at the grasp pose to the settled grasp (-1: close
  // ended before settling), and the start overlap that only the approximate collision shapes had
  // (exact meshes clear) and that the trial resolved: deepest (m, 0 if none) and pair count.
  double closing_translation = -1;   // m
  double closing_rotation = -1;      // rad
  double start_overlap = 0;          // m
  int start_overlap_pairs = 0;       // (object piece, hand link) pairs exempted until they separate
};

struct TrialRecord {
  std::string object;                // object name
  std::string gripper;               // gripper name
  int grasp_id = 0;
  int component = -1;
  // The planner's prediction, written by validation (RecordPrediction), never by the simulator.
  bool predicted_force_closure = false;
  // The planned palm pose G in the object frame O: [x, y, z (m), qw, qx, qy, qz], the first
  // nonzero of qw..qz positive (the plan's X_OG; for an imported grasp the dataset's pose in the
  // palm frame). Absent in records written before it was recorded.
  std::optional<std::array<double, 7>> X_OG;
  double epsilon = 0;                // analytic, the plan's
  nlohmann::json metrics;            // {"name": value}: the plan's metrics
  std::vector<ProtocolResult> protocols;
  double empirical_epsilon = -1;     // min breaking wrench / grip force; -1 if wrench not run
  bool held_all = false;             // held in every protocol that ran (and none unstable)
  nlohmann::json sim_params;         // world parameters (time step, iterations, friction, ...)
  // Object and gripper poses at the end of close and of each protocol (for snapshots).
  std::vector<SimState> states;
  std::vector<std::string> snapshots;  // PNG paths relative to the results folder
  std::string snapshot_error;        // non-empty when a snapshot failed (trial still recorded)
  std::string error;                 // non-empty when the trial could not run at all
  // Protocol presets (sim/preset.h): {name: {verdict, held, graded quantities}}; written only
  // when presets ran (an empty object is not written).
  nlohmann::json presets = nlohmann::json::object();
  // Soft labels (validation/perturb.h): the grasp's perturbed samples and P(held) per label,
  // {"samples", "sigmas", "p_held": {label: {held, n, p, lo, hi}}, ...}; written only with --perturb.
  nlohmann::json perturb = nlohmann::json::object();
  // Imported grasps (validation/dataset_grasps.h): the dataset's own label next to the verdicts,
  // {"format", "label_name", "label", ...}; written only when the grasp came from a dataset file.
  nlohmann::json dataset = nlohmann::json::object();
  // Why `metrics` are null: an imported grasp where closing the gripper found no contact.
  std::string metrics_reason;
  double wall_time = 0;              // s
};

nlohmann::json ToJson(const ProtocolResult& r);
nlohmann::json ToJson(const TrialRecord& r);
nlohmann::json ToJson(const SimState& s);
SimState SimStateFromJson(const nlohmann::json& j);
ProtocolResult ProtocolResultFromJson(const nlohmann::json& j);
TrialRecord TrialRecordFromJson(const nlohmann::json& j);

}  // namespace graspcheck
