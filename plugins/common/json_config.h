// Reading a device plugin's JSON config strictly: every key must be known, every
// value of the right type; errors name the key (TOFU_E_PARSE).
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "tofu/tofu.h"

namespace tofu_sim {

// Thrown while reading a config or a data file; create() turns it into its
// status and error sentence.
struct ConfigError : std::runtime_error {
  ConfigError(tofu_status s, const std::string& what) : std::runtime_error(what), status(s) {}
  tofu_status status;
};

inline void check_keys(const nlohmann::json& j, std::initializer_list<const char*> known,
                       const std::string& where) {
  if (!j.is_object()) throw ConfigError(TOFU_E_PARSE, where + " must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) throw ConfigError(TOFU_E_PARSE, "unknown config key '" + it.key() + "' in " + where);
  }
}

inline double get_number(const nlohmann::json& j, const char* key, double fallback) {
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw ConfigError(TOFU_E_PARSE, std::string("config key '") + key + "' must be a finite number");
  return v.get<double>();
}

inline bool get_bool(const nlohmann::json& j, const char* key, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_boolean())
    throw ConfigError(TOFU_E_PARSE, std::string("config key '") + key + "' must be true or false");
  return j.at(key).get<bool>();
}

inline std::string get_string(const nlohmann::json& j, const char* key, const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string())
    throw ConfigError(TOFU_E_PARSE, std::string("config key '") + key + "' must be a string");
  return j.at(key).get<std::string>();
}

// A fixed-size array of finite numbers, e.g. a position [x, y, z].
template <int N>
inline void get_array(const nlohmann::json& j, const char* key, double (&out)[N]) {
  if (!j.contains(key)) return;
  const nlohmann::json& v = j.at(key);
  bool ok = v.is_array() && v.size() == N;
  for (int i = 0; ok && i < N; ++i) ok = v[i].is_number() && std::isfinite(v[i].get<double>());
  if (!ok)
    throw ConfigError(TOFU_E_PARSE, std::string("config key '") + key + "' must be an array of " +
                                        std::to_string(N) + " finite numbers");
  for (int i = 0; i < N; ++i) out[i] = v[i].get<double>();
}

// An orientation (w, x, y, z): finite and within 10 % of unit length (a
// rounded hand-typed value), then normalised. A zero or far-from-unit one
// is a typo, not a rotation: refused, naming `where`.
inline void get_quaternion(const nlohmann::json& j, const char* key, double (&q)[4], const std::string& where) {
  if (!j.contains(key)) return;
  get_array(j, key, q);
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
