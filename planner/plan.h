// The analytic grasp planner (seed paper, section 4): frames sampled around inertial axes,
// contacts by closing the gripper's geometry, filters cheapest first, quality, ranking.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "planner/mesh.h"
#include "planner/metrics.h"
#include "planner/mesh_io.h"
#include "planner/quality.h"
#include "planner/scene.h"
#include "planner/settings.h"

namespace graspcheck {

// The quality defaults the planner starts from: mu = 0 means "the gripper profile's friction".
// Contacts default to the soft-finger model: flat rubber pads resist torsion about the normal,
// so a parallel-jaw pinch is force closure as it is physically (two hard points never are).
inline QualityParams DefaultPlanQuality() {
  QualityParams q;
  q.mu = 0;
  q.model = ContactModel::kSoftFinger;
  return q;
}

// Counters another thread may read while a plan runs, for progress displays: candidate frames
// generated so far (every target of a decomposition loop adds its own) and those screened.
// Counting only: no result depends on them.
struct PlanProgress {
  std::atomic<long> generated{0};
  std::atomic<long> screened{0};
};

struct PlanParams {
  int candidates = static_cast<int>(settings::kCandidates.default_value);  // frames generated per target
  uint64_t seed = static_cast<uint64_t>(settings::kSeed.default_value);
  QualityParams quality = DefaultPlanQuality();  // mu (the gripper's friction when <= 0), edges, model;
                                                 // rho <= 0: the problem's rho; COM: the whole object's
  double position_sigma = 0.0;   // m, > 0: Gaussian spread of grasp centres around the COM along the
                                 // principal axes; 0 = auto (uniform over 90% of the target's extent)
  double position_sigma_rel = 0.0;  // > 0 (with position_sigma 0): Gaussian spread of grasp centres, sigma
                                    // = this share of the target's extent along each principal axis
  double max_stop_short = -1.0;  // m, >= 0: the open hand must reach the sampled grasp centre within this
                                 // (else the candidate fails collision: the frame is not where the hand
                                 // can be); < 0: the hand stops wherever it first nears the object
  double collision_margin = 0.0; // m, clearance required between gripper and obstacles/table/object
  // A feasible candidate whose palm pose is within these of a better-ranked feasible one is
  // removed from the result and counted in FilterCounts::duplicates (distance 0: keep them).
  double duplicate_distance = settings::kDuplicateDistance.default_value;  // m, palm origins
  double duplicate_angle = settings::kDuplicateAngle.default_value;        // rad, palm rotation
  int threads = 1;               // results are identical for any thread count
  Metric ranking_metric = Metric::kEpsilon;  // score = RankingScore (planner/metrics.h)
  double approach_clearance = 1e-3;  // m, the open hand stops this short of touching the object
  bool compute_volume = false;    // 6-D hull volume (full qhull, ~1-16 ms) for candidates that reach quality
  PlanProgress* progress = nullptr;  // optional counters, updated as candidates are screened
};

// The seed paper's setting (section 4, frames "semi-randomly around the inertial frames"):
// grasp centres drawn from a Gaussian around the target's COM, sigma 3 % of the target's
// extent along each principal axis, and a frame counts only when the open hand reaches it
// (stops at most 5 mm short of it). Every other field as `base`. docs/paper_outcomes.md.
PlanParams SeedFramePlanParams(PlanParams base = {});


// What to plan on. Contacts and sampling use the target (the whole object or one
// decomposition component); collision is always checked against the whole object and scene.
struct PlanTarget {
  const TriangleMesh* target_mesh_O = nullptr;  // contacts are computed on this mesh
  MassProperties target_mass;                   // inertial frame the frames are sampled around
  int component = -1;                           // -1 = whole object
};

// Everything fixed for one object: built once, then reused across targets (components).
struct PlanningProblem {
  Scene scene;
  TriangleMesh object_O;          // the whole object, cleaned, in metres, in its frame O
  MassProperties object_mass;     // whole-object mass properties (unit density)
  double rho = 0;                 // torque scale: max COM-to-vertex distance of the whole object
  std::shared_ptr<const GripperModel> gripper;
  std::string object_name;
  std::string mesh_hash;
  std::vector<std::string> warnings;  // loader repairs, unit warnings, skipped reachability...
  // Opaque acceleration structures (BVHs of object and scene), built by MakePlanningProblem.
  std::shared_ptr<const void> collision_cache;
};

struct FilterCounts {
  int generated = 0;
  int contacts_failed = 0;
  int collision_failed = 0;
  int reachability_failed = 0;
  int reachability_skipped = 0;
  int force_closure_failed = 0;
  int duplicates = 0;  // feasible candidates removed as the same grasp as a better one
  int feasible = 0;    // after duplicates are removed
};

// Removes from `ranked` (best first) every feasible candidate whose palm origin lies within
// `distance` of a better feasible candidate's and whose palm is turned from it by at most
// `angle`: the same grasp, sampled twice. Counts them in counts->duplicates and takes them off
// counts->feasible. distance <= 0 removes nothing.
void RemoveDuplicateGrasps(double distance, double angle, std::vector<GraspCandidate>* ranked, FilterCounts* counts);

struct PlanResult {
  std::vector<GraspCandidate> candidates;  // all of them, ranked: feasible first by score
  FilterCounts counts;
  double seconds = 0;
  nlohmann::json params;   // every parameter, resolved (including defaults)
  int component = -1;
  // True when no grasp is feasible, the target is wider than the full opening along every
  // principal axis and no closing squeezed it (every touch grazed a surface turning away, as
  // at the rim of a big ball): the gripper is too small for this object (or target), not a crash.
  bool gripper_too_small = false;
  std::vector<std::string> notes;  // e.g. "reachability skipped: no arm in the scene"
};

// Loads the object, gripper and scene and builds collision structures.
Expected<PlanningProblem> MakePlanningProblem(const Scene& scene, const LoadOptions& load_options);

// Plans on a target. The whole object: PlanTarget{&problem.object_O, problem.object_mass, -1}.
PlanResult PlanGrasps(const PlanningProblem& problem, const PlanTarget& target, const PlanParams& params);

// Grasps given by their palm poses X_OG (another planner's, a dataset's), scored on the whole
// object as PlanGrasps scores its candidates: the fingers close from the open configuration with
// the planner's contact computation, then the filters (contacts, collision, reachability, force
// closure) and every metric from the contacts closing found, with params' quality settings (also
// where collision or reachability rejects the pose: filters.force_closure stays not evaluated). Where
// closing finds no contact, filters.contacts is kFail with the reason and the metrics are not
// computed (quality left default: callers report them as null, never as 0). Candidate k has id k;
// no ranking. Identical results for any params.threads.
std::vector<GraspCandidate> ScoreGraspsAtPoses(const PlanningProblem& problem, const std::vector<Eigen::Isometry3d>& X_OG,
                                               const PlanParams& params);

}  // namespace graspcheck
