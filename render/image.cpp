#include "render/image.h"

#include <libdeflate.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include "planner/file_io.h"

namespace graspcheck {

Image::Image(int w, int h, Rgba8 fill) : width(w), height(h) {
  rgba.resize(static_cast<size_t>(std::max(w, 0)) * std::max(h, 0) * 4);
  for (size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = fill.r; rgba[i + 1] = fill.g; rgba[i + 2] = fill.b; rgba[i + 3] = fill.a;
  }
}

Rgba8 Image::at(int x, int y) const {
  const uint8_t* p = pixel(x, y);
  return Rgba8{p[0], p[1], p[2], p[3]};
}

void Image::set(int x, int y, Rgba8 c) {
  uint8_t* p = pixel(x, y);
  p[0] = c.r; p[1] = c.g; p[2] = c.b; p[3] = c.a;
}

void Image::blend(int x, int y, Rgba8 c) {
  if (x < 0 || y < 0 || x >= width || y >= height || c.a == 0) return;
  uint8_t* p = pixel(x, y);
  const double sa = c.a / 255.0, da = p[3] / 255.0;
  const double oa = sa + da * (1 - sa);
  if (oa <= 0) return;
  const uint8_t src[3] = {c.r, c.g, c.b};
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<uint8_t>(std::lround((src[k] * sa + p[k] * da * (1 - sa)) / oa));
  p[3] = static_cast<uint8_t>(std::lround(oa * 255.0));
}

namespace {

struct PngWriteState {
  std::string bytes;
  std::string error;
};

void PngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  state->bytes.append(reinterpret_cast<const char*>(data), length);
}
void PngFlush(png_structp) {}
void PngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  if (error) *error = message;
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the pixel loops below read RGBA8 as little-endian words");

// Two pixels per step (little-endian RGBA: alpha in bytes 3 and 7 of each 8).
bool AllOpaque(const Image& image) {
  const uint8_t* p = image.rgba.data();
  const size_t n = image.rgba.size();
  constexpr uint64_t kAlphas = 0xFF000000FF000000ull;
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t two;
    std::memcpy(&two, p + i, 8);
    if ((two & kAlphas) != kAlphas) return false;
  }
  for (i += 3; i < n; i += 4)
    if (p[i] != 255) return false;
  return true;
}

// RGBA to RGB, two pixels per step: the 24 colour bits of each pixel packed into 48 bits and
// stored as 8 bytes, of which the next step overwrites the last 2 (hence the byte-wise tail).
// d has room for 3 * pixels bytes.
void DropAlpha(const uint8_t* s, size_t pixels, uint8_t* d) {
  size_t i = 0;
  for (; i + 3 <= pixels; i += 2) {  // pixel i + 2 exists, so 8 bytes at d + 3 i stay inside
    uint64_t two;
    std::memcpy(&two, s + 4 * i, 8);
    const uint64_t packed = (two & 0xFFFFFFull) | ((two >> 8) & 0xFFFFFF000000ull);
    std::memcpy(d + 3 * i, &packed, 8);
  }
  for (; i < pixels; ++i) {
    d[3 * i] = s[4 * i];
    d[3 * i + 1] = s[4 * i + 1];
    d[3 * i + 2] = s[4 * i + 2];
  }
}
void DropAlpha(const std::vector<uint8_t>& rgba, std::vector<uint8_t>* rgb) {
  rgb->resize(rgba.size() / 4 * 3);
  DropAlpha(rgba.data(), rgba.size() / 4, rgb->data());
}

// libdeflate's compressor for one level, kept per thread (it holds ~0.5 MB of tables).
libdeflate_compressor* ThreadCompressor(int level) {
  struct Deleter {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
  };
  thread_local std::unique_ptr<libdeflate_compressor, Deleter> compressor;
  thread_local int compressor_level = -1;
  if (!compressor || compressor_level != level) {
    compressor.reset(libdeflate_alloc_compressor(level));
    compressor_level = compressor ? level : -1;
  }
  return compressor.get();
}

// The zlib stream of an image's unfiltered scanlines (filter byte 0, then the row's bytes), RGB
// rows when `rgb` or else RGBA rows, into a buffer of this thread that the next call overwrites
// (*stream); returns its size, 0 when libdeflate fails.
size_t DeflateRows(const Image& image, bool rgb, int level, const uint8_t** stream) {
  libdeflate_compressor* c = ThreadCompressor(std::clamp(level, 1, 12));
  if (!c) return 0;
  const size_t channels = rgb ? 3 : 4, stride = 1 + channels * static_cast<size_t>(image.width);
  thread_local std::vector<uint8_t> rows;
  rows.resize(stride * static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    uint8_t* row = rows.data() + stride * static_cast<size_t>(y);
    row[0] = 0;  // filter type None
    const uint8_t* src = image.rgba.data() + 4 * static_cast<size_t>(image.width) * static_cast<size_t>(y);
    if (rgb) DropAlpha(src, static_cast<size_t>(image.width), row + 1);
    else std::memcpy(row + 1, src, channels * static_cast<size_t>(image.width));
  }
  thread_local std::vector<uint8_t> out;  // grown once per size, never cleared: no memset per picture
  out.resize(std::max(out.size(), libdeflate_zlib_compress_bound(c, rows.size())));
  const size_t n = libdeflate_zlib_compress(c, rows.data(), rows.size(), out.data(), out.size());
  *stream = out.data();
  return n;
}

}  // namespace

Expected<std::string> EncodePng(const Image& image, const PngOptions& options) {
  if (image.empty() || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    return MakeError(ErrorCode::kInvalidArgument, "cannot encode an empty or malformed image as PNG");
  const bool rgb = !options.keep_alpha || AllOpaque(image);
  const bool own_deflate = options.libdeflate && options.no_filter;
  const uint8_t* idat = nullptr;
  size_t idat_size = 0;
  if (own_deflate) {
    idat_size = DeflateRows(image, rgb, options.compression_level, &idat);
    if (idat_size == 0) return MakeError(ErrorCode::kRenderFailed, "libdeflate could not compress the image");
  }
  std::vector<uint8_t> rgb_rows;
  if (rgb && !own_deflate) DropAlpha(image.rgba, &rgb_rows);
  std::string error;
  PngWriteState state;
  if (own_deflate) state.bytes.reserve(idat_size + 128);  // signature, IHDR, pHYs, chunk frames
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  if (!png) return MakeError(ErrorCode::kRenderFailed, "libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return MakeError(ErrorCode::kRenderFailed, "libpng: cannot create an info struct");
  }
  std::vector<png_bytep> rows(image.height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return MakeError(ErrorCode::kRenderFailed, "libpng: " + error);
  }
  png_set_write_fn(png, &state, PngWrite, PngFlush);
  png_set_IHDR(png, info, image.width, image.height, 8, rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, std::clamp(options.compression_level, 0, 9));
  if (options.rle) png_set_compression_strategy(png, Z_RLE);
  if (options.no_filter) png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  else if (options.fast_filters) png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  if (options.dpi > 0) {
    const auto ppm = static_cast<png_uint_32>(std::lround(options.dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
  }
  png_write_info(png, info);
  if (own_deflate) {
    // libpng frames the stream as a chunk (length, type, CRC); it counts only IDATs of its own
    // making, so png_write_end would refuse: the IEND chunk is written the same way.
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), idat, idat_size);
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
    png_destroy_write_struct(&png, &info);
    return std::move(state.bytes);
  }
  const size_t stride = static_cast<size_t>(image.width) * (rgb ? 3 : 4);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>((rgb ? rgb_rows.data() : image.rgba.data()) + stride * y);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(state.bytes);
}

Status WritePng(const Image& image, const std::string& path, const PngOptions& options) {
  auto bytes = EncodePng(image, options);
  if (!bytes) return bytes.error();
  if (options.durable) return WriteFileAtomic(path, *bytes);
  // Write a temporary file beside the target, then rename it into place (atomic, no fsync).
  // Plain syscalls: stdio's buffer would add an allocation and a copy per picture.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + "_" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return MakeError(ErrorCode::kIoError, "cannot create " + tmp + ": " + std::strerror(errno));
  bool wrote = true;
  for (size_t done = 0; done < bytes->size();) {
    const ssize_t n = ::write(fd, bytes->data() + done, bytes->size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      wrote = false;
      break;
    }
    done += static_cast<size_t>(n);
  }
  const bool closed = ::close(fd) == 0;
  if (!wrote || !closed) {
    ::unlink(tmp.c_str());
    return MakeError(ErrorCode::kIoError, "cannot write " + path);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return MakeError(ErrorCode::kIoError, "cannot rename onto " + path + ": " + why);
  }
  return Ok{};
}

namespace {

struct PngReadState {
  const std::string* bytes;
  size_t offset = 0;
};

void PngRead(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (state->offset + length > state->bytes->size()) png_error(png, "truncated PNG");
  std::memcpy(data, state->bytes->data() + state->offset, length);
  state->offset += length;
}

// Decodes header and (optionally) pixels.
Status DecodePng(const std::string& path, Image* image, double* dpi) {
  auto bytes = ReadFile(path);
  if (!bytes) return bytes.error();
  if (bytes->size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes->data()), 0, 8) != 0)
    return MakeError(ErrorCode::kUnreadableFormat, path + " is not a PNG file");
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  if (!png) return MakeError(ErrorCode::kRenderFailed, "libpng: cannot create a read struct");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return MakeError(ErrorCode::kRenderFailed, "libpng: cannot create an info struct");
  }
  PngReadState state{&*bytes};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return MakeError(ErrorCode::kUnreadableFormat, path + ": " + error);
  }
  png_set_read_fn(png, &state, PngRead);
  png_read_info(png, info);
  if (dpi) {
    png_uint_32 rx = 0, ry = 0;
    int unit = 0;
    *dpi = 0;
    if (png_get_pHYs(png, info, &rx, &ry, &unit) && unit == PNG_RESOLUTION_METER) *dpi = rx * 0.0254;
  }
  if (image) {
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    const int w = static_cast<int>(png_get_image_width(png, info));
    const int h = static_cast<int>(png_get_image_height(png, info));
    if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 4) png_error(png, "unexpected row layout");
    *image = Image(w, h);
    std::vector<png_bytep> rows(h);
    for (int y = 0; y < h; ++y) rows[y] = image->pixel(0, y);
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return Ok{};
}

}  // namespace

Expected<Image> ReadPng(const std::string& path) {
  Image image;
  auto s = DecodePng(path, &image, nullptr);
  if (!s) return s.error();
  return image;
}

Expected<double> ReadPngDpi(const std::string& path) {
  double dpi = 0;
  auto s = DecodePng(path, nullptr, &dpi);
  if (!s) return s.error();
  return dpi;
}

void Blit(const Image& src, int x, int y, Image* dst) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst->width, x + src.width), y1 = std::min(dst->height, y + src.height);
  if (x1 <= x0) return;
  for (int yy = y0; yy < y1; ++yy)
    std::memcpy(dst->pixel(x0, yy), src.pixel(x0 - x, yy - y), static_cast<size_t>(x1 - x0) * 4);
}

Image Downsample(const Image& src, int factor) {
  if (factor <= 1) return src;
  Image out(src.width / factor, src.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const uint8_t* p = src.pixel(x * factor + dx, y * factor + dy);
          // Average premultiplied colour so transparent samples do not darken edges.
          sum[0] += p[0] * p[3]; sum[1] += p[1] * p[3]; sum[2] += p[2] * p[3]; sum[3] += p[3];
        }
      uint8_t* q = out.pixel(x, y);
      q[3] = static_cast<uint8_t>((sum[3] + n / 2) / n);
      for (int k = 0; k < 3; ++k) q[k] = sum[3] > 0 ? static_cast<uint8_t>((sum[k] + sum[3] / 2) / sum[3]) : 0;
    }
  return out;
}

void FillRect(Image* image, int x, int y, int w, int h, Rgba8 c) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(image->width, x + w), y1 = std::min(image->height, y + h);
  if (x1 <= x0 || y1 <= y0) return;
  if (c.a == 255) {  // opaque: the first row pixel by pixel, the others copied from it
    for (int xx = x0; xx < x1; ++xx) image->set(xx, y0, c);
    const size_t bytes = static_cast<size_t>(x1 - x0) * 4;
    for (int yy = y0 + 1; yy < y1; ++yy) std::memcpy(image->pixel(x0, yy), image->pixel(x0, y0), bytes);
    return;
  }
  for (int yy = y0; yy < y1; ++yy)
    for (int xx = x0; xx < x1; ++xx) image->blend(xx, yy, c);
}

void DrawFrame(Image* image, int t, Rgba8 c) {
  FillRect(image, 0, 0, image->width, t, c);
  FillRect(image, 0, image->height - t, image->width, t, c);
  FillRect(image, 0, t, t, image->height - 2 * t, c);
  FillRect(image, image->width - t, t, t, image->height - 2 * t, c);
}

ImageDiff CompareImages(const Image& a, const Image& b, int tol) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height;
  if (!d.same_size) return d;
  d.diff = Image(a.width, a.height, Rgba8{0, 0, 0, 255});
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.pixel(x, y);
      const uint8_t* q = b.pixel(x, y);
      int worst = 0;
      for (int k = 0; k < 4; ++k) {
        const int e = std::abs(p[k] - q[k]);
        worst = std::max(worst, e);
        sum += e;
      }
      d.max_channel_diff = std::max(d.max_channel_diff, worst);
      const bool over = worst > tol;
      if (over) ++d.pixels_over;
      const auto g = static_cast<uint8_t>(std::min(255, worst * 8));
      d.diff.set(x, y, over ? Rgba8{255, 0, 0, 255} : Rgba8{g, g, g, 255});
    }
  const double n = static_cast<double>(a.width) * a.height;
  d.mean_abs_diff = sum / (4 * n);
  d.fraction_over = d.pixels_over / n;
  return d;
}

}  // namespace graspcheck
