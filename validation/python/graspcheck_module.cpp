// graspcheck._core: the library's calls for Python (docs/python.md). A front-end like the CLI:
// it converts arrays and options to the library's structs, calls the same function the
// matching command calls, and converts back. Long calls run with the GIL released. A library
// Error becomes graspcheck.Error with .code (ErrorCodeName, e.g. "file_not_found") and .message.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "planner/error.h"
#include "planner/grasp_io.h"
#include "planner/gripper.h"
#include "planner/mass_properties_robust.h"
#include "planner/mesh_io.h"
#include "planner/metrics.h"
#include "planner/plan.h"
#include "planner/quality.h"
#include "planner/quality_input.h"
#include "planner/scene_io.h"
#include "planner/settings.h"
#include "planner/strings.h"
#include "planner/version.h"
#include "render/figures.h"
#include "render/report_figures.h"
#include "sim/simulate.h"
#include "validation/dataset_grasps.h"
#include "validation/trials_jsonl.h"
#include "validation/validate_run.h"

namespace py = pybind11;

namespace graspcheck {
namespace {

// Carries a library Error through C++ to the translator below.
struct LibraryError : std::exception {
  Error error;
  explicit LibraryError(Error e) : error(std::move(e)) {}
  const char* what() const noexcept override { return error.message.c_str(); }
};

PyObject* g_error_type = nullptr;

template <typename T>
T Unwrap(Expected<T> e) {
  if (!e) throw LibraryError(e.error());
  return std::move(e).value();
}
void Check(const Status& s) {
  if (!s) throw LibraryError(s.error());
}
[[noreturn]] void Invalid(const std::string& message) { throw LibraryError(MakeError(ErrorCode::kInvalidArgument, message)); }

template <typename Json>
py::object JsonToPython(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> Vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}
py::array_t<double> Mat3(const Eigen::Matrix3d& m) {
  py::array_t<double> a({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.mutable_at(r, c) = m(r, c);
  return a;
}
py::array_t<double> Poses(const std::vector<Eigen::Isometry3d>& X) {
  py::array_t<double> a({static_cast<py::ssize_t>(X.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto m = a.mutable_unchecked<3>();
  for (size_t k = 0; k < X.size(); ++k)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(k, r, c) = X[k].matrix()(r, c);
  return a;
}
std::vector<Eigen::Isometry3d> PosesFrom(const Doubles& poses) {
  if (poses.ndim() != 3 || poses.shape(1) != 4 || poses.shape(2) != 4) Invalid("poses must be an N x 4 x 4 array (X_OG)");
  auto p = poses.unchecked<3>();
  std::vector<Eigen::Isometry3d> out(poses.shape(0));
  for (py::ssize_t k = 0; k < poses.shape(0); ++k) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = p(k, r, c);
    out[k].matrix() = m;
  }
  return out;
}
template <typename T>
py::array_t<T> Column(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}
py::array Bools(const std::vector<bool>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

// As the commands do: --scale times the --units factor.
LoadOptions Load(double scale, const std::string& units) {
  LoadOptions o;
  o.scale = scale;
  if (!units.empty()) o.scale *= Unwrap(UnitScale(units));
  return o;
}

// ---------------------------------------------------------------------------------------

py::tuple PyLoadMesh(const std::string& path, double scale, const std::string& units) {
  LoadedMesh loaded;
  {
    py::gil_scoped_release release;
    loaded = Unwrap(LoadMesh(path, Load(scale, units)));
  }
  const TriangleMesh& m = loaded.mesh;
  py::array_t<double> V({static_cast<py::ssize_t>(m.num_vertices()), py::ssize_t{3}});
  py::array_t<int32_t> F({static_cast<py::ssize_t>(m.num_triangles()), py::ssize_t{3}});
  auto v = V.mutable_unchecked<2>();
  auto f = F.mutable_unchecked<2>();
  for (size_t i = 0; i < m.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) v(i, k) = m.vertices[i][k];
  for (size_t i = 0; i < m.num_triangles(); ++i)
    for (int k = 0; k < 3; ++k) f(i, k) = m.triangles[i][k];
  return py::make_tuple(V, F);
}

py::dict PyMassProperties(const std::string& path, double scale, const std::string& units) {
  std::vector<std::string> warnings;
  RobustMassProperties mp;
  {
    py::gil_scoped_release release;
    LoadedMesh loaded = Unwrap(LoadMesh(path, Load(scale, units)));
    warnings = loaded.report.warnings;
    mp = Unwrap(ComputeMassPropertiesRobust(loaded.mesh, &warnings));
  }
  py::dict d;
  d["volume"] = mp.mass.volume;
  d["center_of_mass"] = Vec3(mp.mass.p_OScm_O);
  d["inertia"] = Mat3(mp.mass.I_Scm_O);
  d["principal_moments"] = Vec3(mp.mass.principal_moments);
  d["principal_axes"] = Mat3(mp.mass.R_OP);  // columns
  d["source"] = MassPropertiesSourceName(mp.source);
  d["warnings"] = warnings;
  return d;
}

// `graspcheck quality`: the arrays become the command's JSON input, read by the same reader
// (its defaults and checks) and reported by the same report.
py::dict PyQuality(const py::dict& contacts, double mu, const Doubles& com, double rho, int edges,
                   const std::string& model, double torsional, bool reference, bool volume) {
  if (!contacts.contains("position") || !contacts.contains("normal"))
    Invalid("contacts must hold 'position' and 'normal' (k x 3 arrays)");
  Doubles p = contacts["position"].cast<Doubles>();
  Doubles n = contacts["normal"].cast<Doubles>();
  if (p.ndim() != 2 || p.shape(1) != 3 || n.ndim() != 2 || n.shape(1) != 3 || p.shape(0) != n.shape(0))
    Invalid("contacts 'position' and 'normal' must be k x 3 arrays of the same k");
  if (com.size() != 3) Invalid("com must hold 3 numbers");
  const py::ssize_t k = p.shape(0);
  nlohmann::json cs = nlohmann::json::array();
  for (py::ssize_t i = 0; i < k; ++i)
    cs.push_back({{"position", {p.at(i, 0), p.at(i, 1), p.at(i, 2)}}, {"normal", {n.at(i, 0), n.at(i, 1), n.at(i, 2)}}});
  if (contacts.contains("finger")) {
    auto f = contacts["finger"].cast<py::array_t<int, py::array::forcecast>>();
    if (f.size() != k) Invalid("contacts 'finger' must have one entry per contact");
    for (py::ssize_t i = 0; i < k; ++i) cs[i]["finger"] = f.at(i);
  }
  if (contacts.contains("weight")) {
    Doubles w = contacts["weight"].cast<Doubles>();
    if (w.size() != k) Invalid("contacts 'weight' must have one entry per contact");
    for (py::ssize_t i = 0; i < k; ++i) cs[i]["weight"] = w.at(i);
  }
  const nlohmann::json doc = {{"mu", mu},       {"com", {com.at(0), com.at(1), com.at(2)}},
                              {"rho", rho},     {"edges", edges},
                              {"model", model}, {"torsional", torsional},
                              {"contacts", cs}};
  QualityInput in = Unwrap(QualityInputFromJson(doc));
  in.params.use_reference_epsilon = reference;
  in.params.compute_volume = volume;
  GraspQuality q;
  {
    py::gil_scoped_release release;
    q = Unwrap(EvaluateGraspQuality(in.contacts, in.params));
  }
  return JsonToPython(QualityReportJson(in, q)).cast<py::dict>();
}

// The defaults of every setting (planner/settings.h, docs/cli.md), by key: the module's
// defaults are the commands'.
py::dict PyDefaults() {
  py::dict d;
  for (const IntSetting& s : AllIntSettings()) d[s.key] = s.default_value;
  for (const RealSetting& s : AllRealSettings()) d[s.key] = s.default_value;
  for (const ChoiceSetting& s : AllChoiceSettings()) d[s.key] = s.default_value;
  return d;
}

// The columns of a list of candidates, in the list's order.
py::dict CandidateColumns(const std::vector<GraspCandidate>& cs) {
  std::vector<Eigen::Isometry3d> X;
  std::vector<int> id, rank, component;
  std::vector<double> opening, score;
  std::vector<std::vector<double>> metric(Metrics().size());
  std::vector<bool> force_closure, feasible, geometric_ok;
  std::vector<std::string> contacts, collision, reachability, fc, reason;
  std::vector<int> num_contacts;
  for (const auto& c : cs) {
    X.push_back(c.X_OG);
    id.push_back(c.id);
    rank.push_back(c.rank);
    component.push_back(c.component);
    opening.push_back(c.opening);
    score.push_back(c.score);
    for (size_t m = 0; m < Metrics().size(); ++m) metric[m].push_back(c.quality.*Metrics()[m].value);
    force_closure.push_back(c.quality.force_closure);
    feasible.push_back(c.filters.feasible());
    geometric_ok.push_back(c.filters.geometric_ok());
    contacts.push_back(VerdictName(c.filters.contacts));
    collision.push_back(VerdictName(c.filters.collision));
    reachability.push_back(VerdictName(c.filters.reachability));
    fc.push_back(VerdictName(c.filters.force_closure));
    reason.push_back(c.filters.reason);
    num_contacts.push_back(static_cast<int>(c.contacts.size()));
  }
  py::dict d;
  d["X_OG"] = Poses(X);
  d["id"] = Column(id);
  d["rank"] = Column(rank);
  d["component"] = Column(component);
  d["opening"] = Column(opening);
  d["score"] = Column(score);
  for (size_t m = 0; m < Metrics().size(); ++m) d[Metrics()[m].name] = Column(metric[m]);
  d["force_closure"] = Bools(force_closure);
  d["feasible"] = Bools(feasible);
  d["geometric_ok"] = Bools(geometric_ok);
  d["contacts_verdict"] = contacts;
  d["collision_verdict"] = collision;
  d["reachability_verdict"] = reachability;
  d["force_closure_verdict"] = fc;
  d["reason"] = reason;
  d["num_contacts"] = Column(num_contacts);
  return d;
}

// `graspcheck plan MESH` without --decompose: MakePlanningProblem, then PlanGrasps on the
// whole object, with the command's defaults.
py::dict PyPlan(const std::string& mesh, const std::string& gripper, int candidates, uint64_t seed, double mu,
                int edges, const std::string& contact_model, double scale, const std::string& units, int threads,
                const std::string& sampling) {
  PlanParams params;
  if (sampling == "seed") {
    params = SeedFramePlanParams(params);
  } else if (sampling != "extent") {
    Invalid("sampling must be extent or seed, not '" + sampling + "'");
  }
  params.candidates = candidates;
  params.seed = seed;
  params.quality.mu = mu;
  params.quality.edges = edges;
  params.quality.model = Unwrap(ParseContactModel(contact_model));
  params.threads = threads;
  Check(CheckSetting(settings::kCandidates, candidates, "candidates"));
  Check(CheckSetting(settings::kEdges, edges, "edges"));
  Check(CheckSetting(settings::kThreads, threads, "threads"));
  Scene scene = IsSceneFile(mesh) ? Unwrap(LoadScene(mesh)) : SceneFromMesh(mesh);
  if (!gripper.empty()) scene.gripper = gripper;
  PlanResult result;
  std::vector<std::string> warnings;
  {
    py::gil_scoped_release release;
    PlanningProblem problem = Unwrap(MakePlanningProblem(scene, Load(scale, units)));
    warnings = problem.warnings;
    result = PlanGrasps(problem, PlanTarget{&problem.object_O, problem.object_mass, -1}, params);
  }
  py::dict d = CandidateColumns(result.candidates);
  py::dict out;
  out["grasps"] = d;
  out["counts"] = JsonToPython(CountsToJson(result.counts));
  out["params"] = JsonToPython(result.params);
  out["seconds"] = result.seconds;
  out["gripper_too_small"] = result.gripper_too_small;
  out["warnings"] = warnings;
  out["notes"] = result.notes;
  return out;
}

// Another planner's grasps file (JSON or CSV, docs/grasps_format.md), or a grasps.json.
py::dict PyReadGrasps(const std::string& path) {
  std::vector<GraspCandidate> cs;
  {
    py::gil_scoped_release release;
    cs = Unwrap(ReadExternalGrasps(path));
  }
  return CandidateColumns(cs);
}

// A dataset's grasp file (docs/datasets.md), read by the reader `graspcheck validate` uses: the
// poses in the file's frame, its labels and object, and with a gripper the palm poses
// ImportedCandidates gives the simulator.
py::dict PyReadDataset(const std::string& path, const std::string& format, const std::string& gripper,
                       const std::string& frame) {
  DatasetGrasps d;
  std::vector<Eigen::Isometry3d> X_OG;
  {
    py::gil_scoped_release release;
    d = Unwrap(ReadDatasetGrasps(path, format));
    if (!gripper.empty()) {
      const GripperModel model = Unwrap(LoadGripper(gripper));
      for (const auto& c : Unwrap(ImportedCandidates(d, model, frame))) X_OG.push_back(c.X_OG);
    }
  }
  py::dict out;
  out["format"] = d.format;
  out["frame"] = d.frame;
  out["X_OA"] = Poses(d.X_OA);
  if (!gripper.empty()) out["X_OG"] = Poses(X_OG);
  const double nan = std::nan("");
  auto column = [&](const std::vector<double>& v) {
    std::vector<double> c(d.X_OA.size(), nan);
    for (size_t k = 0; k < c.size() && k < v.size(); ++k) c[k] = v[k];
    return Column(c);
  };
  out["width"] = column(d.width);
  out["label_name"] = d.label_name;
  out["label"] = column(d.label);
  out["graded_name"] = d.graded_name;
  out["graded"] = column(d.graded);
  out["names"] = d.names;
  out["gripper"] = d.gripper;
  out["object"] = JsonToPython(ObjectDescriptionToJson(d.object));
  return out;
}

// `graspcheck validate GRASPS --object MESH --gripper G` for poses in memory: the same job
// (MakeValidationJob) and runner (RunValidation). Returns (records as JSON texts, notes).
py::tuple PyValidate(const std::string& mesh, const std::string& gripper, const Doubles& poses,
                     const std::vector<double>& openings, const std::vector<std::string>& protocols, int jobs,
                     double scale, const std::string& collision, const py::dict& sim) {
  const std::vector<Eigen::Isometry3d> X = PosesFrom(poses);
  if (!openings.empty() && openings.size() != X.size()) Invalid("openings must have one entry per pose");
  Check(CheckSetting(settings::kJobs, jobs, "jobs"));
  std::vector<GraspCandidate> grasps(X.size());
  for (size_t k = 0; k < X.size(); ++k) {
    grasps[k].id = static_cast<int>(k);
    grasps[k].X_OG = X[k];
    grasps[k].opening = openings.empty() ? -1.0 : openings[k];  // as ReadExternalGrasps: -1 = not given
  }
  SimParams params;
  auto number = [&](const char* key, double fallback) { return sim.contains(key) ? sim[key].cast<double>() : fallback; };
  params.world.time_step = number("time_step", params.world.time_step);
  params.world.solver_iterations = static_cast<int>(number("iterations", params.world.solver_iterations));
  params.material.density = number("density", params.material.density);
  params.material.mass_override = number("mass", 0.0);
  params.material.friction = number("friction", -1.0);
  params.material.grip_force = number("grip_force", -1.0);
  const std::vector<std::string> chosen = protocols.empty() ? SplitList(settings::kProtocols.default_value) : protocols;
  Check(CheckProtocols(chosen));
  Scene scene = SceneFromMesh(mesh, scale);
  scene.gripper = gripper;
  std::vector<std::string> notes, lines;
  {
    py::gil_scoped_release release;
    ValidationJob job = Unwrap(MakeValidationJob(scene, std::move(grasps), collision, params, &notes));
    job.protocols = chosen;
    ValidateOptions opt;
    opt.jobs = jobs;
    opt.keep_states = false;
    ValidateSummary sum = Unwrap(RunValidation(job, opt));
    for (const auto& r : sum.records) lines.push_back(ToJson(r).dump());
  }
  return py::make_tuple(lines, notes);
}

// A trials.jsonl read by the one reader and its torn-line rule (validation/trials_jsonl.h):
// (each record's line, warnings). A torn last line is left out with a warning; damage anywhere
// else is unreadable_format; a missing file is file_not_found (as `render sheet` has it).
py::tuple PyReadTrials(const std::string& path) {
  TrialsJournal journal;
  {
    py::gil_scoped_release release;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw LibraryError(MakeError(ErrorCode::kFileNotFound, "cannot read " + path));
    journal = Unwrap(ReadTrialsJournal(path));
  }
  return py::make_tuple(journal.lines, journal.warnings);
}

// An H x W x 3 uint8 picture: the object ("object"), with its inertial axes ("axes"), or a
// gripper at a pose X_OG ("grasp", the gripper open, as `render grasp` draws a pose without
// joint values).
py::array_t<uint8_t> PyRender(const std::string& mesh, const std::string& kind, const std::string& gripper,
                              const py::object& pose, int width, int height, const std::string& view, int supersample,
                              bool ground, double scale) {
  FigureOptions fo;
  fo.render.width = width;
  fo.render.height = height;
  fo.render.supersample = supersample;
  fo.view = view;
  fo.ground = ground;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  if (kind == "grasp") {
    if (pose.is_none()) Invalid("render grasp needs pose (a 4 x 4 X_OG)");
    Doubles p = pose.cast<Doubles>();
    if (p.ndim() != 2 || p.shape(0) != 4 || p.shape(1) != 4) Invalid("pose must be a 4 x 4 array (X_OG)");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = p.at(r, c);
    X_OG.matrix() = m;
  } else if (kind != "object" && kind != "axes") {
    Invalid("kind must be object, axes or grasp, not '" + kind + "'");
  }
  Image img;
  {
    py::gil_scoped_release release;
    LoadOptions load;
    load.scale = scale;
    TriangleMesh object_O = Unwrap(LoadMesh(mesh, load)).mesh;
    RenderScene scene;
    if (kind == "axes") {
      std::vector<std::string> warnings;
      scene = AxesFigureScene(object_O, Unwrap(ComputeMassPropertiesRobust(object_O, &warnings)).mass);
    } else if (kind == "grasp") {
      GripperModel model = Unwrap(LoadGripper(gripper.empty() ? "parallel_jaw" : gripper));
      GraspCandidate g;
      g.X_OG = X_OG;
      scene = GraspFigureScene(object_O, nullptr, model, g, model.profile.friction);
    } else {
      scene = ObjectFigureScene(object_O);
    }
    img = Unwrap(RenderFigure(std::move(scene), fo));
  }
  py::array_t<uint8_t> out({static_cast<py::ssize_t>(img.height), static_cast<py::ssize_t>(img.width), py::ssize_t{3}});
  auto o = out.mutable_unchecked<3>();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* px = img.pixel(x, y);
      for (int c = 0; c < 3; ++c) o(y, x, c) = px[c];
    }
  return out;
}

}  // namespace
}  // namespace graspcheck

PYBIND11_MODULE(_core, m) {
  using namespace graspcheck;
  m.doc() = "graspcheck's library calls (use the graspcheck package, docs/python.md)";
  g_error_type = PyErr_NewExceptionWithDoc(
      "graspcheck.Error", "A graspcheck library error: .code is its name (e.g. 'file_not_found'), .message its text.",
      PyExc_RuntimeError, nullptr);
  m.attr("Error") = py::handle(g_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const LibraryError& e) {
      py::object err = py::reinterpret_borrow<py::object>(g_error_type)(py::str(e.error.ToString()));
      err.attr("code") = ErrorCodeName(e.error.code);
      err.attr("message") = e.error.message;
      PyErr_SetObject(g_error_type, err.ptr());
    }
  });
  m.attr("__version__") = Version();
  m.def("asset_directory", &AssetDirectory);
  m.def("load_mesh", &PyLoadMesh, py::arg("path"), py::arg("scale") = 1.0, py::arg("units") = "");
  m.def("mass_properties", &PyMassProperties, py::arg("path"), py::arg("scale") = 1.0, py::arg("units") = "");
  m.def("defaults", &PyDefaults);
  m.def("quality", &PyQuality, py::arg("contacts"), py::arg("mu"), py::arg("com"), py::arg("rho"), py::arg("edges"),
        py::arg("model"), py::arg("torsional"), py::arg("reference"), py::arg("volume"));
  m.def("plan", &PyPlan, py::arg("mesh"), py::arg("gripper"), py::arg("candidates"), py::arg("seed"), py::arg("mu"),
        py::arg("edges"), py::arg("contact_model"), py::arg("scale"), py::arg("units"), py::arg("threads"),
        py::arg("sampling"));
  m.def("read_grasps", &PyReadGrasps, py::arg("path"));
  m.def("read_dataset", &PyReadDataset, py::arg("path"), py::arg("format"), py::arg("gripper"), py::arg("frame"));
  m.def("validate", &PyValidate, py::arg("mesh"), py::arg("gripper"), py::arg("poses"), py::arg("openings"),
        py::arg("protocols"), py::arg("jobs"), py::arg("scale"), py::arg("collision"), py::arg("sim"));
  m.def("read_trials", &PyReadTrials, py::arg("path"));
  m.def("render", &PyRender, py::arg("mesh"), py::arg("kind"), py::arg("gripper"), py::arg("pose"), py::arg("width"),
        py::arg("height"), py::arg("view"), py::arg("supersample"), py::arg("ground"), py::arg("scale"));
}
