// Soft labels: each grasp is also simulated N times under seeded perturbations of the palm pose,
// friction, mass and centre of mass, and gets P(held) per label (the standard protocols' held in
// all, and every preset) with a Wilson 95 % interval (docs/protocols.md, "Soft labels").
//
// The unperturbed trial is sample 0 of N + 1; samples 1..N run the standard protocols (close,
// gravity6, shake: those the trial ran) and every preset on a perturbed copy of the grasp and
// world. A sample's draws depend only on (seed, object, gripper, grasp id, sample index), never on
// scheduling, so the labels are the same bits for any --jobs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planner/grasp.h"
#include "planner/gripper.h"
#include "sim/preset.h"
#include "sim/simulate.h"
#include "sim/trial.h"

namespace graspcheck {

// Defaults are planner/settings.h's rows (kPerturb, kPerturbSigma*).
struct PerturbParams {
  int samples = 0;                // N perturbed samples per grasp (0: off)
  double sigma_translation = 0;   // m, palm position noise per axis, in the palm frame G
  double sigma_rotation = 0;      // rad, palm rotation-vector noise per axis, in G
  double sigma_friction = 0;      // share of mu: mu' = mu max(0, 1 + sigma z)
  double sigma_mass = 0;          // share of the mass: m' = m max(0.1, 1 + sigma z) (inertia alike)
  double sigma_com = 0;           // m, centre-of-mass offset per axis, in the object frame O
  uint64_t seed = 1;              // the suite's seed (validate --seed)
  nlohmann::json ToJson() const;  // {"samples", "sigma_translation", ..., "seed"}
};
// The settings table's defaults with `samples` perturbed samples.
PerturbParams DefaultPerturbParams(int samples = 0);

// One sample's draws. Every sample draws all eleven normals (3 position, 3 rotation, friction,
// mass, 3 COM) in that order, so a sigma changes only its own perturbation.
struct Perturbation {
  Eigen::Vector3d p_GGp_G = Eigen::Vector3d::Zero();    // m, perturbed palm Gp in the planned palm G
  Eigen::Vector3d theta_GGp = Eigen::Vector3d::Zero();  // rad, rotation vector of Gp in G
  double friction_scale = 1;
  double mass_scale = 1;
  Eigen::Vector3d p_ScmScmp_O = Eigen::Vector3d::Zero();  // m, COM offset in O
};
// Sample k (>= 1) of a grasp: std::mt19937_64 seeded from params.seed and FNV-1a of
// "object/gripper/grasp_id/k", normals by Box-Muller (planner/sampling.h): portable bit for bit.
Perturbation DrawPerturbation(const PerturbParams& params, const std::string& object, const std::string& gripper,
                              int grasp_id, int sample);

// The perturbed grasp (X_OGp = X_OG X_GGp), object (COM moved, inertia about it kept), world
// (friction and mass scaled on what the run resolved: the profile's friction when none is given,
// mass_override or density) and presets (their own friction, mass or density scaled alike).
GraspCandidate PerturbGrasp(const GraspCandidate& grasp, const Perturbation& d);
SimObject PerturbObject(const SimObject& object, const Perturbation& d);
SimParams PerturbSimParams(const SimParams& params, const GripperModel& gripper, const Perturbation& d);
Preset PerturbPreset(const Preset& preset, const Perturbation& d);

// What a grasp's perturbed samples run on: the trial's own gripper, object, world and presets.
struct PerturbSetup {
  std::shared_ptr<const GripperModel> gripper;
  SimObject object;
  SimParams params;
  std::vector<std::string> protocols;  // the trial's; the samples run its standard ones
  std::vector<Preset> presets;
  PerturbParams perturb;
  std::string gripper_name;            // names the seed (the record's gripper)
};

// The labels a sample is judged by: "standard" (held in every standard protocol the trial ran),
// then each preset's name.
std::vector<std::string> SoftLabelNames(const PerturbSetup& setup);

// Runs samples 1..N of `grasp` after its trial `rec` (sample 0) and returns the record's "perturb"
// object: {"params", "protocols", "samples": [{"sample", "draws", "standard", "presets"}, ...],
// "p_held": {label: {"held", "n", "excluded", "p", "lo", "hi"}}} (Wilson 95 %; excluded samples, e.g.
// a perturbed pose whose start overlaps the object, count on neither side). Never throws: a sample whose world cannot be built is excluded with its reason.
nlohmann::json RunPerturbedSamples(const PerturbSetup& setup, const GraspCandidate& grasp, const TrialRecord& rec);

}  // namespace graspcheck
