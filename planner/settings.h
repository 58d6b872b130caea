// The one table of user-facing settings: their defaults and allowed ranges, shared by every
// command-line flag (validation/cli), the suite reader and the scene/suite schemas. A flag
// `--candidates` and a suite key "candidates" are the same row. Documented in docs/cli.md
// (a test checks that every row appears there). In planner/ because it is the lowest library:
// planner, sim and validation readers can all check against it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "planner/error.h"

namespace graspcheck {

// An integer setting: min <= value <= max. JSON and flag values must be whole numbers in range
// (no fractions, no wrap-around).
struct IntSetting {
  const char* key;       // suite/JSON key; the flag is "--" + key with '_' -> '-'
  int64_t default_value;
  int64_t min;
  int64_t max;
  const char* unit;      // "" when dimensionless
  const char* doc;
};

// A real setting: finite, min < value (min_open) or min <= value, and value <= max.
struct RealSetting {
  const char* key;
  double default_value;
  double min;
  bool min_open;         // true: value must be > min
  double max;
  const char* unit;
  const char* doc;
};

// A named choice (a comma-separated list of allowed names).
struct ChoiceSetting {
  const char* key;
  const char* default_value;
  const char* choices;   // "point,soft,patch"
  const char* doc;
};

namespace settings {
// Planner.
inline constexpr IntSetting kCandidates{"candidates", 200, 1, 100000, "", "grasp frames sampled per planning target"};
inline constexpr IntSetting kSeed{"seed", 1, 0, INT64_MAX, "", "everything random derives from it"};
inline constexpr IntSetting kEdges{"edges", 8, 3, 64, "", "friction-cone edges per contact"};
inline constexpr RealSetting kMu{"mu", 0.0, 0.0, true, 10.0, "", "Coulomb friction for the metrics (not given: the gripper profile's friction)"};
inline constexpr ChoiceSetting kContactModel{"contact_model", "soft", "point,soft,patch",
                                             "point: hard finger; soft: pads resist torsion; patch: pad polygons"};
inline constexpr IntSetting kThreads{"threads", 1, 1, 256, "", "planner threads (results identical for any count)"};
inline constexpr RealSetting kPositionSigma{"position_sigma", 0.0, 0.0, false, 10.0, "m", "Gaussian spread of grasp centres (0: uniform over the extent)"};
inline constexpr RealSetting kPositionSigmaRel{"position_sigma_rel", 0.0, 0.0, false, 10.0, "", "spread as a share of the target's extent"};
inline constexpr RealSetting kMaxStopShort{"max_stop_short", -1.0, -1.0, false, 10.0, "m", "open hand must reach the sampled centre within this (< 0: off)"};
inline constexpr RealSetting kDuplicateDistance{"duplicate_distance", 0.002, 0.0, false, 1.0, "m",
                                                "a feasible grasp whose palm lies this close to a better one's, and turned by at most duplicate_angle, is removed (0: keep duplicates)"};
inline constexpr RealSetting kDuplicateAngle{"duplicate_angle", 0.0872664625997165, 0.0, false, 3.14159265358979, "rad",
                                             "palm rotation within which two feasible grasps this close are the same (5 degrees)"};
inline constexpr RealSetting kLambdaRel{"lambda_rel", 0.01, 0.0, false, 1.0, "", "decomposition concavity limit, share of the bbox diagonal"};
inline constexpr RealSetting kLambda{"lambda", 0.0, 0.0, false, 10.0, "m", "decomposition concavity limit (the larger of lambda and lambda_rel applies)"};
inline constexpr IntSetting kMaxParts{"max_parts", 32, 1, 4096, "", "decomposition components at most"};
inline constexpr IntSetting kSeeds{"seeds", 1, 1, 10000, "", "plan --compare-orders: seeds per case"};
// Objects.
inline constexpr RealSetting kScale{"scale", 1.0, 0.0, true, 1e6, "", "mesh file units to metres (multiplies --units)"};
inline constexpr ChoiceSetting kUnits{"units", "m", "m,cm,mm", "mesh file units"};
// Simulation (defaults are sim/sim_params.h's; a test checks they agree).
inline constexpr ChoiceSetting kProtocols{"protocols", "close,gravity6,shake,wrench,lift", "close,gravity6,shake,wrench,lift",
                                          "disturbance protocols, in this order"};
inline constexpr RealSetting kTimeStep{"time_step", 1.0 / 240.0, 0.0, true, 0.1, "s", "simulation step"};
inline constexpr IntSetting kSolverIterations{"solver_iterations", 90, 1, 100000, "", "constraint solver iterations per step"};
inline constexpr RealSetting kDensity{"density", 1000.0, 0.0, true, 1e5, "kg/m^3", "object density (mass = density x volume)"};
inline constexpr RealSetting kMass{"mass", 0.0, 0.0, true, 1e4, "kg", "object mass, replaces density x volume (not given: from density)"};
inline constexpr RealSetting kFriction{"friction", -1.0, 0.0, false, 10.0, "", "pad-object friction, 0: frictionless (not given: the gripper profile's)"};
inline constexpr IntSetting kWrenchDirections{"wrench_directions", 24, 1, 1000, "", "wrench protocol: directions in the 6-D wrench space"};
inline constexpr RealSetting kGravity6HoldTime{"gravity6_hold_time", 0.5, 0.0, true, 60.0, "s", "gravity6 protocol: seconds per direction"};
inline constexpr RealSetting kShakeDuration{"shake_duration", 0.5, 0.0, true, 60.0, "s", "shake protocol: seconds of shaking"};
inline constexpr RealSetting kGripForce{"grip_force", 0.0, 0.0, true, 1e5, "N", "grip force per finger (not given: the profile's max_grip_force)"};
// Soft labels (validation/perturb.h, docs/protocols.md "Soft labels"): each grasp is also
// simulated `perturb` times under seeded perturbations of these sigmas (0: that one is off).
inline constexpr IntSetting kPerturb{"perturb", 0, 0, 1000, "", "soft labels: perturbed samples per grasp (0: off)"};
inline constexpr RealSetting kPerturbSigmaTranslation{"perturb_sigma_translation", 0.005, 0.0, false, 0.1, "m",
                                                      "soft labels: palm position noise per axis (palm frame)"};
inline constexpr RealSetting kPerturbSigmaRotation{"perturb_sigma_rotation", 0.04363323129985824, 0.0, false, 1.0, "rad",
                                                   "soft labels: palm rotation-vector noise per axis (2.5 deg)"};
inline constexpr RealSetting kPerturbSigmaFriction{"perturb_sigma_friction", 0.2, 0.0, false, 1.0, "",
                                                   "soft labels: friction noise, share of mu"};
inline constexpr RealSetting kPerturbSigmaMass{"perturb_sigma_mass", 0.1, 0.0, false, 0.5, "",
                                               "soft labels: mass noise, share of the mass"};
inline constexpr RealSetting kPerturbSigmaCom{"perturb_sigma_com", 0.002, 0.0, false, 0.1, "m",
                                              "soft labels: centre-of-mass offset noise per axis (object frame)"};
// Harness.
inline constexpr IntSetting kJobs{"jobs", 1, 1, 256, "", "worker threads (results identical for any count)"};
inline constexpr IntSetting kGraspsPerObject{"grasps_per_object", 8, 1, 100000, "", "trials per object x gripper at most"};
inline constexpr IntSetting kGrasps{"grasps", -1, -1, 100000000, "", "validate: first N eligible grasps (-1: all)"};
inline constexpr IntSetting kImageWidth{"image_width", 320, 16, 4096, "px", "snapshot width"};
inline constexpr IntSetting kImageHeight{"image_height", 240, 16, 4096, "px", "snapshot height"};
inline constexpr IntSetting kBootstrapSamples{"bootstrap_samples", 1000, 0, 100000, "", "statistics: resamples per interval"};
inline constexpr IntSetting kReliabilityBins{"reliability_bins", 5, 1, 1000, "", "statistics: calibration bins"};
inline constexpr RealSetting kProgressPeriod{"progress_period", 10.0, 0.0, true, 86400.0, "s", "run --progress plain: seconds between lines"};
// Figures.
inline constexpr IntSetting kWidth{"width", 1200, 1, 1048576, "px", "figure width (and the pixel budget below)"};
inline constexpr IntSetting kHeight{"height", 900, 1, 1048576, "px", "figure height (and the pixel budget below)"};
inline constexpr IntSetting kSupersample{"supersample", 2, 1, 8, "", "render K times larger and filter down"};
inline constexpr IntSetting kMaxRenderPixels{"max_render_pixels", 268435456, 1, 268435456, "px",
                                             "width x height x supersample^2 at most"};
inline constexpr IntSetting kSamples{"samples", 4, 1, 4, "", "MSAA samples"};
inline constexpr RealSetting kDpi{"dpi", 300.0, 0.0, true, 10000.0, "", "resolution written into the PNG"};
inline constexpr IntSetting kCompression{"compression", 9, 0, 9, "", "PNG zlib level"};
inline constexpr IntSetting kColumns{"columns", 6, 1, 100, "", "contact sheet columns"};
inline constexpr IntSetting kCellWidth{"cell_width", 240, 16, 4096, "px", "contact sheet cell width"};
}  // namespace settings

// Every row, in table order (docs/cli.md lists them in the same order).
const std::vector<IntSetting>& AllIntSettings();
const std::vector<RealSetting>& AllRealSettings();
const std::vector<ChoiceSetting>& AllChoiceSettings();

// "1..100000", "(0, 0.1]"
std::string RangeText(const IntSetting& s);
std::string RangeText(const RealSetting& s);

// Range checks of typed values. `where` names the source ("--candidates", "suite.json: /candidates").
// Errors: kInvalidArgument "where must be an integer in 1..100000, got 100000000".
Status CheckSetting(const IntSetting& s, int64_t value, const std::string& where);
Status CheckSetting(const RealSetting& s, double value, const std::string& where);

// Parses the text of a flag value: an integer must be written as one (no fraction, no
// exponent, no overflow); a real must be a finite number. Then range-checks it.
Expected<int64_t> ParseSetting(const IntSetting& s, const std::string& text, const std::string& where);
Expected<double> ParseSetting(const RealSetting& s, const std::string& text, const std::string& where);
// A choice: one of s.choices.
Expected<std::string> ParseSetting(const ChoiceSetting& s, const std::string& text, const std::string& where);

// JSON values (suite, scene and profile readers) are read against these rows by
// JsonFields::Setting (planner/json_util.h): the same ranges, reported as schema errors.

}  // namespace graspcheck
