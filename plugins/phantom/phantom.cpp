// libtofu_device_phantom.so: a PHANToM / Touch device through OpenHaptics
// HDAPI. libHD.so is opened at run time (config "library_path", or the
// normal dlopen search), so the plugin builds without the SDK and opening
// fails at once, with a clear message, where the runtime is absent.
//
// HDAPI runs its own 1 kHz servo thread (the scheduler): our callback reads
// the stylus and sends the latest force each frame. The host's read_state /
// write_force only exchange data with it under a mutex the callback never
// waits for (try_lock: a busy frame keeps the previous sample and force).
//
// Units: HDAPI gives millimetres and mm/s; forces are already newtons.
// World position = offset + scale * device position (m).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "hdapi.h"
#include "json_config.h"
#include "tofu/tofu_plugin.h"

namespace tofu_hd {
namespace {

using nlohmann::json;
using tofu_sim::ConfigError;

// A rotation matrix (column-major 4x4, as HDAPI gives it) to (w, x, y, z).
void matrix_to_quaternion(const double* m, double* q) {
  const double r00 = m[0], r10 = m[1], r20 = m[2];
  const double r01 = m[4], r11 = m[5], r21 = m[6];
  const double r02 = m[8], r12 = m[9], r22 = m[10];
  const double trace = r00 + r11 + r22;
  if (trace > 0) {
    double s = 2 * std::sqrt(trace + 1);
    q[0] = s / 4, q[1] = (r21 - r12) / s, q[2] = (r02 - r20) / s, q[3] = (r10 - r01) / s;
  } else if (r00 > r11 && r00 > r22) {
    double s = 2 * std::sqrt(1 + r00 - r11 - r22);
    q[0] = (r21 - r12) / s, q[1] = s / 4, q[2] = (r01 + r10) / s, q[3] = (r02 + r20) / s;
  } else if (r11 > r22) {
    double s = 2 * std::sqrt(1 + r11 - r00 - r22);
    q[0] = (r02 - r20) / s, q[1] = (r01 + r10) / s, q[2] = s / 4, q[3] = (r12 + r21) / s;
  } else {
    double s = 2 * std::sqrt(1 + r22 - r00 - r11);
    q[0] = (r10 - r01) / s, q[1] = (r02 + r20) / s, q[2] = (r12 + r21) / s, q[3] = s / 4;
  }
}

struct Sample {
  double position[3] = {0, 0, 0};  // m, world
  double orientation[4] = {1, 0, 0, 0};
  double velocity[3] = {0, 0, 0};  // m/s
  uint32_t buttons = 0;
  double timestamp = 0;
};

struct Device {
  Api hd;
  HHD handle = HD_INVALID_HANDLE;
  std::string device_name = "Default PHANToM";
  double offset[3] = {0, 0, 0};
  double scale = 1.0;
  tofu_device_info info{};

  HDSchedulerHandle callback = 0;
  bool running = false;
  std::chrono::steady_clock::time_point t0;

  std::mutex mu;                    // guards sample and force
  Sample sample;
  double force[3] = {0, 0, 0};
  double frame_force[3] = {0, 0, 0};  // the servo thread's own copy
  std::atomic<uint64_t> frames{0};  // frames the callback completed
  std::atomic<bool> faulted{false};
  std::mutex fault_mu;
  std::string fault;                // set once by the callback, then faulted

  std::string error;                // last_error(), host thread
};


// The callback on HDAPI's servo thread: one frame.
HDCallbackCode servo_frame(void* user) {
  Device* d = static_cast<Device*>(user);
  Api& hd = d->hd;
  hd.hdBeginFrame(d->handle);
  double p[3] = {0, 0, 0}, v[3] = {0, 0, 0}, m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  HDint buttons = 0;
  hd.hdGetDoublev(HD_CURRENT_POSITION, p);
  hd.hdGetDoublev(HD_CURRENT_VELOCITY, v);
  hd.hdGetDoublev(HD_CURRENT_TRANSFORM, m);
  hd.hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  // A busy mutex means the host is writing right now: keep last frame's force.
  const bool locked = d->mu.try_lock();
  if (locked) std::memcpy(d->frame_force, d->force, sizeof d->frame_force);
  hd.hdSetDoublev(HD_CURRENT_FORCE, d->frame_force);
  hd.hdEndFrame(d->handle);
  std::string err = hd.take_error();
  if (!err.empty()) {
    if (locked) d->mu.unlock();
    {
      std::lock_guard<std::mutex> lock(d->fault_mu);
      d->fault = "HDAPI error in the servo loop: " + err;
    }
    d->faulted.store(true, std::memory_order_release);
    return HD_CALLBACK_DONE;  // no more frames: the device stays silent
  }
  if (locked) {
    Sample& s = d->sample;
    for (int i = 0; i < 3; ++i) {
      s.position[i] = d->offset[i] + d->scale * p[i] * 1e-3;
      s.velocity[i] = d->scale * v[i] * 1e-3;
    }
    matrix_to_quaternion(m, s.orientation);
    s.buttons = static_cast<uint32_t>(buttons);
    s.timestamp = std::chrono::duration<double>(std::chrono::steady_clock::now() - d->t0).count();
    d->mu.unlock();
    d->frames.fetch_add(1, std::memory_order_release);
  }
  return HD_CALLBACK_CONTINUE;
}

std::string calibration_hint(HDint style) {
  if (style & HD_CALIBRATION_INKWELL) return "put the stylus into the inkwell";
  if (style & HD_CALIBRATION_ENCODER_RESET)
    return "hold the arm in its reset position and run the vendor's calibration";
  return "run the vendor's calibration tool";
}

// Makes the device current, checks calibration (updating it when HDAPI can
// do so itself) and reads its info. Throws ConfigError on failure.
void init_device(Device* d, bool auto_calibrate, double max_force_limit) {
  Api& hd = d->hd;
  d->handle = hd.hdInitDevice(d->device_name.c_str());
  std::string err = hd.take_error();
  if (d->handle == HD_INVALID_HANDLE || !err.empty()) {
    d->handle = HD_INVALID_HANDLE;
    throw ConfigError(TOFU_E_DEVICE, "cannot initialise haptic device '" + d->device_name +
                                         "': " + (err.empty() ? "invalid handle" : err));
  }
  hd.hdMakeCurrentDevice(d->handle);
  HDint style = 0;
  hd.hdGetIntegerv(HD_CALIBRATION_STYLE, &style);
  HDenum calibration = hd.hdCheckCalibration();
  if (calibration == HD_CALIBRATION_NEEDS_UPDATE && auto_calibrate && hd.hdUpdateCalibration &&
      (style & HD_CALIBRATION_AUTO)) {
    hd.hdUpdateCalibration(HD_CALIBRATION_AUTO);
    calibration = hd.hdCheckCalibration();
  }
  if (calibration != HD_CALIBRATION_OK) {
    throw ConfigError(TOFU_E_DEVICE, "haptic device '" + d->device_name + "' needs calibration (" +
                                         (calibration == HD_CALIBRATION_NEEDS_MANUAL_INPUT
                                              ? "manual input"
                                              : "update") +
                                         "): " + calibration_hint(style));
  }
  double max_force = 0, workspace[6] = {0, 0, 0, 0, 0, 0};
  HDint rate = 0;
  hd.hdGetDoublev(HD_NOMINAL_MAX_FORCE, &max_force);
  hd.hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS, workspace);
  hd.hdGetIntegerv(HD_UPDATE_RATE, &rate);
  err = hd.take_error();
  if (!err.empty())
    throw ConfigError(TOFU_E_DEVICE, "cannot read the info of haptic device '" + d->device_name +
                                         "': " + err);
  d->info.max_force = max_force_limit > 0 ? std::min(max_force, max_force_limit) : max_force;
  for (int i = 0; i < 3; ++i) {
    double a = d->offset[i] + d->scale * workspace[i] * 1e-3;
    double b = d->offset[i] + d->scale * workspace[3 + i] * 1e-3;
    d->info.workspace_min[i] = std::min(a, b);
    d->info.workspace_max[i] = std::max(a, b);
  }
  d->info.nominal_rate = rate > 0 ? rate : 1000;
}

void write_error(char* error, size_t size, const std::string& text) {
  if (error != nullptr && size > 0) std::snprintf(error, size, "%s", text.c_str());
}

void release(Device* d) {
  if (d->handle != HD_INVALID_HANDLE) d->hd.hdDisableDevice(d->handle);
  d->handle = HD_INVALID_HANDLE;
  d->hd.unload();
}

tofu_status ph_create(const char* config, void** instance, char* error, size_t error_size) {
  auto d = std::make_unique<Device>();
  try {
    json j = json::parse(config);
    tofu_sim::check_keys(j, {"device_name", "library_path", "offset", "scale", "auto_calibrate",
                             "max_force"});
    d->device_name = tofu_sim::get_string(j, "device_name", d->device_name);
    const std::string library = tofu_sim::get_string(j, "library_path", "");
    tofu_sim::get_array(j, "offset", d->offset);
    d->scale = tofu_sim::get_number(j, "scale", 1.0);
    if (!(d->scale > 0)) throw ConfigError(TOFU_E_PARSE, "config key 'scale' must be > 0");
    const bool auto_calibrate = tofu_sim::get_bool(j, "auto_calibrate", true);
    const double max_force = tofu_sim::get_number(j, "max_force", 0);
    std::string why;
    if (!d->hd.load(library, &why)) throw ConfigError(TOFU_E_PLUGIN, why);
    init_device(d.get(), auto_calibrate, max_force);
  } catch (const ConfigError& e) {
    release(d.get());
    write_error(error, error_size, e.what());
    return e.status;
  } catch (const json::exception& e) {
    release(d.get());
    write_error(error, error_size, e.what());
    return TOFU_E_PARSE;
  } catch (const std::exception& e) {
    release(d.get());
    write_error(error, error_size, e.what());
    return TOFU_E_PLUGIN;
  }
  *instance = d.release();
  return TOFU_OK;
}

tofu_status ph_stop(void* instance);

void ph_destroy(void* instance) {
  Device* d = static_cast<Device*>(instance);
  if (d->running) ph_stop(d);
  release(d);
  delete d;
}

tofu_status ph_start(void* instance) {
  Device* d = static_cast<Device*>(instance);
  Api& hd = d->hd;
  hd.hdMakeCurrentDevice(d->handle);
  d->faulted.store(false);
  d->frames.store(0);
  d->frame_force[0] = d->frame_force[1] = d->frame_force[2] = 0;
  {
    std::lock_guard<std::mutex> lock(d->mu);
    d->force[0] = d->force[1] = d->force[2] = 0;
  }
  d->t0 = std::chrono::steady_clock::now();
  d->callback = hd.hdScheduleAsynchronous(servo_frame, d, HD_MAX_SCHEDULER_PRIORITY);
  hd.hdEnable(HD_FORCE_OUTPUT);
  hd.hdStartScheduler();
  std::string err = hd.take_error();
  if (!err.empty()) {
    hd.hdStopScheduler();
    hd.hdUnschedule(d->callback);
    hd.take_error();
    d->error = "cannot start the HDAPI scheduler: " + err;
    return TOFU_E_DEVICE;
  }
  d->running = true;
  // read_state must have a real sample from the first call: wait (briefly,
  // once) for the scheduler's first frame.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (d->frames.load(std::memory_order_acquire) == 0 && !d->faulted.load() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  if (d->frames.load(std::memory_order_acquire) == 0) {
    ph_stop(d);
    std::lock_guard<std::mutex> lock(d->fault_mu);
    d->error = d->fault.empty() ? "the HDAPI scheduler ran no frame within 500 ms" : d->fault;
    return TOFU_E_DEVICE;
  }
  return TOFU_OK;
}

tofu_status ph_stop(void* instance) {
  Device* d = static_cast<Device*>(instance);
  if (!d->running) return TOFU_OK;
  Api& hd = d->hd;
  {
    std::lock_guard<std::mutex> lock(d->mu);
    d->force[0] = d->force[1] = d->force[2] = 0;
  }
  // Let a frame or two carry the zero force out before the scheduler stops.
  const uint64_t seen = d->frames.load();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
  while (!d->faulted.load() && d->frames.load() < seen + 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  hd.hdStopScheduler();
  hd.hdUnschedule(d->callback);
  d->running = false;
  std::string err = hd.take_error();
  if (!err.empty()) {
    d->error = "stopping the HDAPI scheduler: " + err;
    return TOFU_E_DEVICE;
  }
  return TOFU_OK;
}

tofu_status fault_status(Device* d) {
  std::lock_guard<std::mutex> lock(d->fault_mu);
  d->error = d->fault;
  return TOFU_E_DEVICE;
}

tofu_status ph_read_state(void* instance, tofu_device_state* out) {
  Device* d = static_cast<Device*>(instance);
  if (d->faulted.load(std::memory_order_acquire)) return fault_status(d);
  Sample s;
  {
    std::lock_guard<std::mutex> lock(d->mu);
    s = d->sample;
  }
  tofu_device_state st{};
  st.struct_size = out->struct_size;
  std::memcpy(st.position, s.position, sizeof st.position);
  std::memcpy(st.orientation, s.orientation, sizeof st.orientation);
  std::memcpy(st.velocity, s.velocity, sizeof st.velocity);
  st.buttons = s.buttons;
  st.timestamp = s.timestamp;
  std::memcpy(out, &st, std::min<size_t>(out->struct_size, sizeof st));
  return TOFU_OK;
}

tofu_status ph_write_force(void* instance, const double force[3]) {
  Device* d = static_cast<Device*>(instance);
  if (d->faulted.load(std::memory_order_acquire)) return fault_status(d);
  std::lock_guard<std::mutex> lock(d->mu);
  std::memcpy(d->force, force, sizeof d->force);
  return TOFU_OK;
}

tofu_status ph_get_info(void* instance, tofu_device_info* out) {
  const Device* d = static_cast<const Device*>(instance);
  out->max_force = d->info.max_force;
  std::memcpy(out->workspace_min, d->info.workspace_min, sizeof out->workspace_min);
  std::memcpy(out->workspace_max, d->info.workspace_max, sizeof out->workspace_max);
  out->nominal_rate = d->info.nominal_rate;
  return TOFU_OK;
}

const char* ph_last_error(void* instance) { return static_cast<Device*>(instance)->error.c_str(); }

const tofu_device_plugin kPlugin = {
    TOFU_PLUGIN_ABI_VERSION,
    sizeof(tofu_device_plugin),
    "phantom",
    "PHANToM / Touch haptic device through OpenHaptics HDAPI (libHD.so, loaded at run time)",
    ph_create,
    ph_destroy,
    ph_start,
    ph_stop,
    ph_read_state,
    ph_write_force,
    ph_get_info,
    ph_last_error,
};

}  // namespace
}  // namespace tofu_hd

extern "C" TOFU_PLUGIN_EXPORT const tofu_device_plugin* tofu_device_plugin_entry(void) {
  return &tofu_hd::kPlugin;
}
