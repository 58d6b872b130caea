// trials.jsonl (one TrialRecord per line, docs/suite.md) on hostile bytes, read through
// ReadTrialsJsonl as resume, merge, regress and --report-only read it.
#include "tests/fuzz/fuzz_util.h"
#include "validation/trials_jsonl.h"

GRASPCHECK_FUZZ_TARGET(trials) {
  using namespace graspcheck;
  const auto trials = ReadTrialsJsonl(fuzz::WriteInput("trials.jsonl", data, size));
  if (!trials) fuzz::RequireNamedError(trials.error(), "ReadTrialsJsonl");
  return 0;
}
