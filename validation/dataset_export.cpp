#include "validation/dataset_export.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "planner/grasp_io.h"
#include "validation/trial_verdict.h"
#include "validation/trials_jsonl.h"

namespace graspcheck {

Expected<GraspExport> MakeGraspExport(const std::string& grasps_path, const std::string& trials_path, bool all,
                                      std::vector<std::string>* warnings) {
  auto file = ReadGraspFile(grasps_path);
  if (!file) return file.error();
  std::map<int, double> held;
  if (!trials_path.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(trials_path, ec))
      return MakeError(ErrorCode::kFileNotFound, "cannot read " + trials_path);
    auto trials = ReadTrialsJsonl(trials_path, warnings);
    if (!trials) return trials.error();
    for (const auto& t : *trials)
      if (TrialCounts(t)) held[t.grasp_id] = t.held_all ? 1.0 : 0.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GraspExport e;
  e.object = file->info.object;
  e.gripper = file->info.gripper_profile.empty() ? file->info.gripper_name : file->info.gripper_profile;
  for (const auto& c : file->candidates) {
    if (!all && !c.filters.geometric_ok()) continue;
    e.X_OG.push_back(c.X_OG);
    e.ids.push_back(c.id);
    auto h = held.find(c.id);
    e.held.push_back(h == held.end() ? nan : h->second);
    e.epsilon.push_back(c.filters.contacts == Verdict::kPass ? c.quality.epsilon : nan);
    e.width.push_back(c.opening > 0 ? c.opening : nan);
  }
  return e;
}

Status WriteGraspExport(const GraspExport& e, const std::string& format, const std::string& out) {
  if (format == "acronym") {
    auto model = LoadGripper(e.gripper.empty() ? "parallel_jaw" : e.gripper);
    if (!model) return model.error();
    return WriteAcronymGrasps(out, e, *model);
  }
  if (format == "npy") {
    if (auto st = WritePoseNpy(out, e); !st) return st;
    const std::filesystem::path p(out);
    return WriteLabelsCsv((p.parent_path() / (p.stem().string() + "_labels.csv")).string(), e);
  }
  return MakeError(ErrorCode::kInvalidArgument, "export format must be acronym or npy, not '" + format + "'");
}

}  // namespace graspcheck
