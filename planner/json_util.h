// Reading the JSON files graspcheck loads (suites, scenes, gripper profiles, contacts, grasps):
// one safe parser and one strict field reader, so every file kind reports a bad value the same
// way: the file, the JSON pointer of the value and what is allowed (docs/errors.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planner/error.h"
#include "planner/settings.h"

namespace graspcheck {

// Limits of every JSON file read (docs/errors.md). No graspcheck file nests deeper than ~8.
constexpr int kMaxJsonDepth = 64;
constexpr size_t kMaxJsonBytes = size_t{256} << 20;  // 256 MiB

// Parses `text` (the contents of `file`, named in messages). Refuses, before building anything:
// nesting deeper than kMaxJsonDepth and text longer than kMaxJsonBytes (kLimitExceeded). A
// duplicate key anywhere is kSchemaViolation (with its JSON pointer); text that is not JSON is
// `syntax_code` (the caller's file kind).
Expected<nlohmann::json> ParseJsonText(const std::string& text, const std::string& file,
                                       ErrorCode syntax_code = ErrorCode::kUnreadableFormat);

// Reads and parses a file (kFileNotFound when it does not exist), as ParseJsonText.
Expected<nlohmann::json> ReadJsonFile(const std::string& path, ErrorCode syntax_code = ErrorCode::kUnreadableFormat);

// "/a/b~1c/0" from tokens (escaped per RFC 6901).
std::string JsonPointerChild(const std::string& pointer, const std::string& key);
std::string JsonPointerChild(const std::string& pointer, size_t index);

// An allowed interval of numbers, written as in messages: "[0, 1]", "(0, inf)", ">= 1".
struct NumberRange {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_open = false, max_open = false;
  static NumberRange Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static NumberRange Positive(double hi = HUGE_VAL) { return {0, hi, true, false}; }   // (0, hi]
  static NumberRange NonNegative(double hi = HUGE_VAL) { return {0, hi, false, false}; }  // [0, hi]
  static NumberRange Any() { return {}; }
  static NumberRange Of(const RealSetting& s) { return {s.min, s.max, s.min_open, false}; }
  bool Contains(double v) const;
  std::string ToString() const;
};

// Strict reader of one JSON object's fields. Each Get* reads one optional key (kept at its
// default when absent) and checks its exact type and range; Required* fails when it is absent.
// The first failure is kept and later calls do nothing; Finish() also reports keys that no
// call asked about (unknown keys). Integers reject fractions (1.9) and out-of-range values
// (2^32 + 1 for an int); an integral float such as 1e3 is accepted. Errors: kSchemaViolation,
// message "FILE: POINTER: what is wrong (allowed ...)".
class JsonFields {
 public:
  // `j` must be an object; `pointer` is its JSON pointer in `file` ("" for the root).
  JsonFields(const nlohmann::json& j, std::string file, std::string pointer);
  JsonFields(nlohmann::json&&, std::string, std::string) = delete;  // keeps a reference to `j`

  bool Has(const std::string& key) const;
  JsonFields& Number(const std::string& key, double* out, const NumberRange& range, const char* unit = "");
  JsonFields& Int(const std::string& key, int* out, int64_t min, int64_t max);
  JsonFields& Int64(const std::string& key, int64_t* out, int64_t min, int64_t max);
  JsonFields& Bool(const std::string& key, bool* out);
  JsonFields& String(const std::string& key, std::string* out, bool allow_empty = false);
  // A string from `allowed`.
  JsonFields& Enum(const std::string& key, std::string* out, const std::vector<std::string>& allowed);
  JsonFields& StringList(const std::string& key, std::vector<std::string>* out, bool allow_empty_list = false);
  // A row of planner/settings.h: its key, its range (the one home of both; docs/cli.md).
  JsonFields& Setting(const IntSetting& s, int* out) { return Int(s.key, out, s.min, s.max); }
  JsonFields& Setting(const IntSetting& s, uint64_t* out);  // s.min >= 0 (the seed)
  JsonFields& Setting(const RealSetting& s, double* out) { return Number(s.key, out, NumberRange::Of(s), s.unit); }
  // [x, y, z], each within `range`.
  JsonFields& Vector3(const std::string& key, Eigen::Vector3d* out, const NumberRange& range = NumberRange::Any());
  // Marks a key as known without reading it (a caller reads it itself).
  JsonFields& Known(const std::string& key);
  JsonFields& Require(const std::string& key);

  // Fails (when nothing failed before) with the message for `key`'s value.
  JsonFields& Fail(const std::string& key, const std::string& what);
  std::string PointerOf(const std::string& key) const { return JsonPointerChild(pointer_, key); }
  const std::string& file() const { return file_; }
  // The first failure, or an unknown key.
  Status Finish() const;
  Status status() const { return error_.empty() ? Status(Ok{}) : Status(MakeError(ErrorCode::kSchemaViolation, error_)); }

 private:
  const nlohmann::json* Take(const std::string& key);
  const nlohmann::json& j_;
  std::string file_, pointer_, error_;
  std::set<std::string> seen_;
};

// The error a reader gives for the value at `pointer` of `file`.
Error SchemaError(const std::string& file, const std::string& pointer, const std::string& what);

// Exact integer of a JSON number within [min, max], or an explanation in *why.
bool JsonToInt64(const nlohmann::json& v, int64_t min, int64_t max, int64_t* out, std::string* why);

// An integer field of a record reader (trials.jsonl, grasps.json, planned.json) that falls back
// to `fallback` when the key is absent: an exact integer in [min, max], or it throws
// std::domain_error naming the key. (j.value(key, 0) would static_cast a float such as 9e55 to
// int, which is undefined behaviour; the trials fuzzer found it.)
int IntFieldOr(const nlohmann::json& j, const std::string& key, int fallback,
               int64_t min = std::numeric_limits<int>::min(), int64_t max = std::numeric_limits<int>::max());
// The same for one array element or a bare value, `what` naming it in the message.
int JsonToIntOrThrow(const nlohmann::json& v, const std::string& what,
                     int64_t min = std::numeric_limits<int>::min(), int64_t max = std::numeric_limits<int>::max());
// An array of such integers; absent gives an empty vector.
std::vector<int> IntArrayFieldOr(const nlohmann::json& j, const std::string& key);

// [x, y, z] of finite numbers. A wrong shape or type gives `code` (the caller's file kind);
// a non-finite value gives kNonFiniteValue. `where` names the field in the message.
inline Expected<Eigen::Vector3d> ReadJsonVector3(const nlohmann::json& j, const std::string& where, ErrorCode code) {
  if (!j.is_array() || j.size() != 3) return MakeError(code, where + " must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return MakeError(code, where + " must be an array of 3 numbers");
    v[k] = j[k].get<double>();
    if (!std::isfinite(v[k])) return MakeError(ErrorCode::kNonFiniteValue, where + " is not finite");
  }
  return v;
}

}  // namespace graspcheck
