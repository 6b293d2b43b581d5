// Reading a device plugin's JSON config strictly, by libtofu's one strict
// reader (libtofu/src/core/json/strict_json.h, as scene files are read): every key must be
// known, every value of the right type; errors name the key path
// ("config.press.speed: must be a number, got a string"), TOFU_E_PARSE.
#pragma once

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include "strict_json.h"

namespace tofu_sim {

// Thrown while reading a config or a data file; create() turns it into its
// status and error sentence.
using ConfigError = tofu::json::Error;

// `where`: the key path of j, from the config itself, "config"
// ("config.press", "config.waypoints[1]").
inline void check_keys(const nlohmann::json& j, std::initializer_list<const char*> known,
                       const std::string& where = "config") {
  tofu::json::Object(j, where, known);
}

inline double get_number(const nlohmann::json& j, const char* key, double fallback, const std::string& where = "config") {
  return j.contains(key) ? tofu::json::number(j.at(key), tofu::json::join(where, key)) : fallback;
}

inline bool get_bool(const nlohmann::json& j, const char* key, bool fallback, const std::string& where = "config") {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_boolean())
    tofu::json::error(tofu::json::join(where, key),
                      std::string("must be true or false, got ") + tofu::json::type_name(j.at(key)));
  return j.at(key).get<bool>();
}

inline std::string get_string(const nlohmann::json& j, const char* key, const std::string& fallback,
                              const std::string& where = "config") {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string())
    tofu::json::error(tofu::json::join(where, key),
                      std::string("must be a string, got ") + tofu::json::type_name(j.at(key)));
  return j.at(key).get<std::string>();
}

// A fixed-size array of finite numbers, e.g. a position [x, y, z].
template <int N>
inline void get_array(const nlohmann::json& j, const char* key, double (&out)[N], const std::string& where = "config") {
  if (j.contains(key)) tofu::json::numbers(j.at(key), tofu::json::join(where, key), out, N);
}

// An orientation (w, x, y, z): finite and within 10 % of unit length (a
// rounded hand-typed value), then normalised. A zero or far-from-unit one
// is a typo, not a rotation: refused, naming `where`.
inline void get_quaternion(const nlohmann::json& j, const char* key, double (&q)[4], const std::string& where) {
  if (!j.contains(key)) return;
  get_array(j, key, q, where);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(n - 1) <= 0.1)) {
    char b[160];
    std::snprintf(b, sizeof b, ": '%s' (%g, %g, %g, %g) is not a unit quaternion (w, x, y, z): its length is %g", key,
                  q[0], q[1], q[2], q[3], n);
    throw ConfigError(TOFU_E_PARSE, where + b);
  }
  for (double& v : q) v /= n;
}

}  // namespace tofu_sim
