// graspcheck quality CONTACTS.json [--reference] [--no-volume]: every wrench-space metric for
// contacts the user gives (conventions: docs/metrics.md).
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "planner/file_io.h"
#include "planner/json_util.h"
#include "planner/quality_input.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {
namespace {

constexpr const char* kAbout =
    "Prints every wrench-space metric of the contacts in CONTACTS.json as JSON: force_closure, epsilon\n"
    "(Ferrari-Canny L1), epsilon_inf, volume, sigma_min and the parameters used.\n"
    "CONTACTS.json: {\"mu\": 0.5, \"edges\": 8, \"com\": [x,y,z], \"rho\": 0.05,\n"
    "                \"model\": \"point\"|\"soft\"|\"patch\", \"torsional\": 0.01,\n"
    "                \"contacts\": [{\"position\": [x,y,z], \"normal\": [x,y,z], \"finger\": 0, \"weight\": 1}]}\n"
    "Units: metres. normal is the object's INWARD unit normal. Required: mu, com, rho, contacts\n"
    "(each with position and normal). Defaults: edges 8, model soft (the table in docs/cli.md),\n"
    "torsional 0.01 m (soft model only), finger = contact index, weight 1 (patch model: contacts of one\n"
    "finger share its normal force in proportion to weight).";

int RunQuality(const std::vector<std::string>& argv) {
  std::string path;
  bool reference = false, no_volume = false;
  Parser p("quality", kAbout);
  p.Positional("CONTACTS", &path, "contacts JSON file");
  p.Flag("--reference", &reference, "epsilon and volume from the full qhull hull instead of the fast path");
  p.Flag("--no-volume", &no_volume, "skip the (slower) 6-D hull volume");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  auto text = ReadFile(path);
  if (!text) return Fail(kExitInputError, "file_not_found: cannot open " + path);
  if (text->size() > kMaxContactsFileBytes)
    return Fail(MakeError(ErrorCode::kLimitExceeded, path + " has " + std::to_string(text->size()) +
                                                         " bytes; a contacts file may have at most " +
                                                         std::to_string(kMaxContactsFileBytes) + " (docs/errors.md)"));
  // The one safe parser: bounded nesting, duplicate keys refused (exit 2), else not JSON (exit 3).
  auto j = ParseJsonText(*text, path);
  if (!j) return Fail(j.error());
  Expected<QualityInput> in = QualityInputFromJson(*j);
  if (!in) return Fail(in.error(), path);
  in->params.use_reference_epsilon = reference;
  in->params.compute_volume = !no_volume;
  Expected<GraspQuality> q = EvaluateGraspQuality(in->contacts, in->params);
  if (!q) return Fail(q.error(), path);
  if (in->params.compute_epsilon_inf && !q->epsilon_inf_computed)
    std::fprintf(stderr, "graspcheck: note: epsilon_inf not computed: more than %d fingers (docs/errors.md)\n",
                 kMaxEpsilonInfGroups);
  if (in->params.compute_volume && !q->volume_computed)
    std::fprintf(stderr, "graspcheck: note: volume not computed: %d primitive wrenches, more than the %d the 6-D hull "
                         "is computed for (docs/errors.md)\n", q->wrench_count, kMaxVolumeWrenches);
  std::printf("%s\n", QualityReportJson(*in, *q).dump(2).c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("quality", "wrench-space metrics (epsilon, epsilon_inf, volume, sigma_min) of given contacts",
                   RunQuality);

}  // namespace graspcheck::cli
