// graspcheck's plans and verdicts in the field's formats (docs/datasets.md): `graspcheck export`
// and graspcheck.export_grasps call these.
#pragma once

#include <string>
#include <vector>

#include "planner/error.h"
#include "validation/dataset_grasps.h"

namespace graspcheck {

// The grasps of a grasps.json that `validate` takes by default (those that passed the planner's
// geometric filters; `all`: every candidate), in file order, with their predicted epsilon,
// opening and, when `trials_path` names a trials.jsonl of them, held (1 held in every protocol,
// 0 not, NaN for a grasp without a counted trial). The trials.jsonl is read by the torn-line rule
// (trials_jsonl.h): a torn last line's warning is appended to *warnings when given. Errors: the
// readers' (kFileNotFound, also for a trials_path that does not exist; kUnreadableFormat).
Expected<GraspExport> MakeGraspExport(const std::string& grasps_path, const std::string& trials_path, bool all = false,
                                      std::vector<std::string>* warnings = nullptr);

// Writes `e` as `format`: "acronym" (an .h5, WriteAcronymGrasps, frame "acronym" of e.gripper) or
// "npy" (WritePoseNpy to `out`, WriteLabelsCsv beside it as STEM_labels.csv).
// Errors: kInvalidArgument (unknown format), the gripper loader's, kIoError.
Status WriteGraspExport(const GraspExport& e, const std::string& format, const std::string& out);

}  // namespace graspcheck
