// graspcheck export GRASPS --format acronym|npy --out FILE: plans and verdicts in the field's formats.
#include <cstdio>

#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/dataset_export.h"

namespace graspcheck::cli {
namespace {

int RunExport(const std::vector<std::string>& argv) {
  std::string grasps, trials, format = "acronym", out;
  bool all = false;
  Parser p("export",
           "Writes the grasps of a grasps.json (those `validate` takes; --all: every candidate) and, with\n"
           "--trials, graspcheck's verdicts: as ACRONYM-style HDF5 (grasps/transforms in ACRONYM's gripper frame,\n"
           "grasps/qualities/flex/object_in_gripper = held) or as an N x 4 x 4 .npy of palm poses plus\n"
           "STEM_labels.csv (id,held,epsilon,width). docs/datasets.md.");
  p.Positional("GRASPS", &grasps, "grasps.json from plan");
  p.Text("--trials", &trials, "trials.jsonl of validate or run for these grasps (the labels)", "FILE");
  p.Text("--format", &format, "acronym or npy [default acronym]", "FMT");
  p.Text("-o,--out", &out, "output file (required)", "FILE");
  p.Flag("--all", &all, "every candidate, also those that failed the planner's geometric filters");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (out.empty()) return Fail(kExitUsage, "missing_argument: export needs --out FILE");
  std::vector<std::string> warnings;
  auto e = MakeGraspExport(grasps, trials, all, &warnings);
  if (!e) return Fail(e.error());
  for (const auto& w : warnings) std::fprintf(stderr, "graspcheck: warning: %s\n", w.c_str());
  if (auto st = WriteGraspExport(*e, format, out); !st) return Fail(st.error());
  std::printf("export: %zu grasps -> %s\n", e->X_OG.size(), out.c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("export", "write plans and verdicts as ACRONYM-style HDF5 or N x 4 x 4 .npy", RunExport);

}  // namespace graspcheck::cli
