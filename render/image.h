// 8-bit RGBA images and PNG files (libpng). Row 0 is the TOP of the picture, as in a PNG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planner/error.h"

namespace graspcheck {

// Straight (not premultiplied) RGBA, 8 bits per channel, rows top to bottom.
struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba8& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
  bool operator!=(const Rgba8& o) const { return !(*this == o); }
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // [height][width][4]

  Image() = default;
  Image(int w, int h, Rgba8 fill = Rgba8{});
  bool empty() const { return width <= 0 || height <= 0; }
  uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  const uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  Rgba8 at(int x, int y) const;
  void set(int x, int y, Rgba8 c);
  // Alpha-blends c over the pixel (straight alpha, c.a = coverage).
  void blend(int x, int y, Rgba8 c);
  bool operator==(const Image& o) const { return width == o.width && height == o.height && rgba == o.rgba; }
};

struct PngOptions {
  double dpi = 0;              // written as pHYs when > 0 (pixels per metre = dpi / 0.0254)
  int compression_level = 6;   // zlib 0..9; 1 is several times faster than 6 for snapshots
  bool fast_filters = false;   // true: only the SUB filter (fast); false: libpng's adaptive choice
  // true: no filter on any row (overrides fast_filters). Fastest, and on snapshots (a flat
  // backdrop, Gouraud-shaded parts) also the smallest at zlib level 1: 0.19 ms and 5.7 kB for a
  // 240x180 validate snapshot where SUB took 0.24 ms and 6.2 kB.
  bool no_filter = false;
  bool rle = false;            // zlib's Z_RLE strategy (runs only): faster, for flat-shaded pictures
  // With no_filter: the rows are compressed by libdeflate (level compression_level, 1..12) rather
  // than by zlib inside libpng, and libpng writes them as one IDAT chunk (libpng still writes the
  // signature, IHDR, pHYs and every chunk's CRC). On the 69 snapshots of a 60-grasp mug validate,
  // level 1: 238 us and 5.5 kB per picture, where zlib level 1 took 365 us and 6.3 kB.
  bool libdeflate = false;
  bool keep_alpha = true;      // false, or every pixel opaque: written as RGB (smaller)
  // WritePng: true flushes the file to disk (fsync) before renaming it into place; false only
  // renames (still never a torn file, but may be lost in a power cut). Snapshots use false:
  // thousands of small files, where each fsync cost ~1 ms of CPU and several of waiting.
  bool durable = true;
};

// Encodes to PNG bytes in memory. Errors: kRenderFailed (libpng), kInvalidArgument (empty image).
Expected<std::string> EncodePng(const Image& image, const PngOptions& options = {});
// Encodes and writes atomically. Errors: kIoError when the folder is missing or unwritable.
Status WritePng(const Image& image, const std::string& path, const PngOptions& options = {});
// Reads any 8-bit or 16-bit PNG into RGBA8. Errors: kFileNotFound, kUnreadableFormat.
Expected<Image> ReadPng(const std::string& path);
// Reads the pHYs resolution of a PNG in dots per inch; 0 when absent.
Expected<double> ReadPngDpi(const std::string& path);

// Copies src into dst with its top-left corner at (x, y); clipped to dst.
void Blit(const Image& src, int x, int y, Image* dst);
// Box-filter downsample by an integer factor (supersampling resolve).
Image Downsample(const Image& src, int factor);
// Fills a rectangle (clipped); blends when c.a < 255.
void FillRect(Image* image, int x, int y, int w, int h, Rgba8 c);
// Draws a rectangular frame of the given thickness inside the image border.
void DrawFrame(Image* image, int thickness, Rgba8 c);

// Comparison for golden images.
struct ImageDiff {
  bool same_size = false;
  int max_channel_diff = 0;       // largest |a - b| over all channels, 0..255
  double mean_abs_diff = 0;       // mean |a - b| over all channels, 0..255
  size_t pixels_over = 0;         // pixels with some channel differing by more than the per-pixel tolerance
  double fraction_over = 0;       // pixels_over / pixel count
  Image diff;                     // |a - b| amplified, red where over the tolerance
};
ImageDiff CompareImages(const Image& a, const Image& b, int per_pixel_tolerance);

}  // namespace graspcheck
