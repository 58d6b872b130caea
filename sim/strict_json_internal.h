// Internal to sim/: a strict reader for preset files. Every helper throws StrictJsonError with a
// message that names the field; the public loaders turn it into Error{kInvalidPreset}.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace graspcheck::strict_json {

struct StrictJsonError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// `j` is an object whose every key is in `known`.
inline void Known(const nlohmann::json& j, const std::string& where, const std::vector<std::string>& known) {
  if (!j.is_object()) throw StrictJsonError(where + " must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == it.key();
    if (!ok) throw StrictJsonError(where + ": unknown field '" + it.key() + "' (known: " + Join(known) + ")");
  }
}

inline std::string Field(const std::string& where, const std::string& key) { return where + "." + key; }

inline double Number(const nlohmann::json& v, const std::string& name, double lo, double hi) {
  if (!v.is_number() || v.is_boolean())
    throw StrictJsonError(name + " must be a number (got " + v.dump() + ")");
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    throw StrictJsonError(name + " must be in [" + nlohmann::json(lo).dump() + ", " + nlohmann::json(hi).dump() +
                          "] (got " + v.dump() + ")");
  return x;
}

inline double NumberOr(const nlohmann::json& j, const std::string& where, const std::string& key, double lo,
                       double hi, double fallback) {
  return j.contains(key) ? Number(j.at(key), Field(where, key), lo, hi) : fallback;
}

inline double RequiredNumber(const nlohmann::json& j, const std::string& where, const std::string& key, double lo,
                             double hi) {
  if (!j.contains(key)) throw StrictJsonError(where + ": missing field '" + key + "'");
  return Number(j.at(key), Field(where, key), lo, hi);
}

inline bool BoolOr(const nlohmann::json& j, const std::string& where, const std::string& key, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_boolean()) throw StrictJsonError(Field(where, key) + " must be true or false (got " + j.at(key).dump() + ")");
  return j.at(key).get<bool>();
}

inline std::string StringOr(const nlohmann::json& j, const std::string& where, const std::string& key,
                            const std::vector<std::string>& allowed, const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  if (!v.is_string()) throw StrictJsonError(Field(where, key) + " must be a string (got " + v.dump() + ")");
  const std::string s = v.get<std::string>();
  if (allowed.empty()) return s;
  for (const auto& a : allowed)
    if (a == s) return s;
  throw StrictJsonError(Field(where, key) + " must be one of " + Join(allowed) + " (got \"" + s + "\")");
}

inline Eigen::Vector3d Vector3(const nlohmann::json& v, const std::string& name, double bound) {
  if (!v.is_array() || v.size() != 3) throw StrictJsonError(name + " must be an array of 3 numbers (got " + v.dump() + ")");
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = Number(v[i], name + "[" + std::to_string(i) + "]", -bound, bound);
  return x;
}

inline Eigen::Vector3d Direction(const nlohmann::json& v, const std::string& name) {
  const Eigen::Vector3d d = Vector3(v, name, 1e6);
  if (!(d.norm() > 1e-12)) throw StrictJsonError(name + " must not be the zero vector");
  return d.normalized();
}

inline const nlohmann::json& RequiredArray(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.contains(key)) throw StrictJsonError(where + ": missing field '" + key + "'");
  const auto& v = j.at(key);
  if (!v.is_array() || v.empty()) throw StrictJsonError(Field(where, key) + " must be a non-empty array");
  return v;
}

inline nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace graspcheck::strict_json
