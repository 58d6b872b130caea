#pragma once
// The OpenGL implementation that renders offscreen (Mesa's llvmpipe through OSMesa), for the
// records that make a run reproducible.
#include <string>

#include "planner/error.h"

namespace graspcheck {

// GL_VERSION and GL_RENDERER of a fresh OSMesa context, e.g. "4.5 (Core Profile) Mesa 22.3.6"
// and "llvmpipe (LLVM 15.0.6, 256 bits)". Made once per process (the first call creates and
// drops a context, ~50 ms) and cached. Errors: kRenderFailed when no context can be made.
struct GlInfo {
  std::string version;
  std::string renderer;
};
Expected<GlInfo> OffscreenGlInfo();

}  // namespace graspcheck
