// Checkpoints (tofu_io.h): the whole mutable state of a world in one HDF5
// file, read back bit for bit, so a resumed run equals the uninterrupted
// one. What is saved is the list of the world's state, sim/world_state.h,
// entry by entry under its path; this file says how each type is stored.
//
// Layout (format_version 4; 3, 2 and 1 are still read):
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
//   /report attributes: every field of tofu_step_report but the stage times
//   /guard attributes: energy_budget, energy_floor, elastic_energy,
//         energy_from_bodies, kinetic_energy, potential_energy (the tick
//         guard's ledger, sim/guard.h: a resumed run refuses the ticks the
//         straight run refuses)
//   /implicit_dv (3n): the implicit Euler integrator's warm start (its last
//         dv), with that integrator only: its conjugate gradient then takes
//         the same iterations as the straight run's, bit for bit
// Older formats: 3 had no def attribute `guard` (its guard was always on)
// and no guard energies (the report's stand in with TOFU_FEATURE_ENERGY,
// else the ledger starts afresh, as after tofu_world_set_state); 2 named the
// def's attributes def.material.spring_k, def.gravity[0] ...; 1 had no
// /guard and /implicit_dv (the ledger starts afresh, the warm start at 0).
// Not saved: what the world derives or makes at creation (world_state.h).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "io/def_attributes.h"
#include "io/h5.h"
#include "io/h5_image.h"
#include "io/h5_isolate.h"
#include "sim/world_state.h"
#include "tofu/tofu_io.h"

using tofu::h5::Handle;
using tofu::h5::raise;

namespace {

constexpr uint32_t kFormatVersion = 4;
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

// What a read needs besides the entry.
struct Reading {
  hid_t root;
  const std::string& file;
  uint32_t version;
  uint64_t nodes;
};

// An entry's path: "tool/pose" is `pose` in the group /tool, "positions"
// `positions` in the root.
struct Place {
  Handle group;  // not ok(): the root
  hid_t where;
  std::string name;
};

Place place_to_write(hid_t root, const char* path) {
  const std::string p = path;
  const size_t slash = p.find('/');
  if (slash == std::string::npos) return {Handle(), root, p};
  const std::string g = p.substr(0, slash);
  Handle h = tofu::h5::group(H5Lexists(root, g.c_str(), H5P_DEFAULT) > 0
                                 ? H5Gopen2(root, g.c_str(), H5P_DEFAULT)
                                 : H5Gcreate2(root, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!h.ok()) raise(TOFU_E_IO, "cannot create the group /" + g);
  const hid_t where = h.get();
  return {std::move(h), where, p.substr(slash + 1)};
}

Handle open_group(const Reading& r, const std::string& g) {
  if (H5Lexists(r.root, g.c_str(), H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, r.file + ": group /" + g + " is missing");
  return tofu::h5::group(H5Gopen2(r.root, g.c_str(), H5P_DEFAULT));
}

Place place_to_read(const Reading& r, const char* path) {
  const std::string p = path;
  const size_t slash = p.find('/');
  if (slash == std::string::npos) return {Handle(), r.root, p};
  Handle h = open_group(r, p.substr(0, slash));
  const hid_t where = h.get();
  return {std::move(h), where, p.substr(slash + 1)};
}

// --- how each type of state is written and read

// An array: a dataset of rows of `width` (a plain list for width 1); none
// for an empty one (the state of an integrator the world does not use).
template <class T, class A>
void write_entry(hid_t root, const char* path, const std::vector<T, A>& v, unsigned width) {
  if (v.empty()) return;
  std::vector<hsize_t> dims = {hsize_t(v.size())};
  if (width > 1) dims = {hsize_t(v.size() / width), width};
  tofu::h5::write_dataset<T>(root, path, v.data(), dims);
}
template <class T, class A>
void read_entry(const Reading& r, const char* path, std::vector<T, A>& v, unsigned width) {
  if (v.empty()) return;
  std::vector<hsize_t> dims = {hsize_t(v.size())};
  if (width > 1) dims = {hsize_t(v.size() / width), width};
  const std::vector<T> read = tofu::h5::read_dataset<T>(r.root, path, dims, r.file);
  std::copy(read.begin(), read.end(), v.begin());
}

// A count or a flag: an attribute.
void write_entry(hid_t root, const char* path, uint32_t v, unsigned) {
  Place at = place_to_write(root, path);
  tofu::h5::write_attr<uint32_t>(at.where, at.name.c_str(), v);
}
void read_entry(const Reading& r, const char* path, uint32_t& v, unsigned) {
  Place at = place_to_read(r, path);
  v = tofu::h5::read_attr<uint32_t>(at.where, at.name.c_str(), r.file);
}
void write_entry(hid_t root, const char* path, bool v, unsigned) { write_entry(root, path, uint32_t(v ? 1 : 0), 1); }
void read_entry(const Reading& r, const char* path, bool& v, unsigned) {
  uint32_t u = 0;
  read_entry(r, path, u, 1);
  v = u != 0;
}

// A pose: two attributes, name_position and name_orientation.
void write_entry(hid_t root, const char* path, const tofu::Pose& p, unsigned) {
  Place at = place_to_write(root, path);
  write_pose(at.where, at.name.c_str(), p);
}
void read_entry(const Reading& r, const char* path, tofu::Pose& p, unsigned) {
  Place at = place_to_read(r, path);
  p = read_pose(at.where, at.name.c_str(), r.file);
}

// The contacts: a group of one dataset per field.
void write_entry(hid_t root, const char* path, const std::vector<tofu::Contact>& contacts, unsigned) {
  using tofu::h5::write_dataset;
  Handle g = tofu::h5::group(H5Gcreate2(root, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  const size_t c = contacts.size();
  std::vector<uint32_t> node(c);
  std::vector<uint8_t> body(c), hold(c);
  std::vector<double> anchor(3 * c), normal(3 * c), slide(3 * c);
  for (size_t i = 0; i < c; ++i) {
    const tofu::Contact& k = contacts[i];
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
void read_entry(const Reading& r, const char* path, std::vector<tofu::Contact>& contacts, unsigned) {
  using tofu::h5::read_dataset;
  const std::string& p = r.file;
  Handle g = open_group(r, path);
  std::vector<hsize_t> dims;
  tofu::h5::open_checked(g.get(), "node", H5T_INTEGER, dims, {0}, p);
  const hsize_t c = dims[0];
  if (c > r.nodes) raise(TOFU_E_PARSE, p + ": more contacts than nodes");
  auto node = read_dataset<uint32_t>(g.get(), "node", {c}, p);
  auto body = read_dataset<uint8_t>(g.get(), "body", {c}, p);
  auto chold = read_dataset<uint8_t>(g.get(), "hold", {c}, p);
  auto anchor = read_dataset<double>(g.get(), "anchor", {c, 3}, p);
  auto normal = read_dataset<double>(g.get(), "normal", {c, 3}, p);
  auto slide = read_dataset<double>(g.get(), "slide_force", {c, 3}, p);
  contacts.resize(c);  // the copy's, never the world's: it keeps its capacity n
  for (size_t i = 0; i < c; ++i) {
    if (node[i] >= r.nodes || body[i] > tofu::kGround || chold[i] > tofu::kSliding)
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
  }
}

// The report: a group of one attribute per field (the stage times are for
// profiling, not state).
void write_entry(hid_t root, const char* path, const tofu_step_report& r, unsigned) {
  using tofu::h5::write_attr;
  Handle g = tofu::h5::group(H5Gcreate2(root, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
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
void read_entry(const Reading& rd, const char* path, tofu_step_report& r, unsigned) {
  using tofu::h5::read_attr;
  const std::string& p = rd.file;
  Handle g = open_group(rd, path);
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

// The guard's ledger: a group of attributes (the energies since format 4).
void write_entry(hid_t root, const char* path, const tofu::GuardLedger& g, unsigned) {
  using tofu::h5::write_attr;
  Handle h = tofu::h5::group(H5Gcreate2(root, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  write_attr<double>(h.get(), "energy_budget", g.budget);
  write_attr<double>(h.get(), "energy_floor", g.floor);
  write_attr<double>(h.get(), "elastic_energy", g.energy.elastic);
  write_attr<double>(h.get(), "energy_from_bodies", g.from_bodies);
  write_attr<double>(h.get(), "kinetic_energy", g.energy.kinetic);
  write_attr<double>(h.get(), "potential_energy", g.energy.potential);
}
void read_entry(const Reading& r, const char* path, tofu::GuardLedger& g, unsigned) {
  Handle h = open_group(r, path);
  double* fields[] = {&g.budget, &g.floor, &g.energy.elastic, &g.from_bodies, &g.energy.kinetic, &g.energy.potential};
  const char* names[] = {"energy_budget", "energy_floor", "elastic_energy", "energy_from_bodies", "kinetic_energy",
                         "potential_energy"};
  for (int i = 0; i < (r.version >= 4 ? 6 : 4); ++i) {
    *fields[i] = tofu::h5::read_attr<double>(h.get(), names[i], r.file);
    if (!std::isfinite(*fields[i])) raise(TOFU_E_PARSE, r.file + ": /guard " + names[i] + " is non-finite");
  }
  if (g.budget < 0 || g.floor < 0) raise(TOFU_E_PARSE, r.file + ": /guard energy_budget or energy_floor is negative");
}

// The values a tick could have made, and the entries in agreement.
void check_state(const tofu::WorldState& s, uint32_t window, const std::string& p) {
  if (s.force_history_count > window || s.force_history_head >= window)
    raise(TOFU_E_PARSE, p + ": force history counters out of range");
  for (size_t i = 0; i < s.positions.size(); ++i)
    if (!std::isfinite(s.positions[i]) || !std::isfinite(s.velocities[i])) raise(TOFU_E_PARSE, p + ": non-finite state");
  for (uint8_t a : s.spring_alive)
    if (a > 1) raise(TOFU_E_PARSE, p + ": spring_alive holds values other than 0 and 1");
  for (uint8_t h : s.hold)
    if (h > tofu::kSliding) raise(TOFU_E_PARSE, p + ": hold holds an unknown value");
  for (double v : s.force_history)
    if (!std::isfinite(v)) raise(TOFU_E_PARSE, p + ": /force_history holds a non-finite value");
  for (double v : s.implicit_warm_start)
    if (!std::isfinite(v)) raise(TOFU_E_PARSE, p + ": /implicit_dv holds a non-finite value");
  std::vector<uint8_t> seen(s.hold.size(), 0);
  for (size_t i = 0; i < s.contacts.size(); ++i) {
    const tofu::Contact& k = s.contacts[i];
    if (s.hold[k.node] != k.hold)
      raise(TOFU_E_PARSE, p + ": contact " + std::to_string(i) + " disagrees with /hold on node " + std::to_string(k.node));
    if (seen[k.node]++) raise(TOFU_E_PARSE, p + ": two contacts on node " + std::to_string(k.node));
  }
}

void write_checkpoint(const tofu_world& w, const char* path) {
  const tofu_mesh& m = *w.mesh;
  Handle f = tofu::h5::file(H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.ok()) raise(TOFU_E_IO, std::string("cannot create the checkpoint ") + path);
  const hid_t root = f.get();
  using tofu::h5::write_attr;
  tofu::h5::write_attr_string(root, "tofu_format", kFormat);
  write_attr<uint32_t>(root, "format_version", kFormatVersion);
  write_attr<uint32_t>(root, "library_version", tofu_version());
  write_attr<uint64_t>(root, "node_count", m.node_count());
  write_attr<uint64_t>(root, "spring_count", m.spring_count());
  write_attr<uint64_t>(root, "tet_count", m.tet_count());
  write_attr<uint64_t>(root, "mesh_fingerprint", mesh_fingerprint(m));
  tofu::h5::write_def_attributes(root, w.def, {});
  {  // which tool: checked on load, not state
    Place at = place_to_write(root, "tool/present");
    const tofu::Tool& t = w.tool;
    write_attr<uint32_t>(at.where, "present", t.shape ? 1 : 0);
    double bmin[3] = {0, 0, 0}, bmax[3] = {0, 0, 0};
    if (t.shape)
      for (int j = 0; j < 3; ++j) bmin[j] = t.shape->bounds_min[j], bmax[j] = t.shape->bounds_max[j];
    write_attr<double>(at.where, "bounds_min", bmin, 3);
    write_attr<double>(at.where, "bounds_max", bmax, 3);
  }
#define TOFU_WRITE(id, path, member, width, since, tick, set) write_entry(root, path, w.member, width);
  TOFU_WORLD_STATE(TOFU_WRITE)
#undef TOFU_WRITE
  if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) raise(TOFU_E_IO, std::string(path) + ": flush failed");
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || a == b; }

// The def the file was saved with must be this world's, field by field.
// Formats 1 and 2 stored each value as a double under its legacy name, and
// a paper model's format 1 none of the solid model's fields (read as 0,
// that model's values for them); a field newer than the file has the value
// every world of its time had.
void check_def(hid_t root, uint32_t version, const tofu_world_def& def, const std::string& p) {
  for (const tofu::h5::DefAttribute& a : tofu::h5::def_attributes(def)) {
    double saved[3] = {a.before, 0, 0};
    if (version < a.since) {
    } else if (version >= 3 && a.integer) {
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

// The file's tool must be this world's: present or not, and its shape's bounds.
void check_tool(const Reading& r, const tofu::Tool& tool) {
  const std::string& p = r.file;
  Handle g = open_group(r, "tool");
  const bool present = tofu::h5::read_attr<uint32_t>(g.get(), "present", p) != 0;
  if (present != bool(tool.shape))
    raise(TOFU_E_STATE, p + (present ? ": saved with a tool, this world has none (call tofu_world_set_tool first)"
                                     : ": saved without a tool, this world has one"));
  double bmin[3], bmax[3];
  tofu::h5::read_attr<double>(g.get(), "bounds_min", bmin, 3, p);
  tofu::h5::read_attr<double>(g.get(), "bounds_max", bmax, 3, p);
  if (present)
    for (int j = 0; j < 3; ++j)
      if (!same(bmin[j], tool.shape->bounds_min[j]) || !same(bmax[j], tool.shape->bounds_max[j]))
        raise(TOFU_E_STATE, p + ": saved with another tool shape (its bounds differ from this world's tool)");
}

// Reads and checks the whole image, then changes the world: run twice, in
// the isolated child (on its copy of the world) and then for real.
void read_checkpoint_image(tofu_world& w, const tofu::h5::Image& image) {
  const std::string& p = image.path;
  Handle f = tofu::h5::open_image(image);
  const hid_t root = f.get();
  using tofu::h5::read_attr;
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
  const Reading reading{root, p, version, n};

  // Every entry into a copy of the world's state (its sizes are the
  // world's); an entry newer than the file keeps the world's value here.
  tofu::WorldState state;
#define TOFU_COPY(id, path, member, width, since, tick, set) state.id = w.member;
  TOFU_WORLD_STATE(TOFU_COPY)
#undef TOFU_COPY
#define TOFU_READ(id, path, member, width, since, tick, set) \
  if (version >= since) read_entry(reading, path, state.id, width);
  TOFU_WORLD_STATE(TOFU_READ)
#undef TOFU_READ
  check_tool(reading, w.tool);
  check_state(state, w.def.force_filter_window, p);

  // Everything read and checked: now change the world (nothing can fail
  // from here, and no array is reallocated: the sizes are the world's, and
  // the contacts' room of n was reserved at creation).
  state.report.struct_size = w.report.struct_size;
#define TOFU_COMMIT(id, path, member, width, since, tick, set) w.member = state.id;
  TOFU_WORLD_STATE(TOFU_COMMIT)
#undef TOFU_COMMIT
  w.force_cache.invalidate();  // the next tick computes the forces afresh
  if (version < 2) {
    // Format 1: the ledger starts afresh, as after tofu_world_set_state;
    // the warm start from zero.
    std::fill(w.implicit_warm_start.begin(), w.implicit_warm_start.end(), 0.0);
    tofu::guard_restart(w);
  } else if (version < 4) {
    // Formats 2 and 3 kept the ledger's energies in the report, with
    // TOFU_FEATURE_ENERGY; without, their guard had no energy test: the
    // ledger starts afresh.
    if (w.def.features & TOFU_FEATURE_ENERGY) {
      w.guard.ledger.energy.kinetic = w.report.kinetic_energy;
      w.guard.ledger.energy.potential = w.report.potential_energy;
    } else {
      tofu::guard_restart(w);
    }
  }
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
