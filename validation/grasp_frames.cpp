#include "validation/grasp_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspcheck {
namespace {

// Columns x, y, z (unit, right-handed) and origin p, all in G.
Eigen::Isometry3d Frame(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = x.cross(y);
  X.translation() = p;
  return X;
}

}  // namespace

const std::vector<GraspFrameInfo>& GraspFrames() {
  static const std::vector<GraspFrameInfo> frames = {
      {"palm", "the gripper's palm frame G itself", "graspcheck (docs/grasps_format.md)"},
      {"acronym", "origin at the palm, z = approach, x = -closing, y = z × x",
       "ACRONYM's Franka gripper (fingers open along x at ±0.041 m, tips at z = 0.112 m, base at the origin; NVlabs/acronym "
       "README and its gripper marker), which GraspGen's Franka data keep; checked against franka_ros' hand.urdf "
       "(panda_hand: fingers slide along y, tips 0.112 m along z): X_OG = X_OA · Rz(+90°)"},
      {"graspnet", "x = approach, y = closing (width), z = x × y, origin at the fingertips' centre",
       "graspnetAPI's GraspGroup (rotation columns: approach, width direction; translation `depth` behind the tips)"},
  };
  return frames;
}

double FingertipDepth(const GripperModel& model) {
  const Eigen::Vector3d a_G = model.profile.approach_G.normalized();
  const auto X_GL = ComputeLinkPoses(model, OpenConfiguration(model));
  double best = -std::numeric_limits<double>::infinity();
  for (const FingerSpec& f : model.profile.fingers)
    for (int l : f.pad_link_indices)
      for (const LinkGeometry& g : model.links[l].collisions) {
        const Eigen::Isometry3d X_GGeo = X_GL[l] * g.X_LGeo;
        for (const auto& v : g.mesh_Geo.vertices) best = std::max(best, a_G.dot(X_GGeo * v));
      }
  return std::isfinite(best) ? best : 0.0;
}

Expected<Eigen::Isometry3d> DatasetFrameInPalm(const std::string& frame, const GripperModel& model) {
  const Eigen::Vector3d a = model.profile.approach_G.normalized();
  const Eigen::Vector3d c = (model.profile.closing_G - model.profile.closing_G.dot(a) * a).normalized();
  if (frame == "palm") return Eigen::Isometry3d(Eigen::Isometry3d::Identity());
  if (frame == "acronym") return Frame(-c, a.cross(-c), Eigen::Vector3d::Zero());
  if (frame == "graspnet") return Frame(a, c, FingertipDepth(model) * a);
  std::string known;
  for (const auto& f : GraspFrames()) known += (known.empty() ? "" : ", ") + f.name;
  return MakeError(ErrorCode::kInvalidArgument, "unknown grasp frame '" + frame + "' (known: " + known + ")");
}

}  // namespace graspcheck
