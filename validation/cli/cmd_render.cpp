// graspcheck render KIND ...: figures for papers and README, and contact sheets of trials.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <unistd.h>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/acd.h"
#include "planner/decomposition_io.h"
#include "planner/file_io.h"
#include "planner/grasp_io.h"
#include "planner/json_util.h"
#include "planner/gripper.h"
#include "planner/scene_io.h"
#include "planner/mass_properties_robust.h"
#include "planner/mesh_io.h"
#include "render/camera.h"
#include "render/contact_sheet.h"
#include "render/figures.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/report_figures.h"
#include "render/snapshots.h"
#include "sim/trial.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/trial_verdict.h"
#include "validation/trials_jsonl.h"
#include "validation/dataset_grasps.h"
#include "validation/validate_run.h"

namespace graspcheck::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage = R"(usage: graspcheck render KIND INPUT... -o FILE.png [options]   (graspcheck render KIND -h: every flag)

kinds:
  object MESH               the mesh, shaded
  axes MESH                 the mesh (translucent) with its inertial frame: COM and principal axes
  decomposition DIR|MESH    decompose's output folder (or a mesh, decomposed here with
                            [--lambda L] [--max-parts K]): components in colours, hulls as
                            translucent shells [--no-hulls] [--hull-alpha A]
  grasp GRASPS              one grasp: object, gripper at its grasp configuration,
                            contacts with friction cones (half-angle atan mu) and inward
                            normals [--index I (file order, 0 = best)] [--gripper-alpha A].
                            GRASPS: a grasps.json, another planner's JSON/CSV or a dataset's file
                            (docs/datasets.md; --mesh MESH and --gripper G where it names none),
                            scored by closing as validate scores it
  scene SCENE.json          a scene: table, obstacles, object [--grasps GRASPS.json --index I]
  gripper [NAME|PROFILE]    a gripper (default parallel_jaw) at --opening open|closed|F (0..1)
  sheet DIR|TRIALS.jsonl    contact sheet of the trials' snapshots, ordered by predicted epsilon;
                            trials without PNGs are drawn from their recorded states (object and
                            gripper from the grasps.json under DIR, or --grasps FILE)
                            [--columns C] [--cell-width PX] [--title TEXT] [--snapshot deciding|first|last]
                            (deciding, the default: the picture at the end of the protocol
                            that decided the trial's outcome, as its caption says)

)";

struct Common {
  std::string out;
  RenderOptions options;
  PngOptions png;
  std::string view = "iso";
  std::string camera_spec;
  bool ground = true;
  LoadOptions load;
};

// Every flag of every kind; each kind declares the ones it reads (DeclareFlags).
struct RenderArgs {
  std::vector<std::string> pos;
  Common c;
  std::string units;
  bool transparent = false, no_shadows = false, no_ground = false, no_hulls = false;
  double hull_alpha = kHullAlpha;
  double lambda = 0;
  int max_parts = static_cast<int>(settings::kMaxParts.default_value);  // decompose's (planner/settings.h)
  std::string opening = "open";
  bool profile_marks = false;  // render gripper --axes
  int index = 0;
  double gripper_alpha = 0;  // default per kind
  std::string gripper, mesh, grasps, title, snapshot = "deciding";
  int columns = static_cast<int>(settings::kColumns.default_value);
  int cell_width = static_cast<int>(settings::kCellWidth.default_value);
  bool scale_given = false, lambda_given = false, gripper_alpha_given = false;
};

void DeclareFlags(const std::string& kind, Parser& p, RenderArgs& a) {
  Common& c = a.c;
  c.options.width = static_cast<int>(settings::kWidth.default_value);
  c.options.height = static_cast<int>(settings::kHeight.default_value);
  c.options.msaa_samples = static_cast<int>(settings::kSamples.default_value);
  c.options.supersample = static_cast<int>(settings::kSupersample.default_value);
  c.png.dpi = settings::kDpi.default_value;
  c.png.compression_level = static_cast<int>(settings::kCompression.default_value);
  p.Positionals("INPUT", &a.pos, "the kind's input (see graspcheck render -h)");
  p.Text("-o,--out", &c.out, "output image (required)", "FILE.png");
  p.Int("-W,--width", settings::kWidth, &c.options.width);
  p.Int("-H,--height", settings::kHeight, &c.options.height);
  p.Real("--dpi", settings::kDpi, &c.png.dpi);
  p.Text("--view", &c.view, "front, back, side, left, top, bottom or iso [default iso]", "V");
  p.Text("--camera", &c.camera_spec, "explicit camera: eye, target, up (metres), fov", "ex,ey,ez,tx,ty,tz[,ux,uy,uz[,fov]]");
  p.Real("--scale", settings::kScale, &c.load.scale, "mesh units to metres (default: metres, or the grasps.json's scale)");
  p.Choice("--units", settings::kUnits, &a.units);
  p.Int("--samples", settings::kSamples, &c.options.msaa_samples);
  p.Int("--supersample", settings::kSupersample, &c.options.supersample);
  p.Flag("--transparent", &a.transparent, "transparent background");
  p.Flag("--no-shadows", &a.no_shadows, "no shadows");
  p.Flag("--no-ground", &a.no_ground, "no ground plane");
  p.Int("--compression", settings::kCompression, &c.png.compression_level);
  if (kind == "decomposition") {
    p.Flag("--no-hulls", &a.no_hulls, "components only");
    p.Real("--hull-alpha", {"hull_alpha", a.hull_alpha, 0.0, false, 1.0, "", "hull shell opacity"}, &a.hull_alpha);
    p.Real("--lambda", settings::kLambda, &a.lambda);
    p.Int("--max-parts", settings::kMaxParts, &a.max_parts);
  }
  if (kind == "gripper") {
    p.Text("--opening", &a.opening, "open, closed or a fraction 0..1 [default open]", "open|closed|F");
    p.Flag("--axes", &a.profile_marks, "mark the palm frame (x red, y green, z blue), the approach axis (black) and the pads (orange)");
  }
  if (kind == "grasp" || kind == "scene") {
    p.Int("-i,--index", {"index", 0, 0, INT32_MAX, "", "candidate in file order (0 = best)"}, &a.index);
    p.Real("--gripper-alpha", {"gripper_alpha", kGraspGripperAlpha, 0.0, false, 1.0, "", "gripper opacity (grasp 0.45, scene 1)"},
           &a.gripper_alpha);
    p.Text("-g,--gripper", &a.gripper, "draw this gripper instead of the file's", "G");
  }
  if (kind == "grasp") p.Text("--mesh", &a.mesh, "the object mesh instead of the file's", "MESH");
  if (kind == "scene" || kind == "sheet") p.Text("--grasps", &a.grasps, "a grasps.json", "GRASPS.json");
  if (kind == "sheet") {
    p.Int("--columns", settings::kColumns, &a.columns);
    p.Int("--cell-width", settings::kCellWidth, &a.cell_width);
    p.Text("--title", &a.title, "sheet title", "TEXT");
    p.Text("--snapshot", &a.snapshot, "which picture of a trial: deciding (default), first or last", "deciding|first|last");
  }
}

// After parsing: the flags that combine.
int FinishCommon(const Parser& p, RenderArgs* a) {
  Common& c = a->c;
  if (c.out.empty()) return Fail(kExitUsage, "missing_argument: render needs --out FILE.png");
  c.options.transparent_background = a->transparent;
  c.options.shadows = !a->no_shadows;
  c.ground = !a->no_ground;
  a->scale_given = p.Given("--scale") || p.Given("--units");
  if (!a->units.empty()) c.load.scale *= *UnitScale(a->units);
  a->lambda_given = p.Given("--lambda");
  a->gripper_alpha_given = p.Given("--gripper-alpha");
  const double pixels = static_cast<double>(c.options.width) * c.options.height * c.options.supersample *
                        c.options.supersample;
  if (pixels > static_cast<double>(settings::kMaxRenderPixels.max))
    return Fail(kExitUsage, "bad_value: the image is too large: --width x --height x --supersample^2 is " +
                                std::to_string(static_cast<long long>(pixels)) + " pixels, more than " +
                                std::to_string(settings::kMaxRenderPixels.max));
  if (!NamedViewDirection(c.view)) return Fail(kExitUsage, "bad_value: " + NamedViewDirection(c.view).error().message);
  return kExitOk;
}

// Frames the scene (or uses --camera), renders and writes the PNG.
int RenderAndWrite(RenderScene scene, const Common& c) {
  FigureOptions fo;
  fo.render = c.options;
  fo.dpi = c.png.dpi;
  fo.view = c.view;
  fo.ground = c.ground;
  fo.png_compression = c.png.compression_level;
  if (!c.camera_spec.empty()) {
    auto cam = ParseCameraSpec(c.camera_spec);
    if (!cam) return Fail(kExitUsage, cam.error().ToString());
    fo.camera = *cam;
  }
  if (auto s = WriteFigure(std::move(scene), fo, c.out); !s) return Fail(s.error());
  std::printf("wrote %s (%dx%d, %g dpi)\n", c.out.c_str(), c.options.width, c.options.height, c.png.dpi);
  return kExitOk;
}

Expected<std::shared_ptr<const TriangleMesh>> Load(const std::string& path, const LoadOptions& load) {
  auto m = LoadMesh(path, load);
  if (!m) return m.error();
  for (const auto& w : m->report.warnings) std::fprintf(stderr, "graspcheck: warning: %s: %s\n", path.c_str(), w.c_str());
  return std::shared_ptr<const TriangleMesh>(std::make_shared<TriangleMesh>(std::move(m->mesh)));
}

int InputError(const Error& e) { return Fail(e); }

int RenderObject(const std::vector<std::string>& pos, const Common& c, bool axes) {
  if (pos.size() != 1) return Fail(kExitUsage, std::string("render ") + (axes ? "axes" : "object") + ": give one MESH");
  auto mesh = Load(pos[0], c.load);
  if (!mesh) return InputError(mesh.error());
  if (axes) {
    std::vector<std::string> warnings;
    auto mass = ComputeMassPropertiesRobust(**mesh, &warnings);
    if (!mass) return InputError(mass.error());
    for (const auto& w : warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
    return RenderAndWrite(AxesFigureScene(**mesh, mass->mass), c);
  }
  return RenderAndWrite(ObjectFigureScene(**mesh), c);
}

// Component and hull OBJs of a decomposition folder: the order of decomposition.json when it
// names them, else file-name order; files whose name contains "hull" are hulls. A
// decomposition.json nested beyond the JSON limit is an error (the walk below recurses); one
// that is not JSON is ignored, as before.
Status FindDecompositionFiles(const fs::path& dir, std::vector<std::string>* components, std::vector<std::string>* hulls) {
  std::vector<std::string> named;
  auto text = ReadFile((dir / "decomposition.json").string());
  if (text) {
    auto parsed = ParseJsonText(*text, (dir / "decomposition.json").string());
    if (!parsed && parsed.error().code == ErrorCode::kLimitExceeded) return parsed.error();
    const nlohmann::json j = parsed ? std::move(*parsed) : nlohmann::json(nlohmann::json::value_t::discarded);
    std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& v) {
      if (v.is_string()) {
        const std::string s = v.get<std::string>();
        if (s.size() > 4 && s.substr(s.size() - 4) == ".obj") named.push_back(s);
      } else if (v.is_structured()) {
        for (const auto& e : v) walk(e);
      }
    };
    if (!j.is_discarded()) walk(j);
  }
  std::vector<std::string> files;
  for (int k = 0; fs::exists(dir / ComponentObjName(k)); ++k) {
    components->push_back((dir / ComponentObjName(k)).string());
    if (fs::exists(dir / ComponentHullObjName(k))) hulls->push_back((dir / ComponentHullObjName(k)).string());
  }
  if (!components->empty()) return Ok{};
  for (const auto& s : named) {
    const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : dir / s;
    if (fs::exists(p) && std::find(files.begin(), files.end(), p.string()) == files.end()) files.push_back(p.string());
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".obj") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  for (const auto& f : files) {
    const std::string name = fs::path(f).filename().string();
    (name.find("hull") != std::string::npos ? hulls : components)->push_back(f);
  }
  return Ok{};
}

int RenderDecomposition(const std::vector<std::string>& pos, const RenderArgs& a, const Common& c, bool hulls_on,
                        double hull_alpha) {
  if (pos.size() != 1) return Fail(kExitUsage, "render decomposition: give decompose's output folder or a mesh");
  std::vector<std::shared_ptr<const TriangleMesh>> comps, hulls;
  if (!fs::is_directory(pos[0])) {
    auto mesh = Load(pos[0], c.load);
    if (!mesh) return InputError(mesh.error());
    AcdParams params;
    params.lambda = a.lambda;
    params.lambda_rel = a.lambda_given ? 0.0 : settings::kLambdaRel.default_value;  // as decompose
    params.max_parts = a.max_parts;
    auto d = DecomposeConvex(**mesh, params);
    if (!d) return InputError(d.error());
    for (int leaf : d->leaves) {
      comps.push_back(std::make_shared<TriangleMesh>(d->nodes[leaf].mesh_O));
      if (hulls_on) hulls.push_back(std::make_shared<TriangleMesh>(d->nodes[leaf].hull_O));
    }
    std::printf("%zu components (lambda %.4g m, %.3f s)\n", comps.size(), d->lambda_used, d->seconds);
    return RenderAndWrite(DecompositionFigureScene(comps, hulls, hull_alpha), c);
  }
  std::vector<std::string> comp_files, hull_files;
  if (Status st = FindDecompositionFiles(pos[0], &comp_files, &hull_files); !st.ok()) return Fail(st.error());
  if (comp_files.empty() && hull_files.empty())
    return Fail(kExitInputError, "render decomposition: no component OBJ files in " + pos[0]);
  for (const auto& f : comp_files) {
    auto m = Load(f, c.load);
    if (!m) return InputError(m.error());
    comps.push_back(*m);
  }
  if (hulls_on)
    for (const auto& f : hull_files) {
      auto m = Load(f, c.load);
      if (!m) return InputError(m.error());
      hulls.push_back(*m);
    }
  std::printf("%zu components, %zu hulls\n", comps.size(), hulls.size());
  return RenderAndWrite(DecompositionFigureScene(comps, hulls, hull_alpha), c);
}

int RenderGripper(const std::vector<std::string>& pos, const RenderArgs& a, const Common& c) {
  if (pos.size() > 1) return Fail(kExitUsage, "render gripper: give at most one gripper name or profile");
  auto model = LoadGripper(pos.empty() ? "parallel_jaw" : pos[0]);
  if (!model) return InputError(model.error());
  for (const auto& w : model->warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  const std::string& opening = a.opening;
  const GripperConfiguration q_open = OpenConfiguration(*model), q_closed = ClosedConfiguration(*model);
  GripperConfiguration q = q_open;
  if (opening == "closed") {
    q = q_closed;
  } else if (opening != "open") {
    char* end = nullptr;
    const double f = std::strtod(opening.c_str(), &end);
    if (opening.empty() || *end != '\0' || !(f >= 0 && f <= 1))
      return Fail(kExitUsage, "bad_value: render gripper: --opening is open, closed or a fraction 0..1, got '" + opening + "'");
    q = q_closed + f * (q_open - q_closed);
  }
  std::vector<std::string> warnings;
  RenderScene scene = GripperFigureScene(*model, q, a.profile_marks, &warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  return RenderAndWrite(std::move(scene), c);
}

// The grasp --index picks from a grasps.json, the gripper that draws it (--gripper, else the
// file's) and the friction coefficient its cones show (the plan's mu, else the gripper's).
struct ChosenGrasp {
  GraspCandidate grasp;
  std::unique_ptr<GripperModel> gripper;
  double mu = 0;
};

int ChooseGrasp(const GraspFile& file, long index, const std::string& gripper_override, ChosenGrasp* out) {
  if (index < 0 || index >= static_cast<long>(file.candidates.size()))
    return Fail(kExitUsage, "render: --index " + std::to_string(index) + " is out of range (the file has " +
                                std::to_string(file.candidates.size()) + " candidates)");
  const GraspCandidate& g = file.candidates[index];
  const std::string gripper_name = !gripper_override.empty() ? gripper_override
                                   : !file.info.gripper_profile.empty() ? file.info.gripper_profile
                                                                        : file.info.gripper_name;
  auto model = LoadGripper(gripper_name.empty() ? "parallel_jaw" : gripper_name);
  if (!model) return InputError(model.error());
  double mu = model->profile.friction;
  if (file.info.params.contains("quality") && file.info.params["quality"].contains("mu") &&
      file.info.params["quality"]["mu"].is_number() && file.info.params["quality"]["mu"].get<double>() > 0)
    mu = file.info.params["quality"]["mu"].get<double>();
  std::printf("grasp %ld (id %d): %zu contacts, mu %.3g, force closure %s, epsilon %.4g\n", index, g.id, g.contacts.size(),
              mu, g.quality.force_closure ? "yes" : "no", g.quality.epsilon);
  out->grasp = g;
  out->gripper = std::make_unique<GripperModel>(std::move(*model));
  out->mu = mu;
  return kExitOk;
}

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
}

std::string ResolveNextTo(const std::string& base_file, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path p = fs::path(base_file).parent_path() / path;
  return fs::exists(p) ? p.string() : path;
}

// Another planner's grasps (docs/grasps_format.md) or a dataset's file (docs/datasets.md), read
// and scored by closing as validate reads them (MakeValidationJob), drawn like a planned grasp.
int RenderImportedGrasp(const std::string& path, const RenderArgs& a, const Common& c, double alpha) {
  ValidationInputs in;
  in.grasps_path = path;
  in.object_path = a.mesh;
  if (a.scale_given) in.object_scale = c.load.scale;
  in.gripper = a.gripper;
  in.collision = "hull";  // the figure needs no decomposition
  in.max_grasps = a.index + 1;
  std::vector<std::string> notes;
  auto job = MakeValidationJob(in, SimParams{}, &notes);
  if (!job) return InputError(job.error());
  if (a.index >= static_cast<int>(job->grasps.size()))
    return Fail(kExitUsage, "render: --index " + std::to_string(a.index) + " is out of range (the file has " +
                                std::to_string(job->grasps.size()) + " grasps)");
  std::vector<std::string> warnings;
  RenderScene scene = GraspFigureScene(job->object_O, nullptr, *job->gripper, job->grasps[a.index],
                                       job->gripper->profile.friction, alpha, &warnings);
  PrintWarnings(warnings);
  return RenderAndWrite(std::move(scene), c);
}

int RenderGraspFigure(const std::vector<std::string>& pos, const RenderArgs& a, const Common& c) {
  if (pos.size() != 1) return Fail(kExitUsage, "render grasp: give one grasps file");
  const double alpha = a.gripper_alpha_given ? a.gripper_alpha : kGraspGripperAlpha;
  const std::string ext = fs::path(pos[0]).extension().string();
  if (!DetectDatasetFormat(pos[0]).empty() || ext == ".csv") return RenderImportedGrasp(pos[0], a, c, alpha);
  auto file = ReadGraspFile(pos[0]);
  if (!file && ext == ".json" && !a.mesh.empty()) return RenderImportedGrasp(pos[0], a, c, alpha);  // other planners' JSON
  if (!file) return InputError(file.error());
  LoadOptions load = c.load;
  if (!a.scale_given) load.scale = file->info.object.scale;
  std::optional<Scene> planning_scene;
  const std::string mesh_path = !a.mesh.empty() ? a.mesh : ResolveNextTo(pos[0], file->info.object.mesh_path);
  if (!file->info.scene_path.empty()) {
    auto s = LoadScene(ResolveNextTo(pos[0], file->info.scene_path));
    if (s) {
      planning_scene = std::move(*s);
    } else {
      std::fprintf(stderr, "graspcheck: warning: scene %s: %s; drawing the object alone\n", file->info.scene_path.c_str(),
                   s.error().ToString().c_str());
    }
  }
  auto mesh = Load(mesh_path, load);
  if (!mesh) return InputError(mesh.error());
  // The object the grasps were planned on, at its recorded scale (a --scale or --mesh the user
  // gives is theirs to choose).
  if (!a.scale_given && a.mesh.empty())
    if (auto st = CheckObjectHash(file->info.object, HashMesh(**mesh), mesh_path); !st) return InputError(st.error());
  ChosenGrasp chosen;
  if (int rc = ChooseGrasp(*file, a.index, a.gripper, &chosen); rc != kExitOk) return rc;
  std::vector<std::string> warnings;
  RenderScene scene = GraspFigureScene(**mesh, planning_scene ? &*planning_scene : nullptr, *chosen.gripper, chosen.grasp,
                                       chosen.mu, alpha, &warnings);
  PrintWarnings(warnings);
  return RenderAndWrite(std::move(scene), c);
}

int RenderSceneFigure(const std::vector<std::string>& pos, const RenderArgs& a, const Common& c) {
  if (pos.size() != 1) return Fail(kExitUsage, "render scene: give one scene file");
  auto s = LoadScene(pos[0]);
  if (!s) return InputError(s.error());
  LoadOptions load = c.load;
  if (!a.scale_given) load.scale = s->object_scale;
  auto mesh = Load(s->object_path, load);
  if (!mesh) return InputError(mesh.error());
  ChosenGrasp chosen;
  if (!a.grasps.empty()) {
    auto file = ReadGraspFile(a.grasps);
    if (!file) return InputError(file.error());
    if (int rc = ChooseGrasp(*file, a.index, a.gripper, &chosen); rc != kExitOk) return rc;
  }
  std::vector<std::string> warnings;
  RenderScene scene = SceneFigureScene(*s, **mesh, chosen.gripper.get(), chosen.gripper ? &chosen.grasp : nullptr, chosen.mu,
                                       a.gripper_alpha_given ? a.gripper_alpha : 1.0, &warnings);
  PrintWarnings(warnings);
  std::printf("scene %s: %zu obstacles%s\n", s->name.c_str(), s->obstacles.size(), s->has_table ? ", table" : "");
  return RenderAndWrite(std::move(scene), c);
}

// The recorded state a sheet shows for --snapshot deciding (the one labelled with the protocol
// that decided the outcome, else the last) or last.
const SimState& DecidingOrLastState(const TrialRecord& r, const std::string& which) {
  if (const ProtocolResult* p = which == "deciding" ? DecidingProtocol(r) : nullptr)
    for (const auto& st : r.states)
      if (st.label == p->protocol) return st;
  return r.states.back();
}

// Objects of a results folder: every grasps.json found under it (or given), by object name.
struct SheetObject {
  GraspFileInfo info;
  std::string grasps_path;
  std::unique_ptr<SnapshotScene> scene;
  std::unique_ptr<GripperModel> gripper;
  bool tried = false;
};

void FindGraspFiles(const fs::path& root, int depth, std::map<std::string, SheetObject>* objects) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (e.is_directory() && depth > 0) FindGraspFiles(e.path(), depth - 1, objects);
    if (e.path().filename() != "grasps.json") continue;
    auto file = ReadGraspFile(e.path().string());
    if (!file) continue;
    SheetObject& o = (*objects)[file->info.object.name];
    if (o.grasps_path.empty()) {
      o.info = file->info;
      o.grasps_path = e.path().string();
    }
  }
}

// Renders the state from the trial record when its PNG is missing (validate ran without
// --snapshots). The object and gripper come from the grasps.json of the trial's object.
std::string RenderStateSnapshot(const TrialRecord& r, const SimState& st, SheetObject* o, const fs::path& tmp_dir) {
  if (!o->tried) {
    o->tried = true;
    LoadOptions load;
    load.scale = o->info.object.scale;
    auto mesh = LoadMesh(ResolveNextTo(o->grasps_path, o->info.object.mesh_path), load);
    auto gripper = LoadGripper(!o->info.gripper_profile.empty() ? o->info.gripper_profile : o->info.gripper_name);
    if (!mesh || !gripper) return "";
    o->gripper = std::make_unique<GripperModel>(std::move(*gripper));
    SnapshotParams p;
    auto s = MakeSnapshotScene(mesh->mesh, Eigen::Isometry3d::Identity(), *o->gripper, nullptr, p);
    if (s) o->scene = std::make_unique<SnapshotScene>(std::move(*s));
  }
  if (!o->scene) return "";
  SnapshotFrame f;
  f.label = st.label;
  f.X_WO = st.X_WO;
  f.X_WL = st.X_WL.size() == o->gripper->links.size() ? st.X_WL
                                                       : GripperLinkPosesInWorld(*o->gripper, st.X_WG, st.q);
  f.outcome = st.outcome;
  auto renderer = ThreadRenderer();
  if (!renderer) return "";
  auto img = RenderSnapshot(**renderer, *o->scene, f);
  if (!img) return "";
  const std::string path = (tmp_dir / (r.object + "_" + std::to_string(r.grasp_id) + ".png")).string();
  PngOptions po;
  po.compression_level = 1;
  return WritePng(*img, path, po).ok() ? path : "";
}

int RenderSheet(const std::vector<std::string>& pos, const RenderArgs& a, const Common& c) {
  if (pos.size() != 1) return Fail(kExitUsage, "render sheet: give a results folder or its trials.jsonl");
  fs::path trials = pos[0];
  if (fs::is_directory(trials)) trials /= "trials.jsonl";
  const fs::path root = trials.parent_path().empty() ? fs::path(".") : trials.parent_path();
  if (!fs::is_regular_file(trials)) return Fail(kExitInputError, "render sheet: cannot read " + trials.string());
  std::vector<std::string> warnings;
  auto read = ReadTrialsJsonl(trials.string(), &warnings);
  if (!read) return InputError(read.error());
  for (const auto& w : warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  const std::vector<TrialRecord>& records = *read;
  if (records.empty()) return Fail(kExitInputError, "render sheet: no trials in " + trials.string());
  const std::string& which = a.snapshot;
  if (which != "deciding" && which != "first" && which != "last")
    return Fail(kExitUsage, "render sheet: --snapshot must be deciding, first or last, not " + which);
  std::map<std::string, SheetObject> objects;
  if (!a.grasps.empty()) {
    auto file = ReadGraspFile(a.grasps);
    if (!file) return InputError(file.error());
    objects[file->info.object.name].info = file->info;
    objects[file->info.object.name].grasps_path = a.grasps;
  }
  FindGraspFiles(root, 3, &objects);
  const fs::path tmp = fs::temp_directory_path() / ("graspcheck_sheet_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::create_directories(tmp, ec);
  std::vector<SheetEntry> entries;
  int rendered = 0;
  for (const auto& r : records) {
    SheetEntry e;
    e.object = r.object;
    e.grasp_id = r.grasp_id;
    e.epsilon = r.epsilon;
    e.outcome = TrialOutcome(r);
    if (!r.snapshots.empty()) {
      e.snapshot_png = which == "first" ? r.snapshots.front()
                       : which == "last" ? r.snapshots.back()
                                         : r.snapshots[static_cast<size_t>(DecidingSnapshot(r))];
    } else if (!r.states.empty() && objects.count(r.object)) {
      e.snapshot_png = RenderStateSnapshot(r, which == "first" ? r.states.front() : DecidingOrLastState(r, which), &objects[r.object], tmp);
      rendered += !e.snapshot_png.empty();
    }
    entries.push_back(std::move(e));
  }
  SheetParams sp;
  sp.columns = a.columns;
  sp.cell_width = a.cell_width;
  sp.title = a.title;
  int missing = 0;
  const size_t n = entries.size();
  auto s = WriteContactSheet(std::move(entries), root.string(), sp, c.png.dpi, c.out, &missing);
  fs::remove_all(tmp, ec);
  if (!s) return Fail(s.error());
  std::printf("wrote %s (%zu trials ordered by predicted epsilon; %d rendered from recorded states, %d without a picture)\n",
              c.out.c_str(), n, rendered, missing);
  return kExitOk;
}

int RunRender(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::printf("%s", kUsage);
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string kind = args[0];
  const std::vector<std::string> kinds = {"object", "axes", "decomposition", "grasp", "scene", "gripper", "sheet"};
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    return Fail(kExitUsage, "bad_value: render: unknown kind '" + kind +
                                "' (object, axes, decomposition, grasp, scene, gripper, sheet)\n" + kUsage);
  RenderArgs a;
  Parser p("render " + kind, kUsage);
  DeclareFlags(kind, p, a);
  if (int rc = p.Parse(std::vector<std::string>(args.begin() + 1, args.end())); rc >= 0) return rc;
  if (int rc = FinishCommon(p, &a); rc != kExitOk) return rc;
  const Common& c = a.c;
  const auto& pos = a.pos;
  if (kind == "object") return RenderObject(pos, c, false);
  if (kind == "axes") return RenderObject(pos, c, true);
  if (kind == "decomposition") return RenderDecomposition(pos, a, c, !a.no_hulls, a.hull_alpha);
  if (kind == "gripper") return RenderGripper(pos, a, c);
  if (kind == "grasp") return RenderGraspFigure(pos, a, c);
  if (kind == "scene") return RenderSceneFigure(pos, a, c);
  return RenderSheet(pos, a, c);
}

}  // namespace

GRASPCHECK_COMMAND("render", "offscreen figures (object, axes, decomposition, grasp, scene) and contact sheets", RunRender);

}  // namespace graspcheck::cli
