// Device and Runner: tofu_device.h, the haptic device plugins and the
// real-time servo thread.
#include "common.h"

namespace tofupy {

namespace {

// The `simulated` plugin's config when none is given: the paper's press
// (the stick from 1 mm above the 3 cm cube down to its bottom at 1 mm/s).
const char* const kPaperPress =
    R"({"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.001, "depth": 0.031}})";

struct Device {
  tofu_device* device = nullptr;
  std::atomic<int> runner{0};
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device() { tofu_device_close(device); }
  tofu_device* use() {
    if (!device) fail(TOFU_E_STATE, "the device is closed");
    if (runner.load()) fail(TOFU_E_STATE, "the device belongs to a running Runner: read Runner.snapshot() instead");
    return device;
  }
  void close() {
    use();
    tofu_device* d = device;
    device = nullptr;
    py::gil_scoped_release nogil;
    tofu_device_close(d);
  }
};

struct Runner {
  tofu_runner* runner = nullptr;
  py::object world_obj, device_obj;
  World* world = nullptr;
  Device* device = nullptr;
  bool running = false;
  Runner() = default;
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;
  ~Runner() { destroy(); }
  tofu_runner* use() {
    if (!runner) fail(TOFU_E_STATE, "the runner is closed");
    return runner;
  }
  void start() {
    use();
    if (running) fail(TOFU_E_STATE, "the runner is already running");
    world->use();
    device->use();
    if (world->runner.exchange(1)) fail(TOFU_E_STATE, "the world is run by another Runner");
    if (device->runner.exchange(1)) {
      world->runner.store(0);
      fail(TOFU_E_STATE, "the device is run by another Runner");
    }
    tofu_status s;
    std::string msg;
    {
      py::gil_scoped_release nogil;
      s = tofu_runner_start(runner);
      if (s != TOFU_OK) msg = last_error();
    }
    if (s != TOFU_OK) {
      world->runner.store(0);
      device->runner.store(0);
      fail(s, msg);
    }
    running = true;
  }
  void stop() {
    use();
    tofu_status s;
    std::string msg;
    {
      py::gil_scoped_release nogil;
      s = tofu_runner_stop(runner);
      if (s != TOFU_OK) msg = last_error();
    }
    if (running) {
      running = false;
      world->runner.store(0);
      device->runner.store(0);
    }
    if (s != TOFU_OK) fail(s, msg);
  }
  void destroy() {
    if (!runner) return;
    {
      py::gil_scoped_release nogil;
      tofu_runner_destroy(runner);  // stops it first
    }
    runner = nullptr;
    if (running) {
      running = false;
      world->runner.store(0);
      device->runner.store(0);
    }
  }
};

struct Snapshot {
  tofu_snapshot snap{};
  py::object positions = py::none();
  py::object spring_alive = py::none();
};

}  // namespace

void bind_device(py::module_& m) {
  py::class_<tofu_device_state>(m, "DeviceState", "One sample of a device (read-only).")
      .def_property_readonly("position", [](const tofu_device_state& s) { return tuple_of(s.position); }, "m, tool tip")
      .def_property_readonly("orientation", [](const tofu_device_state& s) { return tuple_of(s.orientation); },
                             "unit quaternion (w, x, y, z)")
      .def_property_readonly("velocity", [](const tofu_device_state& s) { return tuple_of(s.velocity); }, "m/s")
      .def_readonly("buttons", &tofu_device_state::buttons, "bit i = button i pressed")
      .def_readonly("timestamp", &tofu_device_state::timestamp, "s, the device's clock since start")
      .def("__repr__", [](const tofu_device_state& s) {
        return "DeviceState(position=(" + fmt(s.position[0]) + ", " + fmt(s.position[1]) + ", " +
               fmt(s.position[2]) + "), timestamp=" + fmt(s.timestamp) + ")";
      });
  py::class_<tofu_device_info>(m, "DeviceInfo", "What a device can do (read-only).")
      .def_readonly("max_force", &tofu_device_info::max_force, "N: every force is clamped to it")
      .def_property_readonly("workspace_min", [](const tofu_device_info& i) { return tuple_of(i.workspace_min); })
      .def_property_readonly("workspace_max", [](const tofu_device_info& i) { return tuple_of(i.workspace_max); })
      .def_readonly("nominal_rate", &tofu_device_info::nominal_rate, "Hz")
      .def("__repr__", [](const tofu_device_info& i) {
        return "DeviceInfo(max_force=" + fmt(i.max_force) + ", nominal_rate=" + fmt(i.nominal_rate) + ")";
      });
  py::class_<tofu_device_stats>(m, "DeviceStats", "Counters of a device since it was opened (read-only).")
      .def_readonly("reads", &tofu_device_stats::reads)
      .def_readonly("writes", &tofu_device_stats::writes)
      .def_readonly("clamped_forces", &tofu_device_stats::clamped_forces)
      .def_readonly("rate_limited_forces", &tofu_device_stats::rate_limited_forces)
      .def_readonly("nonfinite_forces", &tofu_device_stats::nonfinite_forces)
      .def_readonly("rejected_poses", &tofu_device_stats::rejected_poses)
      .def_readonly("device_errors", &tofu_device_stats::device_errors)
      .def_property_readonly("last_force_sent", [](const tofu_device_stats& s) { return tuple_of(s.last_force_sent); })
      .def("__repr__", [](const tofu_device_stats& s) {
        return "DeviceStats(reads=" + std::to_string(s.reads) + ", writes=" + std::to_string(s.writes) +
               ", clamped_forces=" + std::to_string(s.clamped_forces) + ")";
      });
  py::class_<tofu_device_plugin_desc>(m, "DevicePlugin", "A loadable device plugin found by Device.list().")
      .def_property_readonly("name", [](const tofu_device_plugin_desc& d) { return std::string(d.name); })
      .def_property_readonly("description", [](const tofu_device_plugin_desc& d) { return std::string(d.description); })
      .def_property_readonly("path", [](const tofu_device_plugin_desc& d) { return std::string(d.path); })
      .def_readonly("abi_version", &tofu_device_plugin_desc::abi_version)
      .def("__repr__", [](const tofu_device_plugin_desc& d) {
        return "DevicePlugin(name='" + std::string(d.name) + "', path='" + std::string(d.path) + "')";
      });

  py::class_<Device>(m, "Device",
                     "A haptic device from a plugin: Device.open(\"simulated\", config={...}).\n"
                     "A context manager: `with Device.open(...) as dev:` closes it at the end.")
      .def_static(
          "open",
          [](py::object name_obj, py::object config) {
            if (!py::isinstance<py::str>(name_obj))
              invalid("name must be a plugin name such as 'simulated' (a str), got " + describe(name_obj));
            const std::string name = name_obj.cast<std::string>();
            const std::string json =
                config.is_none() && name == "simulated" ? std::string(kPaperPress) : config_json(config, "config");
            auto d = std::make_unique<Device>();
            tofu_status s;
            std::string msg;
            {
              py::gil_scoped_release nogil;
              s = tofu_device_open(name.c_str(), json.c_str(), &d->device);
              if (s != TOFU_OK) msg = last_error();
            }
            if (s != TOFU_OK) fail(s, msg);
            return d;
          },
          "name"_a, "config"_a = py::none(),
          "Open the plugin `name` (searched along TOFU_PLUGIN_PATH, then the plugins\n"
          "shipped with this package and the install's folder; a name with '/' is a path)\n"
          "and create its device from `config`: a dict (sent as JSON), a JSON string, or\n"
          "None (for 'simulated': the paper's press, the stick from 1 mm above the 3 cm\n"
          "cube to its bottom at 1 mm/s; for another plugin: '{}').")
      .def_static(
          "list",
          [] {
            size_t count = 0;
            check(tofu_device_list(nullptr, 0, &count));
            std::vector<tofu_device_plugin_desc> out(count);
            for (auto& d : out) d.struct_size = sizeof d;
            if (count) check(tofu_device_list(out.data(), out.size(), &count));
            out.resize(std::min(count, out.size()));
            return out;
          },
          "The loadable plugins on the search path.")
      .def("start", [](Device& d) { check(tofu_device_start(d.use())); })
      .def("stop", [](Device& d) { check(tofu_device_stop(d.use())); }, "Sends zero force, then stops.")
      .def(
          "read_state",
          [](Device& d) {
            tofu_device_state s{};
            s.struct_size = sizeof s;
            check(tofu_device_read_state(d.use(), &s));
            return s;
          },
          "The latest sample (StateError before start).")
      .def(
          "write_force",
          [](Device& d, py::object force) {
            const auto f = vec<3>(force, "force");
            check(tofu_device_write_force(d.use(), f.data()));
          },
          "force"_a, "Force to render, N, world frame (clamped to info.max_force; a non-finite one is refused).")
      .def(
          "set_force_rate_limit",
          [](Device& d, py::object step) { check(tofu_device_set_force_rate_limit(d.use(), real(step, "max_step"))); },
          "max_step"_a, "Limit |F_k - F_(k-1)| per write, N (0: off).")
      .def_property_readonly("info",
                             [](Device& d) {
                               tofu_device_info i{};
                               i.struct_size = sizeof i;
                               check(tofu_device_get_info(d.use(), &i));
                               return i;
                             })
      .def_property_readonly(
          "stats",
          [](Device& d) {
            if (!d.device) fail(TOFU_E_STATE, "the device is closed");
            tofu_device_stats s{};
            s.struct_size = sizeof s;
            check(tofu_device_get_stats(d.device, &s));
            return s;
          },
          "DeviceStats; readable while a Runner runs.")
      .def_property_readonly("name",
                             [](Device& d) {
                               if (!d.device) fail(TOFU_E_STATE, "the device is closed");
                               return std::string(tofu_device_name(d.device));
                             })
      .def_property_readonly("description",
                             [](Device& d) {
                               if (!d.device) fail(TOFU_E_STATE, "the device is closed");
                               return std::string(tofu_device_description(d.device));
                             })
      .def_property_readonly("closed", [](const Device& d) { return d.device == nullptr; })
      .def("close", [](Device& d) { if (d.device) d.close(); }, "Stop (zero force first) and unload.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Device& d, py::args) { if (d.device && !d.runner.load()) d.close(); })
      .def("__repr__", [](const Device& d) {
        return d.device ? "<libtofu.Device '" + std::string(tofu_device_name(d.device)) + "'>"
                        : std::string("<libtofu.Device closed>");
      });

  // ------------------------------------------------------------------ Runner
  py::class_<tofu_runner_stats>(m, "RunnerStats", "Timing of a Runner since its last start (read-only).")
      .def_readonly("ticks", &tofu_runner_stats::ticks)
      .def_readonly("overruns", &tofu_runner_stats::overruns)
      .def_readonly("missed_periods", &tofu_runner_stats::missed_periods)
      .def_readonly("device_errors", &tofu_runner_stats::device_errors)
      .def_readonly("world_errors", &tofu_runner_stats::world_errors)
      .def_readonly("achieved_rate", &tofu_runner_stats::achieved_rate, "Hz")
      .def_readonly("jitter_p50_us", &tofu_runner_stats::jitter_p50_us)
      .def_readonly("jitter_p99_us", &tofu_runner_stats::jitter_p99_us)
      .def_readonly("jitter_max_us", &tofu_runner_stats::jitter_max_us)
      .def_readonly("tick_mean_us", &tofu_runner_stats::tick_mean_us)
      .def_readonly("tick_max_us", &tofu_runner_stats::tick_max_us)
      .def_readonly("tick_p50_us", &tofu_runner_stats::tick_p50_us)
      .def_readonly("tick_p99_us", &tofu_runner_stats::tick_p99_us)
      .def_property_readonly("realtime", [](const tofu_runner_stats& s) { return s.realtime != 0; })
      .def_property_readonly("running", [](const tofu_runner_stats& s) { return s.running != 0; })
      .def("__repr__", [](const tofu_runner_stats& s) {
        return "RunnerStats(ticks=" + std::to_string(s.ticks) + ", achieved_rate=" + fmt(s.achieved_rate) +
               ", overruns=" + std::to_string(s.overruns) + ", jitter_p99_us=" + fmt(s.jitter_p99_us) + ")";
      });
  py::class_<Snapshot>(m, "Snapshot", "A consistent picture of the simulation after one servo tick.")
      .def_property_readonly("tick", [](const Snapshot& s) { return s.snap.tick; }, "world tick (0: none yet)")
      .def_property_readonly("runner_tick", [](const Snapshot& s) { return s.snap.runner_tick; })
      .def_property_readonly("tool_position", [](const Snapshot& s) { return tuple_of(s.snap.tool_position); })
      .def_property_readonly("tool_orientation", [](const Snapshot& s) { return tuple_of(s.snap.tool_orientation); })
      .def_property_readonly("buttons", [](const Snapshot& s) { return s.snap.buttons; })
      .def_property_readonly("force_sent", [](const Snapshot& s) { return tuple_of(s.snap.force_sent); },
                             "N, to the device after scaling")
      .def_property_readonly("report", [](const Snapshot& s) { return s.snap.report; })
      .def_property_readonly("positions", [](const Snapshot& s) { return s.positions; },
                             "(n, 3) float64 copy, or None if not asked for")
      .def_property_readonly("spring_alive", [](const Snapshot& s) { return s.spring_alive; },
                             "(s,) uint8 copy, or None if not asked for")
      .def_property_readonly("checksum", [](const Snapshot& s) { return s.snap.checksum; })
      .def("__repr__", [](const Snapshot& s) { return "<libtofu.Snapshot tick=" + std::to_string(s.snap.tick) + ">"; });

  const tofu_runner_def R = tofu_runner_def_default();
  py::class_<Runner>(m, "Runner",
                     "Drives a World and a Device on a real-time servo thread: every period it\n"
                     "reads the device, poses the tool, ticks the world and writes the filtered\n"
                     "reaction force. A context manager: `with Runner(world, device) as r:` starts\n"
                     "it and stops it at the end. While it runs, the world and the device are its\n"
                     "own (their methods and the world's live arrays raise StateError); read\n"
                     "snapshot() instead.")
      .def(py::init([](py::object world, py::object device, py::object period, py::object realtime_priority,
                       py::object force_scale, py::object start_device) {
             World& w = as<World>(world, "world", "a World");
             Device& d = as<Device>(device, "device", "a Device (Device.open(...))");
             tofu_runner_def def = tofu_runner_def_default();
             def.period = real(period, "period");
             def.realtime_priority = int(integer(realtime_priority, "realtime_priority", 0, 99));
             def.force_scale = real(force_scale, "force_scale");
             def.start_device = flag(start_device, "start_device") ? 1 : 0;
             auto r = std::make_unique<Runner>();
             check(tofu_runner_create(w.use(), d.use(), &def, &r->runner));
             r->world_obj = world;
             r->device_obj = device;
             r->world = &w;
             r->device = &d;
             return r;
           }),
           "world"_a, "device"_a, py::kw_only(), "period"_a = R.period, "realtime_priority"_a = R.realtime_priority,
           "force_scale"_a = R.force_scale, "start_device"_a = bool(R.start_device),
           "period s (0: the world's time_step); realtime_priority is the SCHED_FIFO\n"
           "priority to try, 0..99 (0: don't); force_scale multiplies the force sent;\n"
           "start_device starts and stops the device with the runner.")
      .def("start", &Runner::start, "Start the servo thread (resets the stats).")
      .def("stop", &Runner::stop, "Join the servo thread, then send zero force.")
      .def("close", &Runner::destroy, "Stop if running and free the runner.")
      .def_property_readonly("running", [](const Runner& r) { return r.running; })
      .def_property_readonly("world", [](const Runner& r) { return r.world_obj; })
      .def_property_readonly("device", [](const Runner& r) { return r.device_obj; })
      .def_property_readonly("stats",
                             [](Runner& r) {
                               tofu_runner_stats s{};
                               s.struct_size = sizeof s;
                               check(tofu_runner_get_stats(r.use(), &s));
                               return s;
                             })
      .def_property_readonly(
          "last_error",
          [](Runner& r) {
            char buf[1024] = {0};
            check(tofu_runner_last_error(r.use(), buf, sizeof buf));
            return python_names(buf);
          },
          "The last device or world error on the servo thread ('' if none).")
      .def(
          "snapshot",
          [](Runner& r, py::object arrays_obj) {
            const bool arrays = flag(arrays_obj, "arrays");
            tofu_runner* tr = r.use();
            auto s = std::make_unique<Snapshot>();
            s->snap = tofu_snapshot_default();
            if (arrays) {
              const size_t n = tofu_world_node_count(r.world->world);
              py::array_t<double> x({py::ssize_t(n), py::ssize_t(3)});
              py::array_t<uint8_t> alive(py::ssize_t(r.world->spring_count));
              s->snap.positions = x.mutable_data();
              s->snap.node_capacity = n;
              s->snap.spring_alive = alive.mutable_data();
              s->snap.spring_capacity = r.world->spring_count;
              s->positions = x;
              s->spring_alive = alive;
            }
            check(tofu_runner_snapshot(tr, &s->snap));
            s->snap.positions = nullptr;
            s->snap.spring_alive = nullptr;
            return s;
          },
          "arrays"_a = true,
          "The newest published Snapshot, never blocking the servo thread; arrays=True\n"
          "also copies the positions and the spring flags.")
      .def("__enter__", [](py::object self) { self.cast<Runner&>().start(); return self; })
      .def("__exit__", [](Runner& r, py::args) { if (r.runner) r.stop(); })
      .def("__repr__", [](const Runner& r) {
        return std::string("<libtofu.Runner ") + (r.running ? "running" : "stopped") + ">";
      });
  made_by<tofu_device_state>(m, "DeviceState", "read device.read_state()");
  made_by<tofu_device_info>(m, "DeviceInfo", "read device.info");
  made_by<tofu_device_stats>(m, "DeviceStats", "read device.stats");
  made_by<tofu_device_plugin_desc>(m, "DevicePlugin", "read Device.list()");
  made_by<Device>(m, "Device", "use Device.open(name, config)");
  made_by<tofu_runner_stats>(m, "RunnerStats", "read runner.stats");
  made_by<Snapshot>(m, "Snapshot", "use runner.snapshot()");
}

}  // namespace tofupy
