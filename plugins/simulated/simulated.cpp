// libtofu_device_simulated.so: a virtual haptic device with three modes,
// chosen by the JSON config's "mode":
//   "script"  - the tool follows timed waypoints (or the paper's press);
//   "replay"  - the tool plays back a recorded CSV trajectory;
//   "coupled" - a virtual hand on a spring-damper feels the host's force.
// Its clock advances one nominal period (1/rate) per read_state, so a
// simulation is reproducible and runs at any speed; "realtime": true uses
// the wall clock instead. See docs/devices.md for every key.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <memory>
#include <string>

#include "json_config.h"
#include "coupled_hand.h"
#include "replay_csv.h"
#include "trajectory.h"
#include "tofu/tofu_plugin.h"

namespace tofu_sim {
namespace {

using nlohmann::json;

struct Device {
  enum class Mode { kScript, kReplay, kCoupled } mode = Mode::kScript;
  // Device info, like a PHANToM Omni: 3.3 N, 160 x 120 x 70 mm, 1 kHz.
  double rate = 1000;
  double max_force = 3.3;
  double workspace_min[3] = {-0.08, 0.0, -0.035};
  double workspace_max[3] = {0.08, 0.12, 0.035};
  bool realtime = false;
  uint32_t buttons = 0;
  double orientation[4] = {1, 0, 0, 0};  // coupled mode's fixed orientation

  std::unique_ptr<Trajectory> path;      // script, replay
  CoupledParams coupled_params;
  std::unique_ptr<CoupledHand> hand;     // coupled

  bool running = false;
  uint64_t reads = 0;
  std::chrono::steady_clock::time_point t0;
  double force[3] = {0, 0, 0};
  std::string error;
};

Waypoint parse_waypoint(const json& j, size_t index) {
  const std::string where = "config.waypoints[" + std::to_string(index) + "]";
  check_keys(j, {"t", "position", "orientation"}, where);
  if (!j.contains("t") || !j.contains("position"))
    throw ConfigError(TOFU_E_PARSE, where + " needs 't' and 'position'");
  Waypoint w;
  w.t = get_number(j, "t", 0, where);
  get_array(j, "position", w.position, where);
  get_quaternion(j, "orientation", w.orientation, where);
  return w;
}

std::vector<Waypoint> parse_script(const json& j) {
  std::vector<Waypoint> points;
  if (j.contains("press") == j.contains("waypoints"))
    throw ConfigError(TOFU_E_PARSE, "script mode needs exactly one of 'waypoints' and 'press'");
  if (j.contains("press")) {
    // The paper's experiment: from `start`, straight down (-Y) at `speed`
    // until `depth` is covered, then hold.
    const json& p = j.at("press");
    check_keys(p, {"start", "speed", "depth", "orientation"}, "config.press");
    Waypoint a;
    a.position[1] = 0.031;
    get_array(p, "start", a.position, "config.press");
    get_quaternion(p, "orientation", a.orientation, "config.press");
    const double speed = get_number(p, "speed", 0.001, "config.press");
    const double depth = get_number(p, "depth", 0.031, "config.press");
    if (!(speed > 0) || !(depth >= 0))
      throw ConfigError(TOFU_E_PARSE, "press needs 'speed' > 0 and 'depth' >= 0");
    Waypoint b = a;
    b.t = depth / speed;
    b.position[1] -= depth;
    points = {a, b};
  } else {
    const json& w = j.at("waypoints");
    if (!w.is_array() || w.empty())
      throw ConfigError(TOFU_E_PARSE, "config key 'waypoints' must be a non-empty array");
    for (size_t i = 0; i < w.size(); ++i) {
      points.push_back(parse_waypoint(w[i], i));
      if (i > 0 && points[i].t < points[i - 1].t)
        throw ConfigError(TOFU_E_PARSE, "waypoints[" + std::to_string(i) + "]: time goes backwards");
    }
  }
  return points;
}

void parse_coupled(const json& j, CoupledParams* p) {
  p->mass = get_number(j, "mass", p->mass);
  p->stiffness = get_number(j, "stiffness", p->stiffness);
  p->damping = get_number(j, "damping", p->damping);
  if (!(p->mass > 0) || !(p->stiffness >= 0) || !(p->damping >= 0))
    throw ConfigError(TOFU_E_PARSE, "coupled mode needs 'mass' > 0, 'stiffness' >= 0, 'damping' >= 0");
  get_array(j, "target", p->target);
  for (int i = 0; i < 3; ++i) p->start[i] = p->target[i];
  get_array(j, "start", p->start);
  get_array(j, "target_velocity", p->target_velocity);
  if (j.contains("user_force")) {
    const json& f = j.at("user_force");
    if (f.is_array() && !f.empty() && f[0].is_object()) {  // a profile [{t, force}, ...]
      for (size_t i = 0; i < f.size(); ++i) {
        const std::string where = "config.user_force[" + std::to_string(i) + "]";
        check_keys(f[i], {"t", "force"}, where);
        ForceKey k;
        k.t = get_number(f[i], "t", 0, where);
        get_array(f[i], "force", k.force, where);
        if (i > 0 && k.t < p->user_force.back().t)
          throw ConfigError(TOFU_E_PARSE, where + ": time goes backwards");
        p->user_force.push_back(k);
      }
    } else {  // a constant [fx, fy, fz]
      ForceKey k;
      get_array(j, "user_force", k.force);
      p->user_force.push_back(k);
    }
  }
}

void configure(Device* d, const json& j) {
  const std::string mode = get_string(j, "mode", "script");
  if (mode == "script") {
    d->mode = Device::Mode::kScript;
    check_keys(j, {"mode", "rate", "realtime", "max_force", "workspace_min", "workspace_max",
                   "buttons", "waypoints", "press", "interpolation"},
               "config");
  } else if (mode == "replay") {
    d->mode = Device::Mode::kReplay;
    check_keys(j, {"mode", "rate", "realtime", "max_force", "workspace_min", "workspace_max",
                   "buttons", "file", "speed", "interpolation"},
               "config");
  } else if (mode == "coupled") {
    d->mode = Device::Mode::kCoupled;
    check_keys(j, {"mode", "rate", "realtime", "max_force", "workspace_min", "workspace_max",
                   "buttons", "mass", "stiffness", "damping", "start", "target",
                   "target_velocity", "user_force", "orientation"},
               "config");
  } else {
    throw ConfigError(TOFU_E_PARSE,
                      "config key 'mode' must be \"script\", \"replay\" or \"coupled\", got \"" +
                          mode + "\"");
  }
  d->rate = get_number(j, "rate", d->rate);
  d->max_force = get_number(j, "max_force", d->max_force);
  if (!(d->rate > 0) || !(d->max_force > 0))
    throw ConfigError(TOFU_E_PARSE, "'rate' and 'max_force' must be > 0");
  // A servo device: a period between 10 us and 1 s (the coupled hand
  // integrates in 0.1 ms steps, so a slower clock would mean a hang).
  if (!(d->rate >= 1 && d->rate <= 100000))
    throw ConfigError(TOFU_E_PARSE, "'rate' must be in [1, 100000] Hz");
  d->realtime = get_bool(j, "realtime", false);
  get_array(j, "workspace_min", d->workspace_min);
  get_array(j, "workspace_max", d->workspace_max);
  const double buttons = get_number(j, "buttons", 0);
  if (buttons < 0 || buttons > 4294967295.0 || buttons != static_cast<double>(static_cast<uint32_t>(buttons)))
    throw ConfigError(TOFU_E_PARSE, "config key 'buttons' must be an unsigned 32-bit integer");
  d->buttons = static_cast<uint32_t>(buttons);

  const std::string interp = get_string(j, "interpolation", "linear");
  Interpolation interpolation = Interpolation::kLinear;
  if (interp == "smooth") interpolation = Interpolation::kSmooth;
  else if (interp != "linear")
    throw ConfigError(TOFU_E_PARSE, "config key 'interpolation' must be \"linear\" or \"smooth\", got \"" +
                                        interp + "\"");

  if (d->mode == Device::Mode::kScript) {
    d->path = std::make_unique<Trajectory>(parse_script(j), interpolation);
  } else if (d->mode == Device::Mode::kReplay) {
    if (!j.contains("file")) throw ConfigError(TOFU_E_PARSE, "replay mode needs config key 'file'");
    const double speed = get_number(j, "speed", 1.0);
    if (!(speed > 0)) throw ConfigError(TOFU_E_PARSE, "config key 'speed' must be > 0");
    d->path = std::make_unique<Trajectory>(read_replay_csv(get_string(j, "file", ""), speed),
                                           interpolation);
  } else {
    parse_coupled(j, &d->coupled_params);
    get_quaternion(j, "orientation", d->orientation, "coupled mode");
  }
}

void write_error(char* error, size_t size, const char* text) {
  if (error != nullptr && size > 0) std::snprintf(error, size, "%s", text);
}

tofu_status sim_create(const char* config, void** instance, char* error, size_t error_size) {
  try {
    auto d = std::make_unique<Device>();
    configure(d.get(), json::parse(config));
    *instance = d.release();
    return TOFU_OK;
  } catch (const ConfigError& e) {
    write_error(error, error_size, e.what());
    return e.status;
  } catch (const json::exception& e) {
    write_error(error, error_size, e.what());
    return TOFU_E_PARSE;
  } catch (const std::exception& e) {
    write_error(error, error_size, e.what());
    return TOFU_E_PLUGIN;
  }
}

void sim_destroy(void* instance) { delete static_cast<Device*>(instance); }

tofu_status sim_start(void* instance) {
  Device* d = static_cast<Device*>(instance);
  d->running = true;
  d->reads = 0;
  d->t0 = std::chrono::steady_clock::now();
  for (double& f : d->force) f = 0;
  if (d->mode == Device::Mode::kCoupled) d->hand = std::make_unique<CoupledHand>(d->coupled_params);
  return TOFU_OK;
}

tofu_status sim_stop(void* instance) {
  static_cast<Device*>(instance)->running = false;
  return TOFU_OK;
}

tofu_status sim_read_state(void* instance, tofu_device_state* out) {
  Device* d = static_cast<Device*>(instance);
  if (!d->running) {
    d->error = "read_state before start";
    return TOFU_E_STATE;
  }
  // The device's clock: one nominal period per sample, or the wall clock.
  double t = static_cast<double>(d->reads++) / d->rate;
  if (d->realtime)
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - d->t0).count();
  tofu_device_state s{};
  s.struct_size = out->struct_size;
  if (d->mode == Device::Mode::kCoupled) {
    d->hand->advance_to(t, d->force);
    for (int i = 0; i < 3; ++i) {
      s.position[i] = d->hand->position()[i];
      s.velocity[i] = d->hand->velocity()[i];
    }
    for (int i = 0; i < 4; ++i) s.orientation[i] = d->orientation[i];
  } else {
    d->path->sample(t, s.position, s.orientation, s.velocity);
  }
  s.buttons = d->buttons;
  s.timestamp = t;
  std::memcpy(out, &s, std::min<size_t>(out->struct_size, sizeof s));  // never past the host's size
  return TOFU_OK;
}

tofu_status sim_write_force(void* instance, const double force[3]) {
  Device* d = static_cast<Device*>(instance);
  for (int i = 0; i < 3; ++i) d->force[i] = force[i];
  return TOFU_OK;
}

tofu_status sim_get_info(void* instance, tofu_device_info* out) {
  const Device* d = static_cast<const Device*>(instance);
  out->max_force = d->max_force;
  for (int i = 0; i < 3; ++i) {
    out->workspace_min[i] = d->workspace_min[i];
    out->workspace_max[i] = d->workspace_max[i];
  }
  out->nominal_rate = d->rate;
  return TOFU_OK;
}

const char* sim_last_error(void* instance) { return static_cast<Device*>(instance)->error.c_str(); }

const tofu_device_plugin kPlugin = {
    TOFU_PLUGIN_ABI_VERSION,
    sizeof(tofu_device_plugin),
    "simulated",
    "virtual device: scripted path, CSV replay or a spring-damper virtual hand",
    sim_create,
    sim_destroy,
    sim_start,
    sim_stop,
    sim_read_state,
    sim_write_force,
    sim_get_info,
    sim_last_error,
};

}  // namespace
}  // namespace tofu_sim

extern "C" TOFU_PLUGIN_EXPORT const tofu_device_plugin* tofu_device_plugin_entry(void) {
  return &tofu_sim::kPlugin;
}
