// GraspNet-1Billion GraspGroup arrays (graspnetAPI): N x 17 rows of [score, width, height, depth,
// rotation (3 x 3, row-major; columns: approach, width direction, their cross product),
// translation (3), object id], metres, in the object's (or camera's) frame. As .npy
// (GraspGroup.save_npy) or an .npz holding one N x 17 member. The grasp point lies `depth`
// behind the fingertips along the approach: the reader moves the origin to the fingertips'
// centre, the "graspnet" frame of grasp_frames.h.
#include <cmath>

#include "validation/dataset_grasps.h"
#include "validation/dataset_internal.h"
#include "validation/npy_io.h"

namespace graspcheck {

using dataset_internal::Bad;

Expected<DatasetGrasps> ReadGraspNetGrasps(const std::string& path) {
  NpyArray a;
  const bool npz = path.size() >= 4 && path.compare(path.size() - 4, 4, ".npz") == 0;
  if (npz) {
    auto z = ReadNpz(path);
    if (!z) return z.error();
    bool found = false;
    for (auto& [name, m] : *z)
      if (m.shape.size() == 2 && m.shape[1] == 17) {
        a = std::move(m);
        found = true;
        break;
      }
    if (!found) return Bad(path + ": no N x 17 GraspGroup array among the .npz members");
  } else {
    auto r = ReadNpy(path);
    if (!r) return r.error();
    a = std::move(*r);
  }
  if (a.shape.size() != 2 || a.shape[1] != 17) return Bad(path + ": a GraspGroup array is N x 17");
  DatasetGrasps d;
  d.frame = "graspnet";
  d.label_name = "score";
  for (size_t k = 0; k < a.shape[0]; ++k) {
    const double* row = a.data.data() + 17 * k;
    const std::string where = path + ": grasp " + std::to_string(k);
    double m[16] = {row[4], row[5], row[6], row[13], row[7], row[8], row[9], row[14],
                    row[10], row[11], row[12], row[15], 0, 0, 0, 1};
    auto X = dataset_internal::PoseFromRowMajor(m, where);
    if (!X) return X.error();
    if (!std::isfinite(row[0]) || !std::isfinite(row[1]) || !std::isfinite(row[3]))
      return MakeError(ErrorCode::kNonFiniteValue, where + ": score, width or depth is not finite");
    X->translation() += row[3] * X->linear().col(0);  // to the fingertips' centre
    d.X_OA.push_back(*X);
    d.label.push_back(row[0]);
    d.width.push_back(row[1]);
  }
  return d;
}

}  // namespace graspcheck
