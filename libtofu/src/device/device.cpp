// tofu_device_*: open a plugin, and the safety rules every force and pose
// passes through, whatever the plugin.
#include "device/device.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#if TOFU_HAVE_JSON  // CMake: nlohmann-json found
#include <nlohmann/json.hpp>
#endif

#include "core/abi.h"
#include "core/error.h"

namespace {

tofu_status plugin_failed(tofu_device* d, tofu_status s, const char* what) {
  d->errors.fetch_add(1, std::memory_order_relaxed);
  const char* why = d->plugin.table.last_error(d->instance);
  return tofu::fail(s == TOFU_OK ? TOFU_E_DEVICE : s, "device '%s': %s failed: %s",
                    d->plugin.table.name, what, why ? why : "(no message)");
}

// The host checks the JSON itself so every plugin reports malformed text
// the same way; unknown keys only the plugin can know.
tofu_status check_config(const char* config) {
#if TOFU_HAVE_JSON
  try {
    nlohmann::json j = nlohmann::json::parse(config);
    if (!j.is_object())
      return tofu::fail(TOFU_E_PARSE, "device config must be a JSON object, got %s", j.type_name());
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers out of range (1e999)
    return tofu::fail(TOFU_E_PARSE, "device config is not valid JSON: %s", e.what());
  }
#else
  (void)config;
#endif
  return TOFU_OK;
}

// The quaternion's norm without overflow or underflow: scaled by its
// largest component first (a plugin's (1e200, 0, 0, 0) squares to inf, and
// q / inf is 0). Sets *scale and *norm so that q / scale / norm is unit.
void quaternion_norm(const double q[4], double* scale, double* norm) {
  double m = 0;
  for (int i = 0; i < 4; ++i) m = std::max(m, std::fabs(q[i]));
  double n2 = 0;
  if (m > 0)
    for (int i = 0; i < 4; ++i) n2 += (q[i] / m) * (q[i] / m);
  *scale = m;
  *norm = std::sqrt(n2);
}

bool valid_pose(const tofu_device_state& s) {
  for (double v : s.position)
    if (!std::isfinite(v)) return false;
  for (double q : s.orientation)
    if (!std::isfinite(q)) return false;
  double scale, norm;
  quaternion_norm(s.orientation, &scale, &norm);
  if (!(scale * norm > 1e-6)) return false;  // zero-length (or all but)
  for (double v : s.velocity)
    if (!std::isfinite(v)) return false;
  return std::isfinite(s.timestamp);
}

constexpr unsigned kInCall = 1, kClosePending = 2;

tofu_status busy_error(const tofu_device* d) {
  return tofu::fail(TOFU_E_STATE,
                    "device '%s' is still blocked in a call to its plugin (the runner's watchdog gave up "
                    "waiting for it): only tofu_device_close is possible until it returns",
                    d->plugin.table.name);
}

void close_now(tofu_device* d) {
  if (d->started) {
    tofu::send_zero_force_now(d);
    d->started = false;
    d->plugin.table.stop(d->instance);
  }
  d->plugin.table.destroy(d->instance);
  tofu::unload_plugin(&d->plugin);
  delete d;
}

// Around read_state and write_force. leave_call returns false when the
// device was closed meanwhile (and is now gone): the caller touches it no more.
void enter_call(tofu_device* d) { d->flight.fetch_or(kInCall, std::memory_order_acq_rel); }
bool leave_call(tofu_device* d) {
  if (d->flight.fetch_and(~kInCall, std::memory_order_acq_rel) & kClosePending) {
    close_now(d);
    return false;
  }
  return true;
}

tofu_device_state origin_state() {
  tofu_device_state s{};
  s.struct_size = sizeof s;
  s.orientation[0] = 1.0;
  return s;
}

}  // namespace

double tofu::default_force_step(const tofu_device_info& info) {
  const double rate = info.nominal_rate > 0 ? info.nominal_rate : 1000.0;  // checked at open
  return info.max_force / (kForceRampSeconds * rate);
}

void tofu::bound_force_step_by_interval(tofu_device* d, double interval) {
  if (!d->default_step) return;  // the caller's own limit stands
  d->max_force_step = std::min(default_force_step(d->info), d->info.max_force * interval / kForceRampSeconds);
}

void tofu::send_zero_force_from_watchdog(tofu_device* d) {
  const double zero[3] = {0, 0, 0};
  d->plugin.table.write_force(d->instance, zero);
  for (auto& s : d->sent) s.store(0.0, std::memory_order_relaxed);
}

void tofu::forget_last_force(tofu_device* d) {
  for (int i = 0; i < 3; ++i) d->last_force[i] = 0;
}

bool tofu::device_busy(const tofu_device* d) {
  return (d->flight.load(std::memory_order_acquire) & kInCall) != 0;
}

void tofu::send_zero_force_now(tofu_device* d) {
  const double zero[3] = {0, 0, 0};
  d->plugin.table.write_force(d->instance, zero);
  for (int i = 0; i < 3; ++i) {
    d->last_force[i] = 0;
    d->sent[i].store(0.0, std::memory_order_relaxed);
  }
}

extern "C" tofu_status tofu_device_open(const char* name_or_path, const char* config_json,
                                        tofu_device** out) {
  TOFU_GUARD_BEGIN
  if (out == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  const char* config = config_json != nullptr ? config_json : "{}";
  std::string path;
  tofu_status s = tofu::find_plugin_file(name_or_path, &path);
  if (s != TOFU_OK) return s;
  s = check_config(config);
  if (s != TOFU_OK) return s;

  auto d = std::make_unique<tofu_device>();
  s = tofu::load_plugin(path, &d->plugin);
  if (s != TOFU_OK) return s;
  const tofu_device_plugin& t = d->plugin.table;

  char error[TOFU_PLUGIN_ERROR_SIZE] = "";
  void* instance = nullptr;
  s = t.create(config, &instance, error, sizeof error);
  if (s != TOFU_OK || instance == nullptr) {
    error[sizeof error - 1] = '\0';
    s = tofu::fail(s == TOFU_OK ? TOFU_E_PLUGIN : s, "device '%s': %s", t.name,
                   error[0] ? error : "create failed without a message");
    tofu::unload_plugin(&d->plugin);  // t.name lives in the plugin: format first
    return s;
  }
  d->instance = instance;
  d->info.struct_size = sizeof d->info;
  s = t.get_info(instance, &d->info);
  if (s == TOFU_OK && !(std::isfinite(d->info.max_force) && d->info.max_force > 0))
    s = tofu::fail(TOFU_E_PLUGIN, "device '%s' reports max_force %g N: must be finite and > 0",
                   t.name, d->info.max_force);
  else if (s == TOFU_OK && !(d->info.nominal_rate == 0 ||
                             (d->info.nominal_rate >= tofu::kMinNominalRate &&
                              d->info.nominal_rate <= tofu::kMaxNominalRate)))
    // The ramp is set from it: 1e-300 Hz would make it infinite (no ramp).
    s = tofu::fail(TOFU_E_PLUGIN,
                   "device '%s' reports nominal_rate %g Hz: must be in [%g, %g] Hz (or 0: not given, 1 kHz)",
                   t.name, d->info.nominal_rate, tofu::kMinNominalRate, tofu::kMaxNominalRate);
  else if (s != TOFU_OK)
    s = plugin_failed(d.get(), s, "get_info");
  if (s != TOFU_OK) {
    t.destroy(instance);
    tofu::unload_plugin(&d->plugin);
    return s;
  }
  d->last_good = origin_state();
  d->max_force_step = tofu::default_force_step(d->info);
  *out = d.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" void tofu_device_close(tofu_device* device) {
  if (device == nullptr) return;
  // A call still blocked in the plugin closes it when it returns.
  if (device->flight.fetch_or(kClosePending, std::memory_order_acq_rel) & kInCall) return;
  close_now(device);
}

extern "C" tofu_status tofu_device_start(tofu_device* d) {
  if (d == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device is NULL");
  if (tofu::device_busy(d)) return busy_error(d);
  if (d->started) return tofu::fail(TOFU_E_STATE, "device '%s' is already started", d->plugin.table.name);
  tofu_status s = d->plugin.table.start(d->instance);
  if (s != TOFU_OK) return plugin_failed(d, s, "start");
  d->started = true;
  return TOFU_OK;
}

extern "C" tofu_status tofu_device_stop(tofu_device* d) {
  if (d == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device is NULL");
  if (tofu::device_busy(d)) return busy_error(d);
  if (!d->started) return TOFU_OK;
  tofu::send_zero_force_now(d);  // leave the hand free
  d->started = false;
  tofu_status s = d->plugin.table.stop(d->instance);
  if (s != TOFU_OK) return plugin_failed(d, s, "stop");
  return TOFU_OK;
}

extern "C" tofu_status tofu_device_read_state(tofu_device* d, tofu_device_state* out) {
  if (d == nullptr || out == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device or out is NULL");
  if (tofu::caller_struct_size(out) < sizeof(uint32_t))  // checked before a sample is taken
    return tofu::write_out(d->last_good, "tofu_device_state", out);
  if (tofu::device_busy(d)) return busy_error(d);
  if (!d->started) return tofu::fail(TOFU_E_STATE, "device '%s' is not started", d->plugin.table.name);
  tofu_device_state s = origin_state();
  enter_call(d);
  tofu_status st = d->plugin.table.read_state(d->instance, &s);
  if (st != TOFU_OK) {
    tofu::write_out(d->last_good, "tofu_device_state", out);
    st = plugin_failed(d, st, "read_state");
    return leave_call(d) ? st : TOFU_E_STATE;
  }
  if (!valid_pose(s)) {
    d->rejected.fetch_add(1, std::memory_order_relaxed);
    tofu::write_out(d->last_good, "tofu_device_state", out);
    st = tofu::fail(TOFU_E_DEVICE,
                    "device '%s' reported a non-finite pose (%g, %g, %g); kept the last good one",
                    d->plugin.table.name, s.position[0], s.position[1], s.position[2]);
    return leave_call(d) ? st : TOFU_E_STATE;
  }
  // Normalise here so every consumer gets a unit quaternion.
  double scale, norm;
  quaternion_norm(s.orientation, &scale, &norm);
  for (double& q : s.orientation) q = q / scale / norm;
  s.struct_size = sizeof s;
  d->last_good = s;
  d->have_good = true;
  d->reads.fetch_add(1, std::memory_order_relaxed);
  tofu::write_out(s, "tofu_device_state", out);
  return leave_call(d) ? TOFU_OK : TOFU_E_STATE;
}

extern "C" tofu_status tofu_device_write_force(tofu_device* d, const double force[3]) {
  if (d == nullptr || force == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device or force is NULL");
  if (tofu::device_busy(d)) return busy_error(d);
  if (!d->started) return tofu::fail(TOFU_E_STATE, "device '%s' is not started", d->plugin.table.name);
  d->writes.fetch_add(1, std::memory_order_relaxed);
  double f[3] = {force[0], force[1], force[2]};
  tofu_status result = TOFU_OK;
  const bool nonfinite = !tofu::finite3(f);
  if (nonfinite) {
    // Never let a NaN reach a motor: send zero and say so.
    d->nonfinite.fetch_add(1, std::memory_order_relaxed);
    result = tofu::fail(TOFU_E_INVALID_ARGUMENT,
                        "force (%g, %g, %g) has a non-finite component: zero force sent", f[0],
                        f[1], f[2]);
    f[0] = f[1] = f[2] = 0;
  }
  if (d->max_force_step > 0 && !nonfinite) {  // the ramp; a broken force drops to zero at once
    double dx = f[0] - d->last_force[0], dy = f[1] - d->last_force[1], dz = f[2] - d->last_force[2];
    double step = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (step > d->max_force_step) {
      double k = d->max_force_step / step;
      f[0] = d->last_force[0] + dx * k;
      f[1] = d->last_force[1] + dy * k;
      f[2] = d->last_force[2] + dz * k;
      d->rate_limited.fetch_add(1, std::memory_order_relaxed);
    }
  }
  double norm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  if (norm > d->info.max_force) {
    double k = d->info.max_force / norm;
    for (double& c : f) c *= k;
    d->clamped.fetch_add(1, std::memory_order_relaxed);
  }
  enter_call(d);
  tofu_status s = d->plugin.table.write_force(d->instance, f);
  for (int i = 0; i < 3; ++i) {
    d->last_force[i] = f[i];
    d->sent[i].store(f[i], std::memory_order_relaxed);
  }
  if (s != TOFU_OK) result = plugin_failed(d, s, "write_force");
  return leave_call(d) ? result : TOFU_E_STATE;
}

extern "C" tofu_status tofu_device_set_force_rate_limit(tofu_device* d, double max_step) {
  if (d == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device is NULL");
  if (tofu::device_busy(d)) return busy_error(d);
  if (!(std::isfinite(max_step) && max_step >= 0))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "force rate limit must be finite and >= 0, got %g",
                      max_step);
  d->max_force_step = max_step;
  d->default_step = false;
  return TOFU_OK;
}

extern "C" tofu_status tofu_device_get_info(const tofu_device* d, tofu_device_info* out) {
  if (d == nullptr || out == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device or out is NULL");
  return tofu::write_out(d->info, "tofu_device_info", out);
}

extern "C" const char* tofu_device_name(const tofu_device* d) {
  return d != nullptr ? d->plugin.table.name : "";
}

extern "C" const char* tofu_device_description(const tofu_device* d) {
  return d != nullptr && d->plugin.table.description != nullptr ? d->plugin.table.description : "";
}

extern "C" tofu_status tofu_device_get_stats(const tofu_device* d, tofu_device_stats* out) {
  if (d == nullptr || out == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "device or out is NULL");
  tofu_device_stats s{};
  s.struct_size = sizeof s;
  s.reads = d->reads.load(std::memory_order_relaxed);
  s.writes = d->writes.load(std::memory_order_relaxed);
  s.clamped_forces = d->clamped.load(std::memory_order_relaxed);
  s.rate_limited_forces = d->rate_limited.load(std::memory_order_relaxed);
  s.nonfinite_forces = d->nonfinite.load(std::memory_order_relaxed);
  s.rejected_poses = d->rejected.load(std::memory_order_relaxed);
  s.device_errors = d->errors.load(std::memory_order_relaxed);
  for (int i = 0; i < 3; ++i) s.last_force_sent[i] = d->sent[i].load(std::memory_order_relaxed);
  return tofu::write_out(s, "tofu_device_stats", out);
}
