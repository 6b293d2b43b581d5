// libtofu._core: the Python face of the C ABI (tofu.h, tofu_device.h).
//
// Thin on purpose: every call goes through the public C functions; this file
// only converts arguments, hands out numpy views on the library's own arrays
// and turns a failing tofu_status into the matching libtofu.TofuError
// subclass (libtofu/_errors.py) with the tofu_last_error() sentence.
//
// Ownership: a Mesh owns its tofu_mesh; a World owns its tofu_world and holds
// a reference to its Mesh (the C API wants the mesh to outlive the world); a
// numpy view holds a reference to the Python object that owns its memory. A
// Runner holds its World and Device. While a Runner runs, its World and
// Device belong to the servo thread and their methods raise StateError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "tofu/tofu.h"
#include "tofu/tofu_device.h"
#include "tofu/tofu_scene.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

// ----------------------------------------------------------------- errors

// Thrown on the C++ side, translated into libtofu.<Subclass>(message).
struct Failure {
  tofu_status status;
  std::string message;
};

[[noreturn]] void fail(tofu_status s, std::string message) { throw Failure{s, std::move(message)}; }
// After a failing C call, on the thread that made it.
[[noreturn]] void fail_last(tofu_status s) { fail(s, tofu_last_error()); }
inline void check(tofu_status s) {
  if (s != TOFU_OK) fail_last(s);
}
[[noreturn]] void invalid(const std::string& message) { fail(TOFU_E_INVALID_ARGUMENT, message); }

py::object g_error_class;  // libtofu._errors._error_class

void raise_failure(const Failure& f) {
  py::object cls = g_error_class(static_cast<int>(f.status));
  py::str msg(PyUnicode_DecodeUTF8(f.message.data(), static_cast<Py_ssize_t>(f.message.size()),
                                   "replace"),
              false);
  py::object exc = cls(msg);
  exc.attr("status") = static_cast<int>(f.status);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

// --------------------------------------------------------- array helpers

template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  static const T empty{};  // a NULL array (e.g. no tets) is still a view
  py::array a(py::dtype::of<T>(), shape, strides, data ? data : &empty, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::string want_string(py::ssize_t rows, py::ssize_t cols) {
  std::string r = rows < 0 ? "n" : std::to_string(rows);
  return cols < 0 ? "(" + r + ",)" : "(" + r + ", " + std::to_string(cols) + ")";
}

py::array as_array(py::handle obj, const char* name) {
  py::array a = py::reinterpret_steal<py::array>(
      py::detail::npy_api::get().PyArray_FromAny_(obj.ptr(), nullptr, 0, 0, 0, nullptr));
  if (!a) throw py::error_already_set();
  return a;
}

// A C-contiguous float64 copy (or the array itself) of an array-like of
// real numbers with the given shape (rows < 0: any; cols < 0: 1-D).
py::array_t<double, py::array::c_style> doubles(py::handle obj, const char* name, py::ssize_t rows,
                                                py::ssize_t cols) {
  py::array a = as_array(obj, name);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    invalid(std::string(name) + " must be real numbers, got dtype " +
            py::str(a.dtype()).cast<std::string>());
  const bool ok = cols < 0 ? (a.ndim() == 1 && (rows < 0 || a.shape(0) == rows))
                           : (a.ndim() == 2 && (rows < 0 || a.shape(0) == rows) && a.shape(1) == cols);
  if (!ok)
    invalid(std::string(name) + " must have shape " + want_string(rows, cols) + ", got " +
            shape_string(a));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

// Indices: an integer array-like of the given width, no negative entry.
py::array_t<uint32_t, py::array::c_style> indices(py::handle obj, const char* name, py::ssize_t cols) {
  py::array a = as_array(obj, name);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && !(a.size() == 0 && kind == 'f'))
    invalid(std::string(name) + " must be integers, got dtype " + py::str(a.dtype()).cast<std::string>());
  if (!(a.ndim() == 2 && a.shape(1) == cols) && !(a.size() == 0))
    invalid(std::string(name) + " must have shape " + want_string(-1, cols) + ", got " + shape_string(a));
  auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!wide) throw py::error_already_set();
  const int64_t* p = wide.data();
  for (py::ssize_t i = 0; i < wide.size(); ++i)
    if (p[i] < 0 || p[i] > int64_t(UINT32_MAX))
      invalid(std::string(name) + " holds index " + std::to_string(p[i]) + ", out of range");
  auto out = py::array_t<uint32_t, py::array::c_style>(wide.size());
  for (py::ssize_t i = 0; i < wide.size(); ++i) out.mutable_data()[i] = uint32_t(p[i]);
  return out;
}

template <size_t N>
std::array<double, N> vec(py::handle obj, const char* name) {
  auto a = doubles(obj, name, py::ssize_t(N), -1);
  std::array<double, N> v{};
  for (size_t i = 0; i < N; ++i) v[i] = a.data()[i];
  return v;
}

template <size_t N>
py::tuple tuple_of(const double (&v)[N]) {
  py::tuple t(N);
  for (size_t i = 0; i < N; ++i) t[i] = py::float_(v[i]);
  return t;
}

std::string fspath(py::handle path) {
  return py::module_::import("os").attr("fsdecode")(path).cast<std::string>();
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// ------------------------------------------------------------------ mesh

struct Mesh {
  tofu_mesh* mesh = nullptr;
  tofu_mesh_info info{};
  explicit Mesh(tofu_mesh* m) : mesh(m) {
    info.struct_size = sizeof info;
    check(tofu_mesh_get_info(m, &info));
  }
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  ~Mesh() { tofu_mesh_destroy(mesh); }
};

const tofu_mesh_def kMeshDefault = tofu_mesh_def_default();

std::unique_ptr<Mesh> build_mesh(const tofu_mesh_def& def, const char* path = nullptr) {
  tofu_mesh* m = nullptr;
  tofu_status s;
  std::string msg;
  {
    py::gil_scoped_release nogil;
    s = path ? tofu_mesh_build_from_file(path, &def, &m) : tofu_mesh_build(&def, &m);
    if (s != TOFU_OK) msg = tofu_last_error();
  }
  if (s != TOFU_OK) fail(s, msg);
  return std::make_unique<Mesh>(m);
}

tofu_mesh_def network_def(tofu_shape shape, double spacing, const std::array<double, 3>& origin,
                          double snap_distance, uint32_t relax_iterations, double min_tet_quality) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = shape;
  d.spacing = spacing;
  for (int i = 0; i < 3; ++i) d.origin[i] = origin[i];
  d.snap_distance = snap_distance;
  d.relax_iterations = relax_iterations;
  d.min_tet_quality = min_tet_quality;
  return d;
}

// ------------------------------------------------------------------ tool

struct Tool {
  tofu_tool_def def{};
  std::vector<double> points;  // convex hull, 3 per point
  const tofu_tool_def* c_def() {
    def.points = points.empty() ? nullptr : points.data();
    def.point_count = points.size() / 3;
    return &def;
  }
};

const char* tool_shape_name(tofu_tool_shape s) {
  switch (s) {
    case TOFU_TOOL_CYLINDER: return "cylinder";
    case TOFU_TOOL_BOX: return "box";
    case TOFU_TOOL_SPHERE: return "sphere";
    case TOFU_TOOL_CONVEX_HULL: return "convex_hull";
  }
  return "?";
}

// ----------------------------------------------------------------- world

// Marks an object as in use (a step without the GIL, or a running runner)
// so that other Python threads get StateError instead of a data race.
struct Busy {
  std::atomic<int>& flag;
  explicit Busy(std::atomic<int>& f, const char* what) : flag(f) {
    if (flag.exchange(1)) fail(TOFU_E_STATE, what);
  }
  ~Busy() { flag.store(0); }
};

struct World {
  tofu_world* world = nullptr;
  py::object mesh;             // keeps the tofu_mesh alive
  py::object tool = py::none();
  size_t spring_count = 0;
  std::atomic<int> stepping{0};
  std::atomic<int> runner{0};  // 1 while a Runner runs it
  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World() { tofu_world_destroy(world); }  // before `mesh` is released
  tofu_world* use() {
    if (runner.load())
      fail(TOFU_E_STATE, "the world belongs to a running Runner: stop it, or read Runner.snapshot()");
    if (stepping.load()) fail(TOFU_E_STATE, "the world is being stepped by another thread");
    return world;
  }
};

tofu_world_def get_def(World& w) {
  tofu_world_def d = tofu_world_def_default();
  check(tofu_world_get_def(w.world, &d));
  return d;
}

void step_world(World& w, uint64_t ticks) {
  w.use();
  Busy busy(w.stepping, "the world is being stepped by another thread");
  if (ticks == 0) {
    check(tofu_world_step(w.world, 0));
    return;
  }
  // Chunks of ticks without the GIL, doubling while a chunk takes under
  // 2 ms, so Ctrl-C (checked between chunks) answers within ~10 ms and the
  // GIL round trip costs nothing next to the ticks.
  uint64_t done = 0, chunk = 1;
  while (done < ticks) {
    const uint32_t n = uint32_t(std::min<uint64_t>({chunk, ticks - done, UINT32_MAX}));
    tofu_status s;
    std::string msg;
    const auto t0 = std::chrono::steady_clock::now();
    {
      py::gil_scoped_release nogil;
      s = tofu_world_step(w.world, n);
      if (s != TOFU_OK) msg = tofu_last_error();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s != TOFU_OK) fail(s, msg);
    done += n;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (dt < 2e-3 && chunk < (1u << 20))
      chunk *= 2;
    else if (dt > 20e-3 && chunk > 1)
      chunk /= 2;
  }
}

// ---------------------------------------------------------------- device

struct Device {
  tofu_device* device = nullptr;
  std::atomic<int> runner{0};
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device() { tofu_device_close(device); }
  tofu_device* use() {
    if (!device) fail(TOFU_E_STATE, "the device is closed");
    if (runner.load()) fail(TOFU_E_STATE, "the device belongs to a running Runner");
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

std::string config_json(py::handle config) {
  if (config.is_none()) return "{}";
  if (py::isinstance<py::str>(config)) return config.cast<std::string>();
  return py::module_::import("json").attr("dumps")(config).cast<std::string>();
}

// ---------------------------------------------------------------- runner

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
      if (s != TOFU_OK) msg = tofu_last_error();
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
      if (s != TOFU_OK) msg = tofu_last_error();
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


// ----------------------------------------------------------------- scene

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

const char* motion_name(tofu_scene_motion m) {
  switch (m) {
    case TOFU_SCENE_MOTION_NONE: return "none";
    case TOFU_SCENE_MOTION_WAYPOINTS: return "waypoints";
    case TOFU_SCENE_MOTION_DEVICE: return "device";
  }
  return "?";
}

py::dict material_dict(const tofu_material& m) {
  return py::dict("total_mass"_a = m.total_mass, "spring_k"_a = m.spring_k, "damping_alpha"_a = m.damping_alpha,
                  "stretch_limit"_a = m.stretch_limit, "friction_static"_a = m.friction_static,
                  "friction_dynamic"_a = m.friction_dynamic);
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
                  "checkpoint_skipped"_a = bool(s.checkpoint_skipped));
}

struct ProgressCall {
  py::object fn;
  bool failed = false;
  std::optional<py::error_already_set> error;
};

void scene_progress(void* user, uint64_t tick, uint64_t total, double sim_time, double tps) {
  auto* p = static_cast<ProgressCall*>(user);
  if (p->failed) return;
  py::gil_scoped_acquire gil;
  try {
    p->fn(tick, total, sim_time, tps);
  } catch (py::error_already_set& e) {
    p->failed = true;
    p->error.emplace(std::move(e));
  }
}

}  // namespace

// ====================================================================== module

PYBIND11_MODULE(_core, m) {
  m.doc() = "libtofu's C ABI as Python classes (use the `libtofu` package, not this module).";
  g_error_class = py::module_::import("libtofu._errors").attr("_error_class");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Failure& f) {
      raise_failure(f);
    }
  });

  const uint32_t v = tofu_version();
  m.attr("__version__") = std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." +
                          std::to_string(v % 100);
  m.attr("VERSION") = v;
  m.def("version", &tofu_version, "MAJOR*10000 + MINOR*100 + PATCH of the loaded libtofu.");
  m.def(
      "status_string", [](int s) { return std::string(tofu_status_string(tofu_status(s))); }, "status"_a,
      "The C name of a tofu_status code, e.g. status_string(-1) == 'TOFU_E_INVALID_ARGUMENT'.");

  // Enums as the standard library's enum types (int-compatible).
  py::object enum_mod = py::module_::import("enum");
  auto make_enum = [&](const char* kind, const char* name,
                       std::vector<std::pair<const char*, int>> members, const char* doc) {
    py::list items;
    for (auto& [k, val] : members) items.append(py::make_tuple(k, val));
    py::object e = enum_mod.attr(kind)(name, items, "module"_a = "libtofu");
    e.attr("__doc__") = doc;
    m.attr(name) = e;
    return e;
  };
  make_enum("IntFlag", "Feature",
            {{"CUTTING", TOFU_FEATURE_CUTTING},
             {"FRICTION", TOFU_FEATURE_FRICTION},
             {"GROUND", TOFU_FEATURE_GROUND},
             {"ENERGY", TOFU_FEATURE_ENERGY},
             {"RENDER_GEOMETRY", TOFU_FEATURE_RENDER_GEOMETRY},
             {"ALL", TOFU_FEATURE_ALL}},
            "Parts of the tick a world may switch off (World(features=Feature.ALL & ~Feature.GROUND)).");
  make_enum("IntEnum", "Integrator",
            {{"EXPONENTIAL", TOFU_INTEGRATOR_EXPONENTIAL},
             {"SYMPLECTIC_EULER", TOFU_INTEGRATOR_SYMPLECTIC_EULER},
             {"IMPLICIT_EULER", TOFU_INTEGRATOR_IMPLICIT_EULER},
             {"XPBD", TOFU_INTEGRATOR_XPBD}},
            "How a tick advances the free nodes: EXPONENTIAL is the paper's eqs 3-4 (default).");
  make_enum("IntEnum", "ToolShape",
            {{"CYLINDER", TOFU_TOOL_CYLINDER},
             {"BOX", TOFU_TOOL_BOX},
             {"SPHERE", TOFU_TOOL_SPHERE},
             {"CONVEX_HULL", TOFU_TOOL_CONVEX_HULL}},
            "Shape of a Tool.");

  // ---------------------------------------------------------------- MeshInfo
  py::class_<tofu_mesh_info>(m, "MeshInfo", "Counts and edge statistics of a Mesh (read-only).")
      .def_readonly("node_count", &tofu_mesh_info::node_count)
      .def_readonly("surface_node_count", &tofu_mesh_info::surface_node_count)
      .def_readonly("spring_count", &tofu_mesh_info::spring_count)
      .def_readonly("tet_count", &tofu_mesh_info::tet_count)
      .def_readonly("edge_length_min", &tofu_mesh_info::edge_length_min, "m")
      .def_readonly("edge_length_mean", &tofu_mesh_info::edge_length_mean, "m")
      .def_readonly("edge_length_max", &tofu_mesh_info::edge_length_max, "m")
      .def_readonly("volume", &tofu_mesh_info::volume, "m^3, the sum of the tet volumes")
      .def("__repr__", [](const tofu_mesh_info& i) {
        return "MeshInfo(node_count=" + std::to_string(i.node_count) +
               ", surface_node_count=" + std::to_string(i.surface_node_count) +
               ", spring_count=" + std::to_string(i.spring_count) + ", tet_count=" +
               std::to_string(i.tet_count) + ", edge_length_mean=" + fmt(i.edge_length_mean) +
               ", volume=" + fmt(i.volume) + ")";
      });

  // -------------------------------------------------------------------- Mesh
  const tofu_mesh_def& D = kMeshDefault;
  const std::array<double, 3> zero3{0, 0, 0};
  py::class_<Mesh>(m, "Mesh",
                   "An immutable tetrahedral spring network, shared by any number of Worlds.\n\n"
                   "Made by Mesh.box, sphere, cylinder, from_file, from_triangles, from_tets or\n"
                   "from_springs. The array properties are read-only numpy views on the\n"
                   "library's memory that keep the mesh alive.")
      .def_static(
          "box",
          [](std::array<double, 3> size, double spacing, std::array<double, 3> origin, double snap,
             uint32_t relax, double quality) {
            tofu_mesh_def d = network_def(TOFU_SHAPE_BOX, spacing, origin, snap, relax, quality);
            for (int i = 0; i < 3; ++i) d.size[i] = size[i];
            return build_mesh(d);
          },
          "size"_a = std::array<double, 3>{D.size[0], D.size[1], D.size[2]}, "spacing"_a = D.spacing,
          py::kw_only(), "origin"_a = zero3, "snap_distance"_a = D.snap_distance,
          "relax_iterations"_a = D.relax_iterations, "min_tet_quality"_a = D.min_tet_quality,
          "A box of full extents `size` (m) with the centre of its bottom at `origin`,\n"
          "filled with an FCC lattice of nearest-neighbour distance `spacing` (m).\n"
          "The default is the paper's 3 cm cube at 3.4 mm.")
      .def_static(
          "sphere",
          [](double radius, double spacing, std::array<double, 3> origin, double snap, uint32_t relax,
             double quality) {
            tofu_mesh_def d = network_def(TOFU_SHAPE_SPHERE, spacing, origin, snap, relax, quality);
            d.radius = radius;
            return build_mesh(d);
          },
          "radius"_a = D.radius, "spacing"_a = D.spacing, py::kw_only(), "origin"_a = zero3,
          "snap_distance"_a = D.snap_distance, "relax_iterations"_a = D.relax_iterations,
          "min_tet_quality"_a = D.min_tet_quality,
          "A sphere of `radius` (m) resting with its bottom at `origin`.")
      .def_static(
          "cylinder",
          [](double radius, double height, double spacing, std::array<double, 3> origin, double snap,
             uint32_t relax, double quality) {
            tofu_mesh_def d = network_def(TOFU_SHAPE_CYLINDER, spacing, origin, snap, relax, quality);
            d.radius = radius;
            d.height = height;
            return build_mesh(d);
          },
          "radius"_a = D.radius, "height"_a = D.height, "spacing"_a = D.spacing, py::kw_only(),
          "origin"_a = zero3, "snap_distance"_a = D.snap_distance,
          "relax_iterations"_a = D.relax_iterations, "min_tet_quality"_a = D.min_tet_quality,
          "An upright cylinder (axis along +Y) with the centre of its bottom at `origin`.")
      .def_static(
          "from_file",
          [](py::object path, double spacing, std::array<double, 3> origin, bool place_on_ground,
             double snap, uint32_t relax, double quality) {
            tofu_mesh_def d = network_def(TOFU_SHAPE_TRIANGLES, spacing, origin, snap, relax, quality);
            d.place_on_ground = place_on_ground ? 1 : 0;
            const std::string p = fspath(path);
            return build_mesh(d, p.c_str());
          },
          "path"_a, "spacing"_a = D.spacing, py::kw_only(), "origin"_a = zero3,
          "place_on_ground"_a = bool(D.place_on_ground), "snap_distance"_a = D.snap_distance,
          "relax_iterations"_a = D.relax_iterations, "min_tet_quality"_a = D.min_tet_quality,
          "The shape of a closed triangle surface read from a .obj or .stl (ASCII or\n"
          "binary) file. place_on_ground moves its bottom centre to `origin`; False\n"
          "keeps the file's coordinates.")
      .def_static(
          "from_triangles",
          [](py::object vertices, py::object triangles, double spacing, std::array<double, 3> origin,
             bool place_on_ground, double snap, uint32_t relax, double quality) {
            auto vx = doubles(vertices, "vertices", -1, 3);
            auto tr = indices(triangles, "triangles", 3);
            tofu_mesh_def d = network_def(TOFU_SHAPE_TRIANGLES, spacing, origin, snap, relax, quality);
            d.place_on_ground = place_on_ground ? 1 : 0;
            d.vertices = vx.data();
            d.vertex_count = size_t(vx.shape(0));
            d.triangles = tr.data();
            d.triangle_count = size_t(tr.size() / 3);
            return build_mesh(d);
          },
          "vertices"_a, "triangles"_a, "spacing"_a = D.spacing, py::kw_only(), "origin"_a = zero3,
          "place_on_ground"_a = bool(D.place_on_ground), "snap_distance"_a = D.snap_distance,
          "relax_iterations"_a = D.relax_iterations, "min_tet_quality"_a = D.min_tet_quality,
          "The shape of a closed, consistently oriented triangle surface: vertices (n, 3),\n"
          "triangles (t, 3) vertex indices.")
      .def_static(
          "from_tets",
          [](py::object nodes, py::object tets) {
            auto n = doubles(nodes, "nodes", -1, 3);
            auto t = indices(tets, "tets", 4);
            tofu_mesh* out = nullptr;
            check(tofu_mesh_from_tets(n.data(), size_t(n.shape(0)), t.data(), size_t(t.size() / 4), &out));
            return std::make_unique<Mesh>(out);
          },
          "nodes"_a, "tets"_a,
          "Import an outside tetrahedral mesh (TetGen, gmsh): nodes (n, 3) in m, tets (t, 4)\n"
          "node indices, positively oriented (negative tets are refused, not flipped).")
      .def_static(
          "from_springs",
          [](py::object nodes, py::object springs) {
            auto n = doubles(nodes, "nodes", -1, 3);
            auto s = indices(springs, "springs", 2);
            tofu_mesh* out = nullptr;
            check(tofu_mesh_from_springs(n.data(), size_t(n.shape(0)), s.data(), size_t(s.size() / 2),
                                         &out));
            return std::make_unique<Mesh>(out);
          },
          "nodes"_a, "springs"_a,
          "A bare spring network without tets (chains, test rigs): nodes (n, 3), springs (s, 2).\n"
          "Node masses are spread by rest length.")
      .def_property_readonly("info", [](const Mesh& me) { return me.info; }, "MeshInfo: counts and edge lengths.")
      .def_property_readonly("node_count", [](const Mesh& me) { return me.info.node_count; })
      .def_property_readonly("spring_count", [](const Mesh& me) { return me.info.spring_count; })
      .def_property_readonly("tet_count", [](const Mesh& me) { return me.info.tet_count; })
      .def_property_readonly(
          "rest_positions",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_rest_positions(me.mesh), {py::ssize_t(me.info.node_count), 3}, self);
          },
          "(n, 3) float64, m: the nodes at rest (read-only view).")
      .def_property_readonly(
          "springs",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_springs(me.mesh), {py::ssize_t(me.info.spring_count), 2}, self);
          },
          "(s, 2) uint32: the two node indices of each spring (read-only view).")
      .def_property_readonly(
          "rest_lengths",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_rest_lengths(me.mesh), {py::ssize_t(me.info.spring_count)}, self);
          },
          "(s,) float64, m: l0 of each spring (read-only view).")
      .def_property_readonly(
          "tets",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_tets(me.mesh), {py::ssize_t(me.info.tet_count), 4}, self);
          },
          "(t, 4) uint32: node indices of each tetrahedron (read-only view).")
      .def_property_readonly(
          "tet_springs",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_tet_springs(me.mesh), {py::ssize_t(me.info.tet_count), 6}, self);
          },
          "(t, 6) uint32: the spring of tet edges (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) (read-only view).")
      .def_property_readonly(
          "surface_flags",
          [](py::object self) {
            Mesh& me = self.cast<Mesh&>();
            return readonly_view(tofu_mesh_surface_flags(me.mesh), {py::ssize_t(me.info.node_count)}, self);
          },
          "(n,) uint8: 1 for a node on the surface (read-only view).")
      .def("__repr__", [](const Mesh& me) {
        return "<libtofu.Mesh nodes=" + std::to_string(me.info.node_count) +
               " springs=" + std::to_string(me.info.spring_count) +
               " tets=" + std::to_string(me.info.tet_count) + ">";
      });

  // ---------------------------------------------------------------- Material
  const tofu_world_def W = tofu_world_def_default();
  const tofu_material& M = W.material;
  py::class_<tofu_material>(m, "Material",
                            "Material of a world (Table 1 of the paper by default). Mutable; copied\n"
                            "into the World when it is made.")
      .def(py::init([](double total_mass, double spring_k, double damping_alpha, double stretch_limit,
                       double friction_static, double friction_dynamic) {
             return tofu_material{total_mass, spring_k, damping_alpha, stretch_limit, friction_static,
                                  friction_dynamic};
           }),
           py::kw_only(), "total_mass"_a = M.total_mass, "spring_k"_a = M.spring_k,
           "damping_alpha"_a = M.damping_alpha, "stretch_limit"_a = M.stretch_limit,
           "friction_static"_a = M.friction_static, "friction_dynamic"_a = M.friction_dynamic)
      .def_readwrite("total_mass", &tofu_material::total_mass, "kg, spread over the nodes by volume")
      .def_readwrite("spring_k", &tofu_material::spring_k, "N/m, every spring")
      .def_readwrite("damping_alpha", &tofu_material::damping_alpha, "alpha of eq 2")
      .def_readwrite("stretch_limit", &tofu_material::stretch_limit, "l_p of eq 8 (> 1)")
      .def_readwrite("friction_static", &tofu_material::friction_static)
      .def_readwrite("friction_dynamic", &tofu_material::friction_dynamic)
      .def("__eq__",
           [](const tofu_material& a, const tofu_material& b) {
             return std::memcmp(&a, &b, sizeof a) == 0;
           })
      .def("__repr__", [](const tofu_material& x) {
        return "Material(total_mass=" + fmt(x.total_mass) + ", spring_k=" + fmt(x.spring_k) +
               ", damping_alpha=" + fmt(x.damping_alpha) + ", stretch_limit=" + fmt(x.stretch_limit) +
               ", friction_static=" + fmt(x.friction_static) +
               ", friction_dynamic=" + fmt(x.friction_dynamic) + ")";
      });

  // -------------------------------------------------------------------- Tool
  py::class_<Tool>(m, "Tool",
                   "A convex rigid tool. Local frame: axis along +Y, tip at the origin (a stick\n"
                   "occupies 0 <= y <= length). Made by the constructors below; set with\n"
                   "`world.tool = Tool.round_stick()`.")
      .def_static("round_stick", [] { return Tool{tofu_tool_round_stick(), {}}; },
                  "The paper's round stick: 8 mm diameter, 50 mm long.")
      .def_static("square_stick", [] { return Tool{tofu_tool_square_stick(), {}}; },
                  "The paper's square stick: 6 x 6 mm, 50 mm long.")
      .def_static("diagonal_stick", [] { return Tool{tofu_tool_diagonal_stick(), {}}; },
                  "The paper's diagonal stick: 3 x 10 mm, 50 mm long.")
      .def_static(
          "cylinder",
          [](double radius, double length) {
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = TOFU_TOOL_CYLINDER;
            t.def.radius = radius;
            t.def.length = length;
            return t;
          },
          "radius"_a, "length"_a, "A cylinder along +Y from its tip at the origin, m.")
      .def_static(
          "box",
          [](double width, double depth, double length) {
            Tool t{tofu_tool_square_stick(), {}};
            t.def.shape = TOFU_TOOL_BOX;
            t.def.width = width;
            t.def.depth = depth;
            t.def.length = length;
            return t;
          },
          "width"_a, "depth"_a, "length"_a, "A box: width along local X, depth along Z, length along +Y, m.")
      .def_static(
          "sphere",
          [](double radius) {
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = TOFU_TOOL_SPHERE;
            t.def.radius = radius;
            return t;
          },
          "radius"_a, "A sphere of `radius` with its centre at (0, radius, 0).")
      .def_static(
          "convex_hull",
          [](py::object points) {
            auto p = doubles(points, "points", -1, 3);
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = TOFU_TOOL_CONVEX_HULL;
            t.points.assign(p.data(), p.data() + p.size());
            return t;
          },
          "points"_a, "The convex hull of points (n, 3) in the tool's local frame (needs libccd).")
      .def_property_readonly("shape", [](const Tool& t) { return py::module_::import("libtofu").attr("ToolShape")(int(t.def.shape)); })
      .def_property_readonly("radius", [](const Tool& t) { return t.def.radius; })
      .def_property_readonly("width", [](const Tool& t) { return t.def.width; })
      .def_property_readonly("depth", [](const Tool& t) { return t.def.depth; })
      .def_property_readonly("length", [](const Tool& t) { return t.def.length; })
      .def_property_readonly(
          "points",
          [](const Tool& t) -> py::object {
            if (t.points.empty()) return py::none();
            py::array_t<double> a({py::ssize_t(t.points.size() / 3), py::ssize_t(3)});
            std::memcpy(a.mutable_data(), t.points.data(), t.points.size() * sizeof(double));
            return std::move(a);
          },
          "(n, 3) copy of the hull's points, or None.")
      .def("__repr__", [](const Tool& t) {
        std::string s = std::string("Tool.") + tool_shape_name(t.def.shape) + "(";
        switch (t.def.shape) {
          case TOFU_TOOL_CYLINDER: s += "radius=" + fmt(t.def.radius) + ", length=" + fmt(t.def.length); break;
          case TOFU_TOOL_BOX:
            s += "width=" + fmt(t.def.width) + ", depth=" + fmt(t.def.depth) + ", length=" + fmt(t.def.length);
            break;
          case TOFU_TOOL_SPHERE: s += "radius=" + fmt(t.def.radius); break;
          case TOFU_TOOL_CONVEX_HULL: s += std::to_string(t.points.size() / 3) + " points"; break;
        }
        return s + ")";
      });

  // ------------------------------------------------------------------ Report
  py::class_<tofu_step_report>(m, "Report",
                               "What the last tick produced (read-only): tool_force is eq 6, the force\n"
                               "the object exerts on the tool (N, world frame; a stick pressed down\n"
                               "feels +Y); tool_force_filtered is eq 7, what a device renders.")
      .def_readonly("time", &tofu_step_report::time, "s, simulated")
      .def_readonly("tick", &tofu_step_report::tick, "ticks done")
      .def_property_readonly("tool_force", [](const tofu_step_report& r) { return tuple_of(r.tool_force); },
                             "(fx, fy, fz) N, eq 6, this tick")
      .def_property_readonly("tool_force_filtered",
                             [](const tofu_step_report& r) { return tuple_of(r.tool_force_filtered); },
                             "(fx, fy, fz) N, eq 7: mean over the filter window")
      .def_readonly("contact_count", &tofu_step_report::contact_count, "nodes held on the tool")
      .def_readonly("ground_contact_count", &tofu_step_report::ground_contact_count)
      .def_readonly("springs_cut_last_tick", &tofu_step_report::springs_cut_last_tick)
      .def_readonly("springs_alive", &tofu_step_report::springs_alive)
      .def_readonly("kinetic_energy", &tofu_step_report::kinetic_energy, "J (Feature.ENERGY, else 0)")
      .def_readonly("potential_energy", &tofu_step_report::potential_energy,
                    "J: springs + gravity about y = 0 (Feature.ENERGY, else 0)")
      .def("as_dict",
           [](const tofu_step_report& r) {
             return py::dict("time"_a = r.time, "tick"_a = r.tick, "tool_force"_a = tuple_of(r.tool_force),
                             "tool_force_filtered"_a = tuple_of(r.tool_force_filtered),
                             "contact_count"_a = r.contact_count,
                             "ground_contact_count"_a = r.ground_contact_count,
                             "springs_cut_last_tick"_a = r.springs_cut_last_tick,
                             "springs_alive"_a = r.springs_alive, "kinetic_energy"_a = r.kinetic_energy,
                             "potential_energy"_a = r.potential_energy);
           },
           "The fields as a dict.")
      .def("__repr__", [](const tofu_step_report& r) {
        return "Report(time=" + fmt(r.time) + ", tick=" + std::to_string(r.tick) + ", tool_force=(" +
               fmt(r.tool_force[0]) + ", " + fmt(r.tool_force[1]) + ", " + fmt(r.tool_force[2]) +
               "), contact_count=" + std::to_string(r.contact_count) +
               ", springs_cut_last_tick=" + std::to_string(r.springs_cut_last_tick) +
               ", springs_alive=" + std::to_string(r.springs_alive) + ")";
      });

  // ------------------------------------------------------------------- World
  py::class_<World>(m, "World",
                    "The mutable state of one simulation on a Mesh, stepped by fixed ticks.\n\n"
                    "positions, velocities, masses, damping and spring_alive are read-only\n"
                    "numpy views on the library's state: they always show the current\n"
                    "state and keep the world alive. Change the state with set_state().")
      .def(py::init([](py::object mesh, double time_step, uint32_t substeps,
                       std::optional<tofu_material> material, int integrator, std::array<double, 3> gravity,
                       double ground_height, uint32_t force_filter_window, uint32_t features,
                       uint32_t solver_iterations, double solver_tolerance, uint32_t threads) {
             Mesh& me = mesh.cast<Mesh&>();
             tofu_world_def d = tofu_world_def_default();
             d.time_step = time_step;
             d.substeps = substeps;
             if (material) d.material = *material;
             d.integrator = tofu_integrator(integrator);
             for (int i = 0; i < 3; ++i) d.gravity[i] = gravity[i];
             d.ground_height = ground_height;
             d.force_filter_window = force_filter_window;
             d.features = features;
             d.solver_iterations = solver_iterations;
             d.solver_tolerance = solver_tolerance;
             d.threads = threads;
             auto w = std::make_unique<World>();
             tofu_status s;
             std::string msg;
             {
               py::gil_scoped_release nogil;
               s = tofu_world_create(me.mesh, &d, &w->world);
               if (s != TOFU_OK) msg = tofu_last_error();
             }
             if (s != TOFU_OK) fail(s, msg);
             w->mesh = mesh;
             w->spring_count = me.info.spring_count;
             return w;
           }),
           "mesh"_a, py::kw_only(), "time_step"_a = W.time_step, "substeps"_a = W.substeps,
           "material"_a = py::none(), "integrator"_a = int(W.integrator),
           "gravity"_a = std::array<double, 3>{W.gravity[0], W.gravity[1], W.gravity[2]},
           "ground_height"_a = W.ground_height, "force_filter_window"_a = W.force_filter_window,
           "features"_a = W.features, "solver_iterations"_a = W.solver_iterations,
           "solver_tolerance"_a = W.solver_tolerance, "threads"_a = W.threads,
           "A world on `mesh` (which it keeps alive). time_step is tau (s), substeps the\n"
           "integration steps per tick, material a Material (default: Table 1),\n"
           "integrator an Integrator, gravity m/s^2, features a Feature set;\n"
           "solver_iterations / solver_tolerance tune XPBD and implicit Euler (0: their defaults);\n"
           "threads: threads the tick runs on (1; worth it for large meshes, same results).")
      .def_property_readonly("mesh", [](const World& w) { return w.mesh; }, "The Mesh of this world.")
      .def_property(
          "tool", [](const World& w) { return w.tool; },
          [](World& w, py::object tool) {
            if (tool.is_none()) {
              check(tofu_world_set_tool(w.use(), nullptr));
            } else {
              Tool& t = tool.cast<Tool&>();
              check(tofu_world_set_tool(w.use(), t.c_def()));
            }
            w.tool = tool;
          },
          "The Tool (None: no tool). Setting it places the tool at the origin until\n"
          "set_tool_pose; the first pose after that places it without a sweep.")
      .def(
          "set_tool_pose",
          [](World& w, py::object position, py::object orientation) {
            const auto p = vec<3>(position, "position");
            if (orientation.is_none()) {
              check(tofu_world_set_tool_pose(w.use(), p.data(), nullptr));
            } else {
              const auto q = vec<4>(orientation, "orientation");
              check(tofu_world_set_tool_pose(w.use(), p.data(), q.data()));
            }
          },
          "position"_a, "orientation"_a = py::none(),
          "Target pose of the tool for the next tick: position (m) of its tip and the\n"
          "unit quaternion (w, x, y, z) of its orientation (None: identity).")
      .def_property_readonly(
          "tool_pose",
          [](World& w) {
            double p[3], q[4];
            check(tofu_world_get_tool_pose(w.use(), p, q));
            return py::make_tuple(tuple_of(p), tuple_of(q));
          },
          "((x, y, z), (w, x, y, z)): the tool's current pose.")
      .def("step", &step_world, "ticks"_a = 1,
           "Advance `ticks` fixed ticks of time_step. Releases the GIL while it runs and\n"
           "answers Ctrl-C (KeyboardInterrupt) between chunks of ticks; on an error the\n"
           "ticks before the failing one stay done.")
      .def_property_readonly(
          "report",
          [](World& w) {
            tofu_step_report r{};
            r.struct_size = sizeof r;
            check(tofu_world_get_report(w.use(), &r));
            return r;
          },
          "Report of the last tick.")
      .def_property_readonly("node_count", [](const World& w) { return tofu_world_node_count(w.world); })
      .def_property_readonly("spring_count", [](const World& w) { return w.spring_count; })
      .def_property_readonly("memory_bytes", [](const World& w) { return tofu_world_memory_bytes(w.world); },
                             "Bytes of heap the world holds (not counting its mesh).")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_positions(w.world), {py::ssize_t(tofu_world_node_count(w.world)), 3},
                                 self);
          },
          "(n, 3) float64, m (read-only view on the live state).")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_velocities(w.world),
                                 {py::ssize_t(tofu_world_node_count(w.world)), 3}, self);
          },
          "(n, 3) float64, m/s (read-only view on the live state).")
      .def_property_readonly(
          "masses",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_masses(w.world), {py::ssize_t(tofu_world_node_count(w.world))}, self);
          },
          "(n,) float64, kg: m_i (read-only view).")
      .def_property_readonly(
          "damping",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_damping(w.world), {py::ssize_t(tofu_world_node_count(w.world))}, self);
          },
          "(n,) float64, N s/m: c_i of eq 2 (read-only view).")
      .def_property_readonly(
          "spring_alive",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_spring_alive(w.world), {py::ssize_t(w.spring_count)}, self);
          },
          "(s,) uint8: 0 for a cut spring (read-only view on the live state).")
      .def(
          "set_state",
          [](World& w, py::object positions, py::object velocities) {
            const py::ssize_t n = py::ssize_t(tofu_world_node_count(w.world));
            py::array_t<double, py::array::c_style> x, v;
            if (!positions.is_none()) x = doubles(positions, "positions", n, 3);
            if (!velocities.is_none()) v = doubles(velocities, "velocities", n, 3);
            check(tofu_world_set_state(w.use(), positions.is_none() ? nullptr : x.data(),
                                       velocities.is_none() ? nullptr : v.data()));
          },
          "positions"_a = py::none(), "velocities"_a = py::none(),
          "Overwrite positions and/or velocities: array-likes of shape (node_count, 3),\n"
          "finite real numbers (None leaves that part). Contacts are released.")
      .def_property_readonly("time_step", [](World& w) { return get_def(w).time_step; }, "tau, s")
      .def_property_readonly("integrator",
                             [](World& w) { return py::module_::import("libtofu").attr("Integrator")(int(get_def(w).integrator)); })
      .def(
          "stable_time_step",
          [](World& w) {
            double tau = 0;
            check(tofu_world_stable_time_step(w.use(), &tau));
            return tau;
          },
          "Largest tau (s) at which the world's integrator stays stable with its current\n"
          "springs (inf for implicit Euler and XPBD).")
      .def(
          "fragment_count",
          [](World& w) {
            size_t n = 0;
            check(tofu_world_fragment_count(w.use(), &n));
            return n;
          },
          "Connected groups of nodes over alive springs.")
      .def(
          "surface",
          [](World& w) {
            tofu_surface sf{};
            sf.struct_size = sizeof sf;
            check(tofu_world_surface(w.use(), &sf));
            py::array_t<double> v({py::ssize_t(sf.vertex_count), py::ssize_t(3)});
            py::array_t<uint32_t> t({py::ssize_t(sf.triangle_count), py::ssize_t(3)});
            py::array_t<uint8_t> f(py::ssize_t(sf.triangle_count));
            py::array_t<uint32_t> tt(py::ssize_t(sf.triangle_count));
            if (sf.vertex_count) std::memcpy(v.mutable_data(), sf.vertices, 3 * sf.vertex_count * sizeof(double));
            if (sf.triangle_count) {
              std::memcpy(t.mutable_data(), sf.triangles, 3 * sf.triangle_count * sizeof(uint32_t));
              std::memcpy(f.mutable_data(), sf.triangle_flags, sf.triangle_count);
              std::memcpy(tt.mutable_data(), sf.triangle_tets, sf.triangle_count * sizeof(uint32_t));
            }
            return py::dict("vertices"_a = v, "triangles"_a = t, "triangle_flags"_a = f, "triangle_tets"_a = tt,
                            "outer_triangle_count"_a = sf.outer_triangle_count,
                            "fracture_triangle_count"_a = sf.fracture_triangle_count);
          },
          "The visible surface (outer faces plus fracture faces) as copies: a dict of\n"
          "vertices (v, 3), triangles (t, 3), triangle_flags (t,) 0 outer / 1 fracture,\n"
          "triangle_tets (t,), outer_triangle_count, fracture_triangle_count.\n"
          "Needs Feature.RENDER_GEOMETRY.")
      .def_property_readonly("substeps", [](World& w) { return get_def(w).substeps; })
      .def_property_readonly("material", [](World& w) { return get_def(w).material; }, "A copy of the Material.")
      .def_property_readonly("gravity", [](World& w) { return tuple_of(get_def(w).gravity); }, "m/s^2")
      .def_property_readonly("ground_height", [](World& w) { return get_def(w).ground_height; }, "m")
      .def_property_readonly("features",
                             [](World& w) { return py::module_::import("libtofu").attr("Feature")(get_def(w).features); })
      .def("__repr__", [](const World& w) {
        return "<libtofu.World nodes=" + std::to_string(tofu_world_node_count(w.world)) + ">";
      });

  // ------------------------------------------------------------------- Scene
  py::class_<Scene>(m, "Scene",
                    "A parsed JSON scene (tofu_scene.h, docs/scene-format.md): Scene.load(path),\n"
                    "Scene.parse(text_or_dict), Scene.default(). run() is tofu_scene_run;\n"
                    "make_world() + drive() run the same ticks on a World you keep, recording the\n"
                    "per-tick force curve (what libtofu.sweep measures).")
      .def_static(
          "load",
          [](py::object path) {
            auto sc = std::make_unique<Scene>();
            sc->path = fspath(path);
            check(tofu_scene_load(sc->path.c_str(), &sc->scene));
            return sc;
          },
          "path"_a, "Read and check a scene file (ParseError names the key path).")
      .def_static(
          "parse",
          [](py::object json, py::object base_dir) {
            auto sc = std::make_unique<Scene>();
            sc->json = config_json(json);
            if (!base_dir.is_none()) sc->base_dir = fspath(base_dir);
            check(tofu_scene_parse(sc->json.c_str(), base_dir.is_none() ? nullptr : sc->base_dir.c_str(),
                                   &sc->scene));
            return sc;
          },
          "json"_a, "base_dir"_a = py::none(),
          "A scene from a JSON text or a dict (sent as JSON); base_dir resolves a relative\n"
          "object.file (None: the current directory).")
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
            py::dict world("material"_a = material_dict(w.material), "time_step"_a = w.time_step,
                           "substeps"_a = w.substeps, "integrator"_a = int(w.integrator),
                           "gravity"_a = tuple_of(w.gravity), "ground_height"_a = w.ground_height,
                           "force_filter_window"_a = w.force_filter_window, "features"_a = w.features,
                           "solver_iterations"_a = w.solver_iterations, "solver_tolerance"_a = w.solver_tolerance,
                           "threads"_a = w.threads);
            const tofu_mesh_def& me = i.mesh;
            py::dict mesh("shape"_a = int(me.shape), "size"_a = tuple_of(me.size), "radius"_a = me.radius,
                          "height"_a = me.height, "origin"_a = tuple_of(me.origin),
                          "place_on_ground"_a = bool(me.place_on_ground), "spacing"_a = me.spacing,
                          "snap_distance"_a = me.snap_distance, "relax_iterations"_a = me.relax_iterations,
                          "min_tet_quality"_a = me.min_tet_quality);
            py::object tool = py::none();
            if (i.has_tool)
              tool = py::dict("shape"_a = tool_shape_name(i.tool.shape), "radius"_a = i.tool.radius,
                              "width"_a = i.tool.width, "depth"_a = i.tool.depth, "length"_a = i.tool.length,
                              "point_count"_a = i.tool.point_count);
            auto str_or_none = [](const char* c) -> py::object {
              return c ? py::object(py::str(c)) : py::object(py::none());
            };
            return py::dict("name"_a = std::string(i.name ? i.name : ""), "mesh"_a = mesh,
                            "mesh_file"_a = str_or_none(i.mesh_file), "world"_a = world, "tool"_a = tool,
                            "motion"_a = motion_name(i.motion), "device_plugin"_a = str_or_none(i.device_plugin),
                            "duration"_a = i.duration, "ticks"_a = i.ticks,
                            "output_directory"_a = str_or_none(i.output_directory),
                            "has_force_csv"_a = bool(i.has_force_csv), "has_recording"_a = bool(i.has_recording),
                            "has_pictures"_a = bool(i.has_pictures), "has_checkpoint"_a = bool(i.has_checkpoint));
          },
          "What the scene describes (tofu_scene_get_info) as a dict: name, mesh, world,\n"
          "tool, motion ('none', 'waypoints', 'device'), duration (s), ticks, outputs.")
      .def(
          "tool_pose",
          [](const Scene& sc, double t) {
            double p[3], q[4];
            check(tofu_scene_tool_pose(sc.scene, t, p, q));
            return py::make_tuple(tuple_of(p), tuple_of(q));
          },
          "t"_a, "((x, y, z), (w, x, y, z)) of the scripted motion at simulated time t (s).")
      .def(
          "run",
          [](const Scene& sc, py::object output_directory, py::object progress, double progress_interval,
             bool skip_unsupported_outputs) {
            tofu_scene_run_def d = tofu_scene_run_def_default();
            std::string dir;
            if (!output_directory.is_none()) {
              dir = fspath(output_directory);
              d.output_directory = dir.c_str();
            }
            ProgressCall pc{progress};
            if (!progress.is_none()) {
              d.progress = &scene_progress;
              d.user = &pc;
            }
            d.progress_interval = progress_interval;
            d.skip_unsupported_outputs = skip_unsupported_outputs ? 1 : 0;
            tofu_scene_summary sum{};
            sum.struct_size = sizeof sum;
            tofu_status s;
            std::string msg;
            {
              py::gil_scoped_release nogil;
              s = tofu_scene_run(sc.scene, &d, &sum);
              if (s != TOFU_OK) msg = tofu_last_error();
            }
            if (pc.failed) throw std::move(*pc.error);
            py::dict out = summary_dict(sum);
            if (s != TOFU_OK) {
              // The error carries the summary as far as the run got.
              try {
                fail(s, msg);
              } catch (const Failure& f) {
                raise_failure(f);
                py::error_already_set e;
                e.value().attr("summary") = out;
                throw e;
              }
            }
            return out;
          },
          "output_directory"_a = py::none(), "progress"_a = py::none(), "progress_interval"_a = 0.1,
          "skip_unsupported_outputs"_a = false,
          "tofu_scene_run: build what the scene names, run it to the end, write its\n"
          "outputs; returns the summary as a dict. output_directory replaces the scene's;\n"
          "progress(tick, total_ticks, sim_time, ticks_per_second) is called about every\n"
          "progress_interval s of wall time. On failure the TofuError has .summary.")
      .def(
          "make_world",
          [](const Scene& sc, py::object mesh, py::object tool_position, py::object tool_orientation) {
            const tofu_scene_info i = sc.info();
            if (mesh.is_none()) {
              auto built = build_mesh(i.mesh, i.mesh_file);
              mesh = py::cast(std::move(built));
            }
            Mesh& me = mesh.cast<Mesh&>();
            auto w = std::make_unique<World>();
            tofu_status s;
            std::string msg;
            {
              py::gil_scoped_release nogil;
              s = tofu_world_create(me.mesh, &i.world, &w->world);
              if (s != TOFU_OK) msg = tofu_last_error();
            }
            if (s != TOFU_OK) fail(s, msg);
            w->mesh = mesh;
            w->spring_count = me.info.spring_count;
            if (i.has_tool) {
              Tool t{i.tool, {}};
              if (i.tool.points && i.tool.point_count)
                t.points.assign(i.tool.points, i.tool.points + 3 * i.tool.point_count);
              py::object tool = py::cast(std::move(t));
              check(tofu_world_set_tool(w->world, tool.cast<Tool&>().c_def()));
              w->tool = tool;
              double p[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
              if (i.motion == TOFU_SCENE_MOTION_WAYPOINTS) {
                check(tofu_scene_tool_pose(sc.scene, 0.0, p, q));
              } else {
                if (!tool_position.is_none()) {
                  const auto v = vec<3>(tool_position, "tool_position");
                  for (int k = 0; k < 3; ++k) p[k] = v[k];
                }
                if (!tool_orientation.is_none()) {
                  const auto v = vec<4>(tool_orientation, "tool_orientation");
                  for (int k = 0; k < 4; ++k) q[k] = v[k];
                }
              }
              check(tofu_world_set_tool_pose(w->world, p, q));
            }
            return w;
          },
          "mesh"_a = py::none(), "tool_position"_a = py::none(), "tool_orientation"_a = py::none(),
          "A World as tofu_scene_run builds it: the scene's mesh (or `mesh`, one built\n"
          "from the same object, to share it), world def and tool, the tool placed at\n"
          "the motion's pose at t = 0. A scene whose motion is 'none' gives its tool\n"
          "pose here (tofu_scene_info does not carry it).")
      .def(
          "drive",
          [](const Scene& sc, World& w, py::object ticks_obj, bool raise_on_error) {
            const tofu_scene_info i = sc.info();
            if (i.motion == TOFU_SCENE_MOTION_DEVICE)
              fail(TOFU_E_STATE, "drive: the scene's tool is driven by a device; use run()");
            const bool scripted = i.motion == TOFU_SCENE_MOTION_WAYPOINTS && i.has_tool;
            const uint64_t ticks = ticks_obj.is_none() ? i.ticks : ticks_obj.cast<uint64_t>();
            tofu_world* tw = w.use();
            const double tau = get_def(w).time_step;
            Busy busy(w.stepping, "the world is being stepped by another thread");
            const size_t n = size_t(ticks) + 1;
            std::vector<double> time(n), pos(3 * n), force(3 * n), filt(3 * n);
            std::vector<uint64_t> tick(n), contacts(n), alive(n), cut(n);
            tofu_step_report r{};
            r.struct_size = sizeof r;
            auto record = [&](size_t row) {
              double p[3] = {0, 0, 0};
              if (i.has_tool) tofu_world_get_tool_pose(tw, p, nullptr);
              time[row] = r.time;
              tick[row] = r.tick;
              for (int k = 0; k < 3; ++k) {
                pos[3 * row + k] = p[k];
                force[3 * row + k] = r.tool_force[k];
                filt[3 * row + k] = r.tool_force_filtered[k];
              }
              contacts[row] = r.contact_count;
              alive[row] = r.springs_alive;
              cut[row] = r.springs_cut_last_tick;
            };
            check(tofu_world_get_report(tw, &r));
            const uint64_t tick0 = r.tick;
            record(0);
            size_t rows = 1;
            tofu_status s = TOFU_OK;
            std::string msg;
            bool interrupted = false;
            const auto t0 = std::chrono::steady_clock::now();
            for (uint64_t k = 1; k <= ticks && s == TOFU_OK && !interrupted;) {
              const uint64_t end = std::min<uint64_t>(ticks, k + 999);  // ~1000 ticks without the GIL
              {
                py::gil_scoped_release nogil;
                for (; k <= end; ++k) {
                  if (scripted) {
                    double p[3], q[4];
                    const double t = double(tick0 + k) * tau;
                    tofu_scene_tool_pose(sc.scene, t, p, q);
                    if ((s = tofu_world_set_tool_pose(tw, p, q)) != TOFU_OK) {
                      msg = tofu_last_error();
                      break;
                    }
                  }
                  if ((s = tofu_world_step(tw, 1)) != TOFU_OK) {
                    msg = tofu_last_error();
                    break;
                  }
                  tofu_world_get_report(tw, &r);
                  record(rows++);
                }
              }
              if (PyErr_CheckSignals() != 0) interrupted = true;
            }
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (interrupted) throw py::error_already_set();
            auto arr = [&](const auto& v, py::ssize_t cols) {
              using T = typename std::decay_t<decltype(v)>::value_type;
              std::vector<py::ssize_t> shape{py::ssize_t(rows)};
              if (cols > 1) shape.push_back(cols);
              py::array_t<T> a(shape);
              if (rows) std::memcpy(a.mutable_data(), v.data(), rows * size_t(cols) * sizeof(T));
              return a;
            };
            py::dict out("time"_a = arr(time, 1), "tick"_a = arr(tick, 1), "tool_position"_a = arr(pos, 3),
                         "force"_a = arr(force, 3), "force_filtered"_a = arr(filt, 3),
                         "contacts"_a = arr(contacts, 1), "springs_alive"_a = arr(alive, 1),
                         "springs_cut"_a = arr(cut, 1), "ticks"_a = uint64_t(rows - 1),
                         "wall_seconds"_a = wall,
                         "ticks_per_second"_a = wall > 0 ? double(rows - 1) / wall : 0.0,
                         "status"_a = int(s), "error"_a = msg);
            if (s != TOFU_OK && raise_on_error) {
              try {
                fail(s, msg);
              } catch (const Failure& f) {
                raise_failure(f);
                py::error_already_set e;
                e.value().attr("trace") = out;
                throw e;
              }
            }
            return out;
          },
          "world"_a, "ticks"_a = py::none(), "raise_on_error"_a = true,
          "Step `world` (from make_world) through the scene's motion as tofu_scene_run\n"
          "does (pose at k*tau, one tick, report), `ticks` ticks (None: the scene's), and\n"
          "return the per-tick record as a dict of arrays (row 0 = before the first\n"
          "tick): time, tick, tool_position (n, 3), force (n, 3, eq 6), force_filtered\n"
          "(n, 3, eq 7), contacts, springs_alive, springs_cut (that tick); plus ticks,\n"
          "wall_seconds, ticks_per_second, status (0 or the tofu_status of the failing\n"
          "tick, which is rolled back) and error. raise_on_error=False returns a failed\n"
          "run's record instead of raising (the error then has .trace).")
      .def("__repr__", [](const Scene& sc) {
        const tofu_scene_info i = sc.info();
        return "<libtofu.Scene '" + std::string(i.name ? i.name : "") + "' " + fmt(i.duration) + " s>";
      });

  // ------------------------------------------------------------------ Device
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
          [](const std::string& name, py::object config) {
            const std::string json = config_json(config);
            auto d = std::make_unique<Device>();
            tofu_status s;
            std::string msg;
            {
              py::gil_scoped_release nogil;
              s = tofu_device_open(name.c_str(), json.c_str(), &d->device);
              if (s != TOFU_OK) msg = tofu_last_error();
            }
            if (s != TOFU_OK) fail(s, msg);
            return d;
          },
          "name"_a, "config"_a = py::none(),
          "Open the plugin `name` (searched along TOFU_PLUGIN_PATH, then the plugins\n"
          "shipped with this package and the install's folder; a name with '/' is a path)\n"
          "and create its device from `config`: a dict (sent as JSON), a JSON string, or None.")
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
      .def("set_force_rate_limit", [](Device& d, double step) { check(tofu_device_set_force_rate_limit(d.use(), step)); },
           "max_step"_a, "Limit |F_k - F_(k-1)| per write, N (0: off).")
      .def_property_readonly("info",
                             [](Device& d) {
                               tofu_device_info i{};
                               i.struct_size = sizeof i;
                               check(tofu_device_get_info(d.use(), &i));
                               return i;
                             })
      .def_property_readonly("stats",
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
      .def("__repr__", [](const Snapshot& s) {
        return "<libtofu.Snapshot tick=" + std::to_string(s.snap.tick) + ">";
      });

  const tofu_runner_def R = tofu_runner_def_default();
  py::class_<Runner>(m, "Runner",
                     "Drives a World and a Device on a real-time servo thread: every period it\n"
                     "reads the device, poses the tool, ticks the world and writes the filtered\n"
                     "reaction force. A context manager: `with Runner(world, device) as r:` starts\n"
                     "it and stops it at the end. While it runs, the world and the device are its\n"
                     "own (their methods raise StateError); read snapshot() instead.")
      .def(py::init([](py::object world, py::object device, double period, int realtime_priority,
                       double force_scale, bool start_device) {
             World& w = world.cast<World&>();
             Device& d = device.cast<Device&>();
             tofu_runner_def def = tofu_runner_def_default();
             def.period = period;
             def.realtime_priority = realtime_priority;
             def.force_scale = force_scale;
             def.start_device = start_device ? 1 : 0;
             auto r = std::make_unique<Runner>();
             check(tofu_runner_create(w.use(), d.use(), &def, &r->runner));
             r->world_obj = world;
             r->device_obj = device;
             r->world = &w;
             r->device = &d;
             return r;
           }),
           "world"_a, "device"_a, py::kw_only(), "period"_a = R.period,
           "realtime_priority"_a = R.realtime_priority, "force_scale"_a = R.force_scale,
           "start_device"_a = bool(R.start_device),
           "period s (0: the world's time_step); realtime_priority is the SCHED_FIFO\n"
           "priority to try (0: don't); force_scale multiplies the force sent;\n"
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
      .def_property_readonly("last_error",
                             [](Runner& r) {
                               char buf[1024] = {0};
                               check(tofu_runner_last_error(r.use(), buf, sizeof buf));
                               return std::string(buf);
                             },
                             "The last device or world error on the servo thread ('' if none).")
      .def(
          "snapshot",
          [](Runner& r, bool arrays) {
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
            check(tofu_runner_snapshot(r.use(), &s->snap));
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
}
