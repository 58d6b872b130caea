#include "render/text.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <unordered_map>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb/stb_truetype.h>
#pragma GCC diagnostic pop

#include "planner/file_io.h"

#ifndef GRASPCHECK_FONT_PATH
#define GRASPCHECK_FONT_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#endif

namespace graspcheck {

namespace {

struct Font {
  std::string bytes;                  // the file, when it could not be mapped
  const unsigned char* data = nullptr;  // the file's bytes (mapped read-only, or bytes.data())
  size_t size = 0;
  stbtt_fontinfo info;
  std::string error;
};

// Loaded once per process; stbtt_fontinfo is read-only after init, so threads can share it.
// The file is mapped, not read: stb_truetype touches a few tables of DejaVu Sans' 740 kB, and
// copying all of it cost a validate process ~5 ms of page faults on this machine.
const Font& GetFont() {
  static Font font;
  static std::once_flag once;
  std::call_once(once, [] {
    const char* env = std::getenv("GRASPCHECK_FONT");
    const std::string path = env && *env ? env : GRASPCHECK_FONT_PATH;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* m = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (m != MAP_FAILED) {  // kept for the life of the process, like the fontinfo that points into it
        font.data = static_cast<const unsigned char*>(m);
        font.size = static_cast<size_t>(st.st_size);
      }
    }
    if (fd >= 0) ::close(fd);
    if (!font.data) {
      auto bytes = ReadFile(path);
      if (!bytes) {
        font.error = "font " + path + " not found (install Debian's fonts-dejavu-core)";
        return;
      }
      font.bytes = std::move(*bytes);
      font.data = reinterpret_cast<const unsigned char*>(font.bytes.data());
      font.size = font.bytes.size();
    }
    const int offset = stbtt_GetFontOffsetForIndex(font.data, 0);
    if (font.size < 12 || offset < 0 || !stbtt_InitFont(&font.info, font.data, offset)) font.error = "cannot parse font " + path;
  });
  return font;
}

// A rasterised glyph: coverage bitmap and its box relative to the pen on the baseline.
struct Glyph {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<unsigned char> coverage;
};

// Glyphs already rasterised by this thread, by code point, scale and subpixel offset (exact
// float bits, so a cached glyph is the very bitmap stb_truetype would make). Snapshot labels
// repeat a few words ("close: held") thousands of times in a run.
const Glyph& CachedGlyph(const Font& f, int codepoint, float scale, float frac) {
  struct Key {
    int cp;
    uint32_t scale_bits, frac_bits;
    bool operator==(const Key& o) const { return cp == o.cp && scale_bits == o.scale_bits && frac_bits == o.frac_bits; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return (static_cast<size_t>(k.cp) * 0x9E3779B97F4A7C15ull) ^ (static_cast<size_t>(k.scale_bits) << 17) ^ k.frac_bits;
    }
  };
  constexpr size_t kMaxCachedGlyphs = 4096;  // a bound on memory (~1 MB of small glyphs); cleared when full
  thread_local std::unordered_map<Key, Glyph, KeyHash> cache;
  Key key{codepoint, 0, 0};
  std::memcpy(&key.scale_bits, &scale, sizeof scale);
  std::memcpy(&key.frac_bits, &frac, sizeof frac);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  if (cache.size() >= kMaxCachedGlyphs) cache.clear();
  Glyph g;
  int bx0, by0, bx1, by1;
  stbtt_GetCodepointBitmapBoxSubpixel(&f.info, codepoint, scale, scale, frac, 0, &bx0, &by0, &bx1, &by1);
  g.x0 = bx0;
  g.y0 = by0;
  g.w = bx1 - bx0;
  g.h = by1 - by0;
  if (g.w > 0 && g.h > 0) {
    g.coverage.assign(static_cast<size_t>(g.w) * g.h, 0);
    stbtt_MakeCodepointBitmapSubpixel(&f.info, g.coverage.data(), g.w, g.h, g.w, scale, scale, frac, 0, codepoint);
  }
  return cache.emplace(key, std::move(g)).first->second;
}

// Decodes UTF-8; invalid bytes become U+FFFD.
std::vector<int> DecodeUtf8(const std::string& s) {
  std::vector<int> out;
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) { out.push_back(0xFFFD); ++i; continue; }
    int cp = n == 1 ? c : c & (0x7F >> n);
    for (int k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += n;
  }
  return out;
}

Status FontError(const Font& f) {
  return MakeError(f.error.find("not found") != std::string::npos ? ErrorCode::kFileNotFound : ErrorCode::kUnreadableFormat,
                   f.error);
}

}  // namespace

Expected<TextExtent> MeasureText(const std::string& utf8, const TextStyle& style) {
  const Font& f = GetFont();
  if (!f.error.empty()) return FontError(f).error();
  const float scale = stbtt_ScaleForPixelHeight(&f.info, static_cast<float>(style.pixel_height));
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&f.info, &ascent, &descent, &gap);
  const std::vector<int> cps = DecodeUtf8(utf8);
  double x = 0;
  for (size_t i = 0; i < cps.size(); ++i) {
    int advance = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(&f.info, cps[i], &advance, &lsb);
    x += advance * scale;
    if (i + 1 < cps.size()) x += scale * stbtt_GetCodepointKernAdvance(&f.info, cps[i], cps[i + 1]);
  }
  TextExtent e;
  e.width = static_cast<int>(std::ceil(x));
  e.ascent = static_cast<int>(std::ceil(ascent * scale));
  e.height = e.ascent + static_cast<int>(std::ceil(-descent * scale));
  return e;
}

Status DrawText(Image* image, int x0, int y0, const std::string& utf8, const TextStyle& style) {
  const Font& f = GetFont();
  if (!f.error.empty()) return FontError(f);
  const float scale = stbtt_ScaleForPixelHeight(&f.info, static_cast<float>(style.pixel_height));
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&f.info, &ascent, &descent, &gap);
  const int baseline = y0 + static_cast<int>(std::ceil(ascent * scale));
  const std::vector<int> cps = DecodeUtf8(utf8);
  double pen = x0;
  for (size_t i = 0; i < cps.size(); ++i) {
    int advance = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(&f.info, cps[i], &advance, &lsb);
    const float frac = static_cast<float>(pen - std::floor(pen));
    const Glyph& glyph = CachedGlyph(f, cps[i], scale, frac);
    const int w = glyph.w, h = glyph.h;
    if (w > 0 && h > 0) {
      const int gx = static_cast<int>(std::floor(pen)) + glyph.x0, gy = baseline + glyph.y0;
      for (int yy = 0; yy < h; ++yy)
        for (int xx = 0; xx < w; ++xx) {
          const int cov = glyph.coverage[static_cast<size_t>(yy) * w + xx];
          if (cov == 0) continue;
          Rgba8 c = style.color;
          c.a = static_cast<uint8_t>(cov * style.color.a / 255);
          image->blend(gx + xx, gy + yy, c);
        }
    }
    pen += advance * scale;
    if (i + 1 < cps.size()) pen += scale * stbtt_GetCodepointKernAdvance(&f.info, cps[i], cps[i + 1]);
  }
  return Ok{};
}

}  // namespace graspcheck
