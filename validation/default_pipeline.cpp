// The real pipeline: planner + decomposition loop, Bullet trials, OSMesa pictures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "planner/json_util.h"
#include "planner/collision_shape.h"
#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/plan.h"
#include "planner/plan_loop.h"
#include "planner/quality.h"
#include "planner/scene_io.h"
#include "render/contact_sheet.h"
#include "render/figures.h"
#include "render/renderer.h"
#include "render/report_figures.h"
#include "render/snapshots.h"
#include "sim/protocol_registry.h"
#include "sim/simulate.h"
#include "validation/perturb.h"
#include "validation/preset_files.h"
#include "validation/results.h"
#include "validation/trial_verdict.h"
#include "validation/run.h"

namespace graspcheck {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// What one unit's stages share. Built by plan, read by every trial's worker.
struct UnitState {
  PlanningProblem problem;
  std::vector<GraspCandidate> candidates;  // the chosen ones, by position in grasp_ids
  std::vector<int> candidate_of_id;        // grasp id -> index into candidates (-1 none)
  SimObject sim_object;
  SimParams sim_params;
  std::vector<TriangleMesh> part_meshes, part_hulls;  // decomposition leaves, for the figure
  std::optional<SnapshotScene> snapshots;
  std::string snapshot_setup_error;
  // Bullet contexts are not thread-safe: a worker takes one, uses it, puts it back.
  mutable std::mutex mutex;
  mutable std::vector<std::shared_ptr<SimContext>> contexts;
  // Protocol presets (suite "presets"), built by the first trial that needs them.
  mutable std::shared_ptr<PresetRunner> preset_runner;
  mutable std::string preset_error;
  // Soft labels (suite "perturb"): what the perturbed samples run on, built with the presets.
  mutable std::shared_ptr<const PerturbSetup> perturb_setup;
  mutable double snapshot_seconds = 0;
  // The picture of how each trial ended (DecidingSnapshot), for the contact sheet (in memory: small images).
  mutable std::map<int, Image> sheet_frames;
};

// Up to n of the candidates that passed the geometric filters, force closure or not, spread
// evenly over the planner's ranking so that good and poor grasps are both simulated.
std::vector<GraspCandidate> ChooseCandidates(const std::vector<GraspCandidate>& ranked, int n) {
  std::vector<GraspCandidate> ok;
  for (const auto& c : ranked)
    if (c.filters.geometric_ok()) ok.push_back(c);
  if (static_cast<int>(ok.size()) <= n) return ok;
  std::vector<GraspCandidate> chosen;
  for (int k = 0; k < n; ++k) {
    const size_t i = n == 1 ? 0 : static_cast<size_t>(std::llround(double(k) * double(ok.size() - 1) / double(n - 1)));
    chosen.push_back(ok[i]);
  }
  return chosen;
}

Expected<PlanningProblem> LoadUnitProblem(const SuiteUnit& unit) {
  Scene scene;
  if (!unit.object.scene_path.empty()) {
    auto s = LoadScene(unit.object.scene_path);
    if (!s) return s.error();
    scene = *s;
  } else {
    scene = SceneFromMesh(unit.object.mesh_path, unit.object.scale);
  }
  scene.gripper = unit.gripper;
  return MakePlanningProblem(scene, LoadOptions{});
}

// What plan leaves that the trials and figures need besides the problem: simulation
// parameters, snapshot scene, the id index. Shared by planning and by resume's reload.
Status CompleteUnitState(const Suite& suite, const SuiteUnit& unit, UnitState* state, PlannedUnit* pu) {
  state->sim_object.name = unit.object.name;
  state->sim_object.mass = state->problem.object_mass;
  state->sim_object.rho = state->problem.rho;
  state->sim_object.mesh_O = state->problem.object_O;  // the start is judged on the exact mesh
  if (auto s = ApplySimOverrides(suite.sim, suite.source.empty() ? "suite" : suite.source, "/sim", &state->sim_params); !s)
    return s;
  state->sim_params.record_states = suite.snapshots;
  int max_id = -1;
  for (const auto& c : state->candidates) max_id = std::max(max_id, c.id);
  state->candidate_of_id.assign(max_id + 1, -1);
  pu->grasp_ids.clear();
  pu->epsilons.clear();
  for (size_t k = 0; k < state->candidates.size(); ++k) {
    state->candidate_of_id[state->candidates[k].id] = static_cast<int>(k);
    pu->grasp_ids.push_back(state->candidates[k].id);
    pu->epsilons.push_back(state->candidates[k].quality.epsilon);
  }
  std::sort(pu->grasp_ids.begin(), pu->grasp_ids.end());
  if (suite.snapshots) {
    SnapshotParams sp;
    sp.width = suite.image_width;
    sp.height = suite.image_height;
    auto shots = MakeSnapshotScene(state->problem.object_O, Eigen::Isometry3d::Identity(), *state->problem.gripper,
                                   nullptr, sp);
    if (shots) state->snapshots = std::move(*shots);
    else state->snapshot_setup_error = shots.error().ToString();
  }
  return Ok{};
}

// units/<key>/planned.json: everything a unit's trials and figures need, bit for bit
// (poses as matrices, not quaternions), written when planning finished; resume reloads it
// instead of planning again.
constexpr int kPlannedFormat = 2;  // 2: the shape records its fidelity (issue 13)
constexpr const char* kPlannedFile = "planned.json";

nlohmann::json MeshToJson(const TriangleMesh& m) {
  nlohmann::json v = nlohmann::json::array(), t = nlohmann::json::array();
  for (const auto& p : m.vertices) v.push_back({p.x(), p.y(), p.z()});
  for (const auto& f : m.triangles) t.push_back({f.x(), f.y(), f.z()});
  return {{"vertices", v}, {"triangles", t}};
}

TriangleMesh MeshFromJson(const nlohmann::json& j) {  // throws nlohmann::json::exception or std::domain_error
  TriangleMesh m;
  for (const auto& p : j.at("vertices"))
    m.vertices.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
  const int64_t last = static_cast<int64_t>(m.vertices.size()) - 1;
  for (const auto& f : j.at("triangles"))
    m.triangles.emplace_back(JsonToIntOrThrow(f.at(0), "triangle index", 0, last),
                             JsonToIntOrThrow(f.at(1), "triangle index", 0, last),
                             JsonToIntOrThrow(f.at(2), "triangle index", 0, last));
  return m;
}

nlohmann::json PlannedToJson(const UnitState& st, const PlannedUnit& pu) {
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& c : st.candidates) {
    nlohmann::json cj = CandidateToJson(c);
    std::vector<double> X(16);
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) X[4 * r + k] = c.X_OG.matrix()(r, k);
    cj["X_OG_matrix"] = X;  // row-major 4x4, exact
    candidates.push_back(cj);
  }
  nlohmann::json pieces = nlohmann::json::array();
  for (const auto& p : st.sim_object.shape.pieces)
    pieces.push_back({{"hull_O", MeshToJson(p.hull_O)}, {"volume", p.volume}, {"component", p.component}});
  nlohmann::json parts = nlohmann::json::array();
  for (size_t k = 0; k < st.part_meshes.size(); ++k)
    parts.push_back({{"mesh_O", MeshToJson(st.part_meshes[k])}, {"hull_O", MeshToJson(st.part_hulls[k])}});
  const auto& shape = st.sim_object.shape;
  return {{"format", kPlannedFormat},
          {"mesh_hash", st.problem.mesh_hash},
          {"info", ToJson(pu.info)},
          {"candidates", candidates},
          {"shape", {{"pieces", pieces}, {"mesh_volume", shape.mesh_volume}, {"pieces_volume", shape.pieces_volume},
                     {"added_volume_fraction", shape.added_volume_fraction}, {"volume_ratio", shape.volume_ratio},
                     {"hausdorff", shape.hausdorff}, {"budget_hausdorff", shape.budget_hausdorff},
                     {"budget_volume_ratio", shape.budget_volume_ratio}, {"budget_met", shape.budget_met},
                     {"source", shape.source}, {"warnings", shape.warnings}}},
          {"figure_parts", parts}};
}

Expected<PlannedUnit> LoadPlanStage(const Suite& suite, const SuiteUnit& unit, const std::string& out_dir,
                                    const std::string& unit_dir) {
  const std::string path = (fs::path(out_dir) / unit_dir / kPlannedFile).string();
  auto text = ReadFile(path);
  if (!text) return text.error();
  auto stale = [&](const std::string& why) { return MakeError(ErrorCode::kFileNotFound, path + ": " + why); };
  auto parsed = ParseJsonText(*text, path);
  if (!parsed) return stale(parsed.error().message);
  const nlohmann::json& j = *parsed;
  if (!j.is_object() || !j.contains("format") || j["format"] != kPlannedFormat) return stale("not a stored plan");
  auto problem = LoadUnitProblem(unit);
  if (!problem) return problem.error();
  if (!j.contains("mesh_hash") || j["mesh_hash"] != problem->mesh_hash) return stale("the mesh changed since it was planned");
  auto state = std::make_shared<UnitState>();
  state->problem = std::move(*problem);
  PlannedUnit pu;
  try {
    for (const auto& cj : j.at("candidates")) {
      auto c = CandidateFromJson(cj);
      if (!c) return stale(c.error().message);
      const auto X = cj.at("X_OG_matrix").get<std::vector<double>>();
      if (X.size() != 16) return stale("X_OG_matrix must hold 16 numbers");
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) c->X_OG.matrix()(r, k) = X[4 * r + k];
      state->candidates.push_back(std::move(*c));
    }
    const auto& shape = j.at("shape");
    for (const auto& pj : shape.at("pieces")) {
      ConvexPiece piece;
      piece.hull_O = MeshFromJson(pj.at("hull_O"));
      piece.volume = pj.at("volume").get<double>();
      piece.component = JsonToIntOrThrow(pj.at("component"), "component", -1);
      state->sim_object.shape.pieces.push_back(std::move(piece));
    }
    state->sim_object.shape.mesh_volume = shape.at("mesh_volume").get<double>();
    state->sim_object.shape.pieces_volume = shape.at("pieces_volume").get<double>();
    state->sim_object.shape.added_volume_fraction = shape.at("added_volume_fraction").get<double>();
    auto& sh = state->sim_object.shape;
    sh.volume_ratio = shape.at("volume_ratio").get<double>();
    sh.hausdorff = shape.at("hausdorff").get<double>();
    sh.budget_hausdorff = shape.at("budget_hausdorff").get<double>();
    sh.budget_volume_ratio = shape.at("budget_volume_ratio").get<double>();
    sh.budget_met = shape.at("budget_met").get<bool>();
    sh.source = shape.at("source").get<std::string>();
    sh.warnings = shape.at("warnings").get<std::vector<std::string>>();
    for (const auto& part : j.at("figure_parts")) {
      state->part_meshes.push_back(MeshFromJson(part.at("mesh_O")));
      state->part_hulls.push_back(MeshFromJson(part.at("hull_O")));
    }
    auto info = UnitResultFromJson(j.at("info"));
    if (!info) return stale(info.error().message);
    pu.info = std::move(*info);
  } catch (const std::exception& e) {  // nlohmann type errors, JsonToIntOrThrow's domain_error
    return stale(e.what());
  }
  if (auto s = CompleteUnitState(suite, unit, state.get(), &pu); !s) return s.error();
  pu.state = state;
  return pu;
}

Expected<PlannedUnit> PlanStage(const Suite& suite, const SuiteUnit& unit, const std::string& out_dir,
                                const std::string& unit_dir, PlanProgress* progress) {
  const auto t_start = Clock::now();
  auto problem = LoadUnitProblem(unit);
  if (!problem) return problem.error();

  PlanParams params;
  params.candidates = suite.candidates;
  params.seed = unit.seed;
  params.threads = 1;  // the harness parallelises across units and trials
  params.progress = progress;
  if (suite.planner.contains("mu")) params.quality.mu = suite.planner["mu"].get<double>();
  if (suite.planner.contains("edges")) params.quality.edges = suite.planner["edges"].get<int>();
  PlanLoopParams loop;
  auto strategy = ParseLoopStrategy(suite.strategy);
  if (!strategy) return strategy.error();
  loop.strategy = *strategy;
  if (suite.planner.contains("order")) {
    auto order = ParseComponentOrder(suite.planner["order"].get<std::string>());
    if (!order) return order.error();
    loop.order = *order;
  }
  if (suite.planner.contains("lambda_rel")) loop.acd.lambda_rel = suite.planner["lambda_rel"].get<double>();
  if (suite.planner.contains("max_parts")) loop.acd.max_parts = suite.planner["max_parts"].get<int>();
  auto loop_result = PlanWithDecomposition(*problem, params, loop);
  if (!loop_result) return loop_result.error();

  auto state = std::make_shared<UnitState>();
  state->problem = std::move(*problem);
  state->candidates = ChooseCandidates(loop_result->ranked, suite.grasps_per_object);
  // The planner skips the 6-D hull volume while it screens candidates (a full hull each);
  // the grasps that are simulated get it here, with the planner's own mu, rho and COM, so
  // that the volume metric is measured rather than a column of zeros.
  {
    QualityParams with_volume = params.quality;
    if (!(with_volume.mu > 0)) with_volume.mu = state->problem.gripper->profile.friction;
    if (!(with_volume.rho > 0)) with_volume.rho = state->problem.rho;
    with_volume.p_OScm_O = state->problem.object_mass.p_OScm_O;
    with_volume.compute_volume = true;
    for (GraspCandidate& c : state->candidates) {
      if (c.contacts.empty() || c.quality.volume > 0) continue;
      if (auto q = EvaluateGraspQuality(c.contacts, with_volume)) c.quality.volume = q->volume;
    }
  }
  const std::optional<Decomposition>& decomposition = loop_result->decomposition;
  if (decomposition && suite.figures)
    for (int leaf : decomposition->leaves) {
      state->part_meshes.push_back(decomposition->nodes[leaf].mesh_O);
      state->part_hulls.push_back(decomposition->nodes[leaf].hull_O);
    }

  // The simulator's collision shape: the decomposition's hulls when the loop made one, else
  // the object's own decomposition (a non-convex object must not be simulated as its hull).
  // Legacy merging until the baseline is refreshed; the fidelity is recorded either way.
  Expected<CollisionShape> shape = MakeError(ErrorCode::kInternal, "no shape");
  if (decomposition) {
    shape = MakeCollisionShape(*decomposition, CollisionShapeParams::Legacy());
  } else {
    auto d = DecomposeConvex(state->problem.object_O, PlanLoopParams::DefaultLoopAcdParams());
    shape = d ? MakeCollisionShape(*d, CollisionShapeParams::Legacy()) : MakeHullCollisionShape(state->problem.object_O);
  }
  if (!shape) return shape.error();
  state->sim_object.shape = std::move(*shape);
  PlannedUnit pu;
  if (auto s = CompleteUnitState(suite, unit, state.get(), &pu); !s) return s.error();

  // The plan summary: deterministic fields only (times go to plan.json and plan_seconds).
  int geometric = 0, feasible = 0;
  for (const auto& c : loop_result->ranked) {
    geometric += c.filters.geometric_ok();
    feasible += c.filters.feasible();
  }
  const std::string input = unit.object.mesh_path.empty() ? unit.object.scene_path : unit.object.mesh_path;
  pu.info.plan = {{"candidates_generated", static_cast<int>(loop_result->ranked.size())},
                  {"geometric_ok", geometric},
                  {"feasible", feasible},
                  {"simulated", static_cast<int>(pu.grasp_ids.size())},
                  {"planning_targets", static_cast<int>(loop_result->steps.size())},
                  {"found_feasible", loop_result->found_feasible},
                  {"decomposed", decomposition.has_value()},
                  {"collision_pieces", static_cast<int>(state->sim_object.shape.pieces.size())},
                  {"strategy", LoopStrategyName(loop.strategy)},
                  {"order", ComponentOrderName(loop.order)},
                  {"inputs", {{"mesh", RecordPath(input, suite).path},
                              {"mesh_root", RecordPath(input, suite).root},
                              {"mesh_file_hash", HashFileHex(input)},
                              {"mesh_hash", state->problem.mesh_hash},
                              {"gripper", state->problem.gripper->profile.name},
                              {"gripper_urdf_hash", HashFileHex(state->problem.gripper->profile.urdf_path)}}}};
  pu.info.warnings = state->problem.warnings;
  for (const auto& w : state->sim_object.shape.warnings) pu.info.warnings.push_back("collision shape: " + w);
  if (!state->sim_object.shape.budget_met) pu.info.warnings.push_back(FidelityBudgetNote(state->sim_object.shape));
  for (const auto& n : loop_result->notes) pu.info.warnings.push_back(n);
  const std::string abs_unit = (fs::path(out_dir) / unit_dir).string();
  if (auto s = MakeDirectories(abs_unit); !s) return s.error();
  nlohmann::json plan_json = PlanLoopToJson(*loop_result, loop);
  plan_json["simulated_candidates"] = nlohmann::json::array();
  for (const auto& c : state->candidates)
    plan_json["simulated_candidates"].push_back({{"id", c.id}, {"component", c.component},
                                                 {"force_closure", c.quality.force_closure},
                                                 {"quality", MetricsToJson(c.quality)}, {"opening", c.opening}});
  WriteFileAtomic(abs_unit + "/plan.json", plan_json.dump(1) + "\n");
  pu.info.plan_seconds = Since(t_start);
  // Last: its presence means the plan is complete (a failed write only costs a re-plan).
  WriteFileAtomic(abs_unit + "/" + kPlannedFile, PlannedToJson(*state, pu).dump() + "\n");
  pu.state = state;
  return pu;
}

// Every suite preset's verdict on one grasp (sim/preset.h); the runner is built once per unit.
nlohmann::json RunSuitePresets(const Suite& suite, const UnitState& st, const GraspCandidate& grasp,
                               const TrialRecord& rec) {
  std::shared_ptr<PresetRunner> runner;
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!st.preset_runner && st.preset_error.empty()) {
      auto presets = ResolvePresets(suite.presets, suite.asset_dir);
      auto made = presets ? PresetRunner::Make(st.problem.gripper, st.sim_object, st.sim_params, *presets)
                          : Expected<std::shared_ptr<PresetRunner>>(presets.error());
      if (made) st.preset_runner = *made;
      else st.preset_error = made.error().ToString();
    }
    runner = st.preset_runner;
  }
  if (runner) return runner->Run(grasp, rec);
  nlohmann::json out = nlohmann::json::object();
  for (const auto& name : suite.presets) out[name] = {{"verdict", "excluded"}, {"held", false}, {"detail", st.preset_error}};
  return out;
}

// The unit's soft-label setup (validation/perturb.h): its world, object and presets.
std::shared_ptr<const PerturbSetup> UnitPerturbSetup(const Suite& suite, const SuiteUnit& unit, const UnitState& st) {
  std::lock_guard<std::mutex> lock(st.mutex);
  if (!st.perturb_setup) {
    auto setup = std::make_shared<PerturbSetup>();
    setup->gripper = st.problem.gripper;
    setup->object = st.sim_object;
    setup->params = st.sim_params;
    setup->protocols = suite.protocols;
    if (st.preset_runner) setup->presets = st.preset_runner->presets();
    setup->perturb = suite.perturb;
    setup->perturb.seed = suite.seed;
    setup->gripper_name = GripperStem(unit.gripper);
    st.perturb_setup = setup;
  }
  return st.perturb_setup;
}

TrialRecord SimulateStage(const Suite& suite, const SuiteUnit& unit, const PlannedUnit& planned, int grasp_id,
                          const std::string& out_dir, const std::string& unit_dir) {
  const auto& st = *std::static_pointer_cast<const UnitState>(planned.state);
  TrialRecord rec;
  const int k = grasp_id < static_cast<int>(st.candidate_of_id.size()) ? st.candidate_of_id[grasp_id] : -1;
  if (k < 0) {
    rec.error = "grasp id " + std::to_string(grasp_id) + " is not among the planned candidates";
    return rec;
  }
  const GraspCandidate& grasp = st.candidates[k];
  std::shared_ptr<SimContext> ctx;
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    if (!st.contexts.empty()) {
      ctx = st.contexts.back();
      st.contexts.pop_back();
    }
  }
  const auto t0 = Clock::now();
  if (!ctx) {
    auto made = MakeSimContext(st.problem.gripper, st.sim_object, st.sim_params);
    if (!made) {
      rec.error = made.error().ToString();
      RecordPrediction(grasp, &rec);
      return rec;
    }
    ctx = *made;
  }
  std::vector<SimState> states;
  rec = RunTrial(*ctx, grasp, suite.protocols, suite.snapshots ? &states : nullptr);
  if (!suite.presets.empty()) rec.presets = RunSuitePresets(suite, st, grasp, rec);
  if (suite.perturb.samples > 0) rec.perturb = RunPerturbedSamples(*UnitPerturbSetup(suite, unit, st), grasp, rec);
  rec.wall_time = Since(t0);
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    st.contexts.push_back(ctx);
  }
  RecordPrediction(grasp, &rec);
  rec.component = grasp.component;
  if (states.empty()) states = rec.states;
  rec.states.clear();  // poses are in the snapshots; keep trials.jsonl small

  if (suite.snapshots) {
    const auto t1 = Clock::now();
    if (!st.snapshots) {
      rec.snapshot_error = st.snapshot_setup_error;
    } else if (!states.empty()) {
      std::vector<SnapshotFrame> frames;
      for (const auto& s : states) frames.push_back({s.label, s.X_WO, s.X_WL, s.outcome});
      char stem[64];
      std::snprintf(stem, sizeof stem, "g%04d", grasp_id);
      auto paths = RenderTrialSnapshots(*st.snapshots, frames, (fs::path(out_dir) / unit_dir).string(), stem);
      if (paths) {
        for (const auto& p : *paths) rec.snapshots.push_back((fs::path(unit_dir) / p).string());
        // The contact sheet shows the picture of how the trial ended (DecidingSnapshot).
        auto shown = ReadPng((fs::path(out_dir) / rec.snapshots[static_cast<size_t>(DecidingSnapshot(rec))]).string());
        if (shown) {
          std::lock_guard<std::mutex> lock(st.mutex);
          st.sheet_frames[grasp_id] = std::move(*shown);
        }
      } else {
        rec.snapshot_error = paths.error().ToString();
      }
    }
    const double dt = Since(t1);
    std::lock_guard<std::mutex> lock(st.mutex);
    st.snapshot_seconds += dt;
  }
  return rec;
}

void RenderStage(const Suite& suite, const SuiteUnit& unit, const PlannedUnit& planned,
                 const std::vector<TrialRecord>& trials, const std::string& out_dir, const std::string& unit_dir,
                 UnitResult* info) {
  const auto& st = *std::static_pointer_cast<const UnitState>(planned.state);
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    info->render_seconds += st.snapshot_seconds;  // snapshots were drawn inside trials
  }
  const fs::path dir = fs::path(out_dir) / unit_dir;
  if (suite.snapshots) {
    // Trials of an earlier, interrupted session have their last frame on disk only.
    std::map<int, Image> frames;
    {
      std::lock_guard<std::mutex> lock(st.mutex);
      frames = st.sheet_frames;
    }
    for (const auto& t : trials)
      if (!frames.count(t.grasp_id) && !t.snapshots.empty())
        if (auto img = ReadPng((fs::path(out_dir) / t.snapshots[static_cast<size_t>(DecidingSnapshot(t))]).string()))
          frames[t.grasp_id] = std::move(*img);
    // The sheet `render sheet` draws (WriteContactSheet), from the pictures in memory.
    std::vector<SheetEntry> entries;
    for (const auto& t : trials)
      if (frames.count(t.grasp_id)) {
        SheetEntry e;
        e.object = t.object;
        e.grasp_id = t.grasp_id;
        e.epsilon = t.epsilon;
        e.outcome = TrialOutcome(t);
        e.image = std::move(frames.at(t.grasp_id));
        entries.push_back(std::move(e));
      }
    if (entries.empty()) return;
    SheetParams sp;
    sp.columns = 4;
    sp.cell_width = 200;
    sp.title = unit.object.name + " / " + unit.gripper + ", by predicted epsilon";
    if (auto s = WriteContactSheet(std::move(entries), out_dir, sp, FigureOptions{}.dpi, (dir / "contact_sheet.png").string()))
      info->contact_sheet = (fs::path(unit_dir) / "contact_sheet.png").string();
    else
      info->warnings.push_back("contact sheet: " + s.error().ToString());
  }
}

void FiguresStage(const Suite& suite, const SuiteUnit& unit, const PlannedUnit& planned, const std::string& out_dir,
                  const std::string& unit_dir, UnitResult* info) {
  const auto& st = *std::static_pointer_cast<const UnitState>(planned.state);
  if (!suite.figures) return;
  // The figures `render decomposition` and `render grasp` draw (render/report_figures.h), at
  // the report's size.
  const FigureOptions fo = ReportFigureOptions();
  if (!st.part_meshes.empty()) {
    std::vector<std::shared_ptr<const TriangleMesh>> parts, hulls;
    for (size_t k = 0; k < st.part_meshes.size(); ++k) {
      parts.push_back(std::make_shared<TriangleMesh>(st.part_meshes[k]));
      hulls.push_back(std::make_shared<TriangleMesh>(st.part_hulls[k]));
    }
    const std::string rel = (fs::path(unit_dir) / "decomposition.png").string();
    if (auto s = WriteFigure(DecompositionFigureScene(parts, hulls), fo, (fs::path(out_dir) / rel).string()))
      info->figures.push_back(rel);
    else
      info->warnings.push_back("decomposition figure: " + s.error().ToString());
  }
  // The best-ranked simulated grasp with its contacts and friction cones.
  if (!st.candidates.empty()) {
    const GripperModel& gripper = *st.problem.gripper;
    const RenderScene scene =
        GraspFigureScene(st.problem.object_O, nullptr, gripper, st.candidates.front(), gripper.profile.friction);
    const std::string rel = (fs::path(unit_dir) / "grasp.png").string();
    if (auto s = WriteFigure(scene, fo, (fs::path(out_dir) / rel).string())) info->figures.push_back(rel);
    else info->warnings.push_back("grasp figure: " + s.error().ToString());
  }
}

}  // namespace

Expected<Pipeline> MakeDefaultPipeline() {
  Pipeline p;
  p.description = "planner (decomposition loop) + Bullet trials + OSMesa snapshots and figures";
  p.plan = PlanStage;
  p.simulate = SimulateStage;
  p.render = RenderStage;
  p.figures = FiguresStage;
  p.load_plan = LoadPlanStage;
  return p;
}

}  // namespace graspcheck
