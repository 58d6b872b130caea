// graspcheck make-assets [--out DIR] [--only NAME]: regenerates the bundled assets.
// The committed files in assets/ are exactly what this writes; a test checks that.
#include <cstdio>

#include "planner/file_io.h"
#include "planner/gripper.h"
#include "validation/cli/asset_generators.h"
#include "validation/cli/command.h"
#include "validation/cli/parse.h"

namespace graspcheck::cli {

bool RegisterAssetGenerator(const std::string& name, AssetGenerator generator) {
  const_cast<std::map<std::string, AssetGenerator>&>(AssetGenerators())[name] = generator;
  return true;
}

const std::map<std::string, AssetGenerator>& AssetGenerators() {
  static std::map<std::string, AssetGenerator> generators;
  return generators;
}

namespace {
int RunMakeAssets(const std::vector<std::string>& argv) {
  std::string out = AssetDirectory(), only;
  Parser p("make-assets", "Regenerates the bundled objects and grippers (default DIR: the asset folder).");
  p.Text("-o,--out", &out, "asset folder to write", "DIR");
  p.Text("--only", &only, "only this generator (objects, grippers)", "NAME");
  if (int rc = p.Parse(argv); rc >= 0) return rc;
  if (auto st = MakeDirectories(out); !st.ok()) return Fail(kExitIoError, st.error().ToString());
  int ran = 0;
  for (const auto& [name, generator] : AssetGenerators()) {
    if (!only.empty() && only != name) continue;
    if (auto st = generator(out); !st.ok()) return Fail(kExitIoError, name + ": " + st.error().ToString());
    std::printf("make-assets: wrote %s into %s\n", name.c_str(), out.c_str());
    ++ran;
  }
  if (ran == 0) return Fail(kExitUsage, "bad_value: no asset generator named '" + only + "'");
  return kExitOk;
}
}  // namespace

GRASPCHECK_COMMAND("make-assets", "regenerate the bundled objects and grippers", RunMakeAssets);

}  // namespace graspcheck::cli
