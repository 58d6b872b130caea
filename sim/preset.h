// Protocol presets: the success rules of the field's grasp datasets as data (assets/protocols/
// NAME.json, format in docs/protocols.md), run on Bullet over the disturbance kinds of
// sim/protocol_registry.h. Presets run on Bullet, not on the engines they come from.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/gripper.h"
#include "sim/protocol_registry.h"
#include "sim/simulate.h"

namespace graspcheck {

struct Preset {
  std::string name;                    // [a-z0-9_]+, the key of the trial record's "presets" object
  std::string description;
  std::string engine;                  // the engine the original ran on (documentation only)
  nlohmann::json sources;              // [{"field", "value", "source"}]: where each number comes from
  // World and material overrides; < 0: the run's own (the suite's or validate's parameters).
  double time_step = -1;               // s
  double friction = -1;                // Coulomb mu, pad-object
  double mass = -1;                    // kg, fixed mass (inertia scaled alike)
  double density = -1;                 // kg/m^3 (exclusive with mass)
  std::vector<Disturbance> disturbances;
  SuccessRule success;
  // True when the preset only reads today's protocols from the record (kind "standard").
  bool Standard() const;
};

// Strict reader: every field known, every value of its type and range. `origin` (a file name)
// prefixes messages. Errors: kInvalidPreset naming the field.
Expected<Preset> PresetFromJson(const nlohmann::json& j, const std::string& origin);
Expected<Preset> LoadPresetFile(const std::string& path);
nlohmann::json ToJson(const Preset& p);

// A "standard" preset's verdict: `p.protocols` as the trial's record gives them, held when every one
// held ({"verdict", "held", "fall_time", "max_translation", ...}; excluded when one was not run, was
// unstable or an invalid start, or the trial had an error).
nlohmann::json StandardPresetVerdict(const StandardProtocol& p, const TrialRecord& rec);

// The world a preset's close and branches run in: `base` with the preset's overrides.
SimParams PresetSimParams(const Preset& p, const SimParams& base);

// Runs presets on grasps of one (gripper, object). Presets whose close phase is the same (same
// world, material and close parameters) close once and branch from that settled state.
// Thread-safe: each call takes a context of its close group from a pool (or builds one).
class PresetRunner {
 public:
  static Expected<std::shared_ptr<PresetRunner>> Make(std::shared_ptr<const GripperModel> gripper, SimObject object,
                                                      const SimParams& base, std::vector<Preset> presets);
  ~PresetRunner();
  // {"NAME": {"verdict", "held", "close", "branches", graded quantities...}, ...} for every
  // preset; `standard` is the trial's own record (for kind "standard" presets).
  nlohmann::json Run(const GraspCandidate& grasp, const TrialRecord& standard) const;
  const std::vector<Preset>& presets() const { return presets_; }

 private:
  struct Group;
  PresetRunner() = default;
  std::shared_ptr<const GripperModel> gripper_;
  SimObject object_;
  std::vector<Preset> presets_;
  std::vector<int> group_of_;                 // [presets] close group, -1 for standard presets
  std::vector<std::unique_ptr<Group>> groups_;
};

}  // namespace graspcheck
