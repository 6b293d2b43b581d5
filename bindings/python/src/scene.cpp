// Scene: tofu_scene.h. run() is tofu_scene_run; make_world() is
// tofu_scene_create_world and drive() runs tofu_scene_run's loop on that World
// with an on_tick that keeps the per-tick record (what libtofu.sweep measures).
#include <unistd.h>

#include <chrono>
#include <functional>
#include <type_traits>

#include "common.h"

namespace tofupy {

namespace {

struct Scene {
  tofu_scene* scene = nullptr;
  std::string json;      // the text it was parsed from ("" for a file)
  std::string base_dir;  // resolves a relative object.file
  std::string path;      // the file it was loaded from, or ""
  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene() { tofu_scene_destroy(scene); }
  tofu_scene_info info() const {
    tofu_scene_info i{};
    i.struct_size = sizeof i;
    check(tofu_scene_get_info(scene, &i));
    return i;
  }
};

const char* motion_name(int m) {
  switch (m) {
    case TOFU_SCENE_MOTION_NONE: return "none";
    case TOFU_SCENE_MOTION_WAYPOINTS: return "waypoints";
    case TOFU_SCENE_MOTION_DEVICE: return "device";
  }
  return "?";
}

py::dict summary_dict(const tofu_scene_summary& s) {
  return py::dict("node_count"_a = s.node_count, "surface_node_count"_a = s.surface_node_count,
                  "spring_count"_a = s.spring_count, "tet_count"_a = s.tet_count, "ticks"_a = s.ticks,
                  "sim_time"_a = s.sim_time, "wall_seconds"_a = s.wall_seconds,
                  "ticks_per_second"_a = s.ticks_per_second, "springs_cut"_a = s.springs_cut,
                  "first_cut_time"_a = s.first_cut_time, "fragments"_a = s.fragments,
                  "peak_force"_a = tuple_of(s.peak_force), "peak_force_y"_a = s.peak_force_y,
                  "final_force"_a = tuple_of(s.final_force), "frames_recorded"_a = s.frames_recorded,
                  "pictures_written"_a = s.pictures_written, "csv_rows"_a = s.csv_rows,
                  "recording_skipped"_a = bool(s.recording_skipped), "pictures_skipped"_a = bool(s.pictures_skipped),
                  "checkpoint_skipped"_a = bool(s.checkpoint_skipped), "cancelled"_a = bool(s.cancelled));
}

// tofu_scene_run_def.cancel, when this libtofu has it: a flag the run reads
// between ticks (set here from the progress callback on Ctrl-C).
// Only a pointer to an integer flag (int, volatile int, std::atomic<int>) is
// used; any other shape of `cancel` leaves the run uncancelled rather than
// failing the build.
template <class T>
struct IsFlag : std::is_integral<T> {};
template <class T>
struct IsFlag<std::atomic<T>> : std::is_integral<T> {};
template <class D, class = void>
struct HasCancel : std::false_type {};
template <class D>
struct HasCancel<D, std::void_t<decltype(std::declval<D&>().cancel)>>
    : std::bool_constant<std::is_pointer_v<decltype(D::cancel)> &&
                         IsFlag<std::remove_cv_t<std::remove_pointer_t<decltype(D::cancel)>>>::value> {};
constexpr bool kRunCancels = HasCancel<tofu_scene_run_def>::value;

// The progress callback of Scene.run: every ~20 ms of wall time it takes the
// GIL to look for Ctrl-C (and calls the user's progress function at its own
// interval); a KeyboardInterrupt, or an exception from the user's function,
// stops the run where tofu_scene_run_def.cancel lets it.
struct ProgressCall {
  py::object fn;
  double interval = 0.1;
  double last_call = -1e300;
  bool failed = false;
  std::optional<py::error_already_set> error;
  std::function<void()> cancel = [] {};
};

template <class D, bool = HasCancel<D>::value>
struct CancelFlag {
  void arm(D&, ProgressCall&) {}
};
template <class D>
struct CancelFlag<D, true> {
  std::remove_cv_t<std::remove_pointer_t<decltype(std::declval<D&>().cancel)>> flag{};
  void arm(D& d, ProgressCall& pc) {
    d.cancel = &flag;
    pc.cancel = [this] { flag = 1; };
  }
};

// The cancelling branch compiles with a def that has the flag (this libtofu's
// may not have it yet).
struct DefWithCancel {
  volatile int* cancel = nullptr;
};
struct DefWithAtomicCancel {
  std::atomic<int>* cancel = nullptr;
};
struct DefWithCancelFunction {
  int (*cancel)(void*) = nullptr;
};
static_assert(HasCancel<DefWithCancel>::value && HasCancel<DefWithAtomicCancel>::value);
static_assert(!HasCancel<DefWithCancelFunction>::value && !HasCancel<tofu_mesh_def>::value);
template struct CancelFlag<DefWithCancel>;
template struct CancelFlag<DefWithAtomicCancel>;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void scene_progress(void* user, uint64_t tick, uint64_t total, double sim_time, double tps) {
  auto* p = static_cast<ProgressCall*>(user);
  if (p->failed) return;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    p->failed = true;
    p->error.emplace();
    p->cancel();
    return;
  }
  if (p->fn.is_none()) return;
  const double now = wall_now();
  if (now - p->last_call < p->interval && tick != total) return;
  p->last_call = now;
  try {
    p->fn(tick, total, sim_time, tps);
  } catch (py::error_already_set& e) {
    p->failed = true;
    p->error.emplace(std::move(e));
    p->cancel();
  }
}

// Scene overrides: {"key.path": value} (value as JSON) or ["key.path=value"].
std::vector<std::string> set_args(py::handle set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::dict>(set)) {
    py::object dumps = py::module_::import("json").attr("dumps");
    for (auto item : py::reinterpret_borrow<py::dict>(set)) {
      if (!py::isinstance<py::str>(item.first))
        invalid("set: a key must be a key path such as 'material.spring_k', got " + describe(item.first));
      std::string value;
      try {
        value = dumps(item.second).cast<std::string>();
      } catch (py::error_already_set& e) {
        invalid("set['" + item.first.cast<std::string>() + "'] must be a JSON value: " + std::string(py::str(e.value())));
      }
      out.push_back(item.first.cast<std::string>() + "=" + value);
    }
    return out;
  }
  if (py::isinstance<py::str>(set) || !py::isinstance<py::sequence>(set))
    invalid("set must be a dict {key path: value} or a list of \"key.path=value\" strings, got " + describe(set));
  for (auto x : py::reinterpret_borrow<py::sequence>(set)) {
    if (!py::isinstance<py::str>(x)) invalid("set: each override must be a \"key.path=value\" string, got " + describe(x));
    out.push_back(x.cast<std::string>());
  }
  return out;
}

// The bytes drive() keeps per tick: time, tick, 3 x 3 doubles, 4 counts.
constexpr size_t kRowBytes = sizeof(double) * 10 + sizeof(uint64_t) * 4;

// Scene.drive's record, kept by tofu_scene_run's on_tick without the GIL; it
// takes the GIL every 1000 ticks to look for Ctrl-C.
struct TickRecord {
  std::vector<double> time, pos, force, filt;
  std::vector<uint64_t> tick, contacts, alive, cut;
  bool has_tool = false;
  bool out_of_memory = false;
  uint64_t since_signals = 0;
  std::optional<py::error_already_set> interrupt;

  void reserve(size_t rows) {
    for (auto* v : {&time, &pos, &force, &filt}) v->reserve(v == &time ? rows : 3 * rows);
    for (auto* v : {&tick, &contacts, &alive, &cut}) v->reserve(rows);
  }
  void add(tofu_world* w, const tofu_step_report& r) {
    double p[3] = {0, 0, 0};
    if (has_tool) tofu_world_get_tool_pose(w, p, nullptr);
    time.push_back(r.time);
    tick.push_back(r.tick);
    for (int k = 0; k < 3; ++k) {
      pos.push_back(p[k]);
      force.push_back(r.tool_force[k]);
      filt.push_back(r.tool_force_filtered[k]);
    }
    contacts.push_back(r.contact_count);
    alive.push_back(r.springs_alive);
    cut.push_back(r.springs_cut_last_tick);
  }
  static tofu_status on_tick(void* user, tofu_world* w, const tofu_step_report* r) {
    auto* rec = static_cast<TickRecord*>(user);
    try {
      rec->add(w, *r);
    } catch (const std::bad_alloc&) {
      rec->out_of_memory = true;
      return TOFU_E_OUT_OF_MEMORY;
    }
    if (++rec->since_signals < 1000) return TOFU_OK;
    rec->since_signals = 0;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return TOFU_OK;
    rec->interrupt.emplace();
    return TOFU_E_CANCELLED;
  }
};

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

}  // namespace

void bind_scene(py::module_& m) {
  m.attr("_SCENE_RUN_CANCELS") = kRunCancels;  // Scene.run stops on Ctrl-C (tests)
  py::class_<Scene>(m, "Scene",
                    "A parsed JSON scene (tofu_scene.h, docs/scene-format.md): Scene.load(path),\n"
                    "Scene.parse(text_or_dict), Scene.default(). run() is tofu_scene_run;\n"
                    "make_world() + drive() run the same ticks on a World you keep, recording the\n"
                    "per-tick force curve (what libtofu.sweep measures).")
      .def_static(
          "load",
          [](py::object path, py::object set) {
            auto sc = std::make_unique<Scene>();
            sc->path = fspath(path);
            const std::vector<std::string> sets = set_args(set);
            std::vector<const char*> c;
            for (const auto& x : sets) c.push_back(x.c_str());
            check(tofu_scene_load_with(sc->path.c_str(), c.data(), c.size(), &sc->scene));
            return sc;
          },
          "path"_a, "set"_a = py::none(),
          "Read and check a scene file (ParseError names the key path). set: overrides\n"
          "applied before the check, a dict {\"motion.start[1]\": 0.02, ...} (values sent as\n"
          "JSON) or a list of \"key.path=value\" strings, as tofu-run --set.")
      .def_static(
          "parse",
          [](py::object json, py::object base_dir, py::object set) {
            auto sc = std::make_unique<Scene>();
            sc->json = config_json(json, "json");
            if (!base_dir.is_none()) sc->base_dir = fspath(base_dir, "base_dir");
            const std::vector<std::string> sets = set_args(set);
            std::vector<const char*> c;
            for (const auto& x : sets) c.push_back(x.c_str());
            check(tofu_scene_parse_with(sc->json.c_str(), base_dir.is_none() ? nullptr : sc->base_dir.c_str(),
                                        c.data(), c.size(), &sc->scene));
            return sc;
          },
          "json"_a, "base_dir"_a = py::none(), "set"_a = py::none(),
          "A scene from a JSON text or a dict (sent as JSON); base_dir resolves a relative\n"
          "object.file (None: the current directory); set: overrides, as for load().")
      .def_static("default_json", [] { return std::string(tofu_scene_default_json()); },
                  "The embedded default scene (the paper's cube press) as JSON text.")
      .def_property_readonly("json", [](const Scene& sc) { return sc.json; },
                             "The JSON text it was parsed from ('' when loaded from a file).")
      .def_property_readonly("path", [](const Scene& sc) -> py::object {
        return sc.path.empty() ? py::object(py::none()) : py::object(py::str(sc.path));
      })
      .def_property_readonly(
          "info",
          [](const Scene& sc) {
            const tofu_scene_info i = sc.info();
            const tofu_world_def& w = i.world;
            py::dict world("model"_a = model_name(w.material.model), "material"_a = material_dict(w.material),
                           "time_step"_a = w.time_step, "substeps"_a = w.substeps,
                           "integrator"_a = int(w.integrator), "gravity"_a = tuple_of(w.gravity),
                           "ground_height"_a = w.ground_height, "force_filter_window"_a = w.force_filter_window,
                           "features"_a = w.features, "solver_iterations"_a = w.solver_iterations,
                           "solver_tolerance"_a = w.solver_tolerance, "threads"_a = w.threads,
                           "guard"_a = w.guard != 0);
            const tofu_mesh_def& me = i.mesh;
            py::dict mesh("shape"_a = int(me.shape), "size"_a = tuple_of(me.size), "radius"_a = me.radius,
                          "height"_a = me.height, "origin"_a = tuple_of(me.origin),
                          "place_on_ground"_a = bool(me.place_on_ground), "spacing"_a = me.spacing,
                          "snap_distance"_a = me.snap_distance, "relax_iterations"_a = me.relax_iterations,
                          "min_tet_quality"_a = me.min_tet_quality);
            py::object tool = py::none();
            if (i.has_tool)
              tool = py::dict("shape"_a = tool_shape_name(int(i.tool.shape)), "radius"_a = i.tool.radius,
                              "width"_a = i.tool.width, "depth"_a = i.tool.depth, "length"_a = i.tool.length,
                              "point_count"_a = i.tool.point_count);
            auto str_or_none = [](const char* c) -> py::object {
              return c ? py::object(py::str(c)) : py::object(py::none());
            };
            return py::dict("name"_a = std::string(i.name ? i.name : ""), "mesh"_a = mesh,
                            "mesh_file"_a = str_or_none(i.mesh_file), "world"_a = world, "tool"_a = tool,
                            "motion"_a = motion_name(int(i.motion)), "device_plugin"_a = str_or_none(i.device_plugin),
                            "duration"_a = i.duration, "ticks"_a = i.ticks,
                            "output_directory"_a = str_or_none(i.output_directory),
                            "has_force_csv"_a = bool(i.has_force_csv), "has_recording"_a = bool(i.has_recording),
                            "has_pictures"_a = bool(i.has_pictures), "has_checkpoint"_a = bool(i.has_checkpoint));
          },
          "What the scene describes (tofu_scene_get_info) as a dict: name, mesh, world\n"
          "(with its model and material), tool, motion ('none', 'waypoints', 'device'),\n"
          "duration (s), ticks, outputs.")
      .def(
          "tool_pose",
          [](const Scene& sc, py::object t) {
            double p[3], q[4];
            check(tofu_scene_tool_pose(sc.scene, real(t, "t"), p, q));
            return py::make_tuple(tuple_of(p), tuple_of(q));
          },
          "t"_a, "((x, y, z), (w, x, y, z)) of the scripted motion at simulated time t (s).")
      .def(
          "run",
          [](const Scene& sc, py::object output_directory, py::object progress, py::object progress_interval,
             py::object skip_unsupported_outputs) {
            tofu_scene_run_def d = tofu_scene_run_def_default();
            std::string dir;
            if (!output_directory.is_none()) {
              dir = fspath(output_directory, "output_directory");
              d.output_directory = dir.c_str();
            }
            if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
              invalid("progress must be a callable progress(tick, total_ticks, sim_time, ticks_per_second) or "
                      "None, got " + describe(progress));
            ProgressCall pc;
            pc.fn = progress;
            pc.interval = real(progress_interval, "progress_interval");
            if (!(pc.interval >= 0)) invalid("progress_interval must be >= 0 s, got " + fmt(pc.interval));
            d.progress = &scene_progress;
            d.user = &pc;
            d.progress_interval = std::min(pc.interval, 0.02);  // Ctrl-C is looked for this often
            CancelFlag<tofu_scene_run_def> cancel;
            cancel.arm(d, pc);
            d.skip_unsupported_outputs = flag(skip_unsupported_outputs, "skip_unsupported_outputs") ? 1 : 0;
            tofu_scene_summary sum{};
            sum.struct_size = sizeof sum;
            tofu_status s;
            std::string msg;
            {
              py::gil_scoped_release nogil;
              s = tofu_scene_run(sc.scene, &d, &sum);
              if (s != TOFU_OK) msg = last_error();
            }
            py::dict out = summary_dict(sum);
            if (pc.failed) {  // Ctrl-C or the progress function's exception, with the summary so far
              py::error_already_set e = std::move(*pc.error);
              e.value().attr("summary") = out;
              throw e;
            }
            if (s != TOFU_OK) {
              // The error carries the summary as far as the run got.
              py::error_already_set e = failure_exception(Failure{s, msg});
              e.value().attr("summary") = out;
              throw e;
            }
            return out;
          },
          "output_directory"_a = py::none(), "progress"_a = py::none(), "progress_interval"_a = 0.1,
          "skip_unsupported_outputs"_a = false,
          "tofu_scene_run: build what the scene names, run it to the end, write its\n"
          "outputs; returns the summary as a dict. output_directory replaces the scene's;\n"
          "progress(tick, total_ticks, sim_time, ticks_per_second) is called about every\n"
          "progress_interval s of wall time. On failure the TofuError has .summary. Ctrl-C\n"
          "(KeyboardInterrupt) or an exception from progress stops the run between ticks,\n"
          "its outputs written as at its end (tofu_scene_run_def.cancel); the exception has\n"
          ".summary, with cancelled=True.")
      .def(
          "make_world",
          [](const Scene& sc, py::object mesh, py::object tool_position, py::object tool_orientation) {
            const tofu_scene_info i = sc.info();
            tofu_status s = TOFU_OK;
            std::string msg;
            if (mesh.is_none()) {
              tofu_mesh* m = nullptr;
              {
                py::gil_scoped_release nogil;
                if ((s = tofu_scene_build_mesh(sc.scene, &m)) != TOFU_OK) msg = last_error();
              }
              if (s != TOFU_OK) fail(s, msg);
              mesh = py::cast(std::make_unique<Mesh>(m));
            }
            Mesh& me = as<Mesh>(mesh, "mesh", "a Mesh built from the scene's object, or None");
            auto w = std::make_unique<World>();
            {
              py::gil_scoped_release nogil;
              if ((s = tofu_scene_create_world(sc.scene, me.mesh, &w->world)) != TOFU_OK) msg = last_error();
            }
            if (s != TOFU_OK) fail(s, msg);
            w->mesh = mesh;
            w->spring_count = me.info.spring_count;
            if (i.has_tool) {
              Tool t{i.tool, {}};
              if (i.tool.points && i.tool.point_count)
                t.points.assign(i.tool.points, i.tool.points + 3 * i.tool.point_count);
              w->tool = py::cast(std::move(t));
              const bool moved = !tool_position.is_none() || !tool_orientation.is_none();
              if (moved && i.motion != TOFU_SCENE_MOTION_WAYPOINTS) {
                double p[3], q[4];
                check(tofu_world_get_tool_pose(w->world, p, q));
                if (!tool_position.is_none()) {
                  const auto v = vec<3>(tool_position, "tool_position");
                  for (int k = 0; k < 3; ++k) p[k] = v[k];
                }
                if (!tool_orientation.is_none()) {
                  const auto v = vec<4>(tool_orientation, "tool_orientation");
                  for (int k = 0; k < 4; ++k) q[k] = v[k];
                }
                // Set afresh, so that this pose places the tool as the scene's would (no sweep).
                check(tofu_world_set_tool(w->world, w->tool.cast<Tool&>().c_def()));
                check(tofu_world_set_tool_pose(w->world, p, q));
              }
            }
            return w;
          },
          "mesh"_a = py::none(), "tool_position"_a = py::none(), "tool_orientation"_a = py::none(),
          "tofu_scene_create_world: a World as tofu_scene_run builds it, the scene's\n"
          "mesh (or `mesh`, one built from the same object, to share it), world def\n"
          "(its model and material) and tool, the tool placed where the run starts it\n"
          "(the motion's pose at t = 0, else tool.position). tool_position and\n"
          "tool_orientation place it elsewhere when the motion is not scripted.")
      .def(
          "drive",
          [](const Scene& sc, py::object world, py::object ticks_obj, py::object raise_obj) {
            World& w = as<World>(world, "world", "a World (Scene.make_world())");
            const bool raise_on_error = flag(raise_obj, "raise_on_error");
            const tofu_scene_info i = sc.info();
            const uint64_t ticks = ticks_obj.is_none() ? i.ticks : count(ticks_obj, "ticks");
            // The record of every tick is kept: refuse what cannot fit before ticking.
            const double need = (double(ticks) + 1.0) * double(kRowBytes), have = physical_memory_bytes();
            if (have > 0 && need > have)
              fail(TOFU_E_OUT_OF_MEMORY,
                   "drive(ticks=" + std::to_string(ticks) + ") would record " + fmt(double(ticks) + 1.0) +
                       " rows of " + std::to_string(kRowBytes) + " bytes (" + fmt(need / 1e9) +
                       " GB), more than this machine's " + fmt(have / 1e9) +
                       " GB of memory: drive fewer ticks at a time (the world goes on where it stopped)");
            tofu_world* tw = w.use();
            Busy busy(w.stepping, kSteppedElsewhere);
            TickRecord rec;
            rec.has_tool = i.has_tool != 0;
            tofu_step_report r{};
            r.struct_size = sizeof r;
            check(tofu_world_get_report(tw, &r));
            try {
              rec.reserve(size_t(std::min<uint64_t>(ticks, uint64_t(1) << 20)) + 1);
              rec.add(tw, r);
            } catch (const std::bad_alloc&) {
              rec.out_of_memory = true;
            }
            tofu_status s = TOFU_OK;
            std::string msg;
            const auto t0 = std::chrono::steady_clock::now();
            if (ticks > 0 && !rec.out_of_memory) {
              // The scene's own loop (tofu_scene_run) on this world, the record kept by on_tick.
              tofu_scene_run_def d = tofu_scene_run_def_default();
              d.world = tw;
              d.ticks = ticks;
              d.no_outputs = 1;
              d.on_tick = &TickRecord::on_tick;
              d.user = &rec;
              tofu_scene_summary sum{};
              sum.struct_size = sizeof sum;
              py::gil_scoped_release nogil;
              if ((s = tofu_scene_run(sc.scene, &d, &sum)) != TOFU_OK) msg = last_error();
            }
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (rec.interrupt) {
              py::error_already_set e = std::move(*rec.interrupt);
              throw e;
            }
            if (rec.out_of_memory)
              fail(TOFU_E_OUT_OF_MEMORY, "drive: out of memory for the record after " +
                                             std::to_string(rec.time.size()) + " rows: drive fewer ticks at a time");
            const size_t rows = rec.time.size();
            auto arr = [&](const auto& v, py::ssize_t cols) {
              using T = typename std::decay_t<decltype(v)>::value_type;
              std::vector<py::ssize_t> shape{py::ssize_t(rows)};
              if (cols > 1) shape.push_back(cols);
              py::array_t<T> a(shape);
              if (rows) std::memcpy(a.mutable_data(), v.data(), rows * size_t(cols) * sizeof(T));
              return a;
            };
            py::dict out("time"_a = arr(rec.time, 1), "tick"_a = arr(rec.tick, 1),
                         "tool_position"_a = arr(rec.pos, 3), "force"_a = arr(rec.force, 3),
                         "force_filtered"_a = arr(rec.filt, 3), "contacts"_a = arr(rec.contacts, 1),
                         "springs_alive"_a = arr(rec.alive, 1), "springs_cut"_a = arr(rec.cut, 1),
                         "ticks"_a = uint64_t(rows - 1), "wall_seconds"_a = wall,
                         "ticks_per_second"_a = wall > 0 ? double(rows - 1) / wall : 0.0, "status"_a = int(s),
                         "error"_a = msg);
            if (s != TOFU_OK && raise_on_error) {
              py::error_already_set e = failure_exception(Failure{s, msg});
              e.value().attr("trace") = out;
              throw e;
            }
            return out;
          },
          "world"_a, "ticks"_a = py::none(), "raise_on_error"_a = true,
          "Step `world` (from make_world) through the scene's motion by tofu_scene_run's\n"
          "own loop (tofu_scene_run_def.world, no outputs written), `ticks` ticks (None:\n"
          "the scene's), and return the per-tick record as a dict of arrays (row 0 =\n"
          "before the first tick): time, tick, tool_position (n, 3), force (n, 3, eq 6),\n"
          "force_filtered (n, 3, eq 7), contacts, springs_alive, springs_cut (that tick);\n"
          "plus ticks, wall_seconds, ticks_per_second, status (0 or the tofu_status of\n"
          "the failing tick, which is rolled back) and error. raise_on_error=False\n"
          "returns a failed run's record instead of raising (the error then has .trace).\n"
          "The record is kept in memory (112 bytes a tick): more ticks than fit are\n"
          "OutOfMemory before any tick. Answers Ctrl-C (KeyboardInterrupt) every ~1000\n"
          "ticks.")
      .def("__repr__", [](const Scene& sc) {
        const tofu_scene_info i = sc.info();
        return "<libtofu.Scene '" + std::string(i.name ? i.name : "") + "' " + fmt(i.duration) + " s>";
      });
  made_by<Scene>(m, "Scene", "use Scene.load(path) or Scene.parse(json)");
}

}  // namespace tofupy
