// tofu.hpp: a header-only C++17 face of libtofu's C ABI.
//
//   #include <tofu/tofu.hpp>   (or "bindings/cpp/tofu.hpp")
//
//   tofu::Mesh mesh = tofu::Mesh::box();                 // the paper's 3 cm cube
//   tofu::World world(mesh);                             // Table 1, tau = 1 ms
//   world.set_tool(tofu::tools::round_stick());
//   world.set_tool_pose({0, 0.031, 0});
//   world.step();
//   tofu_step_report r = world.report();
//
// - RAII owners tofu::Mesh, tofu::World, tofu::Device, tofu::Runner,
//   tofu::Scene, and the plain owners tofu::Recording, tofu::RecordingReader
//   and tofu::Renderer: movable, not copyable; the destructor frees the
//   handle (a moved-from object holds nothing). get() gives the C handle for
//   calls this header does not wrap; each also adopts a handle a C call made
//   (tofu::World(raw)), so C-level code and tests share one owner.
// - Every failing call throws tofu::Error, carrying the tofu_status and the
//   tofu_last_error() sentence.
// - Arrays are tofu::Span<const T>: a pointer and a count into the library's
//   memory (no copy), valid while the owner lives. A World's spans always show
//   the current state (the C ABI keeps the arrays in place).
// - Lifetimes are the C API's: a Mesh must outlive the Worlds made from it,
//   and a World and a Device must outlive the Runner that drives them.
//
// Only the public C headers are used: no physics here.
#ifndef TOFU_TOFU_HPP
#define TOFU_TOFU_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tofu/tofu.h"
#include "tofu/tofu_device.h"
#include "tofu/tofu_io.h"
#include "tofu/tofu_render.h"
#include "tofu/tofu_scene.h"

namespace tofu {

// ------------------------------------------------------------------ errors

class Error : public std::runtime_error {
 public:
  Error(tofu_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  tofu_status status() const noexcept { return status_; }
  // "TOFU_E_INVALID_ARGUMENT", ...
  const char* status_name() const noexcept { return tofu_status_string(status_); }

 private:
  tofu_status status_;
};

// Throws tofu::Error with the thread's last-error sentence unless s is TOFU_OK.
inline void check(tofu_status s) {
  if (s != TOFU_OK) throw Error(s, tofu_last_error());
}

// "0.2.0": the version of the library actually loaded.
inline std::string version_string() {
  const uint32_t v = tofu_version();
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." +
         std::to_string(v % 100);
}

// ------------------------------------------------------------------- views

// A read-only view of `size` contiguous T (like std::span<const T>).
template <class T>
class Span {
 public:
  using value_type = T;
  using const_iterator = const T*;
  constexpr Span() noexcept = default;
  constexpr Span(const T* data, size_t size) noexcept : data_(data), size_(size) {}
  constexpr const T* data() const noexcept { return data_; }
  constexpr size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr const T& operator[](size_t i) const noexcept { return data_[i]; }
  const T& at(size_t i) const {
    if (i >= size_) throw std::out_of_range("tofu::Span index " + std::to_string(i) + " >= " + std::to_string(size_));
    return data_[i];
  }
  constexpr const T* begin() const noexcept { return data_; }
  constexpr const T* end() const noexcept { return data_ + size_; }
  // Element i of an array of N-vectors (N = 3: positions; 2: springs; 4: tets).
  template <size_t N>
  std::array<T, N> row(size_t i) const {
    std::array<T, N> r{};
    for (size_t k = 0; k < N; ++k) r[k] = at(N * i + k);
    return r;
  }
  std::vector<T> to_vector() const { return std::vector<T>(begin(), end()); }

 private:
  const T* data_ = nullptr;
  size_t size_ = 0;
};

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z

namespace detail {
// Move-only owner of a C handle with its destroy function.
template <class H, void (*Destroy)(H*)>
class Handle {
 public:
  Handle() noexcept = default;
  explicit Handle(H* h) noexcept : h_(h) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() noexcept {
    if (h_) Destroy(h_);
    h_ = nullptr;
  }
  H* get() const noexcept { return h_; }
  H* release() noexcept { return std::exchange(h_, nullptr); }
  explicit operator bool() const noexcept { return h_ != nullptr; }
  H* checked(const char* what) const {
    if (!h_) throw Error(TOFU_E_STATE, std::string(what) + " is empty (moved from)");
    return h_;
  }

 private:
  H* h_ = nullptr;
};

inline void need(bool ok, const std::string& message) {
  if (!ok) throw Error(TOFU_E_INVALID_ARGUMENT, message);
}
}  // namespace detail

// -------------------------------------------------------------------- mesh

class Mesh {
 public:
  Mesh() noexcept = default;
  // Takes ownership of a handle made by the C API.
  explicit Mesh(tofu_mesh* adopt) noexcept : h_(adopt) {}

  static Mesh build(const tofu_mesh_def& def) {
    tofu_mesh* m = nullptr;
    check(tofu_mesh_build(&def, &m));
    return Mesh(m);
  }
  // Box of full extents `size` (m), bottom centre at the origin; default: the paper's cube.
  static Mesh box(const Vec3& size = {0.03, 0.03, 0.03}, double spacing = 0.0034) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.shape = TOFU_SHAPE_BOX;
    for (int i = 0; i < 3; ++i) d.size[i] = size[i];
    d.spacing = spacing;
    return build(d);
  }
  static Mesh sphere(double radius, double spacing = 0.0034) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.shape = TOFU_SHAPE_SPHERE;
    d.radius = radius;
    d.spacing = spacing;
    return build(d);
  }
  static Mesh cylinder(double radius, double height, double spacing = 0.0034) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.shape = TOFU_SHAPE_CYLINDER;
    d.radius = radius;
    d.height = height;
    d.spacing = spacing;
    return build(d);
  }
  // A .obj or .stl shape; def gives spacing, placement, relaxation.
  static Mesh from_file(const std::string& path, const tofu_mesh_def& def = tofu_mesh_def_default()) {
    tofu_mesh* m = nullptr;
    check(tofu_mesh_build_from_file(path.c_str(), &def, &m));
    return Mesh(m);
  }
  // nodes: 3 doubles per node; tets: 4 indices per tet.
  static Mesh from_tets(const std::vector<double>& nodes, const std::vector<uint32_t>& tets) {
    detail::need(nodes.size() % 3 == 0, "nodes must hold 3 doubles per node, got " + std::to_string(nodes.size()));
    detail::need(tets.size() % 4 == 0, "tets must hold 4 indices per tet, got " + std::to_string(tets.size()));
    tofu_mesh* m = nullptr;
    check(tofu_mesh_from_tets(nodes.data(), nodes.size() / 3, tets.data(), tets.size() / 4, &m));
    return Mesh(m);
  }
  // nodes: 3 doubles per node; springs: 2 indices per spring.
  static Mesh from_springs(const std::vector<double>& nodes, const std::vector<uint32_t>& springs) {
    detail::need(nodes.size() % 3 == 0, "nodes must hold 3 doubles per node, got " + std::to_string(nodes.size()));
    detail::need(springs.size() % 2 == 0, "springs must hold 2 indices per spring, got " + std::to_string(springs.size()));
    tofu_mesh* m = nullptr;
    check(tofu_mesh_from_springs(nodes.data(), nodes.size() / 3, springs.data(), springs.size() / 2, &m));
    return Mesh(m);
  }

  tofu_mesh_info info() const {
    tofu_mesh_info i{};
    i.struct_size = sizeof i;
    check(tofu_mesh_get_info(h(), &i));
    return i;
  }
  size_t node_count() const { return info().node_count; }
  size_t spring_count() const { return info().spring_count; }
  size_t tet_count() const { return info().tet_count; }
  Span<double> rest_positions() const { return {tofu_mesh_rest_positions(h()), 3 * info().node_count}; }
  Span<uint32_t> springs() const { return {tofu_mesh_springs(h()), 2 * info().spring_count}; }
  Span<double> rest_lengths() const { return {tofu_mesh_rest_lengths(h()), info().spring_count}; }
  Span<uint32_t> tets() const { return {tofu_mesh_tets(h()), 4 * info().tet_count}; }
  Span<uint32_t> tet_springs() const { return {tofu_mesh_tet_springs(h()), 6 * info().tet_count}; }
  Span<uint8_t> surface_flags() const { return {tofu_mesh_surface_flags(h()), info().node_count}; }

  tofu_mesh* get() const noexcept { return h_.get(); }
  tofu_mesh* release() noexcept { return h_.release(); }
  explicit operator bool() const noexcept { return bool(h_); }

 private:
  tofu_mesh* h() const { return h_.checked("tofu::Mesh"); }
  detail::Handle<tofu_mesh, tofu_mesh_destroy> h_;
};

// -------------------------------------------------------------------- tools

namespace tools {
inline tofu_tool_def round_stick() { return tofu_tool_round_stick(); }
inline tofu_tool_def square_stick() { return tofu_tool_square_stick(); }
inline tofu_tool_def diagonal_stick() { return tofu_tool_diagonal_stick(); }
inline tofu_tool_def cylinder(double radius, double length) {
  tofu_tool_def t = tofu_tool_round_stick();
  t.shape = TOFU_TOOL_CYLINDER;
  t.radius = radius;
  t.length = length;
  return t;
}
inline tofu_tool_def box(double width, double depth, double length) {
  tofu_tool_def t = tofu_tool_square_stick();
  t.shape = TOFU_TOOL_BOX;
  t.width = width;
  t.depth = depth;
  t.length = length;
  return t;
}
inline tofu_tool_def sphere(double radius) {
  tofu_tool_def t = tofu_tool_round_stick();
  t.shape = TOFU_TOOL_SPHERE;
  t.radius = radius;
  return t;
}
// `points` (3 doubles each) must live until World::set_tool returns (the world copies them).
inline tofu_tool_def convex_hull(const std::vector<double>& points) {
  tofu_tool_def t = tofu_tool_round_stick();
  t.shape = TOFU_TOOL_CONVEX_HULL;
  t.points = points.data();
  t.point_count = points.size() / 3;
  return t;
}
}  // namespace tools

// -------------------------------------------------------------------- world

class World {
 public:
  World() noexcept = default;
  // Takes ownership of a handle made by the C API (its mesh must outlive it).
  explicit World(tofu_world* adopt) noexcept : h_(adopt) {
    tofu_mesh_info i{};
    i.struct_size = sizeof i;
    if (adopt && tofu_mesh_get_info(tofu_world_mesh(adopt), &i) == TOFU_OK) spring_count_ = i.spring_count;
  }
  // The mesh must outlive the world.
  explicit World(const Mesh& mesh, const tofu_world_def& def = tofu_world_def_default()) {
    tofu_world* w = nullptr;
    check(tofu_world_create(mesh.get(), &def, &w));
    h_ = Handle(w);
    spring_count_ = mesh.spring_count();
  }

  void set_tool(const tofu_tool_def& tool) { check(tofu_world_set_tool(h(), &tool)); }
  void clear_tool() { check(tofu_world_set_tool(h(), nullptr)); }
  void set_tool_pose(const Vec3& position) { check(tofu_world_set_tool_pose(h(), position.data(), nullptr)); }
  void set_tool_pose(const Vec3& position, const Quat& orientation) {
    check(tofu_world_set_tool_pose(h(), position.data(), orientation.data()));
  }
  std::pair<Vec3, Quat> tool_pose() const {
    std::pair<Vec3, Quat> p;
    check(tofu_world_get_tool_pose(h(), p.first.data(), p.second.data()));
    return p;
  }
  void step(uint32_t ticks = 1) { check(tofu_world_step(h(), ticks)); }
  // Another thread may call this while step() runs: it throws Error with
  // TOFU_E_CANCELLED between two ticks (tofu_world_cancel).
  void cancel() { check(tofu_world_cancel(h())); }
  tofu_step_report report() const {
    tofu_step_report r{};
    r.struct_size = sizeof r;
    check(tofu_world_get_report(h(), &r));
    return r;
  }
  tofu_world_def def() const {
    tofu_world_def d = tofu_world_def_default();
    check(tofu_world_get_def(h(), &d));
    return d;
  }

  size_t node_count() const { return tofu_world_node_count(h()); }
  size_t spring_count() const { return spring_count_; }
  size_t memory_bytes() const { return tofu_world_memory_bytes(h()); }
  // Reads the memory the next tick uses into the caches, changing nothing, for at
  // most max_seconds (tofu_world_prefetch): a servo loop calls it just before
  // its deadline.
  void prefetch(double max_seconds = HUGE_VAL) const { check(tofu_world_prefetch(h(), max_seconds)); }
  // Live views: 3 per node (positions, velocities), 1 per node, 1 per spring.
  Span<double> positions() const { return {tofu_world_positions(h()), 3 * node_count()}; }
  Span<double> velocities() const { return {tofu_world_velocities(h()), 3 * node_count()}; }
  Span<double> masses() const { return {tofu_world_masses(h()), node_count()}; }
  Span<double> damping() const { return {tofu_world_damping(h()), node_count()}; }
  Span<uint8_t> spring_alive() const { return {tofu_world_spring_alive(h()), spring_count_}; }

  // Either vector may be empty (kept as is); otherwise 3 * node_count() values.
  void set_state(const std::vector<double>& positions, const std::vector<double>& velocities = {}) {
    const size_t n = 3 * node_count();
    detail::need(positions.empty() || positions.size() == n,
                 "positions must hold " + std::to_string(n) + " doubles, got " + std::to_string(positions.size()));
    detail::need(velocities.empty() || velocities.size() == n,
                 "velocities must hold " + std::to_string(n) + " doubles, got " + std::to_string(velocities.size()));
    check(tofu_world_set_state(h(), positions.empty() ? nullptr : positions.data(),
                               velocities.empty() ? nullptr : velocities.data()));
  }
  void set_velocities(const std::vector<double>& velocities) { set_state({}, velocities); }

  tofu_world* get() const noexcept { return h_.get(); }
  tofu_world* release() noexcept { return h_.release(); }
  explicit operator bool() const noexcept { return bool(h_); }

 private:
  using Handle = detail::Handle<tofu_world, tofu_world_destroy>;
  tofu_world* h() const { return h_.checked("tofu::World"); }
  Handle h_;
  size_t spring_count_ = 0;
};

// ------------------------------------------------------------------- device

class Device {
 public:
  Device() noexcept = default;
  // Takes ownership of a handle made by the C API.
  explicit Device(tofu_device* adopt) noexcept : h_(adopt) {}
  // A plugin by name (TOFU_PLUGIN_PATH, then the install's folder) or path,
  // with its JSON config.
  static Device open(const std::string& name_or_path, const std::string& config_json = "{}") {
    tofu_device* d = nullptr;
    check(tofu_device_open(name_or_path.c_str(), config_json.c_str(), &d));
    Device dev;
    dev.h_ = Handle(d);
    return dev;
  }
  static std::vector<tofu_device_plugin_desc> list() {
    size_t count = 0;
    check(tofu_device_list(nullptr, 0, &count));
    std::vector<tofu_device_plugin_desc> out(count);
    for (auto& p : out) p.struct_size = sizeof p;
    if (count) check(tofu_device_list(out.data(), out.size(), &count));
    out.resize(std::min(count, out.size()));
    return out;
  }
  void start() { check(tofu_device_start(h())); }
  void stop() { check(tofu_device_stop(h())); }
  tofu_device_state read_state() {
    tofu_device_state s{};
    s.struct_size = sizeof s;
    check(tofu_device_read_state(h(), &s));
    return s;
  }
  void write_force(const Vec3& force) { check(tofu_device_write_force(h(), force.data())); }
  void set_force_rate_limit(double max_step) { check(tofu_device_set_force_rate_limit(h(), max_step)); }
  tofu_device_info info() const {
    tofu_device_info i{};
    i.struct_size = sizeof i;
    check(tofu_device_get_info(h(), &i));
    return i;
  }
  tofu_device_stats stats() const {
    tofu_device_stats s{};
    s.struct_size = sizeof s;
    check(tofu_device_get_stats(h(), &s));
    return s;
  }
  std::string name() const { return tofu_device_name(h()); }
  std::string description() const { return tofu_device_description(h()); }

  tofu_device* get() const noexcept { return h_.get(); }
  tofu_device* release() noexcept { return h_.release(); }
  explicit operator bool() const noexcept { return bool(h_); }

 private:
  using Handle = detail::Handle<tofu_device, tofu_device_close>;
  tofu_device* h() const { return h_.checked("tofu::Device"); }
  Handle h_;
};

// ------------------------------------------------------------------- runner

// A snapshot with its own buffers, sized for a world.
struct Snapshot {
  tofu_snapshot snap = tofu_snapshot_default();
  std::vector<double> positions;     // 3 per node
  std::vector<uint8_t> spring_alive; // 1 per spring
};

class Runner {
 public:
  Runner() noexcept = default;
  // The world and the device must outlive the runner; while it runs they
  // belong to its servo thread (use snapshot()).
  Runner(World& world, Device& device, const tofu_runner_def& def = tofu_runner_def_default()) {
    tofu_runner* r = nullptr;
    check(tofu_runner_create(world.get(), device.get(), &def, &r));
    h_ = Handle(r);
    node_count_ = world.node_count();
    spring_count_ = world.spring_count();
  }
  void start() { check(tofu_runner_start(h())); }
  void stop() { check(tofu_runner_stop(h())); }
  tofu_runner_stats stats() const {
    tofu_runner_stats s{};
    s.struct_size = sizeof s;
    check(tofu_runner_get_stats(h(), &s));
    return s;
  }
  std::string last_error() const {
    char buf[1024] = {0};
    check(tofu_runner_last_error(h(), buf, sizeof buf));
    return buf;
  }
  // The newest published snapshot; with_arrays also copies positions and spring flags.
  Snapshot snapshot(bool with_arrays = true) {
    Snapshot s;
    if (with_arrays) {
      s.positions.resize(3 * node_count_);
      s.spring_alive.resize(spring_count_);
      s.snap.positions = s.positions.data();
      s.snap.node_capacity = node_count_;
      s.snap.spring_alive = s.spring_alive.data();
      s.snap.spring_capacity = spring_count_;
    }
    check(tofu_runner_snapshot(h(), &s.snap));
    s.snap.positions = nullptr;  // the vectors may move with the Snapshot
    s.snap.spring_alive = nullptr;
    return s;
  }

  tofu_runner* get() const noexcept { return h_.get(); }
  explicit operator bool() const noexcept { return bool(h_); }

 private:
  using Handle = detail::Handle<tofu_runner, tofu_runner_destroy>;
  tofu_runner* h() const { return h_.checked("tofu::Runner"); }
  Handle h_;
  size_t node_count_ = 0, spring_count_ = 0;
};

// -------------------------------------------------------------------- scene

// A parsed scene file (tofu_scene.h, docs/scene-format.md).
class Scene {
 public:
  Scene() noexcept = default;
  // Takes ownership of a handle made by the C API.
  explicit Scene(tofu_scene* adopt) noexcept : h_(adopt) {}
  static Scene load(const std::string& path) {
    tofu_scene* s = nullptr;
    check(tofu_scene_load(path.c_str(), &s));
    return Scene(s);
  }
  // base_dir resolves a relative object.file ("": the current directory).
  static Scene parse(const std::string& json, const std::string& base_dir = "") {
    tofu_scene* s = nullptr;
    check(tofu_scene_parse(json.c_str(), base_dir.empty() ? nullptr : base_dir.c_str(), &s));
    return Scene(s);
  }
  tofu_scene_info info() const {
    tofu_scene_info i{};
    i.struct_size = sizeof i;
    check(tofu_scene_get_info(h(), &i));
    return i;
  }
  // The scene's mesh, and its world on a mesh (the mesh must outlive the world).
  Mesh build_mesh() const {
    tofu_mesh* m = nullptr;
    check(tofu_scene_build_mesh(h(), &m));
    return Mesh(m);
  }
  World create_world(const Mesh& mesh) const {
    tofu_world* w = nullptr;
    check(tofu_scene_create_world(h(), mesh.get(), &w));
    return World(w);
  }
  // tofu_scene_run; a failing run throws Error (the summary as far as it got is lost: use the C call to keep it).
  tofu_scene_summary run(const tofu_scene_run_def& def = tofu_scene_run_def_default()) const {
    tofu_scene_summary sum{};
    sum.struct_size = sizeof sum;
    check(tofu_scene_run(h(), &def, &sum));
    return sum;
  }

  tofu_scene* get() const noexcept { return h_.get(); }
  tofu_scene* release() noexcept { return h_.release(); }
  explicit operator bool() const noexcept { return bool(h_); }

 private:
  tofu_scene* h() const { return h_.checked("tofu::Scene"); }
  detail::Handle<tofu_scene, tofu_scene_destroy> h_;
};

// ------------------------------------------------- recordings and pictures

// Plain owners of the io and render handles (tofu_io.h, tofu_render.h), made
// by their C calls: tofu::Recording rec(raw); rec.get(). A recording is
// closed by its destructor without a status: call tofu_recording_close(
// rec.release()) to see a failed write.
namespace detail {
inline void close_recording(tofu_recording* r) { tofu_recording_close(r); }
}  // namespace detail
using Recording = detail::Handle<tofu_recording, detail::close_recording>;
using RecordingReader = detail::Handle<tofu_recording_reader, tofu_recording_reader_close>;
using Renderer = detail::Handle<tofu_renderer, tofu_renderer_destroy>;

}  // namespace tofu

#endif  // TOFU_TOFU_HPP
