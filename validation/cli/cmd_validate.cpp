// graspcheck validate GRASPS --out DIR: Bullet trials for planned (or any planner's) grasps.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "planner/file_io.h"
#include "planner/strings.h"
#include "render/snapshots.h"
#include "sim/protocol_registry.h"
#include "sim/simulate.h"
#include "planner/mesh_io.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "planner/gripper.h"
#include "validation/preset_files.h"
#include "validation/report_html.h"
#include "validation/trial_verdict.h"
#include "validation/trials_csv.h"
#include "validation/validate_run.h"
#include "validation/validate_summary.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kAbout =
    "Simulates each grasp in Bullet (docs/protocols.md) and appends one JSON line per trial to\n"
    "DIR/trials.jsonl as trials finish (in grasp order once the run ends); --resume keeps finished trials.\n"
    "GRASPS is a grasps.json from `plan` (its object is loaded as planned: same mesh, same scale; a mesh\n"
    "that no longer matches is an object_mismatch error), or another planner's JSON/CSV of palm poses in\n"
    "the object frame (docs/grasps_format.md), which then needs --object and --gripper, or a dataset's grasp\n"
    "file (ACRONYM .h5, isaac_grasp .yaml, GraspNet .npy/.npz, N x 4 x 4 poses .npy/.csv, MultiGripperGrasp\n"
    ".json; docs/datasets.md) whose labels are kept beside the verdicts. Imported grasps are scored by\n"
    "closing the gripper at their poses (metrics null, with the reason, where closing touches nothing).\n"
    "Default grasps: every candidate that passed the planner's geometric filters (--all: every candidate).\n"
    "At the end DIR/trials.csv holds the same trials as a tidy table (docs/trials.md), DIR/validate.json the\n"
    "summary and DIR/report.html the page for a person (with the dataset labels' agreement for imported grasps).";

// The protocols as the help lists them, from the registry (sim/protocol_registry.h).
std::string ProtocolNames() {
  std::string names;
  for (const std::string& p : AllProtocols()) names += (names.empty() ? "" : ", ") + p;
  return names;
}

std::string About() {
  std::string about = std::string(kAbout) + "\nProtocols (docs/protocols.md), run in this order:";
  for (const ProtocolInfo& p : Protocols()) about += std::string("\n  ") + p.name + ": " + p.doc;
  return about;
}

// Trials simulated before their snapshots are drawn in a row (ValidateOptions::after_trial_batch).
constexpr int kSnapshotBatch = 8;

int RunValidate(const std::vector<std::string>& argv) {
  // Snapshots render in the worker that ran the trial (see docs/suite.md, LP_NUM_THREADS).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  ValidationInputs in;
  SimParams params;
  std::string out, protocol_list = settings::kProtocols.default_value, units, preset_list;
  int jobs = static_cast<int>(settings::kJobs.default_value);
  bool resume = false, snapshots = false;
  in.collision = "acd";
  Parser p("validate", About());
  p.Positional("GRASPS", &in.grasps_path, "grasps.json from plan, or another planner's JSON/CSV");
  p.Text("-o,--out", &out, "output folder (required)", "DIR");
  p.Text("-p,--protocols", &protocol_list, "comma-separated protocols, of " + ProtocolNames() + " [default " +
                                              settings::kProtocols.default_value + "]", "LIST");
  p.Text("--preset", &preset_list, "comma-separated protocol presets run on every grasp too: bundled names (" +
                                      std::to_string(BundledPresetNames(AssetDirectory()).size()) +
                                      " in assets/protocols) or preset files (docs/protocols.md)", "LIST");
  p.Int("-j,--jobs", settings::kJobs, &jobs);
  p.Flag("--resume", &resume, "keep the finished trials already in DIR/trials.jsonl");
  p.Int("-n,--grasps", settings::kGrasps, &in.max_grasps);
  p.Flag("--all", &in.all_candidates, "also grasps that failed the planner's geometric filters");
  p.Flag("--snapshots", &snapshots, "render a picture at the end of each protocol");
  p.Text("--object", &in.object_path, "the object mesh (other planners' grasps)", "MESH");
  p.Real("--scale", settings::kScale, &in.object_scale, "scale of --object to metres");
  p.Choice("--units", settings::kUnits, &units, "units of --object");
  p.Text("-g,--gripper", &in.gripper, "bundled gripper name or profile path", "G");
  p.Text("--format", &in.format, "grasp file format: acronym, isaac_grasp, graspnet, poses, multigrippergrasp or "
                                  "graspcheck (the JSON/CSV above) [default: from the extension and contents]", "FMT");
  p.Text("--frame", &in.frame, "the frame the file's poses are in: palm, acronym or graspnet [default: the format's]",
         "FRAME");
  p.Text("--collision", &in.collision,
         "object collision shape: acd (the planner's decomposition, 16 pieces), budget (hulls within the fidelity "
         "budget, docs/acd.md), hull (one convex hull), or an OBJ of hulls made elsewhere (V-HACD, CoACD: one "
         "object or group per hull, in the object's units)", "acd|budget|hull|HULLS.obj");
  p.Real("--time-step", settings::kTimeStep, &params.world.time_step);
  p.Int("--iterations,--solver-iterations", settings::kSolverIterations, &params.world.solver_iterations);
  p.Real("--density", settings::kDensity, &params.material.density);
  p.Real("--mass", settings::kMass, &params.material.mass_override);
  p.Real("--friction", settings::kFriction, &params.material.friction);
  p.Real("--grip-force", settings::kGripForce, &params.material.grip_force);
  // Soft labels (docs/protocols.md, "Soft labels"): N perturbed samples per grasp.
  PerturbParams perturb = DefaultPerturbParams();
  p.Int("--perturb", settings::kPerturb, &perturb.samples);
  p.Real("--perturb-sigma-translation", settings::kPerturbSigmaTranslation, &perturb.sigma_translation);
  p.Real("--perturb-sigma-rotation", settings::kPerturbSigmaRotation, &perturb.sigma_rotation);
  p.Real("--perturb-sigma-friction", settings::kPerturbSigmaFriction, &perturb.sigma_friction);
  p.Real("--perturb-sigma-mass", settings::kPerturbSigmaMass, &perturb.sigma_mass);
  p.Real("--perturb-sigma-com", settings::kPerturbSigmaCom, &perturb.sigma_com);
  p.Int("--seed", settings::kSeed, &perturb.seed, "seed of the perturbed samples");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (out.empty()) return Fail(kExitUsage, "missing_argument: validate needs --out DIR");
  if (!units.empty()) {
    if (in.object_path.empty()) return Fail(kExitUsage, "bad_flag_combination: --units describes --object MESH");
    in.object_units = units;
    in.object_scale *= *UnitScale(units);
  }
  const std::vector<std::string> protocols = SplitList(protocol_list);
  if (auto st = CheckProtocols(protocols); !st.ok()) return Fail(kExitUsage, "bad_value: --protocols: " + st.error().message);

  // The renderer's one-time cost (OSMesa context, llvmpipe's first JIT) runs on another core
  // while the job loads and decomposes the object (PrewarmThreadRenderer).
  if (snapshots) PrewarmSnapshotRenderer();
  // Every way out of this function waits for it first (WaitForPrewarm): a warm-up still drawing
  // while the program's statics are destroyed could use one that is gone.
  struct WaitOnExit {
    ~WaitOnExit() { WaitForPrewarm(); }
  } wait_on_exit;
  std::vector<std::string> notes;
  in.score_threads = jobs;
  auto job = MakeValidationJob(in, params, &notes);
  if (!job) return Fail(job.error());  // docs/errors.md's exit code (a schema or limit error: 2)
  job->protocols = protocols;
  if (!preset_list.empty()) {
    auto presets = ResolvePresets(SplitPresetList(preset_list), AssetDirectory());
    if (!presets) return Fail(presets.error(), "--preset");
    job->presets = std::move(*presets);
  }
  job->perturb = perturb;
  for (const auto& n : notes) std::fprintf(stderr, "graspcheck: note: %s\n", n.c_str());
  if (auto st = MakeDirectories(out); !st.ok()) return Fail(kExitIoError, st.error().ToString());

  ValidateOptions opt;
  opt.jobs = jobs;
  opt.resume = resume;
  opt.trials_path = (std::filesystem::path(out) / "trials.jsonl").string();
  opt.keep_states = true;
  std::shared_ptr<SnapshotScene> shots;
  if (snapshots) {
    auto scene = MakeSnapshotScene(job->object_O, Eigen::Isometry3d::Identity(), *job->gripper, nullptr);
    if (!scene) {
      std::fprintf(stderr, "graspcheck: warning: snapshots off: %s\n", scene.error().ToString().c_str());
    } else {
      shots = std::make_shared<SnapshotScene>(std::move(*scene));
      opt.after_trial_batch = kSnapshotBatch;
      opt.after_trial = [shots, out](TrialRecord* rec, const std::vector<SimState>& states) {
        std::vector<SnapshotFrame> frames;
        for (const auto& s : states) frames.push_back({s.label, s.X_WO, s.X_WL, s.outcome});
        char stem[64];
        std::snprintf(stem, sizeof stem, "g%04d", rec->grasp_id);
        auto paths = RenderTrialSnapshots(*shots, frames, out, stem);
        if (paths)
          rec->snapshots = *paths;
        else
          rec->snapshot_error = paths.error().ToString();
      };
    }
  }
  opt.progress = [](int done, int total) { std::fprintf(stderr, "validate: %d/%d trials\n", done, total); };
  auto sum = RunValidation(*job, opt);
  if (!sum) return Fail(sum.error());

  const OutcomeCounts counts = CountOutcomes(sum->records);
  const nlohmann::json summary = ValidateSummaryJson(in, *job, *sum, counts, jobs, notes);
  if (auto st = WriteFileAtomic((std::filesystem::path(out) / "validate.json").string(), summary.dump(1) + "\n");
      !st.ok())
    return Fail(kExitIoError, st.error().ToString());
  if (auto st = WriteFileAtomic((std::filesystem::path(out) / "trials.csv").string(),
                                TrialsCsv(sum->records, MetricNames(sum->records)));
      !st.ok())
    return Fail(kExitIoError, st.error().ToString());
  const RunResults results = ValidationRunResults(*job, *sum, jobs);
  if (auto st = WriteFileAtomic((std::filesystem::path(out) / "report.html").string(),
                                ReportHtml(results, AnalyzeRun(results, jobs), out));
      !st.ok())
    return Fail(kExitIoError, st.error().ToString());
  std::printf("validate: %s with %s: %zu trials (%d run, %d resumed, %d errors, %d unstable) in %.2f s, %.1f trials/s\n",
              job->object.name.c_str(), job->gripper->profile.name.c_str(), sum->records.size(), sum->ran,
              sum->resumed, sum->errors, sum->unstable, sum->seconds, sum->trials_per_second);
  for (const auto& [proto, m] : counts.per_protocol) {
    std::printf("  %-9s", proto.c_str());
    for (const auto& [o, c] : m) std::printf(" %s %d", o.c_str(), c);
    std::printf("\n");
  }
  std::printf("  force closure predicted: held %d, failed %d; not predicted: held %d, failed %d\n", counts.fc_held,
              counts.fc_failed, counts.not_fc_held, counts.not_fc_failed);
  for (const Preset& pr : job->presets) {
    int held = 0, judged = 0;
    for (const auto& r : sum->records) {
      const std::string v = r.presets.is_object() && r.presets.contains(pr.name) ? r.presets[pr.name].value("verdict", "") : "";
      judged += v == "held" || v == "failed";
      held += v == "held";
    }
    std::printf("  preset %-18s held %d of %d judged\n", pr.name.c_str(), held, judged);
  }
  if (summary.contains("dataset_agreement")) {
    const auto& a = summary["dataset_agreement"];
    const auto& c = a["confusion"];
    std::printf("  dataset label %s >= %g vs held: success held %d, failed %d; failure held %d, failed %d; kappa %s\n",
                a.value("label_name", "").c_str(), a["threshold"].get<double>(), c["label_success_held"].get<int>(),
                c["label_success_failed"].get<int>(), c["label_failure_held"].get<int>(),
                c["label_failure_failed"].get<int>(), a["kappa"]["value"].dump().c_str());
  }
  std::printf("  wrote %s\n", opt.trials_path.c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("validate", "simulate grasps in Bullet (" + ProtocolNames() + ")", RunValidate);

}  // namespace graspcheck::cli
