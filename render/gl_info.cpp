#include "render/gl_info.h"

#include <mutex>

#include "render/renderer.h"

namespace graspcheck {

Expected<GlInfo> OffscreenGlInfo() {
  static std::once_flag once;
  static Expected<GlInfo> cached = MakeError(ErrorCode::kRenderFailed, "not queried");
  std::call_once(once, [] {
    auto r = Renderer::Create();
    if (!r) {
      cached = r.error();
      return;
    }
    cached = GlInfo{(*r)->gl_version(), (*r)->gl_renderer()};
  });
  return cached;
}

}  // namespace graspcheck
