// A scene file (JSON, docs/scene.md) on hostile bytes, read through LoadScene (obstacle meshes
// and primitives included). Written in work/, so "../objects/mug.obj" is the bundled mug.
#include "planner/scene_io.h"
#include "tests/fuzz/fuzz_util.h"

GRASPCHECK_FUZZ_TARGET(scene) {
  using namespace graspcheck;
  const std::string path = fuzz::WriteInput("input.scene.json", data, size);
  (void)IsSceneFile(path);
  const Expected<Scene> scene = LoadScene(path);
  if (!scene) fuzz::RequireNamedError(scene.error(), "LoadScene");
  return 0;
}
