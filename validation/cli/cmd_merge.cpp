// graspcheck merge --out DIR SHARD_DIR...: combine `run --shard K/N` folders into one result.
#include <cstdio>

#include "validation/cli/command.h"
#include "validation/cli/parse.h"
#include "validation/merge.h"

namespace graspcheck::cli {
namespace {

int RunMerge(const std::vector<std::string>& argv) {
  std::vector<std::string> shards;
  std::string out;
  MergeOptions options;
  Parser p("merge",
           "Combines the results folders of `graspcheck run --shard K/N` into DIR, identical to an unsharded\n"
           "run of the same suite (apart from wall times). Every shard 0..N-1 must be given once unless\n"
           "--allow-missing.");
  p.Positionals("SHARD_DIR", &shards, "the shards' results folders", 1);
  p.Text("-o,--out", &out, "merged results folder (required)", "DIR");
  p.Flag("--allow-missing", &options.allow_missing, "merge even when some shards are missing");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (out.empty()) return Fail(kExitUsage, "missing_argument: merge needs --out DIR");
  auto r = MergeResultFolders(shards, out, options);
  if (!r) return Fail(r.error());
  std::printf("merge: %zu shard(s), %zu units, %zu trials -> %s\n", shards.size(), r->units.size(), r->trials.size(),
              out.c_str());
  return kExitOk;
}

}  // namespace

GRASPCHECK_COMMAND("merge", "combine `run --shard K/N` folders into one result", RunMerge);

}  // namespace graspcheck::cli
