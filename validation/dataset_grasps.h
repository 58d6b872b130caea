// The field's grasp files, read and written (docs/datasets.md): one module per format
// (dataset_acronym.cpp, dataset_isaac_grasp.cpp, dataset_graspnet.cpp, dataset_poses.cpp,
// dataset_multigripper.cpp), one frame registry (grasp_frames.h), and here what they share.
// Poses come back in the dataset's own gripper frame A (X_OA, metres, object frame O) with the
// name of that frame; ImportedCandidates turns them into palm poses for a graspcheck gripper.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/grasp.h"
#include "planner/grasp_io.h"
#include "planner/gripper.h"

namespace graspcheck {

// What a dataset file holds, in its own frame and its own label.
struct DatasetGrasps {
  std::string format;                     // "acronym", "isaac_grasp", "graspnet", "poses", "multigrippergrasp"
  std::string frame;                      // GraspFrames() name the poses are in
  std::vector<Eigen::Isometry3d> X_OA;    // [n] the dataset's gripper frame A in the object frame O (m)
  std::vector<double> width;              // [n] m, the dataset's opening; NaN where not given
  std::string label_name;                 // e.g. "object_in_gripper", "confidence", "score", "result"
  std::vector<double> label;              // [n] the dataset's own label; NaN where not given (empty: none)
  std::string graded_name;                // a graded quantity the dataset also gives ("result_time"), or ""
  std::vector<double> graded;             // [n] or empty
  ObjectDescription object;               // mesh path, scale and physical properties, where the file gives them
  std::string gripper;                    // the gripper the file names ("" = not named)
  std::vector<std::string> names;         // [n] grasp names where the file has them (isaac_grasp), else empty
};

// The formats by name, in a fixed order.
const std::vector<std::string>& DatasetFormats();

// The format of `path` from its extension and, for .npy/.npz/.json/.csv, its contents: "acronym"
// (.h5, .hdf5), "isaac_grasp" (.yaml, .yml), "graspnet" (an N x 17 array), "poses" (N x 4 x 4, or
// a CSV with columns m00..m33), "multigrippergrasp" (a JSON object with "pose"), or "" when it is
// none of these (graspcheck's own grasps.json, JSON or CSV: ReadExternalGrasps).
std::string DetectDatasetFormat(const std::string& path);

// Reads `path` as `format` ("" = DetectDatasetFormat). Errors: kFileNotFound, kUnreadableFormat
// (naming the field at fault), kNonFiniteValue, kInvalidArgument (unknown format).
Expected<DatasetGrasps> ReadDatasetGrasps(const std::string& path, const std::string& format = "");

// Per-format readers (the same contract).
Expected<DatasetGrasps> ReadAcronymGrasps(const std::string& path);
Expected<DatasetGrasps> ReadIsaacGraspYaml(const std::string& path);
Expected<DatasetGrasps> ReadGraspNetGrasps(const std::string& path);
Expected<DatasetGrasps> ReadPoseGrasps(const std::string& path);
Expected<DatasetGrasps> ReadMultiGripperGrasps(const std::string& path);

// Palm poses for `model`: X_OG = X_OA * inverse(X_GA) with X_GA = DatasetFrameInPalm(frame)
// (`frame` "" = the file's). Candidates have ids in file order, every filter not evaluated, no
// contacts, opening = the dataset width (or -1). Errors: kInvalidArgument (unknown frame).
Expected<std::vector<GraspCandidate>> ImportedCandidates(const DatasetGrasps& d, const GripperModel& model,
                                                         const std::string& frame = "");

// {"format", "label_name", "label", "graded_name", "graded"} of grasp k (nulls where absent), as
// trial records carry it next to graspcheck's verdicts.
nlohmann::json DatasetLabelJson(const DatasetGrasps& d, size_t k);

// Grasps and verdicts to export: palm poses of `gripper` and, per grasp, graspcheck's label.
struct GraspExport {
  std::vector<Eigen::Isometry3d> X_OG;    // [n] palm poses in O
  std::vector<int> ids;                   // [n] grasp ids
  std::vector<double> held;               // [n] 1 held in every protocol, 0 not, NaN not simulated
  std::vector<double> epsilon;            // [n] predicted epsilon (NaN where not scored)
  std::vector<double> width;              // [n] m, opening at the grasp (NaN where unknown)
  ObjectDescription object;
  std::string gripper;                    // graspcheck gripper name
};

// ACRONYM-style HDF5: grasps/transforms (n x 4 x 4, in the "acronym" frame of `model`),
// grasps/qualities/flex/object_in_gripper (held), grasps/qualities/graspcheck/{epsilon,held},
// grasps/ids, grasps/width, object/{file,scale,mass,friction,density} (what is known) and the
// attributes graspcheck_gripper and graspcheck_frame. Written atomically. Errors: kIoError.
Status WriteAcronymGrasps(const std::string& path, const GraspExport& e, const GripperModel& model);
// n x 4 x 4 float64 .npy of the palm poses (frame "palm"). Errors: kIoError.
Status WritePoseNpy(const std::string& path, const GraspExport& e);
// id,held,epsilon,width (empty cells where NaN), one row per grasp in export order. Errors: kIoError.
Status WriteLabelsCsv(const std::string& path, const GraspExport& e);

}  // namespace graspcheck
