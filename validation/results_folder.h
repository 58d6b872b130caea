// A results folder (docs/suite.md): its layout, run.json, reading it back (resume, merge,
// regress, --report-only), and who owns what in it. Layout:
//   run.json              suite (resolved), shard, versions: written when the run starts
//   run.lock              flock(2)ed by the run writing the folder (a second run is refused)
//   owned.txt             the run's manifest: every file and folder it created, one per line
//   trials.jsonl          one TrialRecord per line, appended as trials finish (trials_jsonl.h)
//   units/<key>.json      one UnitResult per object x gripper, written when the unit is done
//   units/<key>/...       that unit's plan, figures, snapshots and contact sheet
//   calibration_gate.json run's calibration gate, before the first trial (validation/calibration_gate.h)
//   timing.json, trials.csv, junit.xml, report.html, then summary.json: written at the end;
//   summary.json, written last, marks a finished run.
//
// Ownership: a run removes only what owned.txt lists (a replaced run's files), so a user's
// units/my_notes.txt or units/keepdir/ survive. A unit's folder units/<key>/ is listed as a
// whole when the run created it. A folder written before manifests existed is cleared by its
// run.json: the fixed outputs above and the units of its recorded suite, nothing else.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "validation/results.h"
#include "validation/suite.h"

namespace graspcheck {

// The calibration gate's record in a results folder.
constexpr const char* kCalibrationGateFile = "calibration_gate.json";

// run.json content: suite, its hash, shard, version.
nlohmann::json RunManifest(const Suite& suite, const Shard& shard);

// Reads run.json, units/*.json, timing.json and trials.jsonl back. kFileNotFound without
// run.json; kUnreadableFormat (naming the file and field) for a file that is not valid JSON or
// has a field of the wrong type. A torn last line of trials.jsonl is ignored, with a warning
// in RunResults::warnings.
Expected<RunResults> LoadResultsFolder(const std::string& dir);

// A results folder held by one writer. Open takes an exclusive flock on DIR/run.lock for the
// object's lifetime: a second writer gets kInvalidArgument ("... is being written by another
// run") at once. Claim* append to DIR/owned.txt before the file is written, so a kill never
// leaves an unlisted file. Thread-safe.
class RunFolder {
 public:
  static Expected<std::unique_ptr<RunFolder>> Open(const std::string& dir);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& dir() const { return dir_; }
  // A file the run writes (relative to the folder).
  Status Claim(const std::string& rel);
  // A folder; `whole`: the run created it and owns everything in it (a unit's folder), else
  // it is removed only when empty once the run's files are gone.
  Status ClaimFolder(const std::string& rel, bool whole);
  // Removes what the folder's manifest lists (or, without one, the files a run writes by name
  // and the units of run.json's suite), and the manifest itself. The lock stays.
  Status ClearOwned();
  // Removes temporary files of interrupted atomic writes (".NAME.tmpXXXXXX", "NAME.tmp<pid>_<id>")
  // in the folder and in the unit folders it owns. Returns how many.
  int RemoveOrphanTemporaries();

 private:
  RunFolder(std::string dir, int lock_fd) : dir_(std::move(dir)), lock_fd_(lock_fd) {}
  std::string dir_;
  int lock_fd_ = -1;
  std::mutex mutex_;
};

}  // namespace graspcheck
