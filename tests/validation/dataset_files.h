// Small grasp files in each dataset's own layout (docs/datasets.md), written by the tests: the
// poses given are the ones the reader must give back (X_OA, the dataset's gripper frame in O).
// ACRONYM HDF5 and N x 4 x 4 .npy come from the library's writers (WriteAcronymGrasps,
// WritePoseNpy); these are the layouts graspcheck only reads.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "validation/npy_io.h"

namespace graspcheck::testing {

inline void WriteText(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// 17 significant digits: a double through text and back, bit for bit.
inline std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// isaac_grasp YAML (GraspGen): grasps "grasp_K" with confidence, position, orientation {w, xyz}.
inline std::string IsaacGraspYaml(const std::vector<Eigen::Isometry3d>& X_OA, const std::vector<double>& confidence,
                                  const std::string& object_file = "box.obj", double object_scale = 0.001) {
  std::string y = "format: isaac_grasp\nformat_version: 1.0\nobject_frame: /World/box\ngripper_frame: /World/palm\n"
                  "object_file: " + object_file + "\nobject_scale: " + Num(object_scale) + "\ngrasps:\n";
  for (size_t k = 0; k < X_OA.size(); ++k) {
    const Eigen::Quaterniond q(X_OA[k].linear());
    const auto& t = X_OA[k].translation();
    y += "  grasp_" + std::to_string(k) + ":\n    confidence: " + Num(confidence[k]) + "\n    position: [" + Num(t.x()) +
         ", " + Num(t.y()) + ", " + Num(t.z()) + "]\n    orientation: {w: " + Num(q.w()) + ", xyz: [" + Num(q.x()) + ", " +
         Num(q.y()) + ", " + Num(q.z()) + "]}\n    cspace_position:\n      left_finger_joint: 0.01\n";
  }
  return y;
}

// A GraspNet-1Billion GraspGroup, N x 17: score, width, height, depth, rotation (row-major),
// translation, object id. GraspNet's translation is the grasp centre, `depth` behind the
// fingertips along its approach (x): the file stores X_OA's origin moved back by depth, which
// the reader moves forward again.
inline NpyArray GraspNetGroup(const std::vector<Eigen::Isometry3d>& X_OA, const std::vector<double>& score,
                              const std::vector<double>& width, const std::vector<double>& depth) {
  NpyArray a;
  a.shape = {X_OA.size(), 17};
  for (size_t k = 0; k < X_OA.size(); ++k) {
    std::vector<double> row = {score[k], width[k], 0.02, depth[k]};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) row.push_back(X_OA[k].linear()(r, c));
    const Eigen::Vector3d t = X_OA[k].translation() - depth[k] * X_OA[k].linear().col(0);
    for (int i = 0; i < 3; ++i) row.push_back(t[i]);
    row.push_back(7);  // object id
    a.data.insert(a.data.end(), row.begin(), row.end());
  }
  return a;
}

// Plain N x 4 x 4 poses as CSV: columns m00..m33 and an optional label (NaN: an empty cell).
inline std::string PosesCsv(const std::vector<Eigen::Isometry3d>& X_OA, const std::vector<double>& label) {
  std::string csv = "# palm poses\n";
  for (int i = 0; i < 16; ++i) csv += "m" + std::to_string(i / 4) + std::to_string(i % 4) + ",";
  csv += "label\n";
  for (size_t k = 0; k < X_OA.size(); ++k) {
    for (int i = 0; i < 16; ++i) csv += Num(X_OA[k].matrix()(i / 4, i % 4)) + ",";
    csv += (k < label.size() && label[k] == label[k] ? Num(label[k]) : std::string()) + "\n";
  }
  return csv;
}

// MultiGripperGrasp JSON: pose [x, y, z, qw, qx, qy, qz] per grasp, result and result_time.
inline nlohmann::json MultiGripperGraspJson(const std::string& gripper, const std::vector<Eigen::Isometry3d>& X_OA,
                                            const std::vector<double>& result, const std::vector<double>& result_time) {
  nlohmann::json j = {{"gripper", gripper}, {"object_ID", "box"}, {"pose", nlohmann::json::array()},
                      {"result", result}, {"result_time", result_time}};
  for (const auto& x : X_OA) {
    const Eigen::Quaterniond q(x.linear());
    j["pose"].push_back({x.translation().x(), x.translation().y(), x.translation().z(), q.w(), q.x(), q.y(), q.z()});
  }
  return j;
}

}  // namespace graspcheck::testing
