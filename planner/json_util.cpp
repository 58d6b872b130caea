#include "planner/json_util.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "planner/file_io.h"

namespace graspcheck {
namespace {

using nlohmann::json;

// Integers beyond 2^53 are not exact in a double: such a float is refused as an integer.
constexpr double kMaxExactDouble = 9007199254740992.0;
constexpr size_t kMaxQuotedValue = 60;  // characters of a bad value shown in a message

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

std::string Quote(const json& v) {
  std::string s = v.dump();
  if (s.size() > kMaxQuotedValue) s = s.substr(0, kMaxQuotedValue) + "...";
  return s;
}

const char* TypeName(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

// Thrown out of nlohmann's parser callback to stop at the first duplicate key.
struct DuplicateKey {
  std::string pointer;
};

// Tracks the JSON pointer of the value being parsed, and the keys seen in each open object.
class DuplicateKeyCheck {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back({false, 0, "", {}}); break;
      case json::parse_event_t::array_start: frames_.push_back({true, 0, "", {}}); break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) throw DuplicateKey{Pointer()};
        break;
      }
      case json::parse_event_t::value: ElementDone(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  void ElementDone() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string Pointer() const {
    std::string p;
    for (const Frame& f : frames_) p = f.array ? JsonPointerChild(p, f.index) : JsonPointerChild(p, f.key);
    return p;
  }
  std::vector<Frame> frames_;
};

// Deepest nesting of arrays and objects in `text` (strings skipped); stops counting past
// `limit` and reports the byte offset where it was passed.
int NestingDepth(const std::string& text, int limit, size_t* where) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (depth > limit) {
        *where = i;
        return depth;
      }
    } else if (c == ']' || c == '}') --depth;
  }
  return deepest;
}

size_t LineOf(const std::string& text, size_t offset) {
  size_t line = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

}  // namespace

std::string JsonPointerChild(const std::string& pointer, const std::string& key) {
  std::string out = pointer + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string JsonPointerChild(const std::string& pointer, size_t index) { return pointer + "/" + std::to_string(index); }

Expected<json> ParseJsonText(const std::string& text, const std::string& file, ErrorCode syntax_code) {
  if (text.size() > kMaxJsonBytes)
    return MakeError(ErrorCode::kLimitExceeded, file + ": " + std::to_string(text.size()) +
                                                    " bytes of JSON, more than the limit of " +
                                                    std::to_string(kMaxJsonBytes) + " bytes");
  size_t where = 0;
  if (NestingDepth(text, kMaxJsonDepth, &where) > kMaxJsonDepth)
    return MakeError(ErrorCode::kLimitExceeded, file + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                                    " levels (line " + std::to_string(LineOf(text, where)) + ")");
  try {
    return json::parse(text, DuplicateKeyCheck());
  } catch (const DuplicateKey& d) {
    return MakeError(ErrorCode::kSchemaViolation, file + ": " + d.pointer + ": duplicate key (each key may appear once)");
  } catch (const json::exception& e) {
    return MakeError(syntax_code, file + ": not valid JSON: " + e.what());
  }
}

Expected<json> ReadJsonFile(const std::string& path, ErrorCode syntax_code) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  return ParseJsonText(*text, path, syntax_code);
}

bool NumberRange::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string NumberRange::ToString() const {
  return std::string(min_open || std::isinf(min) ? "(" : "[") + Num(min) + ", " + Num(max) +
         (max_open || std::isinf(max) ? ")" : "]");
}

Error SchemaError(const std::string& file, const std::string& pointer, const std::string& what) {
  const std::string where = pointer.empty() ? std::string("(top level)") : pointer;
  return MakeError(ErrorCode::kSchemaViolation, (file.empty() ? "" : file + ": ") + where + ": " + what);
}

bool JsonToInt64(const json& v, int64_t min, int64_t max, int64_t* out, std::string* why) {
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (v.is_number_integer() && !v.is_number_unsigned()) {
    const int64_t x = v.get<int64_t>();
    if (x < min || x > max) {
      *why = "must be " + range + ", got " + std::to_string(x);
      return false;
    }
    *out = x;
    return true;
  }
  if (v.is_number_unsigned()) {
    const uint64_t x = v.get<uint64_t>();
    if (max < 0 || x > static_cast<uint64_t>(max) || (min > 0 && x < static_cast<uint64_t>(min))) {
      *why = "must be " + range + ", got " + std::to_string(x);
      return false;
    }
    *out = static_cast<int64_t>(x);
    return true;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d)) {
      *why = "must be " + range + ", got " + Quote(v) + " (not an integer)";
      return false;
    }
    if (std::fabs(d) > kMaxExactDouble || d < static_cast<double>(min) || d > static_cast<double>(max)) {
      *why = "must be " + range + ", got " + Quote(v);
      return false;
    }
    *out = static_cast<int64_t>(d);
    return true;
  }
  *why = "must be " + range + ", got " + std::string(TypeName(v)) + " " + Quote(v);
  return false;
}

int JsonToIntOrThrow(const json& v, const std::string& what, int64_t min, int64_t max) {
  min = std::max<int64_t>(min, std::numeric_limits<int>::min());
  max = std::min<int64_t>(max, std::numeric_limits<int>::max());
  int64_t x = 0;
  std::string why;
  if (!JsonToInt64(v, min, max, &x, &why)) throw std::domain_error(what + " " + why);
  return static_cast<int>(x);
}

int IntFieldOr(const json& j, const std::string& key, int fallback, int64_t min, int64_t max) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  return JsonToIntOrThrow(j.at(key), "\"" + key + "\"", min, max);
}

std::vector<int> IntArrayFieldOr(const json& j, const std::string& key) {
  std::vector<int> out;
  if (!j.is_object() || !j.contains(key)) return out;
  const json& a = j.at(key);
  if (!a.is_array()) throw std::domain_error("\"" + key + "\" must be an array of integers, got " + TypeName(a));
  out.reserve(a.size());
  for (size_t i = 0; i < a.size(); ++i) out.push_back(JsonToIntOrThrow(a[i], "\"" + key + "\"[" + std::to_string(i) + "]"));
  return out;
}

JsonFields::JsonFields(const json& j, std::string file, std::string pointer)
    : j_(j), file_(std::move(file)), pointer_(std::move(pointer)) {
  if (!j_.is_object()) {
    error_ = SchemaError(file_, pointer_, std::string("must be an object, got ") + TypeName(j_)).message;
  }
}

bool JsonFields::Has(const std::string& key) const { return j_.is_object() && j_.contains(key); }

const json* JsonFields::Take(const std::string& key) {
  seen_.insert(key);
  if (!error_.empty() || !j_.contains(key)) return nullptr;
  return &j_[key];
}

JsonFields& JsonFields::Fail(const std::string& key, const std::string& what) {
  if (error_.empty()) error_ = SchemaError(file_, PointerOf(key), what).message;
  return *this;
}

JsonFields& JsonFields::Known(const std::string& key) {
  seen_.insert(key);
  return *this;
}

JsonFields& JsonFields::Require(const std::string& key) {
  seen_.insert(key);
  if (error_.empty() && !j_.contains(key)) error_ = SchemaError(file_, PointerOf(key), "is required").message;
  return *this;
}

JsonFields& JsonFields::Number(const std::string& key, double* out, const NumberRange& range, const char* unit) {
  const json* v = Take(key);
  if (!v) return *this;
  const std::string allowed = "a number in " + range.ToString() + (*unit ? std::string(" ") + unit : "");
  if (!v->is_number()) return Fail(key, "must be " + allowed + ", got " + TypeName(*v) + " " + Quote(*v));
  const double d = v->get<double>();
  if (!range.Contains(d)) return Fail(key, "must be " + allowed + ", got " + Quote(*v));
  *out = d;
  return *this;
}

JsonFields& JsonFields::Int64(const std::string& key, int64_t* out, int64_t min, int64_t max) {
  const json* v = Take(key);
  if (!v) return *this;
  std::string why;
  if (!JsonToInt64(*v, min, max, out, &why)) Fail(key, why);
  return *this;
}

JsonFields& JsonFields::Int(const std::string& key, int* out, int64_t min, int64_t max) {
  min = std::max<int64_t>(min, std::numeric_limits<int>::min());
  max = std::min<int64_t>(max, std::numeric_limits<int>::max());
  int64_t x = *out;
  Int64(key, &x, min, max);
  if (error_.empty()) *out = static_cast<int>(x);
  return *this;
}

JsonFields& JsonFields::Setting(const IntSetting& s, uint64_t* out) {
  int64_t x = static_cast<int64_t>(*out);
  Int64(s.key, &x, std::max<int64_t>(s.min, 0), s.max);
  if (error_.empty()) *out = static_cast<uint64_t>(x);
  return *this;
}

JsonFields& JsonFields::Bool(const std::string& key, bool* out) {
  const json* v = Take(key);
  if (!v) return *this;
  if (!v->is_boolean()) return Fail(key, std::string("must be true or false, got ") + TypeName(*v) + " " + Quote(*v));
  *out = v->get<bool>();
  return *this;
}

JsonFields& JsonFields::String(const std::string& key, std::string* out, bool allow_empty) {
  const json* v = Take(key);
  if (!v) return *this;
  if (!v->is_string()) return Fail(key, std::string("must be a string, got ") + TypeName(*v) + " " + Quote(*v));
  if (!allow_empty && v->get<std::string>().empty()) return Fail(key, "must be a non-empty string");
  *out = v->get<std::string>();
  return *this;
}

JsonFields& JsonFields::Enum(const std::string& key, std::string* out, const std::vector<std::string>& allowed) {
  std::string list;
  for (size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
  const json* v = Take(key);
  if (!v) return *this;
  if (!v->is_string()) return Fail(key, "must be one of " + list + ", got " + TypeName(*v) + " " + Quote(*v));
  const std::string s = v->get<std::string>();
  for (const auto& a : allowed)
    if (a == s) {
      *out = s;
      return *this;
    }
  return Fail(key, "must be one of " + list + ", got " + Quote(*v));
}

JsonFields& JsonFields::StringList(const std::string& key, std::vector<std::string>* out, bool allow_empty_list) {
  const json* v = Take(key);
  if (!v) return *this;
  if (!v->is_array()) return Fail(key, std::string("must be an array of strings, got ") + TypeName(*v));
  if (v->empty() && !allow_empty_list) return Fail(key, "must be a non-empty array of strings");
  std::vector<std::string> items;
  for (size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    if (!e.is_string() || e.get<std::string>().empty()) {
      if (error_.empty())
        error_ = SchemaError(file_, JsonPointerChild(PointerOf(key), i),
                             std::string("must be a non-empty string, got ") + TypeName(e) + " " + Quote(e))
                     .message;
      return *this;
    }
    items.push_back(e.get<std::string>());
  }
  *out = std::move(items);
  return *this;
}

JsonFields& JsonFields::Vector3(const std::string& key, Eigen::Vector3d* out, const NumberRange& range) {
  const json* v = Take(key);
  if (!v) return *this;
  const std::string allowed = "an array of 3 numbers in " + range.ToString();
  if (!v->is_array() || v->size() != 3) return Fail(key, "must be " + allowed + ", got " + Quote(*v));
  Eigen::Vector3d x;
  for (int k = 0; k < 3; ++k) {
    if (!(*v)[k].is_number() || !range.Contains((*v)[k].get<double>()))
      return Fail(key, "must be " + allowed + ", got " + Quote(*v));
    x[k] = (*v)[k].get<double>();
  }
  *out = x;
  return *this;
}

Status JsonFields::Finish() const {
  if (!error_.empty()) return MakeError(ErrorCode::kSchemaViolation, error_);
  std::string known;
  for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!seen_.count(it.key()))
      return SchemaError(file_, JsonPointerChild(pointer_, it.key()), "unknown key (known keys: " + known + ")");
  return Ok{};
}

}  // namespace graspcheck
