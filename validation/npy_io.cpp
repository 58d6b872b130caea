#include "validation/npy_io.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <unzip.h>
#include <zip.h>

#include "planner/file_io.h"

namespace graspcheck {
namespace {

Error Bad(const std::string& m) { return MakeError(ErrorCode::kUnreadableFormat, m); }

// The value of `key` in the header's Python dict literal ("'descr': '<f8', ...").
bool HeaderField(const std::string& h, const std::string& key, std::string* value) {
  const size_t k = h.find("'" + key + "'");
  if (k == std::string::npos) return false;
  size_t p = h.find(':', k);
  if (p == std::string::npos) return false;
  ++p;
  while (p < h.size() && std::isspace(static_cast<unsigned char>(h[p]))) ++p;
  if (p >= h.size()) return false;
  size_t end;
  if (h[p] == '\'') {
    end = h.find('\'', p + 1);
    if (end == std::string::npos) return false;
    *value = h.substr(p + 1, end - p - 1);
  } else if (h[p] == '(') {
    end = h.find(')', p);
    if (end == std::string::npos) return false;
    *value = h.substr(p + 1, end - p - 1);
  } else {
    end = p;
    while (end < h.size() && (std::isalnum(static_cast<unsigned char>(h[end])))) ++end;
    *value = h.substr(p, end - p);
  }
  return true;
}

bool HostLittleEndian() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

}  // namespace

size_t NpyArray::size() const {
  size_t n = 1;
  for (size_t s : shape) n *= s;
  return n;
}

Expected<NpyArray> ParseNpy(const std::string& bytes, const std::string& where) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return Bad(where + ": not an .npy file (bad magic)");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len, offset;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return Bad(where + ": truncated .npy header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    return Bad(where + ": unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) return Bad(where + ": truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);
  std::string descr, fortran, shape_text;
  if (!HeaderField(header, "descr", &descr) || !HeaderField(header, "fortran_order", &fortran) ||
      !HeaderField(header, "shape", &shape_text))
    return Bad(where + ": .npy header lacks descr, fortran_order or shape");
  NpyArray a;
  std::stringstream ss(shape_text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \tL");
    if (b == std::string::npos) continue;
    item = item.substr(b, e - b + 1);
    try {
      size_t used = 0;
      const unsigned long long v = std::stoull(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      a.shape.push_back(static_cast<size_t>(v));
    } catch (...) {
      return Bad(where + ": bad .npy shape (" + shape_text + ")");
    }
  }
  if (descr.size() < 3) return Bad(where + ": unsupported dtype '" + descr + "'");
  const char order = descr[0], kind = descr[1];
  int width = 0;
  try {
    width = std::stoi(descr.substr(2));
  } catch (...) {
    return Bad(where + ": unsupported dtype '" + descr + "'");
  }
  const bool ok_kind = (kind == 'f' && (width == 4 || width == 8)) ||
                       ((kind == 'i' || kind == 'u') && (width == 1 || width == 2 || width == 4 || width == 8)) ||
                       (kind == 'b' && width == 1);
  if (!ok_kind || (order != '<' && order != '>' && order != '|' && order != '='))
    return Bad(where + ": unsupported dtype '" + descr + "' (floats, integers and bools only)");
  const size_t n = a.size();
  const size_t data_at = offset + header_len;
  if (bytes.size() - data_at != n * static_cast<size_t>(width))
    return Bad(where + ": the data holds " + std::to_string(bytes.size() - data_at) + " bytes, the shape needs " +
               std::to_string(n * width));
  const bool swap = width > 1 && ((order == '<') != HostLittleEndian()) && order != '|' && order != '=';
  a.data.resize(n);
  for (size_t i = 0; i < n; ++i) {
    unsigned char b[8];
    std::memcpy(b, bytes.data() + data_at + i * width, width);
    if (swap)
      for (int k = 0; k < width / 2; ++k) std::swap(b[k], b[width - 1 - k]);
    double v = 0;
    if (kind == 'f' && width == 8) {
      std::memcpy(&v, b, 8);
    } else if (kind == 'f') {
      float f;
      std::memcpy(&f, b, 4);
      v = f;
    } else if (kind == 'b') {
      v = b[0] ? 1.0 : 0.0;
    } else if (kind == 'u') {
      uint64_t u = 0;
      std::memcpy(&u, b, width);  // little-endian host (checked by HostLittleEndian for swaps)
      v = static_cast<double>(u);
    } else {
      int64_t s = 0;
      std::memcpy(&s, b, width);
      if (width < 8 && (b[width - 1] & 0x80)) s -= int64_t{1} << (8 * width);
      v = static_cast<double>(s);
    }
    a.data[i] = v;
  }
  if (fortran == "True" && a.shape.size() > 1) {  // to C order
    std::vector<double> c(n);
    const size_t d = a.shape.size();
    std::vector<size_t> idx(d, 0);
    for (size_t f = 0; f < n; ++f) {
      size_t ci = 0;
      for (size_t k = 0; k < d; ++k) ci = ci * a.shape[k] + idx[k];
      c[ci] = a.data[f];
      for (size_t k = 0; k < d; ++k) {  // Fortran order: the first index runs fastest
        if (++idx[k] < a.shape[k]) break;
        idx[k] = 0;
      }
    }
    a.data = std::move(c);
  }
  return a;
}

std::string SerializeNpy(const NpyArray& a) {
  std::string shape;
  for (size_t s : a.shape) shape += std::to_string(s) + ", ";
  if (a.shape.size() > 1) shape.resize(shape.size() - 1);  // (N, 4, 4); a 1-D shape keeps its comma
  if (a.shape.size() > 1) shape.pop_back();
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + shape + "), }";
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(1);
  out += static_cast<char>(0);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>((header.size() >> 8) & 0xff);
  out += header;
  const size_t at = out.size();
  out.resize(at + a.data.size() * 8);
  for (size_t i = 0; i < a.data.size(); ++i) {
    unsigned char b[8];
    std::memcpy(b, &a.data[i], 8);
    if (!HostLittleEndian())
      for (int k = 0; k < 4; ++k) std::swap(b[k], b[7 - k]);
    std::memcpy(&out[at + i * 8], b, 8);
  }
  return out;
}

Expected<NpyArray> ReadNpy(const std::string& path) {
  auto bytes = ReadFile(path);
  if (!bytes) return bytes.error();
  return ParseNpy(*bytes, path);
}

Status WriteNpy(const std::string& path, const NpyArray& a) { return WriteFileAtomic(path, SerializeNpy(a)); }

Expected<std::map<std::string, NpyArray>> ReadNpz(const std::string& path) {
  if (!std::filesystem::exists(path)) return MakeError(ErrorCode::kFileNotFound, path + ": no such file");
  unzFile zf = unzOpen64(path.c_str());
  if (!zf) return Bad(path + ": not an .npz (zip) file");
  std::map<std::string, NpyArray> out;
  std::string error;
  for (int rc = unzGoToFirstFile(zf); rc == UNZ_OK && error.empty(); rc = unzGoToNextFile(zf)) {
    char name[1024];
    unz_file_info64 info;
    if (unzGetCurrentFileInfo64(zf, &info, name, sizeof name, nullptr, 0, nullptr, 0) != UNZ_OK) {
      error = path + ": unreadable zip entry";
      break;
    }
    std::string member = name;
    if (member.size() < 4 || member.compare(member.size() - 4, 4, ".npy") != 0) continue;
    if (unzOpenCurrentFile(zf) != UNZ_OK) {
      error = path + ": cannot open member " + member;
      break;
    }
    std::string bytes(static_cast<size_t>(info.uncompressed_size), '\0');
    const int got = bytes.empty() ? 0 : unzReadCurrentFile(zf, bytes.data(), static_cast<unsigned>(bytes.size()));
    const int closed = unzCloseCurrentFile(zf);  // checks the CRC
    if (got != static_cast<int>(bytes.size()) || closed != UNZ_OK) {
      error = path + ": member " + member + " is truncated or fails its CRC";
      break;
    }
    auto a = ParseNpy(bytes, path + ":" + member);
    if (!a) {
      error = a.error().message;
      break;
    }
    out[member.substr(0, member.size() - 4)] = std::move(*a);
  }
  unzClose(zf);
  if (!error.empty()) return Bad(error);
  return out;
}

Status WriteNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays) {
  const std::string tmp = path + ".tmp";
  zipFile zf = zipOpen64(tmp.c_str(), APPEND_STATUS_CREATE);
  if (!zf) return MakeError(ErrorCode::kIoError, path + ": cannot create");
  bool ok = true;
  for (const auto& [name, a] : arrays) {
    const std::string bytes = SerializeNpy(a);
    zip_fileinfo zi{};
    ok = ok && zipOpenNewFileInZip64(zf, (name + ".npy").c_str(), &zi, nullptr, 0, nullptr, 0, nullptr, 0, 0, 1) == ZIP_OK;
    ok = ok && zipWriteInFileInZip(zf, bytes.data(), static_cast<unsigned>(bytes.size())) == ZIP_OK;
    ok = ok && zipCloseFileInZip(zf) == ZIP_OK;
  }
  ok = zipClose(zf, nullptr) == ZIP_OK && ok;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    return MakeError(ErrorCode::kIoError, path + ": cannot write");
  }
  return Ok{};
}

}  // namespace graspcheck
