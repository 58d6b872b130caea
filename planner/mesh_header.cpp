#include "planner/mesh_header.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "planner/mesh_io.h"

namespace graspcheck {
namespace {

constexpr size_t kMaxHeaderBytes = 1 << 16;  // a PLY header longer than this is not one
constexpr size_t kChunk = 1 << 16;

// Sequential reader over a file in fixed-size chunks.
class ChunkReader {
 public:
  ChunkReader(const std::string& path, uintmax_t offset) : in_(path, std::ios::binary) {
    in_.seekg(static_cast<std::streamoff>(offset));
  }
  // Next byte, or -1 at the end.
  int Get() {
    if (pos_ == len_ && !Fill()) return -1;
    return static_cast<unsigned char>(buf_[pos_++]);
  }
  // Skips `n` bytes; false when the file ends first.
  bool Skip(uint64_t n) {
    while (n > 0) {
      if (pos_ == len_ && !Fill()) return false;
      const uint64_t take = std::min<uint64_t>(n, len_ - pos_);
      pos_ += take;
      n -= take;
    }
    return true;
  }
  bool Read(char* out, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const int c = Get();
      if (c < 0) return false;
      out[i] = static_cast<char>(c);
    }
    return true;
  }
  // Next whitespace-separated token; empty at the end.
  std::string Token() {
    int c = Get();
    while (c >= 0 && std::isspace(c)) c = Get();
    std::string t;
    while (c >= 0 && !std::isspace(c)) {
      t += static_cast<char>(c);
      c = Get();
    }
    return t;
  }

 private:
  bool Fill() {
    in_.read(buf_, kChunk);
    len_ = static_cast<size_t>(in_.gcount());
    pos_ = 0;
    return len_ > 0;
  }
  std::ifstream in_;
  char buf_[kChunk];
  size_t pos_ = 0, len_ = 0;
};

struct PlyProperty {
  bool list = false;
  int count_size = 0;  // bytes of a list's length (binary)
  bool count_signed = false;
  int size = 0;        // bytes of the scalar, or of one list item
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Bytes of a PLY scalar type, 0 when the name is not one; *is_signed for integer types.
int PlyTypeSize(const std::string& t, bool* is_signed = nullptr) {
  struct T { const char* name; int size; bool is_signed; };
  static const T kTypes[] = {{"char", 1, true},    {"int8", 1, true},     {"uchar", 1, false},  {"uint8", 1, false},
                             {"short", 2, true},   {"int16", 2, true},    {"ushort", 2, false}, {"uint16", 2, false},
                             {"int", 4, true},     {"int32", 4, true},    {"uint", 4, false},   {"uint32", 4, false},
                             {"float", 4, true},   {"float32", 4, true},  {"double", 8, true},  {"float64", 8, true}};
  for (const T& k : kTypes)
    if (t == k.name) {
      if (is_signed) *is_signed = k.is_signed;
      return k.size;
    }
  return 0;
}

bool IsIntegerType(const std::string& t) { return t.find("float") == std::string::npos && t != "double"; }

bool ParseCount(const std::string& s, uint64_t* out) {
  if (s.empty() || s.size() > 19 || !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  *out = std::strtoull(s.c_str(), nullptr, 10);
  return true;
}

Error Truncated(const std::string& path, const std::string& what) {
  return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + " is truncated or inconsistent: " + what);
}

Status CheckCounts(const std::string& path, uint64_t vertices, uint64_t faces) {
  if (vertices > kMaxMeshVertices || faces > kMaxMeshTriangles)
    return MakeError(ErrorCode::kLimitExceeded, "mesh " + path + " declares " + std::to_string(vertices) +
                                                    " vertices and " + std::to_string(faces) + " faces; the limits are " +
                                                    std::to_string(kMaxMeshVertices) + " vertices and " +
                                                    std::to_string(kMaxMeshTriangles) + " faces");
  return Ok{};
}

uint64_t ReadUnsigned(const char* b, int size, bool big_endian, bool is_signed, bool* negative) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const unsigned char byte = static_cast<unsigned char>(b[big_endian ? i : size - 1 - i]);
    v = (v << 8) | byte;
  }
  *negative = is_signed && (v >> (8 * size - 1)) & 1;
  return v;
}

Status CheckPly(const std::string& path, uintmax_t file_size, const std::string& head) {
  const size_t end = head.find("end_header");
  if (end == std::string::npos) return Truncated(path, "PLY header has no end_header in its first 64 KiB");
  size_t data = head.find('\n', end);
  if (data == std::string::npos) return Truncated(path, "PLY header ends without a newline after end_header");
  ++data;
  std::istringstream lines(head.substr(0, end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string w;
    words >> w;
    if (w == "format") {
      words >> format;
    } else if (w == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      if (!ParseCount(count, &e.count)) return Truncated(path, "PLY element '" + e.name + "' has a bad count '" + count + "'");
      elements.push_back(e);
    } else if (w == "property") {
      if (elements.empty()) return Truncated(path, "PLY property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        p.list = true;
        p.count_size = PlyTypeSize(count_type, &p.count_signed);
        p.size = PlyTypeSize(item_type);
        if (!p.count_size || !IsIntegerType(count_type) || !p.size)
          return Truncated(path, "PLY list property types '" + count_type + " " + item_type + "' are not PLY types");
      } else {
        p.size = PlyTypeSize(type);
        if (!p.size) return Truncated(path, "PLY property type '" + type + "' is not a PLY type");
      }
      elements.back().properties.push_back(p);
    } else if (!w.empty() && w != "ply" && w != "comment" && w != "obj_info") {
      // assimp's reader searches on past a line it does not know, and can loop (a fuzzer
      // finding): the header holds only the keywords of the PLY format.
      std::string shown = w.substr(0, 24);
      for (char& c : shown)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
      return Truncated(path, "PLY header line '" + shown + (w.size() > 24 ? "..." : "") +
                                 "' is not a PLY keyword (format, element, property, comment, obj_info)");
    }
  }
  const bool ascii = format == "ascii";
  const bool big_endian = format == "binary_big_endian";
  if (!ascii && !big_endian && format != "binary_little_endian")
    return MakeError(ErrorCode::kUnreadableFormat, "mesh " + path + ": unknown PLY format '" + format + "'");
  const uintmax_t available = file_size - data;

  uint64_t vertices = 0, faces = 0;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") vertices = e.count;
    if (e.name == "face") faces = e.count;
  }
  if (Status st = CheckCounts(path, vertices, faces); !st.ok()) return st;

  // Each item takes at least this much, whatever its lists hold: refuse a header that promises
  // more than the file can hold before reading any data.
  long double least = 0;
  for (const PlyElement& e : elements) {
    long double per_item = 0;
    for (const PlyProperty& p : e.properties) per_item += ascii ? 2 : p.list ? p.count_size : p.size;
    least += per_item * static_cast<long double>(e.count);
  }
  if (ascii) least -= 1;  // the last token needs no separator
  if (least > static_cast<long double>(available)) {
    std::string declared;
    for (const PlyElement& e : elements) declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
    return Truncated(path, "the PLY header declares " + declared + ", which need at least " +
                               std::to_string(static_cast<uint64_t>(std::min<long double>(least, 1e19L))) +
                               " bytes; the file holds " + std::to_string(available) + " after its header");
  }
  // Walk the data: every declared item, list lengths included, must be there.
  ChunkReader r(path, data);
  for (const PlyElement& e : elements) {
    bool fixed = true;
    uint64_t row = 0;
    for (const PlyProperty& p : e.properties) {
      fixed = fixed && !p.list;
      row += p.size;
    }
    auto short_at = [&](uint64_t item) {
      return Truncated(path, "the file ends in PLY element '" + e.name + "' at item " + std::to_string(item) + " of " +
                                 std::to_string(e.count));
    };
    if (!ascii && fixed) {
      if (!r.Skip(row * e.count)) return short_at(0);  // the bound above makes this exact
      continue;
    }
    for (uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        if (ascii) {
          const std::string t = r.Token();
          if (t.empty()) return short_at(i);
          if (!p.list) continue;
          char* stop = nullptr;
          const long long n = std::strtoll(t.c_str(), &stop, 10);
          if (*stop != '\0' || n < 0)
            return Truncated(path, "PLY element '" + e.name + "' item " + std::to_string(i) + " has a bad list length '" + t + "'");
          for (long long k = 0; k < n; ++k)
            if (r.Token().empty()) return short_at(i);
        } else if (!p.list) {
          if (!r.Skip(p.size)) return short_at(i);
        } else {
          char b[4];
          if (!r.Read(b, p.count_size)) return short_at(i);
          bool negative = false;
          const uint64_t n = ReadUnsigned(b, p.count_size, big_endian, p.count_signed, &negative);
          if (negative)
            return Truncated(path, "PLY element '" + e.name + "' item " + std::to_string(i) + " has a negative list length");
          if (!r.Skip(n * p.size)) return short_at(i);
        }
      }
    }
  }
  return Ok{};
}

Status CheckBinaryStl(const std::string& path, uintmax_t file_size, const std::string& head) {
  size_t first = head.find_first_not_of(" \t\r\n");
  const bool says_solid = first != std::string::npos && head.compare(first, 5, "solid") == 0;
  if (file_size < 84) {
    if (says_solid) return Ok{};  // ASCII: assimp's text parser has no counts to trust
    return Truncated(path, "a binary STL needs an 84-byte header, the file has " + std::to_string(file_size) + " bytes");
  }
  uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(head[80 + i]);
  const uintmax_t needed = 84 + 50 * static_cast<uintmax_t>(n);
  if (says_solid && needed != file_size) return Ok{};  // ASCII
  if (Status st = CheckCounts(path, 0, n); !st.ok()) return st;
  if (needed > file_size)
    return Truncated(path, "the binary STL header declares " + std::to_string(n) + " triangles (" +
                               std::to_string(needed) + " bytes), the file has " + std::to_string(file_size));
  return Ok{};
}

Status CheckOff(const std::string& path, uintmax_t file_size) {
  ChunkReader r(path, 0);
  std::string t = r.Token();
  if (t.size() < 3 || t.compare(t.size() - 3, 3, "OFF") != 0) return Ok{};
  uint64_t v = 0, f = 0;
  std::string vs = r.Token();
  while (!vs.empty() && vs[0] == '#') {  // a comment: skip to the end of the line
    int c = 0;
    while ((c = r.Get()) >= 0 && c != '\n') {}
    vs = r.Token();
  }
  const std::string fs_ = r.Token();
  // assimp reads the counts with strtoul, unchecked: a count of 20 digits or "-1" wraps to an
  // allocation of gigabytes (a fuzzer finding). A count beyond 19 digits is beyond every limit.
  auto count = [](const std::string& t, uint64_t* n) {
    if (ParseCount(t, n)) return true;
    const bool digits = !t.empty() && std::all_of(t.begin(), t.end(), [](unsigned char c) { return std::isdigit(c); });
    if (digits) *n = UINT64_MAX;
    return digits;
  };
  if (!count(vs, &v) || !count(fs_, &f))
    return Truncated(path, "the OFF header's counts '" + vs.substr(0, 24) + " " + fs_.substr(0, 24) + "' are not counts");
  if (Status st = CheckCounts(path, v, f); !st.ok()) return st;
  // A vertex is at least "x y z\n" (6 bytes), a face at least "3 a b c\n" (8 bytes).
  const long double least = 6.0L * v + 8.0L * f;
  if (least > static_cast<long double>(file_size))
    return Truncated(path, "the OFF header declares " + std::to_string(v) + " vertices and " + std::to_string(f) +
                               " faces, more than its " + std::to_string(file_size) + " bytes can hold");
  return Ok{};
}

// COLLADA's number lists (<p>, <v>, <vcount>, <h>, <float_array>, <int_array>) hold only
// numbers: Debian's assimp loops for ever on a stray character inside an index list (a fuzzer
// finding, "<p>0 2 1 0$1 ...</p>"), so any other character is refused before it reads the file.
Status CheckColladaNumberLists(const std::string& path) {
  static const char* const kLists[] = {"p", "v", "vcount", "h", "float_array", "int_array"};
  ChunkReader r(path, 0);
  uint64_t offset = 0;  // of the character last read
  auto next = [&] {
    ++offset;
    return r.Get();
  };
  for (int c = next(); c >= 0;) {
    if (c != '<') {
      c = next();
      continue;
    }
    std::string name;
    while ((c = next()) >= 0 && !std::isspace(c) && c != '>' && c != '/' && name.size() < 16) name += static_cast<char>(c);
    if (std::find_if(std::begin(kLists), std::end(kLists), [&](const char* l) { return name == l; }) == std::end(kLists))
      continue;
    int prev = 0;
    while (c >= 0 && c != '>') prev = c, c = next();  // the rest of the start tag
    if (c < 0 || prev == '/') continue;              // the end of the file, or an empty <p/>
    while ((c = next()) >= 0 && c != '<')
      if (!std::isspace(c) && !std::isdigit(c) && !std::strchr("+-.eE", c)) {
        char shown[8];
        std::snprintf(shown, sizeof shown, std::isprint(c) ? "'%c'" : "0x%02x", c);
        return Truncated(path, "COLLADA <" + name + "> holds " + shown + " at byte " + std::to_string(offset) +
                                   ", which is not part of a number");
      }
  }
  return Ok{};
}

}  // namespace

Status CheckMeshHeader(const std::string& path, uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return MakeError(ErrorCode::kFileNotFound, "cannot open mesh file " + path);
  std::string head(std::min<uintmax_t>(file_size, kMaxHeaderBytes), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (head.compare(0, 4, "ply\n") == 0 || head.compare(0, 5, "ply\r\n") == 0) return CheckPly(path, file_size, head);
  if (ext == ".stl") return CheckBinaryStl(path, file_size, head);
  if (ext == ".off") return CheckOff(path, file_size);
  if (ext == ".dae") return CheckColladaNumberLists(path);
  return Ok{};
}

}  // namespace graspcheck
