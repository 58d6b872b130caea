// graspcheck inspect MESH [--json] [--scale S | --units mm|cm|m]: loads a mesh the way every
// command does and prints its topology, repairs, warnings and mass properties.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "planner/mass_properties_robust.h"
#include "planner/mesh_io.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kAbout =
    "Loads MESH (OBJ, STL, PLY, DAE, glTF/GLB, ...), cleans it and prints its topology, the\n"
    "repairs made, warnings and its mass properties for unit density (volume in m^3, centre of\n"
    "mass, inertia about the centre of mass in the mesh frame, principal moments and axes).";

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

int RunInspect(const std::vector<std::string>& argv) {
  std::string path, units;
  bool json = false;
  LoadOptions options;
  Parser p("inspect", kAbout);
  p.Positional("MESH", &path, "exactly one mesh path");
  p.Flag("--json", &json, "print JSON");
  p.Real("--scale", settings::kScale, &options.scale);
  p.Choice("--units", settings::kUnits, &units);
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (p.Given("--scale") && p.Given("--units"))
    return Fail(kExitUsage, "bad_flag_combination: give either --scale or --units, not both");
  if (!units.empty()) options.scale = *UnitScale(units);
  const auto loaded = LoadMesh(path, options);
  if (!loaded.ok()) return Fail(loaded.error());
  const TriangleMesh& mesh = loaded->mesh;
  const MeshReport& report = loaded->report;
  std::vector<std::string> warnings = report.warnings;
  const auto mass = ComputeMassPropertiesRobust(mesh, &warnings);
  if (!mass.ok()) return Fail(mass.error(), path);
  const MassProperties& mp = mass->mass;
  const Aabb box = ComputeAabb(mesh);

  nlohmann::ordered_json j;
  j["path"] = path;
  j["format"] = report.format;
  j["scale"] = options.scale;
  j["triangles"] = mesh.num_triangles();
  j["vertices"] = mesh.num_vertices();
  j["closed"] = report.closed;
  j["manifold"] = report.topology.non_manifold_edges == 0;
  j["boundary_edges"] = report.topology.boundary_edges;
  j["non_manifold_edges"] = report.topology.non_manifold_edges;
  j["components"] = report.topology.components;
  j["consistently_oriented"] = report.topology.consistently_oriented;
  j["volume"] = mp.volume;
  j["center_of_mass"] = Vec(mp.p_OScm_O);
  j["inertia"] = {Vec(mp.I_Scm_O.row(0)), Vec(mp.I_Scm_O.row(1)), Vec(mp.I_Scm_O.row(2))};
  j["principal_moments"] = Vec(mp.principal_moments);
  // One unit vector per moment, in the mesh frame (the columns of R_OP).
  j["principal_axes"] = {Vec(mp.R_OP.col(0)), Vec(mp.R_OP.col(1)), Vec(mp.R_OP.col(2))};
  j["mass_properties_source"] = MassPropertiesSourceName(mass->source);
  j["bounding_box"] = {{"min", Vec(box.min)}, {"max", Vec(box.max)}, {"size", Vec(box.size())}};
  j["input_vertices"] = report.input_vertices;
  j["input_triangles"] = report.input_triangles;
  j["repairs"] = report.repairs;
  j["warnings"] = warnings;
  j["hash"] = HashMesh(mesh);

  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("mesh        %s (%s)\n", path.c_str(), report.format.c_str());
  std::printf("triangles   %zu (vertices %zu; read %zu triangles)\n", mesh.num_triangles(), mesh.num_vertices(),
              report.input_triangles);
  std::printf("closed      %s  manifold %s  boundary edges %zu  non-manifold edges %zu  components %zu\n",
              report.closed ? "yes" : "no", report.topology.non_manifold_edges == 0 ? "yes" : "no",
              report.topology.boundary_edges, report.topology.non_manifold_edges, report.topology.components);
  std::printf("size        %.6g x %.6g x %.6g m\n", box.size().x(), box.size().y(), box.size().z());
  std::printf("volume      %.9g m^3 (%s)\n", mp.volume, MassPropertiesSourceName(mass->source));
  std::printf("com         [%.9g, %.9g, %.9g] m\n", mp.p_OScm_O.x(), mp.p_OScm_O.y(), mp.p_OScm_O.z());
  std::printf("inertia     (unit density, about the COM, mesh frame; kg m^2 per kg/m^3)\n");
  for (int r = 0; r < 3; ++r)
    std::printf("            [%.9g, %.9g, %.9g]\n", mp.I_Scm_O(r, 0), mp.I_Scm_O(r, 1), mp.I_Scm_O(r, 2));
  for (int k = 0; k < 3; ++k)
    std::printf("principal   %.9g about [%.6f, %.6f, %.6f]\n", mp.principal_moments[k], mp.R_OP(0, k), mp.R_OP(1, k),
                mp.R_OP(2, k));
  for (const auto& r : report.repairs) std::printf("repaired    %s\n", r.c_str());
  for (const auto& w : warnings) std::printf("warning     %s\n", w.c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("inspect", "print a mesh's topology, repairs and mass properties", RunInspect);

}  // namespace graspcheck::cli
