// Two registries, each listed once:
// - the trial's protocols (close, gravity6, shake, wrench, lift): name, documentation, parameters
//   and run function, in the table of sim/simulate.cpp beside the run functions
//   (docs/protocols.md, "Protocols");
// - the disturbance kinds that protocol presets (sim/preset.h) are made of: each kind is a typed
//   parameter struct, a strict JSON reader and a run function, listed once in the table of
//   sim/protocol_registry.cpp (docs/protocols.md, "Presets").
// Units: SI; directions are in the world frame W (= the object frame at the start of the trial).
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/json_util.h"
#include "sim/sim_params.h"
#include "sim/trial.h"

namespace graspcheck {

// ---- The trial's protocols ----------------------------------------------------------------
// RunTrial, CheckProtocols, AllProtocols, StandardProtocols, SimParams::ToJson, the suite's
// "protocols" and "sim" keys, the CLI's help and the presets' "standard" kind iterate over
// Protocols(). A new protocol is its parameter struct in SimParams, its run function and row in
// sim/simulate.cpp, and its test.

// A suite "sim" key that sets one of a protocol's parameters (docs/suite.md). ApplySimOverrides
// (sim/sim_params.h), the one reader of a suite's "sim" block, reads every protocol's keys with
// these rows.
struct ProtocolParameter {
  const char* key;   // the suite key: "gravity6_hold_time"
  const char* unit;  // "" when dimensionless or a name
  const char* doc;
  // Reads the key (when present) into params with its planner/settings.h row's type and range;
  // a bad value is f's schema error naming the file and JSON pointer.
  void (*read)(JsonFields& f, SimParams* params);
};

// What a run function gets (the settled grasp, the trial's record, where states go); defined in
// sim/simulate.cpp.
struct ProtocolRun;

struct ProtocolInfo {
  const char* name;  // the key in every record, list and flag value
  const char* doc;   // one line, as docs/protocols.md states it
  bool standard;     // one of StandardProtocols() (validate's default set, the "standard" preset's)
  nlohmann::json (*params)(const SimParams&);       // its parameters, as every record gives them
  std::vector<ProtocolParameter> suite_parameters;  // its suite "sim" keys
  // Runs it from the settled grasp. nullptr for close, which RunTrial always runs first.
  ProtocolResult (*run)(const ProtocolRun&);
};

// Every protocol, in the order trials run and record them; close first.
const std::vector<ProtocolInfo>& Protocols();
// nullptr for a name that is not a protocol.
const ProtocolInfo* FindProtocol(const std::string& name);

// ---- The presets' disturbance kinds -------------------------------------------------------

// Constant forces on the object's COM: factor x m x 9.81 N along direction_W (normalised).
struct ForceSegment {
  double duration = 0.5;                                   // s
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();    // in the protocol's frame, unit after loading
  double factor = 1.0;                                     // in units of the object's weight m g
};
struct ForceProtocol {
  std::vector<ForceSegment> segments;
  // true: the segments follow one another in one world and the rule is judged once at the end
  // (GraspDataGen's tugs); false: every segment is its own branch from the settled grasp.
  bool sequential = false;
  Eigen::Vector3d gravity_W = Eigen::Vector3d::Zero();     // m/s^2 on the object meanwhile
  // Frame of the directions: "world" (W) or "palm" (the palm frame G of the settled grasp:
  // GraspDataGen's world is its gripper's frame, approach along +z).
  std::string frame = "world";
};

// Gravity along each direction in turn, every direction a branch from the settled grasp.
struct GravityProtocol {
  std::vector<Eigen::Vector3d> directions_W;               // unit after loading
  double gravity = 9.81;                                   // m/s^2
  double duration = 0.5;                                   // s per direction
};

// The palm moves through offsets from its settled pose (world frame), one minimum-jerk segment
// per waypoint, under gravity_W: lifts and shakes.
struct PalmWaypoint {
  double duration = 0.5;                                   // s to reach the offset
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();      // m, from the settled palm position
};
struct PalmPathProtocol {
  std::vector<PalmWaypoint> waypoints;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);
};

// Today's graspcheck protocols (docs/protocols.md): not simulated again, read from the trial's
// own record; the preset is held when every listed protocol held.
struct StandardProtocol {
  std::vector<std::string> protocols = StandardProtocols();
};

using DisturbanceParams = std::variant<ForceProtocol, GravityProtocol, PalmPathProtocol, StandardProtocol>;
struct SuccessRule;
struct Disturbance {
  std::string kind;  // a name from ProtocolKindNames()
  DisturbanceParams params;
  // This disturbance's own rule ("success" inside it), else the preset's.
  std::shared_ptr<const SuccessRule> success;
};

// How a preset judges one branch (and the preset from its branches). Motion is the object's COM
// and orientation relative to the palm, from `reference`.
struct SuccessRule {
  std::string reference = "settled";  // "settled": the grasp after close; "planned": as planned, before closing
  double max_translation = -1;        // m; < 0: not judged
  double max_rotation = -1;           // rad; < 0: not judged
  bool throughout = false;            // thresholds at every step (else at the end of each branch)
  std::string contact = "none";       // at the end of each branch: "none", "any" (some hand contact), "all_fingers"
  double min_rise = -1;               // m: object COM rise along world +z at the end of a branch; < 0: not judged
  double min_pass_fraction = 1.0;     // share of branches that must pass, in (0, 1]
};

// What one branch did, and whether it passed the rule.
struct BranchResult {
  std::string name;                   // "+x", "tug 2", "path"
  bool passed = false;
  bool unstable = false;              // the simulation diverged: no verdict
  double max_translation = 0;         // m, from the rule's reference
  double max_rotation = 0;            // rad
  double end_translation = 0;         // m at the last step
  double end_rotation = 0;            // rad
  double rise = 0;                    // m, COM along world +z since the branch started
  bool contact_end = false;           // some hand-object contact at the last step
  bool all_fingers_end = false;       // every finger touches at the last step
  double time_to_fail = -1;           // s: first step the rule was broken or the object left the hand; -1 never
  double sim_time = 0;                // s simulated
  int steps = 0;
  bool early_stop = false;            // a constant load met the at-rest test (docs/protocols.md)
  std::string detail;
};

// Names of the kinds, in the registry's order: "force", "gravity", "palm_path", "standard".
const std::vector<std::string>& ProtocolKindNames();

// Strict reader of one disturbance object ({"kind": ..., kind's fields}); `where` prefixes
// messages. Errors: kInvalidPreset naming the field (unknown field, wrong type, out of range).
Expected<Disturbance> DisturbanceFromJson(const nlohmann::json& j, const std::string& where);
nlohmann::json ToJson(const Disturbance& d);
Expected<SuccessRule> SuccessRuleFromJson(const nlohmann::json& j, const std::string& where);
nlohmann::json ToJson(const SuccessRule& r);
nlohmann::json ToJson(const BranchResult& b);

}  // namespace graspcheck
