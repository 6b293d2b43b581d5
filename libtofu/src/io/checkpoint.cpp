// Checkpoints (tofu_io.h): the whole mutable state of a world in one HDF5
// file, read back bit for bit, so a resumed run equals the uninterrupted
// one. Reads and writes the members of struct tofu_world (sim/world.h).
//
// Layout (format_version 3; 2 and 1 are still read: 2 named the def's
// attributes def.material.spring_k, def.gravity[0] ...; 1 had no /guard and
// /implicit_dv, its guard ledger then starts afresh and the warm start at 0):
//   /   attributes: tofu_format = "tofu-checkpoint", format_version,
//       library_version, node/spring/tet counts, mesh_fingerprint, the
//       world def under the names recordings use (io/def_attributes.h:
//       material.spring_k, gravity (3 values), ..., checked on load),
//       force_history_count/head
//   /positions (n,3) /velocities (n,3) /spring_alive (s) /hold (n)
//   /force_history (window,3)
//   /contacts/{node, body, hold, anchor (c,3), normal (c,3), slide_force (c,3)}
//   /tool attributes: present, placed, pose and target (position, w x y z),
//         bounds_min/max of the shape (to check the same tool is set)
//   /report attributes: every field of tofu_step_report
//   /guard attributes: energy_budget, energy_floor, elastic_energy,
//         energy_from_bodies (the tick guard's ledger, docs/architecture.md
//         "The tick guard": a resumed run refuses the ticks the straight
//         run refuses)
//   /implicit_dv (3n): the implicit Euler integrator's warm start (its last
//         dv), with that integrator only: its conjugate gradient then takes
//         the same iterations as the straight run's, bit for bit
// Not saved: what the world recomputes (masses, damping, integrator
// constants, cut thresholds, scratch, the visible surface).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "io/def_attributes.h"
#include "io/h5.h"
#include "io/h5_image.h"
#include "io/h5_isolate.h"
#include "sim/world.h"
#include "tofu/tofu_io.h"

using tofu::h5::Handle;
using tofu::h5::raise;

namespace tofu {
double* implicit_warm_start(ImplicitSolver& s, size_t* size);  // integrate_implicit.cpp
}

namespace {

constexpr uint32_t kFormatVersion = 3;
constexpr const char* kFormat = "tofu-checkpoint";

uint64_t mesh_fingerprint(const tofu_mesh& m) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the bytes
  const auto mix = [&h](const void* data, size_t bytes) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(m.rest_positions.data(), m.rest_positions.size() * sizeof(double));
  mix(m.springs.data(), m.springs.size() * sizeof(uint32_t));
  mix(m.tets.data(), m.tets.size() * sizeof(uint32_t));
  return h;
}

void write_pose(hid_t g, const char* prefix, const tofu::Pose& p) {
  const double pos[3] = {p.position.x(), p.position.y(), p.position.z()};
  const double q[4] = {p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()};
  tofu::h5::write_attr<double>(g, (std::string(prefix) + "_position").c_str(), pos, 3);
  tofu::h5::write_attr<double>(g, (std::string(prefix) + "_orientation").c_str(), q, 4);
}
tofu::Pose read_pose(hid_t g, const char* prefix, const std::string& file) {
  double pos[3], q[4];
  tofu::h5::read_attr<double>(g, (std::string(prefix) + "_position").c_str(), pos, 3, file);
  tofu::h5::read_attr<double>(g, (std::string(prefix) + "_orientation").c_str(), q, 4, file);
  // Only a pose a tick could have made: finite, with a unit quaternion
  // (stored normalised, so it is not renormalised: that keeps the bits).
  for (double v : pos)
    if (!std::isfinite(v)) raise(TOFU_E_PARSE, file + ": tool " + prefix + " position is non-finite");
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!std::isfinite(norm2) || std::abs(norm2 - 1.0) > 1e-9)
    raise(TOFU_E_PARSE, file + ": tool " + prefix + " orientation is not a unit quaternion");
  tofu::Pose p;
  p.position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  p.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  return p;
}

void write_checkpoint(const tofu_world& w, const char* path) {
  const tofu_mesh& m = *w.mesh;
  Handle f = tofu::h5::file(H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.ok()) raise(TOFU_E_IO, std::string("cannot create the checkpoint ") + path);
  const hid_t root = f.get();
  using tofu::h5::write_attr;
  using tofu::h5::write_dataset;
  tofu::h5::write_attr_string(root, "tofu_format", kFormat);
  write_attr<uint32_t>(root, "format_version", kFormatVersion);
  write_attr<uint32_t>(root, "library_version", tofu_version());
  write_attr<uint64_t>(root, "node_count", m.node_count());
  write_attr<uint64_t>(root, "spring_count", m.spring_count());
  write_attr<uint64_t>(root, "tet_count", m.tet_count());
  write_attr<uint64_t>(root, "mesh_fingerprint", mesh_fingerprint(m));
  tofu::h5::write_def_attributes(root, w.def, {});
  write_attr<uint32_t>(root, "force_history_count", w.force_history_count);
  write_attr<uint32_t>(root, "force_history_head", w.force_history_head);

  const hsize_t n = m.node_count(), s = m.spring_count();
  write_dataset<double>(root, "positions", w.positions.data(), {n, 3});
  write_dataset<double>(root, "velocities", w.velocities.data(), {n, 3});
  write_dataset<uint8_t>(root, "spring_alive", w.spring_alive.data(), {s});
  write_dataset<uint8_t>(root, "hold", w.hold.data(), {n});
  write_dataset<double>(root, "force_history", w.force_history.data(), {w.force_history.size() / 3, 3});

  {
    Handle g = tofu::h5::group(H5Gcreate2(root, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const size_t c = w.contacts.size();
    std::vector<uint32_t> node(c);
    std::vector<uint8_t> body(c), hold(c);
    std::vector<double> anchor(3 * c), normal(3 * c), slide(3 * c);
    for (size_t i = 0; i < c; ++i) {
      const tofu::Contact& k = w.contacts[i];
      node[i] = k.node;
      body[i] = uint8_t(k.body);
      hold[i] = uint8_t(k.hold);
      for (int j = 0; j < 3; ++j) {
        anchor[3 * i + j] = k.anchor[j];
        normal[3 * i + j] = k.normal[j];
        slide[3 * i + j] = k.slide_force[j];
      }
    }
    write_dataset<uint32_t>(g.get(), "node", node.data(), {c});
    write_dataset<uint8_t>(g.get(), "body", body.data(), {c});
    write_dataset<uint8_t>(g.get(), "hold", hold.data(), {c});
    write_dataset<double>(g.get(), "anchor", anchor.data(), {c, 3});
    write_dataset<double>(g.get(), "normal", normal.data(), {c, 3});
    write_dataset<double>(g.get(), "slide_force", slide.data(), {c, 3});
  }
  {
    Handle g = tofu::h5::group(H5Gcreate2(root, "tool", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const tofu::Tool& t = w.tool;
    write_attr<uint32_t>(g.get(), "present", t.shape ? 1 : 0);
    write_attr<uint32_t>(g.get(), "placed", t.placed ? 1 : 0);
    write_pose(g.get(), "pose", t.pose);
    write_pose(g.get(), "target", t.target);
    double bmin[3] = {0, 0, 0}, bmax[3] = {0, 0, 0};
    if (t.shape)
      for (int j = 0; j < 3; ++j) bmin[j] = t.shape->bounds_min[j], bmax[j] = t.shape->bounds_max[j];
    write_attr<double>(g.get(), "bounds_min", bmin, 3);
    write_attr<double>(g.get(), "bounds_max", bmax, 3);
  }
  {
    Handle g = tofu::h5::group(H5Gcreate2(root, "report", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const tofu_step_report& r = w.report;
    write_attr<double>(g.get(), "time", r.time);
    write_attr<uint64_t>(g.get(), "tick", r.tick);
    write_attr<double>(g.get(), "tool_force", r.tool_force, 3);
    write_attr<double>(g.get(), "tool_force_filtered", r.tool_force_filtered, 3);
    write_attr<uint64_t>(g.get(), "contact_count", r.contact_count);
    write_attr<uint64_t>(g.get(), "ground_contact_count", r.ground_contact_count);
    write_attr<uint64_t>(g.get(), "springs_cut_last_tick", r.springs_cut_last_tick);
    write_attr<uint64_t>(g.get(), "springs_alive", r.springs_alive);
    write_attr<double>(g.get(), "kinetic_energy", r.kinetic_energy);
    write_attr<double>(g.get(), "potential_energy", r.potential_energy);
  }
  {
    Handle g = tofu::h5::group(H5Gcreate2(root, "guard", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    write_attr<double>(g.get(), "energy_budget", w.energy_budget);
    write_attr<double>(g.get(), "energy_floor", w.energy_floor);
    write_attr<double>(g.get(), "elastic_energy", w.elastic_energy);
    write_attr<double>(g.get(), "energy_from_bodies", w.energy_from_bodies);
  }
  if (w.implicit) {
    size_t size = 0;
    const double* dv = tofu::implicit_warm_start(*w.implicit, &size);
    write_dataset<double>(root, "implicit_dv", dv, {hsize_t(size)});
  }
  if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) raise(TOFU_E_IO, std::string(path) + ": flush failed");
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || a == b; }

// The def the file was saved with must be this world's, field by field.
// Formats 1 and 2 stored each value as a double under its legacy name, and
// a paper model's format 1 none of the solid model's fields (read as 0,
// that model's values for them).
void check_def(hid_t root, uint32_t version, const tofu_world_def& def, const std::string& p) {
  for (const tofu::h5::DefAttribute& a : tofu::h5::def_attributes(def)) {
    double saved[3] = {0, 0, 0};
    if (version >= 3 && a.integer) {
      saved[0] = double(tofu::h5::read_attr<int64_t>(root, a.name, p));
    } else if (version >= 3) {
      tofu::h5::read_attr<double>(root, a.name, saved, a.count, p);
    } else {
      for (unsigned k = 0; k < a.count; ++k) {
        const std::string name = tofu::h5::legacy_checkpoint_name(a, k);
        if (!(a.solid && H5Aexists(root, name.c_str()) <= 0))
          saved[k] = tofu::h5::read_attr<double>(root, name.c_str(), p);
      }
    }
    for (unsigned k = 0; k < a.count; ++k) {
      if (same(saved[k], a.value[k])) continue;
      const std::string field = a.count > 1 ? std::string(a.name) + "[" + std::to_string(k) + "]" : a.name;
      char b[256];
      std::snprintf(b, sizeof b, ": saved with %s = %.17g, this world has %.17g", field.c_str(), saved[k], a.value[k]);
      raise(TOFU_E_STATE, p + b);
    }
  }
}

// Reads and checks the whole image, then changes the world: run twice, in
// the isolated child (on its copy of the world) and then for real.
void read_checkpoint_image(tofu_world& w, const tofu::h5::Image& image) {
  const std::string& p = image.path;
  Handle f = tofu::h5::open_image(image);
  const hid_t root = f.get();
  using tofu::h5::read_attr;
  using tofu::h5::read_dataset;
  if (tofu::h5::read_attr_string(root, "tofu_format", p) != kFormat)
    raise(TOFU_E_PARSE, p + ": not a libtofu checkpoint (tofu_format is not \"" + kFormat + "\")");
  const uint32_t version = read_attr<uint32_t>(root, "format_version", p);
  if (version < 1 || version > kFormatVersion)
    raise(TOFU_E_PARSE, p + ": checkpoint format version " + std::to_string(version) + ", this library reads 1 to " +
                            std::to_string(kFormatVersion));
  const tofu_mesh& m = *w.mesh;
  const uint64_t n = m.node_count(), s = m.spring_count();
  if (read_attr<uint64_t>(root, "node_count", p) != n || read_attr<uint64_t>(root, "spring_count", p) != s ||
      read_attr<uint64_t>(root, "tet_count", p) != m.tet_count() ||
      read_attr<uint64_t>(root, "mesh_fingerprint", p) != mesh_fingerprint(m))
    raise(TOFU_E_STATE, p + ": saved from another mesh (counts or rest positions differ from this world's)");
  check_def(root, version, w.def, p);
  const uint32_t window = w.def.force_filter_window;
  const uint32_t fh_count = read_attr<uint32_t>(root, "force_history_count", p);
  const uint32_t fh_head = read_attr<uint32_t>(root, "force_history_head", p);
  if (fh_count > window || fh_head >= window) raise(TOFU_E_PARSE, p + ": force history counters out of range");

  auto positions = read_dataset<double>(root, "positions", {n, 3}, p);
  auto velocities = read_dataset<double>(root, "velocities", {n, 3}, p);
  auto alive = read_dataset<uint8_t>(root, "spring_alive", {s}, p);
  auto hold = read_dataset<uint8_t>(root, "hold", {n}, p);
  auto history = read_dataset<double>(root, "force_history", {window, 3}, p);
  for (size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]) || !std::isfinite(velocities[i])) raise(TOFU_E_PARSE, p + ": non-finite state");
  for (uint8_t a : alive)
    if (a > 1) raise(TOFU_E_PARSE, p + ": spring_alive holds values other than 0 and 1");
  for (uint8_t h : hold)
    if (h > tofu::kSliding) raise(TOFU_E_PARSE, p + ": hold holds an unknown value");

  std::vector<tofu::Contact> contacts;
  {
    if (H5Lexists(root, "contacts", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /contacts is missing");
    Handle g = tofu::h5::group(H5Gopen2(root, "contacts", H5P_DEFAULT));
    std::vector<hsize_t> dims;
    tofu::h5::open_checked(g.get(), "node", H5T_INTEGER, dims, {0}, p);
    const hsize_t c = dims[0];
    if (c > n) raise(TOFU_E_PARSE, p + ": more contacts than nodes");
    auto node = read_dataset<uint32_t>(g.get(), "node", {c}, p);
    auto body = read_dataset<uint8_t>(g.get(), "body", {c}, p);
    auto chold = read_dataset<uint8_t>(g.get(), "hold", {c}, p);
    auto anchor = read_dataset<double>(g.get(), "anchor", {c, 3}, p);
    auto normal = read_dataset<double>(g.get(), "normal", {c, 3}, p);
    auto slide = read_dataset<double>(g.get(), "slide_force", {c, 3}, p);
    contacts.resize(c);
    for (size_t i = 0; i < c; ++i) {
      if (node[i] >= n || body[i] > tofu::kGround || chold[i] > tofu::kSliding)
        raise(TOFU_E_PARSE, p + ": contact " + std::to_string(i) + " is out of range");
      tofu::Contact& k = contacts[i];
      k.node = node[i];
      k.body = tofu::ContactBody(body[i]);
      k.hold = tofu::NodeHold(chold[i]);
      k.anchor = Eigen::Vector3d(anchor[3 * i], anchor[3 * i + 1], anchor[3 * i + 2]);
      k.normal = Eigen::Vector3d(normal[3 * i], normal[3 * i + 1], normal[3 * i + 2]);
      k.slide_force = Eigen::Vector3d(slide[3 * i], slide[3 * i + 1], slide[3 * i + 2]);
      if (!k.anchor.allFinite() || !k.normal.allFinite() || !k.slide_force.allFinite())
        raise(TOFU_E_PARSE, p + ": contact " + std::to_string(i) + " has a non-finite anchor, normal or force");
      if (hold[k.node] != k.hold)
        raise(TOFU_E_PARSE, p + ": contact " + std::to_string(i) + " disagrees with /hold on node " + std::to_string(k.node));
    }
    std::vector<uint8_t> seen(n, 0);
    for (const tofu::Contact& k : contacts) {
      if (seen[k.node]++) raise(TOFU_E_PARSE, p + ": two contacts on node " + std::to_string(k.node));
    }
  }
  bool placed = false;
  tofu::Pose pose, target;
  {
    if (H5Lexists(root, "tool", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /tool is missing");
    Handle g = tofu::h5::group(H5Gopen2(root, "tool", H5P_DEFAULT));
    const bool present = read_attr<uint32_t>(g.get(), "present", p) != 0;
    if (present != bool(w.tool.shape))
      raise(TOFU_E_STATE, p + (present ? ": saved with a tool, this world has none (call tofu_world_set_tool first)"
                                       : ": saved without a tool, this world has one"));
    placed = read_attr<uint32_t>(g.get(), "placed", p) != 0;
    pose = read_pose(g.get(), "pose", p);
    target = read_pose(g.get(), "target", p);
    double bmin[3], bmax[3];
    read_attr<double>(g.get(), "bounds_min", bmin, 3, p);
    read_attr<double>(g.get(), "bounds_max", bmax, 3, p);
    if (present)
      for (int j = 0; j < 3; ++j)
        if (!same(bmin[j], w.tool.shape->bounds_min[j]) || !same(bmax[j], w.tool.shape->bounds_max[j]))
          raise(TOFU_E_STATE, p + ": saved with another tool shape (its bounds differ from this world's tool)");
  }
  tofu_step_report r = w.report;
  {
    if (H5Lexists(root, "report", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /report is missing");
    Handle g = tofu::h5::group(H5Gopen2(root, "report", H5P_DEFAULT));
    r.time = read_attr<double>(g.get(), "time", p);
    r.tick = read_attr<uint64_t>(g.get(), "tick", p);
    read_attr<double>(g.get(), "tool_force", r.tool_force, 3, p);
    read_attr<double>(g.get(), "tool_force_filtered", r.tool_force_filtered, 3, p);
    r.contact_count = size_t(read_attr<uint64_t>(g.get(), "contact_count", p));
    r.ground_contact_count = size_t(read_attr<uint64_t>(g.get(), "ground_contact_count", p));
    r.springs_cut_last_tick = size_t(read_attr<uint64_t>(g.get(), "springs_cut_last_tick", p));
    r.springs_alive = size_t(read_attr<uint64_t>(g.get(), "springs_alive", p));
    r.kinetic_energy = read_attr<double>(g.get(), "kinetic_energy", p);
    r.potential_energy = read_attr<double>(g.get(), "potential_energy", p);
    const double values[] = {r.time, r.tool_force[0], r.tool_force[1], r.tool_force[2], r.tool_force_filtered[0],
                             r.tool_force_filtered[1], r.tool_force_filtered[2], r.kinetic_energy, r.potential_energy};
    for (double v : values)
      if (!std::isfinite(v)) raise(TOFU_E_PARSE, p + ": /report holds a non-finite value");
  }
  for (double v : history)
    if (!std::isfinite(v)) raise(TOFU_E_PARSE, p + ": /force_history holds a non-finite value");
  // The guard's ledger and the implicit warm start (version 2).
  double guard[4] = {0, 0, 0, 0};  // energy_budget, energy_floor, elastic_energy, energy_from_bodies
  std::vector<double> warm_start;
  size_t warm_size = 0;
  double* warm = w.implicit ? tofu::implicit_warm_start(*w.implicit, &warm_size) : nullptr;
  if (version >= 2) {
    if (H5Lexists(root, "guard", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /guard is missing");
    Handle g = tofu::h5::group(H5Gopen2(root, "guard", H5P_DEFAULT));
    const char* names[4] = {"energy_budget", "energy_floor", "elastic_energy", "energy_from_bodies"};
    for (int i = 0; i < 4; ++i) {
      guard[i] = read_attr<double>(g.get(), names[i], p);
      if (!std::isfinite(guard[i])) raise(TOFU_E_PARSE, p + ": /guard " + names[i] + " is non-finite");
    }
    if (guard[0] < 0 || guard[1] < 0)
      raise(TOFU_E_PARSE, p + ": /guard energy_budget or energy_floor is negative");
    if (warm != nullptr) {
      if (H5Lexists(root, "implicit_dv", H5P_DEFAULT) <= 0)
        raise(TOFU_E_PARSE, p + ": dataset /implicit_dv is missing (saved by the implicit Euler integrator)");
      warm_start = read_dataset<double>(root, "implicit_dv", {hsize_t(warm_size)}, p);
      for (double v : warm_start)
        if (!std::isfinite(v)) raise(TOFU_E_PARSE, p + ": /implicit_dv holds a non-finite value");
    }
  }
  // Everything read and checked: now change the world (nothing can fail
  // from here, and no array is reallocated: the sizes are the world's).
  std::memcpy(w.positions.data(), positions.data(), positions.size() * sizeof(double));
  std::memcpy(w.velocities.data(), velocities.data(), velocities.size() * sizeof(double));
  std::memcpy(w.spring_alive.data(), alive.data(), alive.size());
  std::memcpy(w.hold.data(), hold.data(), hold.size());
  w.spring_forces_ready = false;  // the next tick computes eq 5 afresh
  std::memcpy(w.force_history.data(), history.data(), history.size() * sizeof(double));
  w.force_history_count = fh_count;
  w.force_history_head = fh_head;
  w.contacts.assign(contacts.begin(), contacts.end());  // capacity n was reserved at creation
  w.tool.placed = placed;
  w.tool.pose = pose;
  w.tool.target = target;
  if (version >= 2) {
    // The guard's ledger as saved, so the resumed run refuses what the
    // straight one does; and the warm start, so it iterates the same.
    w.energy_budget = guard[0];
    w.energy_floor = guard[1];
    w.elastic_energy = guard[2];
    w.energy_from_bodies = guard[3];
    if (warm != nullptr) std::memcpy(warm, warm_start.data(), warm_size * sizeof(double));
  } else {
    // Version 1: the ledger starts afresh, as after tofu_world_set_state;
    // the warm start from zero.
    if (w.def.features & TOFU_FEATURE_ENERGY) {
      tofu::update_energy(w);
      w.energy_budget = w.report.kinetic_energy + w.elastic_energy;
    }
    if (warm != nullptr) std::fill(warm, warm + warm_size, 0.0);
  }
  w.report = r;
}

void read_checkpoint(tofu_world& w, const char* path) {
  const tofu::h5::Image image = tofu::h5::load_image(path);
  tofu::h5::check_in_child(image.path, image.bytes.size(), [&] { read_checkpoint_image(w, image); });
  read_checkpoint_image(w, image);
}

}  // namespace

extern "C" tofu_status tofu_world_save(const tofu_world* w, const char* path) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!path || !*path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL or empty");
  TOFU_H5_BEGIN
  write_checkpoint(*w, path);
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" tofu_status tofu_world_load(tofu_world* w, const char* path) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!path || !*path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL or empty");
  TOFU_H5_BEGIN
  read_checkpoint(*w, path);
  return TOFU_OK;
  TOFU_H5_END
}
