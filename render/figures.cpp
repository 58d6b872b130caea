#include "render/figures.h"

#include <algorithm>
#include <cmath>

#include "planner/primitives.h"
#include "render/primitives.h"

namespace graspcheck {

Eigen::Vector4d PaletteColor(int index, double alpha) {
  static const double kColors[][3] = {
      {0.00, 0.45, 0.70}, {0.90, 0.62, 0.00}, {0.00, 0.62, 0.45}, {0.80, 0.40, 0.00}, {0.34, 0.71, 0.91},
      {0.80, 0.47, 0.65}, {0.94, 0.89, 0.26}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.09, 0.75, 0.81},
      {0.74, 0.74, 0.13}, {0.84, 0.15, 0.16}};
  const int n = sizeof(kColors) / sizeof(kColors[0]);
  const auto& c = kColors[((index % n) + n) % n];
  return Eigen::Vector4d(c[0], c[1], c[2], alpha);
}

void AddMesh(RenderScene* scene, std::shared_ptr<const TriangleMesh> mesh, const Eigen::Isometry3d& X_WM,
             const Material& material) {
  DrawItem item;
  item.mesh = std::move(mesh);
  item.X_WM = X_WM;
  item.material = material;
  scene->items.push_back(std::move(item));
}

void AddDecomposition(RenderScene* scene, const std::vector<std::shared_ptr<const TriangleMesh>>& components_O,
                      const std::vector<std::shared_ptr<const TriangleMesh>>& hulls_O, const Eigen::Isometry3d& X_WO,
                      double hull_alpha) {
  for (size_t i = 0; i < components_O.size(); ++i) {
    Material m;
    m.rgba = PaletteColor(static_cast<int>(i));
    AddMesh(scene, components_O[i], X_WO, m);
  }
  for (size_t i = 0; i < hulls_O.size(); ++i) {
    Material m;
    m.rgba = PaletteColor(static_cast<int>(i), hull_alpha);
    m.specular = 0.4;
    DrawItem item;
    item.mesh = hulls_O[i];
    item.X_WM = X_WO;
    item.material = m;
    item.crease_angle = 0;  // hull facets read better flat
    scene->items.push_back(std::move(item));
  }
}

void AddInertialFrame(RenderScene* scene, const MassProperties& mass, const TriangleMesh& mesh_O,
                      const Eigen::Isometry3d& X_WO) {
  double size = 0;
  for (const auto& v : mesh_O.vertices) size = std::max(size, (v - mass.p_OScm_O).norm());
  size = std::max(size, 1e-4);
  const double shaft = 0.018 * size, head = 0.05 * size;
  Material com;
  com.rgba = Eigen::Vector4d(0.1, 0.1, 0.1, 1);
  Eigen::Isometry3d X_WCom = X_WO * Eigen::Translation3d(mass.p_OScm_O);
  AddMesh(scene, std::make_shared<TriangleMesh>(MakeSphereMesh(0.045 * size, 12, 24)), X_WCom, com);
  const Eigen::Vector4d axis_colors[3] = {{0.85, 0.15, 0.15, 1}, {0.15, 0.65, 0.20, 1}, {0.15, 0.30, 0.90, 1}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a_O = mass.R_OP.col(k).normalized();
    double reach = 0;
    for (const auto& v : mesh_O.vertices) reach = std::max(reach, (v - mass.p_OScm_O).dot(a_O));
    const double length = reach + 0.25 * size;
    Eigen::Isometry3d X_OA = Eigen::Isometry3d::Identity();
    X_OA.linear() = RotationFromZ(a_O);
    X_OA.translation() = mass.p_OScm_O;
    Material m;
    m.rgba = axis_colors[k];
    m.cast_shadow = false;
    AddMesh(scene, std::make_shared<TriangleMesh>(MakeArrowMesh(length, shaft, 2.4 * shaft, head * 2.2)), X_WO * X_OA, m);
  }
}

void AddGripperProfileMarks(RenderScene* scene, const GripperModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                            const Eigen::Isometry3d& X_WG) {
  // The hand's size as drawn: the farthest collision vertex from the palm origin.
  double size = 1e-3;
  for (size_t l = 0; l < model.links.size() && l < X_WL.size(); ++l)
    for (const LinkGeometry& g : model.links[l].collisions)
      for (const Eigen::Vector3d& v : g.mesh_Geo.vertices)
        size = std::max(size, (X_WL[l] * (g.X_LGeo * v) - X_WG.translation()).norm());
  const double shaft = 0.012 * size;
  auto arrow = [&](const Eigen::Vector3d& dir_G, double length, double radius, const Eigen::Vector4d& rgba) {
    Eigen::Isometry3d X_GA = Eigen::Isometry3d::Identity();
    X_GA.linear() = RotationFromZ(dir_G.normalized());
    Material m;
    m.rgba = rgba;
    m.cast_shadow = false;
    AddMesh(scene, std::make_shared<TriangleMesh>(MakeArrowMesh(length, radius, 2.4 * radius, 6 * radius)), X_WG * X_GA, m);
  };
  const Eigen::Vector4d axis_colors[3] = {{0.85, 0.15, 0.15, 1}, {0.15, 0.65, 0.20, 1}, {0.15, 0.30, 0.90, 1}};
  for (int k = 0; k < 3; ++k) arrow(Eigen::Vector3d::Unit(k), 0.45 * size, shaft, axis_colors[k]);
  arrow(model.profile.approach_G, 1.3 * size, 1.6 * shaft, Eigen::Vector4d(0.08, 0.08, 0.08, 1));
  Material pad;
  pad.rgba = Eigen::Vector4d(0.95, 0.55, 0.10, 1.0);
  for (const FingerSpec& f : model.profile.fingers)
    for (int l : f.pad_link_indices)
      for (const LinkGeometry& g : model.links[l].collisions)
        AddMesh(scene, std::make_shared<TriangleMesh>(g.mesh_Geo), X_WL[l] * g.X_LGeo, pad);
}

GripperVisual BuildGripperVisual(const GripperModel& model) {
  GripperVisual v;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const GripperLink& link = model.links[l];
    bool visuals_ok = !link.visuals.empty();
    for (const auto& g : link.visuals) visuals_ok = visuals_ok && !g.mesh_Geo.empty();
    const std::vector<LinkGeometry>* source = &link.visuals;
    if (!visuals_ok) {
      source = &link.collisions;
      if (!link.visuals.empty())
        v.warnings.push_back("link '" + link.name + "': a visual mesh is missing; drawing its collision geometry");
      else if (!link.collisions.empty())
        v.warnings.push_back("link '" + link.name + "' has no visual geometry; drawing its collision geometry");
    }
    for (const auto& g : *source) {
      if (g.mesh_Geo.empty()) continue;
      GripperVisual::Part p;
      p.link = l;
      p.X_LGeo = g.X_LGeo;
      p.mesh_Geo = std::make_shared<TriangleMesh>(g.mesh_Geo);
      // Collision geometry keeps the default grey; visuals carry their URDF material.
      p.rgba = visuals_ok ? g.rgba : figure_colors::kGripper;
      p.rgba[3] = 1.0;
      v.parts.push_back(std::move(p));
    }
  }
  // Upper bound on the hand's reach from the palm origin: joint offsets along each chain
  // plus the part's own extent (the configuration is unknown here).
  std::vector<double> offset(model.links.size(), 0.0);
  for (int pass = 0; pass < static_cast<int>(model.joints.size()); ++pass)
    for (const auto& j : model.joints)
      if (j.parent_link >= 0 && j.child_link >= 0)
        offset[j.child_link] = offset[j.parent_link] + j.X_PJ.translation().norm() + std::abs(j.upper) + std::abs(j.lower);
  for (const auto& p : v.parts)
    for (const auto& q : p.mesh_Geo->vertices)
      v.radius = std::max(v.radius, offset[p.link] + (p.X_LGeo * q).norm());
  return v;
}

void AddGripper(RenderScene* scene, const GripperVisual& visual, const std::vector<Eigen::Isometry3d>& X_WL, double alpha) {
  for (const auto& p : visual.parts) {
    if (p.link < 0 || p.link >= static_cast<int>(X_WL.size())) continue;
    Material m;
    m.rgba = p.rgba;
    m.rgba[3] = alpha;
    m.specular = 0.45;
    m.shininess = 64;
    AddMesh(scene, p.mesh_Geo, X_WL[p.link] * p.X_LGeo, m);
  }
}

std::vector<Eigen::Isometry3d> GripperLinkPosesInWorld(const GripperModel& model, const Eigen::Isometry3d& X_WG,
                                                       const GripperConfiguration& q_in) {
  GripperConfiguration q = q_in;
  if (q.size() != model.num_joints()) q = OpenConfiguration(model);
  ApplyMimic(model, &q);
  std::vector<Eigen::Isometry3d> X_WL = ComputeLinkPoses(model, q);
  for (auto& X : X_WL) X = X_WG * X;
  return X_WL;
}

void AddContacts(RenderScene* scene, const std::vector<Contact>& contacts, const Eigen::Isometry3d& X_WO, double mu,
                 double object_radius, double size) {
  const double h = size > 0 ? size : 0.3 * std::max(object_radius, 1e-4);
  const double half_angle = std::atan(std::max(mu, 0.0));
  auto cone = std::make_shared<TriangleMesh>(MakeApexConeMesh(h * std::tan(half_angle), h, 40));
  auto arrow = std::make_shared<TriangleMesh>(MakeArrowMesh(0.8 * h, 0.02 * h, 0.06 * h, 0.18 * h));
  auto dot = std::make_shared<TriangleMesh>(MakeSphereMesh(0.05 * h, 10, 20));
  for (const auto& c : contacts) {
    const Eigen::Vector3d n_O = c.nhat_C_O.normalized();
    Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();
    X_OC.translation() = c.p_OC_O;
    Material pm;
    pm.rgba = Eigen::Vector4d(0.1, 0.1, 0.1, 1);
    AddMesh(scene, dot, X_WO * X_OC, pm);
    // Cone: apex at the contact, opening outwards (towards the finger).
    Eigen::Isometry3d X_OK = X_OC;
    X_OK.linear() = RotationFromZ(-n_O);
    Material cm;
    cm.rgba = PaletteColor(c.finger + 1, figure_colors::kCone[3]);
    cm.specular = 0.3;
    DrawItem item;
    item.mesh = cone;
    item.X_WM = X_WO * X_OK;
    item.material = cm;
    item.crease_angle = 0.6;
    scene->items.push_back(item);
    // Inward normal: an arrow from outside ending at the contact.
    Eigen::Isometry3d X_ON = Eigen::Isometry3d::Identity();
    X_ON.linear() = RotationFromZ(n_O);
    X_ON.translation() = c.p_OC_O - 0.8 * h * n_O;
    Material nm;
    nm.rgba = figure_colors::kNormal;
    nm.cast_shadow = false;
    AddMesh(scene, arrow, X_WO * X_ON, nm);
  }
}

void AddSceneObstacles(RenderScene* scene, const Scene& ps) {
  for (const auto& o : ps.obstacles) {
    std::shared_ptr<TriangleMesh> mesh;
    if (!o.mesh_B.empty()) mesh = std::make_shared<TriangleMesh>(o.mesh_B);
    else if (o.type == Obstacle::Type::kBox) mesh = std::make_shared<TriangleMesh>(MakeBoxMesh(o.box_size));
    else if (o.type == Obstacle::Type::kCylinder) mesh = std::make_shared<TriangleMesh>(MakeCylinderMesh(o.radius, o.length, 48));
    if (!mesh || mesh->empty()) continue;
    Material m;
    m.rgba = figure_colors::kObstacle;
    AddMesh(scene, mesh, o.X_WB, m);
  }
  if (ps.has_table) {
    scene->ground.enabled = true;
    scene->ground.z = ps.table_height;
  }
}

void PlaceGroundUnder(RenderScene* scene) {
  double z = 1e300;
  for (const auto& item : scene->items)
    for (const auto& v : item.mesh->vertices) z = std::min(z, (item.X_WM * v).z());
  scene->ground.enabled = true;
  scene->ground.z = z < 1e299 ? z : 0.0;
}

}  // namespace graspcheck
