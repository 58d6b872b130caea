#include "planner/json_util.h"
#include "validation/dataset_grasps.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "planner/file_io.h"
#include "validation/dataset_internal.h"
#include "validation/grasp_frames.h"
#include "validation/npy_io.h"

namespace graspcheck {

namespace dataset_internal {

Expected<Eigen::Isometry3d> PoseFromRowMajor(const double* m, const std::string& where) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[4 * r + c];
  if (!M.allFinite()) return MakeError(ErrorCode::kNonFiniteValue, where + ": the pose is not finite");
  if (M.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kRotationTolerance)
      return Bad(where + ": the pose's last row is not 0 0 0 1");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > kRotationTolerance || std::abs(R.determinant() - 1) > kRotationTolerance)
    return Bad(where + ": the pose's rotation is not a rotation (|R^T R - I| = " + std::to_string(off) + ")");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // float64 rotations are kept bit for bit; float32 ones (ACRONYM stores some) re-orthonormalised.
  X.linear() = off <= 1e-12 ? R : Eigen::Matrix3d(Eigen::Quaterniond(R).normalized().toRotationMatrix());
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

Expected<Eigen::Isometry3d> PoseFromQuaternion(const double* p, const double* q_wxyz, const std::string& where) {
  Eigen::Quaterniond q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
  const Eigen::Vector3d t(p[0], p[1], p[2]);
  if (!t.allFinite() || !q.coeffs().allFinite()) return MakeError(ErrorCode::kNonFiniteValue, where + ": the pose is not finite");
  if (!(q.norm() > 1e-9)) return Bad(where + ": zero quaternion");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = t;
  return X;
}

}  // namespace dataset_internal

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The first non-comment CSV line.
std::string FirstCsvLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    return Lower(line);
  }
  return "";
}

std::string Num(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

const std::vector<std::string>& DatasetFormats() {
  static const std::vector<std::string> f = {"acronym", "isaac_grasp", "graspnet", "poses", "multigrippergrasp"};
  return f;
}

std::string DetectDatasetFormat(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".h5" || ext == ".hdf5") return "acronym";
  if (ext == ".yaml" || ext == ".yml") return "isaac_grasp";
  auto shape_format = [](const NpyArray& a) -> std::string {
    if (a.shape.size() == 2 && a.shape[1] == 17) return "graspnet";
    if (a.shape.size() == 3 && a.shape[1] == 4 && a.shape[2] == 4) return "poses";
    return "";
  };
  if (ext == ".npy") {
    auto a = ReadNpy(path);
    return a ? shape_format(*a) : "poses";  // an unreadable .npy is reported by the poses reader
  }
  if (ext == ".npz") {
    auto z = ReadNpz(path);
    if (!z) return "graspnet";
    for (const auto& [name, a] : *z)
      if (!shape_format(a).empty()) return shape_format(a);
    return "graspnet";
  }
  if (ext == ".json") {
    auto text = ReadFile(path);
    if (!text) return "";
    const auto j = ParseJsonText(*text, path);
    return j && j->is_object() && j->contains("pose") ? "multigrippergrasp" : "";
  }
  if (ext == ".csv") return FirstCsvLine(path).find("m00") != std::string::npos ? "poses" : "";
  return "";
}

Expected<DatasetGrasps> ReadDatasetGrasps(const std::string& path, const std::string& format) {
  if (!std::filesystem::exists(path)) return MakeError(ErrorCode::kFileNotFound, path + ": no such file");
  const std::string f = format.empty() ? DetectDatasetFormat(path) : format;
  Expected<DatasetGrasps> d = MakeError(ErrorCode::kInternal, "unreachable");
  if (f == "acronym") {
    d = ReadAcronymGrasps(path);
  } else if (f == "isaac_grasp") {
    d = ReadIsaacGraspYaml(path);
  } else if (f == "graspnet") {
    d = ReadGraspNetGrasps(path);
  } else if (f == "poses") {
    d = ReadPoseGrasps(path);
  } else if (f == "multigrippergrasp") {
    d = ReadMultiGripperGrasps(path);
  } else {
    std::string known;
    for (const auto& n : DatasetFormats()) known += (known.empty() ? "" : ", ") + n;
    return MakeError(ErrorCode::kInvalidArgument, (f.empty() ? path + ": not a dataset grasp file" : "unknown format '" + f + "'") +
                                                      " (formats: " + known + ")");
  }
  if (d) d->format = f;
  return d;
}

Expected<std::vector<GraspCandidate>> ImportedCandidates(const DatasetGrasps& d, const GripperModel& model,
                                                         const std::string& frame) {
  auto X_GA = DatasetFrameInPalm(frame.empty() ? d.frame : frame, model);
  if (!X_GA) return X_GA.error();
  const Eigen::Isometry3d X_AG = X_GA->inverse();
  std::vector<GraspCandidate> out(d.X_OA.size());
  for (size_t k = 0; k < d.X_OA.size(); ++k) {
    GraspCandidate& c = out[k];
    c.id = static_cast<int>(k);
    c.X_OG = d.X_OA[k] * X_AG;
    c.opening = k < d.width.size() && std::isfinite(d.width[k]) ? d.width[k] : -1.0;
  }
  return out;
}

nlohmann::json DatasetLabelJson(const DatasetGrasps& d, size_t k) {
  auto value = [](const std::vector<double>& v, size_t i) -> nlohmann::json {
    if (i >= v.size() || !std::isfinite(v[i])) return nullptr;
    return v[i];
  };
  nlohmann::json j = {{"format", d.format}, {"label_name", d.label_name.empty() ? nlohmann::json() : nlohmann::json(d.label_name)},
                      {"label", value(d.label, k)}};
  if (!d.graded_name.empty()) {
    j["graded_name"] = d.graded_name;
    j["graded"] = value(d.graded, k);
  }
  if (k < d.names.size()) j["name"] = d.names[k];
  return j;
}

Status WritePoseNpy(const std::string& path, const GraspExport& e) {
  NpyArray a;
  a.shape = {e.X_OG.size(), 4, 4};
  a.data.reserve(e.X_OG.size() * 16);
  for (const auto& X : e.X_OG)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a.data.push_back(X.matrix()(r, c));
  return WriteNpy(path, a);
}

Status WriteLabelsCsv(const std::string& path, const GraspExport& e) {
  std::ostringstream s;
  s << "id,held,epsilon,width\n";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto at = [&](const std::vector<double>& v, size_t i) { return i < v.size() ? v[i] : nan; };
  for (size_t k = 0; k < e.X_OG.size(); ++k)
    s << (k < e.ids.size() ? e.ids[k] : static_cast<int>(k)) << ',' << Num(at(e.held, k)) << ',' << Num(at(e.epsilon, k))
      << ',' << Num(at(e.width, k)) << '\n';
  return WriteFileAtomic(path, s.str());
}

}  // namespace graspcheck
