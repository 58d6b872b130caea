#include "planner/gripper_opening.h"

#include <algorithm>
#include <cmath>

namespace graspcheck {

double PadOpening(const GripperModel& model, const GripperConfiguration& q) {
  if (model.profile.fingers.size() != 2) return std::nan("");
  const auto X_GL = ComputeLinkPoses(model, q);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int f = 0; f < 2; ++f) {
    for (int l : model.profile.fingers[f].pad_link_indices) {
      for (const LinkGeometry& g : model.links[l].collisions) {
        for (const auto& v : g.mesh_Geo.vertices) {
          const double s = model.profile.closing_G.dot(X_GL[l] * (g.X_LGeo * v));
          lo[f] = std::min(lo[f], s);
          hi[f] = std::max(hi[f], s);
        }
      }
    }
  }
  return std::max(lo[0] - hi[1], lo[1] - hi[0]);
}

}  // namespace graspcheck
