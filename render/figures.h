// Scene builders for figures and snapshots: the object and its decomposition, the inertial
// frame, the gripper, contacts with friction cones, the table and obstacles. Each adds
// DrawItems to a RenderScene; nothing here touches GL.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/contact.h"
#include "planner/gripper.h"
#include "planner/mass_properties.h"
#include "planner/mesh.h"
#include "planner/scene.h"
#include "render/renderer.h"

namespace graspcheck {

// Distinct, colour-blind-friendly colours (Okabe-Ito then Tableau), cycling.
Eigen::Vector4d PaletteColor(int index, double alpha = 1.0);

// Colours used throughout figures.
namespace figure_colors {
const Eigen::Vector4d kObject(0.80, 0.78, 0.72, 1.0);
const Eigen::Vector4d kGripper(0.45, 0.47, 0.52, 1.0);
const Eigen::Vector4d kObstacle(0.62, 0.52, 0.42, 1.0);
const Eigen::Vector4d kCone(0.95, 0.55, 0.10, 0.35);
const Eigen::Vector4d kNormal(0.80, 0.10, 0.10, 1.0);
}  // namespace figure_colors

// Adds one mesh at X_WM.
void AddMesh(RenderScene* scene, std::shared_ptr<const TriangleMesh> mesh, const Eigen::Isometry3d& X_WM,
             const Material& material);

// The decomposition's components in palette colours, and optionally their hulls as
// translucent shells of the same colours.
void AddDecomposition(RenderScene* scene, const std::vector<std::shared_ptr<const TriangleMesh>>& components_O,
                      const std::vector<std::shared_ptr<const TriangleMesh>>& hulls_O, const Eigen::Isometry3d& X_WO,
                      double hull_alpha = 0.25);

// The inertial frame: a sphere at the COM and arrows along the principal axes (x red,
// y green, z blue, ascending moments), each reaching past the mesh's extent along it.
void AddInertialFrame(RenderScene* scene, const MassProperties& mass, const TriangleMesh& mesh_O,
                      const Eigen::Isometry3d& X_WO);

// The gripper's drawable parts, built once per model: visual geometry with its materials,
// falling back to collision geometry (with a warning) for links whose visuals are missing.
struct GripperVisual {
  struct Part {
    int link = -1;
    Eigen::Isometry3d X_LGeo = Eigen::Isometry3d::Identity();
    std::shared_ptr<const TriangleMesh> mesh_Geo;
    Eigen::Vector4d rgba = figure_colors::kGripper;
  };
  std::vector<Part> parts;
  std::vector<std::string> warnings;
  double radius = 0;  // m, largest distance of a part vertex from the palm origin (links at identity)
};
GripperVisual BuildGripperVisual(const GripperModel& model);

// Draws the gripper with link poses X_WL (one per model link, as from ComputeLinkPoses
// composed with X_WG). alpha < 1 draws it translucent.
void AddGripper(RenderScene* scene, const GripperVisual& visual, const std::vector<Eigen::Isometry3d>& X_WL,
                double alpha = 1.0);

// What a profile says about the hand, to check it by eye (render gripper --axes): the palm
// frame G at its origin (x red, y green, z blue), the approach axis (black, longer, from the
// palm origin) and the pads' collision geometry in orange, sized to the hand as posed (X_WL).
void AddGripperProfileMarks(RenderScene* scene, const GripperModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                            const Eigen::Isometry3d& X_WG);

// X_WG * X_GL for every link at configuration q (mimic joints applied).
std::vector<Eigen::Isometry3d> GripperLinkPosesInWorld(const GripperModel& model, const Eigen::Isometry3d& X_WG,
                                                       const GripperConfiguration& q);

// Contacts (in O): a sphere at each point, its friction cone (apex at the contact, opening
// outwards along -n, half-angle atan(mu), translucent) and the inward normal as an arrow
// ending at the contact. `size` is the cone height, m (0 = auto from `object_radius`).
void AddContacts(RenderScene* scene, const std::vector<Contact>& contacts, const Eigen::Isometry3d& X_WO, double mu,
                 double object_radius, double size = 0);

// The scene's table (as the ground plane, at its height) and obstacles.
void AddSceneObstacles(RenderScene* scene, const Scene& planning_scene);

// A ground plane just under everything drawn so far (z of the lowest vertex).
void PlaceGroundUnder(RenderScene* scene);

}  // namespace graspcheck
