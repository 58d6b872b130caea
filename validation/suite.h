// Suites: what an experiment runs. A suite lists objects (mesh or scene files), grippers,
// planner parameters, protocols, seeds and the number of grasps; format in docs/suite.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "sim/sim_params.h"
#include "validation/perturb.h"

namespace graspcheck {

// A suite's numbers are checked against planner/settings.h's rows (docs/cli.md) before any work.

struct SuiteObject {
  std::string name;        // unique within the suite; names results
  std::string mesh_path;   // resolved absolute or working-folder-relative path ("" if scene)
  std::string scene_path;  // scene JSON (planner/scene.h), "" if mesh
  double scale = 1.0;      // loader scale to metres
  std::string file_hash;   // FNV-1a of the mesh (or scene) file's bytes when the suite was read
};

struct Suite {
  std::string name = "default";
  std::string source;                    // file it came from, "" for the built-in default
  std::vector<SuiteObject> objects;
  std::vector<std::string> grippers = {"parallel_jaw", "three_contact"};
  int grasps_per_object = 8;             // at most this many trials per object x gripper
  int candidates = 200;                  // frames sampled per planning target
  std::string strategy = "exhaustive";   // decomposition loop strategy (planner/plan_loop.h)
  nlohmann::json planner = nlohmann::json::object();  // further planner / decomposition options
  std::vector<std::string> protocols = AllProtocols();  // names from the registry (sim/protocol_registry.h)
  nlohmann::json sim = nlohmann::json::object();      // simulation parameter overrides
  // Protocol presets run on every grasp besides the protocols (bundled names or preset file
  // paths, resolved against the suite's folder; docs/protocols.md). Empty: none.
  std::vector<std::string> presets;
  // Soft labels: perturbed samples per grasp and their sigmas ("perturb", "perturb_sigma_*";
  // validation/perturb.h). perturb.seed is unused here: the samples draw from `seed`.
  PerturbParams perturb = DefaultPerturbParams();
  uint64_t seed = 1;                     // everything random derives from this
  bool snapshots = true;                 // per-trial snapshots and contact sheets
  bool figures = true;                   // decomposition and grasp figures per object
  int image_width = 320, image_height = 240;  // px, snapshots
  int bootstrap_samples = 1000;          // statistics: resamples per interval
  int reliability_bins = 5;
  // The asset folder the suite was read with: bundled objects are recorded relative to it.
  // Not part of the recorded suite (another clone has its own).
  std::string asset_dir;
};

// One unit of work: an object with a gripper. Units are the grain of sharding and resume.
struct SuiteUnit {
  int index = 0;           // position in the suite's unit order (objects outer, grippers inner)
  SuiteObject object;
  std::string gripper;
  std::string key;         // "<object>__<gripper>", file-name safe
  uint64_t seed = 0;       // derived from the suite seed and key only (independent of sharding)
};

// Parsed "K/N" with 0 <= K < N.
struct Shard {
  int index = 0;
  int count = 1;
};
Expected<Shard> ParseShard(const std::string& text);

// The default suite: every object in assets/objects/objects.json (or every mesh file in
// assets/objects/ when there is no index) with both bundled grippers.
Expected<Suite> DefaultSuite(const std::string& asset_dir);

// Loads a suite file (JSON). Relative paths resolve against the suite file's folder, or the
// asset folder for an object with "root": "assets"; the object list may be "bundled" for the
// bundled objects. Everything is checked before any work: exact types, the ranges above, the
// planner and sim blocks (sim/sim_params.h), protocol names. Errors: kFileNotFound,
// kUnreadableFormat (not JSON), kSchemaViolation (unknown or duplicate keys, wrong types,
// out-of-range values, unknown protocols, duplicate object names: file, JSON pointer, range),
// kLimitExceeded (nesting).
Expected<Suite> LoadSuite(const std::string& path, const std::string& asset_dir);

// Suite from a JSON value; base_dir resolves relative paths, `file` names it in messages.
Expected<Suite> SuiteFromJson(const nlohmann::json& j, const std::string& base_dir, const std::string& asset_dir,
                              const std::string& file = "suite");

// A path as results record it, so that they reproduce from another clone: relative to the
// asset folder (root "assets") when inside it, else relative to the suite file's folder
// (root "suite") when inside that, else as given (root "").
struct RecordedPath {
  std::string path;
  std::string root;  // "assets", "suite" or ""
};
RecordedPath RecordPath(const std::string& path, const Suite& suite);

// Complete form (what run.json and summary.json record, and what merge checks shards
// against): object paths as RecordPath gives them, with each file's content hash. It reads
// back with SuiteFromJson(j, folder of the suite file, asset folder).
nlohmann::json ToJson(const Suite& suite);

// The folder recorded suite paths with root "suite" resolve against: the suite file's folder
// (its recorded "source", itself relative to asset_dir when "source_root" is "assets").
std::string RecordedSuiteFolder(const nlohmann::json& recorded_suite, const std::string& asset_dir);

// The one name of a gripper, from its suite entry (a bundled name or a path): the file name
// without folders and without its extension, where a profile's ".profile.json" counts as one
// ("grippers/parallel_jaw.urdf" -> "parallel_jaw", "my_franka.profile.json" -> "my_franka").
// Trials, units, unit keys, trials.csv, summary.json and the report all name a gripper by it.
std::string GripperStem(const std::string& gripper);

// Every unit in order; then the ones of a shard: unit i belongs to shard i mod N.
std::vector<SuiteUnit> SuiteUnits(const Suite& suite);
std::vector<SuiteUnit> ShardUnits(const std::vector<SuiteUnit>& units, const Shard& shard);

// Stable FNV-1a 64-bit hash, hex; of a file's bytes ("" if unreadable) and of a string.
std::string HashFileHex(const std::string& path);
std::string HashStringHex(const std::string& text);
uint64_t HashString64(const std::string& text);

}  // namespace graspcheck
