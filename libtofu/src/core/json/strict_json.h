// The one strict reader of JSON inputs (nlohmann-json underneath): scene
// files (scene/scene_parse.cpp) and the device plugins' configs
// (plugins/common/json_config.h). An object's keys must all be known, every
// value of its type; an error names the key path and what was wrong
// ("tool.radius: must be a number, got a string"), thrown as json::Error for
// the entry point to turn into its tofu_status and sentence.
//
// Header-only, and uses only the public tofu.h: the plugins, which see no
// library internals, include it too.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "tofu/tofu.h"

namespace tofu::json {

using Value = nlohmann::json;

struct Error : std::runtime_error {
  Error(tofu_status s, const std::string& what) : std::runtime_error(what), status(s) {}
  tofu_status status;
};

// "path: what" as TOFU_E_PARSE.
[[noreturn]] inline void error(const std::string& path, const std::string& what) {
  throw Error(TOFU_E_PARSE, path + ": " + what);
}

inline std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

inline std::string element(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

inline const char* type_name(const Value& j) {
  switch (j.type()) {
    case Value::value_t::null: return "null";
    case Value::value_t::object: return "an object";
    case Value::value_t::array: return "an array";
    case Value::value_t::string: return "a string";
    case Value::value_t::boolean: return "a boolean";
    case Value::value_t::number_integer:
    case Value::value_t::number_unsigned:
    case Value::value_t::number_float: return "a number";
    default: return "not a value";
  }
}

inline std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A finite number.
inline double number(const Value& v, const std::string& path) {
  if (!v.is_number()) error(path, std::string("must be a number, got ") + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) error(path, "must be finite");
  return d;
}

// An array of exactly n finite numbers.
inline void numbers(const Value& v, const std::string& path, double* out, size_t n) {
  if (!v.is_array() || v.size() != n)
    error(path, "must be an array of " + std::to_string(n) + " numbers, got " +
                    (v.is_array() ? std::to_string(v.size()) + " elements" : std::string(type_name(v))));
  for (size_t i = 0; i < n; ++i) out[i] = number(v[i], element(path, i));
}

// An object whose keys are all known; accessors with defaults and ranges,
// each error naming the key's path. `path` "" is the document itself,
// called `root` in messages.
class Object {
 public:
  Object(const Value& j, std::string path, std::initializer_list<const char*> keys, const char* root = "scene")
      : j_(j), path_(std::move(path)) {
    if (!j.is_object()) error(path_.empty() ? root : path_, std::string("must be an object, got ") + type_name(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known |= it.key() == k;
      if (!known) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        error(join(path_, it.key()), "unknown key (known here: " + list + ")");
      }
    }
  }
  bool has(const char* key) const { return j_.contains(key); }
  const Value& at(const char* key) const { return j_.at(key); }
  std::string path(const char* key) const { return join(path_, key); }

  double number(const char* key, double def) const { return has(key) ? json::number(at(key), path(key)) : def; }
  double positive(const char* key, double def, const char* unit = "") const {
    const double d = number(key, def);
    if (!(d > 0)) error(path(key), std::string("must be > 0") + unit + ", got " + fmt(d));
    return d;
  }
  double non_negative(const char* key, double def, const char* unit = "") const {
    const double d = number(key, def);
    if (!(d >= 0)) error(path(key), std::string("must be >= 0") + unit + ", got " + fmt(d));
    return d;
  }
  double in_range(const char* key, double def, double lo, double hi) const {
    const double d = number(key, def);
    if (!(d >= lo && d <= hi)) error(path(key), "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
    return d;
  }
  uint32_t integer(const char* key, uint32_t def, uint32_t lo, uint32_t hi) const {
    if (!has(key)) return def;
    const Value& v = at(key);
    if (!v.is_number_integer() && !v.is_number_unsigned())
      error(path(key), std::string("must be an integer, got ") + type_name(v) + (v.is_number() ? " with a fraction" : ""));
    // An unsigned value past INT64_MAX reads as a negative long long: refused as out of range either way.
    const bool negative = v.is_number_integer() && v.get<long long>() < 0;
    const unsigned long long d = negative ? 0 : v.get<unsigned long long>();
    if (negative || d < lo || d > hi)
      error(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
    return uint32_t(d);
  }
  bool boolean(const char* key, bool def) const {
    if (!has(key)) return def;
    const Value& v = at(key);
    if (!v.is_boolean()) error(path(key), std::string("must be true or false, got ") + type_name(v));
    return v.get<bool>();
  }
  std::string string(const char* key, const std::string& def) const {
    if (!has(key)) return def;
    const Value& v = at(key);
    if (!v.is_string()) error(path(key), std::string("must be a string, got ") + type_name(v));
    return v.get<std::string>();
  }
  void vector(const char* key, double* out, size_t n) const {
    if (has(key)) numbers(at(key), path(key), out, n);
  }

 private:
  const Value& j_;
  std::string path_;
};

}  // namespace tofu::json
