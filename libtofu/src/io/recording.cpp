// HDF5 recordings (tofu_io.h): the mesh and parameters once, then frames at
// a chosen rate into chunked, extendable, compressed datasets, flushed every
// few frames; an XDMF sidecar for ParaView. And the reader.
//
// Layout (format_version 2):
//   /                 attributes: tofu_format = "tofu-recording", format_version,
//                     library_version, frame_rate, and the world def as in
//                     checkpoints (io/def_attributes.h: material.spring_k,
//                     time_step, gravity (3 values), integrator and
//                     integrator_name, features and feature_names,
//                     material.model and material.model_name, ...;
//                     attribute_units: their units as JSON)
//   /mesh/rest_positions (n, 3) f64   /mesh/springs (s, 2) u32
//   /mesh/rest_lengths (s) f64        /mesh/tets (t, 4) u32
//   /mesh/surface_flags (n) u8
//   /frames/time (F) f64  tick (F) u64  positions (F, n, 3) f64
//          spring_alive (F, s) u8  tool_position (F, 3)  tool_orientation (F, 4)
//          force (F, 3)  force_filtered (F, 3)   (all f64 but tick, alive)
//          velocities (F, n, 3)  displacement (F, n, 3) f32 (positions -
//          rest, for viewers that keep the rest mesh fixed)
//          tet_cut_edges (F, t) u8 (cut springs among a tet's 6 edges)
//          tet_intact (F, t) u8 (1: none cut)  tool_axis (F, 2, 3) (the
//          tool's tip and a point 5 cm up its axis, for drawing)
//   every dataset with a physical quantity has a "units" attribute;
//   /metadata/<name>: texts set by tofu_recording_set_text (a scene's JSON)
//   /xdmf/<field>/<frame>: virtual datasets, one frame of a /frames series
//   each (no copy), for the XDMF sidecar: meshio and VTK's XDMF readers
//   read whole datasets, not slabs (docs/scene-format.md, "Recordings in
//   ParaView, VTK and meshio").
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "core/abi.h"
#include "io/h5.h"
#include "io/h5_image.h"
#include "io/h5_isolate.h"
#include "io/def_attributes.h"
#include "sim/world.h"
#include "tofu/tofu_io.h"

using tofu::h5::Handle;
using tofu::h5::raise;

namespace {

// 2: the def's attributes named as in checkpoints (io/def_attributes.h);
// 1 named them spring_k, gravity, material_model. Both are read.
constexpr uint32_t kFormatVersion = 2;
constexpr const char* kFormat = "tofu-recording";

// One extendable dataset of frames: (F, inner...) with F unlimited.
struct Series {
  Handle d;
  std::vector<hsize_t> inner;  // dimensions after the frame axis
  hid_t mem_type = -1;

  void create(hid_t group, const char* name, hid_t file_type, hid_t mtype, std::vector<hsize_t> inner_dims,
              uint32_t compression) {
    inner = std::move(inner_dims);
    mem_type = mtype;
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk;
    size_t frame_size = 1;
    for (hsize_t x : inner) dims.push_back(x), max.push_back(x), frame_size *= size_t(x);
    // Chunks of about 64 KiB, at least one frame: small series batch many frames.
    const hsize_t frames_per_chunk = std::max<hsize_t>(1, std::min<hsize_t>(1024, 65536 / (8 * frame_size)));
    chunk.push_back(frames_per_chunk);
    for (hsize_t x : inner) chunk.push_back(x == 0 ? 1 : x);
    Handle sp = tofu::h5::space(H5Screate_simple(int(dims.size()), dims.data(), max.data()));
    Handle dcpl = tofu::h5::plist(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
    if (compression > 0) {
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), compression);
    }
    d = tofu::h5::dataset(H5Dcreate2(group, name, file_type, sp.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    if (!d.ok()) raise(TOFU_E_IO, std::string("cannot create dataset /frames/") + name);
    path = std::string("/frames/") + name;
  }
  std::string path;

  // Writes frame `index` (the dataset grows to index + 1 frames).
  void append(hsize_t index, const void* data) {
    std::vector<hsize_t> dims{index + 1}, start{index}, count{1};
    for (hsize_t x : inner) dims.push_back(x), start.push_back(0), count.push_back(x);
    if (H5Dset_extent(d.get(), dims.data()) < 0) raise(TOFU_E_IO, "cannot extend a frame dataset");
    size_t total = 1;
    for (hsize_t x : inner) total *= size_t(x);
    if (total == 0) return;
    Handle fs = tofu::h5::space(H5Dget_space(d.get()));
    H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Handle ms = tofu::h5::space(H5Screate_simple(int(count.size()), count.data(), nullptr));
    if (H5Dwrite(d.get(), mem_type, ms.get(), fs.get(), H5P_DEFAULT, data) < 0)
      raise(TOFU_E_IO, "cannot write a frame (disk full?)");
  }
};

void set_units(hid_t obj, const char* units) { tofu::h5::write_attr_string(obj, "units", units); }

void set_units(hid_t where, const char* name, const char* units) {
  Handle d = tofu::h5::dataset(H5Dopen2(where, name, H5P_DEFAULT));
  if (!d.ok()) raise(TOFU_E_IO, std::string("cannot open dataset ") + name);
  set_units(d.get(), units);
}

// A virtual dataset: frame k of the series `src` (F, inner...) as a dataset
// of shape inner (or `shape` when given), in the same file, no copy.
void virtual_frame(hid_t group, const std::string& name, const Series& src, hsize_t k, hsize_t frames,
                   hid_t file_type, std::vector<hsize_t> shape = {}) {
  if (shape.empty()) shape = src.inner;
  std::vector<hsize_t> sdims{frames}, smax{H5S_UNLIMITED}, start{k}, count{1};
  for (hsize_t x : src.inner) sdims.push_back(x), smax.push_back(x), start.push_back(0), count.push_back(x);
  Handle vspace = tofu::h5::space(H5Screate_simple(int(shape.size()), shape.data(), nullptr));
  Handle sspace = tofu::h5::space(H5Screate_simple(int(sdims.size()), sdims.data(), smax.data()));
  H5Sselect_hyperslab(sspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle dcpl = tofu::h5::plist(H5Pcreate(H5P_DATASET_CREATE));
  if (H5Pset_virtual(dcpl.get(), vspace.get(), ".", src.path.c_str(), sspace.get()) < 0)
    raise(TOFU_E_IO, "cannot map " + name + " onto " + src.path);
  Handle d = tofu::h5::dataset(H5Dcreate2(group, name.c_str(), file_type, vspace.get(), H5P_DEFAULT, dcpl.get(),
                                          H5P_DEFAULT));
  if (!d.ok()) raise(TOFU_E_IO, "cannot create the virtual dataset " + name);
}

void write_parameters(hid_t root, const tofu_world_def& d, double rate) {
  using tofu::h5::write_attr;
  tofu::h5::write_attr_string(root, "tofu_format", kFormat);
  write_attr<uint32_t>(root, "format_version", kFormatVersion);
  write_attr<uint32_t>(root, "library_version", tofu_version());
  write_attr<double>(root, "frame_rate", rate);
  tofu::h5::write_def_attributes(root, d, {{"frame_rate", "1/s"}});
}

}  // namespace

struct tofu_recording {
  std::string path;
  Handle file;
  Series time, tick, positions, alive, tool_position, tool_orientation, force, filtered;
  Series velocities, displacement, cut_edges, intact, tool_axis;
  std::vector<double> rest;                  // rest positions, 3n
  std::vector<uint32_t> tet_springs;         // 6 per tet
  std::vector<float> scratch;                // 3n: the displacement of one frame
  std::vector<uint8_t> tet_cut, tet_ok;      // t
  bool has_tool_frames = false;              // a tool was placed in some frame
  size_t nodes = 0, springs = 0, tets = 0;
  uint64_t frames = 0;
  double rate = 0;
  double next_time = 0;
  uint32_t flush_every = 10, since_flush = 0;
  bool xdmf = true;
  std::vector<double> times;  // for the XDMF sidecar

  void flush() {
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) raise(TOFU_E_IO, path + ": flush failed");
    since_flush = 0;
  }

  // The per-frame virtual datasets the XDMF names (/xdmf/<field>/<frame>).
  void write_virtual_frames() {
    Handle x = tofu::h5::group(H5Gcreate2(file.get(), "xdmf", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!x.ok()) raise(TOFU_E_IO, path + ": cannot create /xdmf");
    struct Field {
      const char* name;
      const Series* src;
      hid_t type;
      std::vector<hsize_t> shape;
    };
    std::vector<Field> fields = {{"positions", &positions, H5T_IEEE_F64LE, {}},
                                 {"displacement", &displacement, H5T_IEEE_F32LE, {}},
                                 {"velocities", &velocities, H5T_IEEE_F64LE, {}},
                                 {"tet_cut_edges", &cut_edges, H5T_STD_U8LE, {}},
                                 {"tet_intact", &intact, H5T_STD_U8LE, {}}};
    if (has_tool_frames) {
      fields.push_back({"tool_axis", &tool_axis, H5T_IEEE_F64LE, {}});
      fields.push_back({"tool_force_filtered", &filtered, H5T_IEEE_F64LE, {1, 3}});
    }
    for (const Field& f : fields) {
      Handle g = tofu::h5::group(H5Gcreate2(x.get(), f.name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      if (!g.ok()) raise(TOFU_E_IO, path + ": cannot create /xdmf/" + f.name);
      for (uint64_t k = 0; k < frames; ++k) virtual_frame(g.get(), frame_name(k), *f.src, k, frames, f.type, f.shape);
    }
  }

  static std::string frame_name(uint64_t k) {
    char b[32];
    std::snprintf(b, sizeof b, "%06llu", (unsigned long long)k);
    return b;
  }

  // One XDMF 3 file that VTK's XDMF reader (ParaView's "XDMF Reader") and
  // meshio's TimeSeriesReader both read: whole datasets only (the /xdmf
  // virtual ones), the tets written once and included in later frames, the
  // object's collection last (meshio takes the last one). VTK and ParaView
  // see the points move; meshio takes frame 0's points as its fixed mesh
  // and gets "displacement" per step.
  void write_xdmf() const {
    const std::string h5 = std::filesystem::path(path).filename().string();
    const auto item = [&](const std::string& dims, const char* type, int precision, const std::string& where) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
             std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + where + "</DataItem>";
    };
    const std::string n3 = std::to_string(nodes) + " 3", t = std::to_string(tets);
    std::string o;
    o += "<?xml version=\"1.0\" ?>\n"
         "<!-- libtofu recording. ParaView: open this file with the \"XDMF Reader\"; meshio: "
         "meshio.xdmf.TimeSeriesReader(this file). docs/scene-format.md -->\n"
         "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n <Domain>\n";
    char tv[64];
    if (has_tool_frames) {
      o += "  <Grid Name=\"tool\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (uint64_t k = 0; k < frames; ++k) {
        const std::string f = frame_name(k);
        std::snprintf(tv, sizeof tv, "%.9g", times[k]);
        o += "   <Grid Name=\"tool_" + std::to_string(k) + "\" GridType=\"Uniform\">\n    <Time Value=\"" + tv +
             "\"/>\n"
             "    <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"1\">"
             "<DataItem Dimensions=\"1 2\" NumberType=\"Int\" Precision=\"4\" Format=\"XML\">0 1</DataItem></Topology>\n"
             "    <Geometry GeometryType=\"XYZ\">" + item("2 3", "Float", 8, "/xdmf/tool_axis/" + f) + "</Geometry>\n"
             "    <Attribute Name=\"force_filtered\" AttributeType=\"Vector\" Center=\"Cell\">" +
             item("1 3", "Float", 8, "/xdmf/tool_force_filtered/" + f) + "</Attribute>\n   </Grid>\n";
      }
      o += "  </Grid>\n";
    }
    o += "  <Grid Name=\"tofu\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (uint64_t k = 0; k < frames; ++k) {
      const std::string f = frame_name(k);
      std::snprintf(tv, sizeof tv, "%.9g", times[k]);
      o += "   <Grid Name=\"frame_" + std::to_string(k) + "\" GridType=\"Uniform\">\n    <Time Value=\"" + tv + "\"/>\n";
      if (k == 0)
        o += "    <Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"" + t + "\">" +
             item(t + " 4", "UInt", 4, "/mesh/tets") + "</Topology>\n";
      else
        o += "    <xi:include xpointer=\"xpointer(//Grid[@Name='frame_0']/Topology)\"/>\n";
      o += "    <Geometry GeometryType=\"XYZ\">" + item(n3, "Float", 8, "/xdmf/positions/" + f) + "</Geometry>\n"
           "    <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">" +
           item(n3, "Float", 4, "/xdmf/displacement/" + f) + "</Attribute>\n"
           "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">" +
           item(n3, "Float", 8, "/xdmf/velocities/" + f) + "</Attribute>\n"
           "    <Attribute Name=\"cut_edges\" AttributeType=\"Scalar\" Center=\"Cell\">" +
           item(t, "UChar", 1, "/xdmf/tet_cut_edges/" + f) + "</Attribute>\n"
           "    <Attribute Name=\"intact\" AttributeType=\"Scalar\" Center=\"Cell\">" +
           item(t, "UChar", 1, "/xdmf/tet_intact/" + f) + "</Attribute>\n"
           "    <Attribute Name=\"surface\" AttributeType=\"Scalar\" Center=\"Node\">" +
           item(std::to_string(nodes), "UChar", 1, "/mesh/surface_flags") + "</Attribute>\n   </Grid>\n";
    }
    o += "  </Grid>\n </Domain>\n</Xdmf>\n";
    // Checked through the close, like every output.
    const std::string xmf = path + ".xmf";
    std::FILE* fp = std::fopen(xmf.c_str(), "w");
    if (!fp) raise(TOFU_E_IO, xmf + ": cannot create the XDMF sidecar");
    const bool ok = std::fwrite(o.data(), 1, o.size(), fp) == o.size();
    const bool flushed = std::fflush(fp) == 0;
    const bool closed = std::fclose(fp) == 0;
    if (!ok || !flushed || !closed) raise(TOFU_E_IO, xmf + ": cannot write the XDMF sidecar (disk full?)");
  }
};

extern "C" tofu_status tofu_recording_create(const char* path, const tofu_world* w, const tofu_recording_def* def,
                                             tofu_recording** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!path || !*path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL or empty");
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  tofu_recording_def d{};  // NULL: the defaults; an older caller's smaller def: the defaults past its size
  if (tofu_status s = tofu::read_def(def, tofu_recording_def_default(), "tofu_recording_def", &d); s != TOFU_OK)
    return s;
  if (!(std::isfinite(d.rate) && d.rate >= 0)) return fail(TOFU_E_INVALID_ARGUMENT, "rate must be >= 0 frames/s, got %g", d.rate);
  if (d.compression > 9) return fail(TOFU_E_INVALID_ARGUMENT, "compression must be in [0, 9], got %u", d.compression);
  if (d.flush_every < 1) return fail(TOFU_E_INVALID_ARGUMENT, "flush_every must be >= 1 frame");
  TOFU_H5_BEGIN
  auto r = std::make_unique<tofu_recording>();
  r->path = path;
  r->rate = d.rate;
  r->flush_every = d.flush_every;
  r->xdmf = d.write_xdmf != 0;
  const tofu_mesh& m = *w->mesh;
  r->nodes = m.node_count();
  r->springs = m.spring_count();
  r->tets = m.tet_count();
  r->file = tofu::h5::file(H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!r->file.ok()) return fail(TOFU_E_IO, "cannot create the recording %s", path);
  const hid_t root = r->file.get();
  write_parameters(root, w->def, d.rate);
  {
    Handle g = tofu::h5::group(H5Gcreate2(root, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    using tofu::h5::write_dataset;
    const hsize_t n = r->nodes, s = r->springs, t = r->tets;
    write_dataset<double>(g.get(), "rest_positions", m.rest_positions.data(), {n, 3}, int(d.compression));
    write_dataset<uint32_t>(g.get(), "springs", m.springs.data(), {s, 2}, int(d.compression));
    write_dataset<double>(g.get(), "rest_lengths", m.rest_lengths.data(), {s}, int(d.compression));
    write_dataset<uint32_t>(g.get(), "tets", m.tets.data(), {t, 4}, int(d.compression));
    write_dataset<uint8_t>(g.get(), "surface_flags", m.surface_flags.data(), {n}, int(d.compression));
    set_units(g.get(), "rest_positions", "m");
    set_units(g.get(), "rest_lengths", "m");
  }
  r->rest = m.rest_positions;
  r->tet_springs = m.tet_springs;
  r->scratch.resize(3 * r->nodes);
  r->tet_cut.resize(r->tets);
  r->tet_ok.resize(r->tets);
  Handle f = tofu::h5::group(H5Gcreate2(root, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  const hid_t g = f.get();
  const uint32_t c = d.compression;
  r->time.create(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, c);
  r->tick.create(g, "tick", H5T_STD_U64LE, H5T_NATIVE_UINT64, {}, c);
  r->positions.create(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {r->nodes, 3}, c);
  r->alive.create(g, "spring_alive", H5T_STD_U8LE, H5T_NATIVE_UINT8, {r->springs}, c);
  r->tool_position.create(g, "tool_position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, c);
  r->tool_orientation.create(g, "tool_orientation", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {4}, c);
  r->force.create(g, "force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, c);
  r->filtered.create(g, "force_filtered", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, c);
  r->velocities.create(g, "velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {r->nodes, 3}, c);
  r->displacement.create(g, "displacement", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {r->nodes, 3}, c);
  r->cut_edges.create(g, "tet_cut_edges", H5T_STD_U8LE, H5T_NATIVE_UINT8, {r->tets}, c);
  r->intact.create(g, "tet_intact", H5T_STD_U8LE, H5T_NATIVE_UINT8, {r->tets}, c);
  r->tool_axis.create(g, "tool_axis", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {2, 3}, c);
  const std::pair<Series*, const char*> units[] = {
      {&r->time, "s"},          {&r->positions, "m"},     {&r->tool_position, "m"},    {&r->force, "N"},
      {&r->filtered, "N"},      {&r->velocities, "m/s"},  {&r->displacement, "m"},     {&r->tool_axis, "m"},
      {&r->tick, "1"},          {&r->alive, "1"},         {&r->tool_orientation, "1"}, {&r->cut_edges, "1"},
      {&r->intact, "1"}};
  for (const auto& [series, u] : units) set_units(series->d.get(), u);
  r->flush();
  *out = r.release();
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" tofu_status tofu_recording_add_frame(tofu_recording* r, const tofu_world* w, int force, int* written) {
  using tofu::fail;
  if (written) *written = 0;
  if (!r) return fail(TOFU_E_INVALID_ARGUMENT, "recording is NULL");
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (w->mesh->node_count() != r->nodes || w->mesh->spring_count() != r->springs)
    return fail(TOFU_E_INVALID_ARGUMENT, "the world's mesh (%zu nodes, %zu springs) is not the recording's (%zu, %zu)",
                w->mesh->node_count(), w->mesh->spring_count(), r->nodes, r->springs);
  const tofu_step_report& rep = w->report;
  const double t = rep.time;
  const bool due = force || r->frames == 0 || r->rate <= 0 || t >= r->next_time - 1e-9 / std::max(r->rate, 1.0);
  if (!due) return TOFU_OK;
  TOFU_H5_BEGIN
  const hsize_t k = r->frames;
  double pos[3] = {0, 0, 0}, ori[4] = {1, 0, 0, 0};
  if (w->tool.shape) {
    for (int i = 0; i < 3; ++i) pos[i] = w->tool.pose.position[i];
    ori[0] = w->tool.pose.orientation.w();
    ori[1] = w->tool.pose.orientation.x();
    ori[2] = w->tool.pose.orientation.y();
    ori[3] = w->tool.pose.orientation.z();
  }
  const uint64_t tick = rep.tick;
  r->time.append(k, &t);
  r->tick.append(k, &tick);
  r->positions.append(k, w->positions.data());
  r->alive.append(k, w->spring_alive.data());
  r->tool_position.append(k, pos);
  r->tool_orientation.append(k, ori);
  r->force.append(k, rep.tool_force);
  r->filtered.append(k, rep.tool_force_filtered);
  r->velocities.append(k, w->velocities.data());
  for (size_t i = 0; i < 3 * r->nodes; ++i) r->scratch[i] = float(w->positions[i] - r->rest[i]);
  r->displacement.append(k, r->scratch.data());
  for (size_t e = 0; e < r->tets; ++e) {
    uint8_t cut = 0;
    for (int j = 0; j < 6; ++j) cut += w->spring_alive[r->tet_springs[6 * e + j]] ? 0 : 1;
    r->tet_cut[e] = cut;
    r->tet_ok[e] = cut == 0;
  }
  r->cut_edges.append(k, r->tet_cut.data());
  r->intact.append(k, r->tet_ok.data());
  // The tool's axis for drawing: the tip and 5 cm along its local +Y.
  double axis[6] = {pos[0], pos[1], pos[2], pos[0], pos[1], pos[2]};
  if (w->tool.shape) {
    const Eigen::Vector3d up = w->tool.pose.orientation * Eigen::Vector3d(0, 0.05, 0);
    for (int i = 0; i < 3; ++i) axis[3 + i] += up[i];
    r->has_tool_frames = true;
  }
  r->tool_axis.append(k, axis);
  r->frames = k + 1;
  r->times.push_back(t);
  if (r->rate > 0) r->next_time = (std::floor(t * r->rate + 1e-6) + 1) / r->rate;
  if (++r->since_flush >= r->flush_every) r->flush();
  if (written) *written = 1;
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" tofu_status tofu_recording_flush(tofu_recording* r) {
  if (!r) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "recording is NULL");
  TOFU_H5_BEGIN
  r->flush();
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" uint64_t tofu_recording_frame_count(const tofu_recording* r) { return r ? r->frames : 0; }

extern "C" tofu_status tofu_recording_set_text(tofu_recording* r, const char* name, const char* text) {
  using tofu::fail;
  if (!r) return fail(TOFU_E_INVALID_ARGUMENT, "recording is NULL");
  if (!name || !*name) return fail(TOFU_E_INVALID_ARGUMENT, "name is NULL or empty");
  if (!text) return fail(TOFU_E_INVALID_ARGUMENT, "text is NULL");
  for (const char* c = name; *c; ++c)
    if (!(std::isalnum(static_cast<unsigned char>(*c)) || *c == '_' || *c == '-' || *c == '.'))
      return fail(TOFU_E_INVALID_ARGUMENT, "name '%s': only letters, digits, '_', '-' and '.'", name);
  TOFU_H5_BEGIN
  const hid_t root = r->file.get();
  if (H5Lexists(root, "metadata", H5P_DEFAULT) <= 0) {
    Handle g = tofu::h5::group(H5Gcreate2(root, "metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!g.ok()) return fail(TOFU_E_IO, "%s: cannot create /metadata", r->path.c_str());
  }
  Handle g = tofu::h5::group(H5Gopen2(root, "metadata", H5P_DEFAULT));
  if (H5Lexists(g.get(), name, H5P_DEFAULT) > 0)
    return fail(TOFU_E_STATE, "%s: /metadata/%s is already set", r->path.c_str(), name);
  const std::string v = text;
  Handle t = tofu::h5::type(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), v.size() + 1);
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  Handle sp = tofu::h5::space(H5Screate(H5S_SCALAR));
  Handle d = tofu::h5::dataset(H5Dcreate2(g.get(), name, t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!d.ok() || H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.c_str()) < 0)
    return fail(TOFU_E_IO, "%s: cannot write /metadata/%s", r->path.c_str(), name);
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" tofu_status tofu_recording_close(tofu_recording* r) {
  if (!r) return TOFU_OK;
  const std::lock_guard<std::recursive_mutex> lock(tofu::h5::io_mutex());  // the file closes with `owned`
  std::unique_ptr<tofu_recording> owned(r);
  TOFU_H5_BEGIN
  if (r->xdmf) {
    r->write_virtual_frames();
    r->flush();
    r->write_xdmf();
  } else {
    r->flush();
  }
  return TOFU_OK;
  TOFU_H5_END
}

// ------------------------------------------------------------------ reader
//
// The file is read into memory and opened from there (h5_image.h). At open,
// a forked child (h5_isolate.h) opens it and reads the mesh and every frame
// with the functions below; the host opens it only if that went through, so
// its later tofu_recording_read_mesh / _read_frame calls read checked bytes.

struct tofu_recording_reader {
  std::string path;
  tofu::h5::Image image;  // before the handles: they close first
  Handle file;
  Handle frames_group;
  tofu_recording_info info{};
  std::string note;  // where the frames stop short of those the file declares ("": they do not)
};

namespace {

// deflate cannot compress more than about 1032:1: a file declaring more
// data than that (plus its metadata) was not written by libtofu.
constexpr double kMaxCompression = 1100;

void open_reader(tofu_recording_reader& r) {
  const std::string& p = r.path;
  r.frames_group.reset();
  r.file = tofu::h5::open_image(r.image);
  const hid_t root = r.file.get();
  if (tofu::h5::read_attr_string(root, "tofu_format", p) != kFormat)
    raise(TOFU_E_PARSE, p + ": not a libtofu recording (tofu_format is not \"" + kFormat + "\")");
  const uint32_t version = tofu::h5::read_attr<uint32_t>(root, "format_version", p);
  if (version != 1 && version != kFormatVersion)
    raise(TOFU_E_PARSE, p + ": recording format version " + std::to_string(version) + ", this library reads 1 and " +
                            std::to_string(kFormatVersion));
  tofu_recording_info& i = r.info;
  i = tofu_recording_info{};
  i.struct_size = sizeof i;
  i.format_version = version;
  i.library_version = tofu::h5::read_attr<uint32_t>(root, "library_version", p);
  i.time_step = tofu::h5::read_attr<double>(root, "time_step", p);
  i.rate = tofu::h5::read_attr<double>(root, "frame_rate", p);
  std::vector<hsize_t> dims;
  if (H5Lexists(root, "mesh", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /mesh is missing");
  Handle mesh = tofu::h5::group(H5Gopen2(root, "mesh", H5P_DEFAULT));
  // In a file cut short, the mesh must lie in the bytes that are there
  // (the zeros past them would read as a mesh).
  const uint64_t real_end = r.image.bytes.size() - r.image.missing_bytes;
  const auto within_file = [&](const Handle& d, const char* name) {
    if (r.image.missing_bytes == 0) return;
    const auto lost = [&] {
      raise(TOFU_E_PARSE, p + ": the file is cut short (" + std::to_string(r.image.missing_bytes) +
                              " bytes before the end its header records) and its /mesh/" + name + " was in them");
    };
    Handle dcpl = tofu::h5::plist(H5Dget_create_plist(d.get()));
    if (H5Pget_layout(dcpl.get()) == H5D_CONTIGUOUS) {
      const haddr_t at = H5Dget_offset(d.get());
      if (H5Dget_storage_size(d.get()) > 0 && (at == HADDR_UNDEF || at + H5Dget_storage_size(d.get()) > real_end))
        lost();
    } else if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {  // the mesh's chunks run along its first dimension
      hsize_t chunk[2] = {0, 0}, coord[2] = {0, 0};
      if (H5Pget_chunk(dcpl.get(), 2, chunk) < 1 || chunk[0] == 0) lost();
      for (hsize_t k = 0; k < dims[0]; k += chunk[0]) {
        coord[0] = k;
        unsigned mask = 0;
        haddr_t at = HADDR_UNDEF;
        hsize_t size = 0;
        if (H5Dget_chunk_info_by_coord(d.get(), coord, &mask, &at, &size) < 0 || at == HADDR_UNDEF ||
            at + size > real_end)
          lost();
      }
    }
  };
  within_file(tofu::h5::open_checked(mesh.get(), "rest_positions", H5T_FLOAT, dims, {0, 3}, p), "rest_positions");
  i.node_count = size_t(dims[0]);
  within_file(tofu::h5::open_checked(mesh.get(), "springs", H5T_INTEGER, dims, {0, 2}, p), "springs");
  i.spring_count = size_t(dims[0]);
  within_file(tofu::h5::open_checked(mesh.get(), "tets", H5T_INTEGER, dims, {0, 4}, p), "tets");
  i.tet_count = size_t(dims[0]);
  within_file(tofu::h5::open_checked(mesh.get(), "surface_flags", H5T_INTEGER, dims, {i.node_count}, p),
              "surface_flags");
  if (H5Lexists(root, "frames", H5P_DEFAULT) <= 0) raise(TOFU_E_PARSE, p + ": group /frames is missing");
  r.frames_group = tofu::h5::group(H5Gopen2(root, "frames", H5P_DEFAULT));
  const hid_t g = r.frames_group.get();
  // Every series must be there with its shape; the frame count is the
  // smallest length (a killed writer may have grown some a frame further).
  struct Expect {
    const char* name;
    H5T_class_t cls;
    std::vector<hsize_t> dims;
  };
  const hsize_t n = i.node_count, s = i.spring_count;
  const Expect series[] = {{"time", H5T_FLOAT, {0}},
                           {"tick", H5T_INTEGER, {0}},
                           {"positions", H5T_FLOAT, {0, n, 3}},
                           {"spring_alive", H5T_INTEGER, {0, s}},
                           {"tool_position", H5T_FLOAT, {0, 3}},
                           {"tool_orientation", H5T_FLOAT, {0, 4}},
                           {"force", H5T_FLOAT, {0, 3}},
                           {"force_filtered", H5T_FLOAT, {0, 3}}};
  uint64_t count = UINT64_MAX;
  for (const Expect& e : series) {
    tofu::h5::open_checked(g, e.name, e.cls, dims, e.dims, p);
    count = std::min<uint64_t>(count, dims[0]);
  }
  i.frame_count = count;
  // What the reader hands out, in bytes, must fit in the file (compressed).
  const double mesh_bytes = 33.0 * double(n) + 8.0 * double(s) + 16.0 * double(i.tet_count);
  const double frame_bytes = 24.0 * double(n) + double(s) + 16 + 80;
  const double declared = mesh_bytes + double(count) * frame_bytes;
  if (declared > kMaxCompression * double(r.image.bytes.size())) {
    char b[320];
    std::snprintf(b, sizeof b,
                  ": declares %.4g bytes of mesh and frames (%zu nodes, %llu frames), more than a %zu-byte file "
                  "holds even compressed (damaged)",
                  declared, i.node_count, (unsigned long long)count, r.image.bytes.size());
    raise(TOFU_E_PARSE, p + b);
  }
}

void read_mesh_into(const tofu_recording_reader& r, double* rest_positions, uint32_t* springs, uint32_t* tets,
                    uint8_t* surface_flags) {
  Handle mesh = tofu::h5::group(H5Gopen2(r.file.get(), "mesh", H5P_DEFAULT));
  const hsize_t n = r.info.node_count, s = r.info.spring_count, t = r.info.tet_count;
  if (rest_positions) {
    auto v = tofu::h5::read_dataset<double>(mesh.get(), "rest_positions", {n, 3}, r.path);
    std::copy(v.begin(), v.end(), rest_positions);
  }
  if (springs) {
    auto v = tofu::h5::read_dataset<uint32_t>(mesh.get(), "springs", {s, 2}, r.path);
    std::copy(v.begin(), v.end(), springs);
  }
  if (tets) {
    auto v = tofu::h5::read_dataset<uint32_t>(mesh.get(), "tets", {t, 4}, r.path);
    std::copy(v.begin(), v.end(), tets);
  }
  if (surface_flags) {
    auto v = tofu::h5::read_dataset<uint8_t>(mesh.get(), "surface_flags", {n}, r.path);
    std::copy(v.begin(), v.end(), surface_flags);
  }
}

// One series of frames, opened with its shape and storage checked again
// (open_checked), so even an unchecked file cannot make libhdf5 over-read.
struct SeriesReader {
  const char* name;
  hid_t mem_type;
  std::vector<hsize_t> inner;
  Handle d;
  hsize_t length = 0;

  SeriesReader(hid_t group, const char* n, H5T_class_t cls, hid_t mtype, std::vector<hsize_t> inner_dims,
               const std::string& file)
      : name(n), mem_type(mtype), inner(std::move(inner_dims)) {
    std::vector<hsize_t> dims, expect{0};
    expect.insert(expect.end(), inner.begin(), inner.end());
    d = tofu::h5::open_checked(group, name, cls, dims, expect, file);
    length = dims[0];
  }

  // Frame `index` into out (the inner dimensions' values).
  void read(hsize_t index, void* out, const std::string& file) const { read(index, 1, out, file); }
  // Frames [first, first + frames) into out.
  void read(hsize_t first, hsize_t frames, void* out, const std::string& file) const {
    if (first >= length || frames > length - first) raise(TOFU_E_PARSE, file + ": /frames/" + name + " is too short");
    std::vector<hsize_t> start{first}, count{frames};
    for (hsize_t x : inner) start.push_back(0), count.push_back(x);
    Handle fs = tofu::h5::space(H5Dget_space(d.get()));
    if (H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
      raise(TOFU_E_PARSE, file + ": /frames/" + name + " is too short");
    Handle ms = tofu::h5::space(H5Screate_simple(int(count.size()), count.data(), nullptr));
    if (H5Dread(d.get(), mem_type, ms.get(), fs.get(), H5P_DEFAULT, out) < 0)
      raise(TOFU_E_IO, file + ": cannot read /frames/" + name + " (truncated file?)");
  }
};

// The eight series, opened once; read_frame reads one frame of each.
struct FrameReader {
  SeriesReader time, tick, positions, alive, tool_position, tool_orientation, force, filtered;

  explicit FrameReader(const tofu_recording_reader& r)
      : time(r.frames_group.get(), "time", H5T_FLOAT, H5T_NATIVE_DOUBLE, {}, r.path),
        tick(r.frames_group.get(), "tick", H5T_INTEGER, H5T_NATIVE_UINT64, {}, r.path),
        positions(r.frames_group.get(), "positions", H5T_FLOAT, H5T_NATIVE_DOUBLE, {r.info.node_count, 3}, r.path),
        alive(r.frames_group.get(), "spring_alive", H5T_INTEGER, H5T_NATIVE_UINT8, {r.info.spring_count}, r.path),
        tool_position(r.frames_group.get(), "tool_position", H5T_FLOAT, H5T_NATIVE_DOUBLE, {3}, r.path),
        tool_orientation(r.frames_group.get(), "tool_orientation", H5T_FLOAT, H5T_NATIVE_DOUBLE, {4}, r.path),
        force(r.frames_group.get(), "force", H5T_FLOAT, H5T_NATIVE_DOUBLE, {3}, r.path),
        filtered(r.frames_group.get(), "force_filtered", H5T_FLOAT, H5T_NATIVE_DOUBLE, {3}, r.path) {}

  void read_frame(const std::string& p, uint64_t index, tofu_recording_frame* f) const {
    tofu_recording_frame v = *f;
    time.read(index, &v.time, p);
    tick.read(index, &v.tick, p);
    if (f->positions) positions.read(index, f->positions, p);
    if (f->spring_alive) alive.read(index, f->spring_alive, p);
    tool_position.read(index, v.tool_position, p);
    tool_orientation.read(index, v.tool_orientation, p);
    force.read(index, v.force, p);
    filtered.read(index, v.force_filtered, p);
    *f = v;
  }
};

// The frames of a writer that was killed (docs/reliability.md): the datasets
// may declare frames whose compressed chunks were never written whole, or
// were extended for a frame that was never written at all (its tick is the
// fill value 0). The reader gives the frames before the first such one.
class IntactFrames {
 public:
  explicit IntactFrames(const tofu_recording_reader& r) : r_(r), frames_(r) {}

  // Frames [0, K) of the first `limit` that every series reads, with
  // ticks that never go down; *note says why K stops short ("" if not).
  uint64_t count(uint64_t limit, std::string* note) {
    const uint64_t total = std::min<uint64_t>(limit, r_.info.frame_count);
    size_t widest = 1;
    for (const SeriesReader* s : all()) widest = std::max(widest, row_bytes(*s));
    // One block of frames for every series, of up to 1 MiB of the widest
    // (a row at a time, an hour's recording would take a minute to open).
    const uint64_t per = std::max<uint64_t>(1, (uint64_t(1) << 20) / widest);
    for (uint64_t k = 0; k < total; k += per) {
      const uint64_t n = std::min<uint64_t>(per, total - k);
      const uint64_t tick_before = last_tick_;
      if (reads(k, n, note)) continue;
      // The block holds the first bad frame: the longest good start of it.
      uint64_t good = 0, bad = n;
      std::string why = *note;
      while (bad - good > 1) {
        const uint64_t mid = good + (bad - good) / 2;
        std::string w;
        last_tick_ = tick_before;
        if (reads(k, mid, &w))
          good = mid;
        else
          bad = mid, why = w;
      }
      const uint64_t intact = k + good;
      *note = describe(intact, why);
      return intact;
    }
    note->clear();
    return total;
  }

  // The sentence for frames that stop at `intact` of those declared.
  std::string describe(uint64_t intact, const std::string& why) const {
    char b[200];
    std::snprintf(b, sizeof b, "frames %llu to %llu of the %llu the file declares cannot be read intact, ",
                  (unsigned long long)intact, (unsigned long long)(r_.info.frame_count - 1),
                  (unsigned long long)r_.info.frame_count);
    return r_.path + ": " + b + "the reader gives the " + std::to_string(intact) + " before them (a writer killed "
           "mid-run?): " + why;
  }

 private:
  std::vector<const SeriesReader*> all() const {
    return {&frames_.time,          &frames_.tick,         &frames_.positions, &frames_.alive,
            &frames_.tool_position, &frames_.tool_orientation, &frames_.force, &frames_.filtered};
  }
  static size_t row_bytes(const SeriesReader& s) {
    size_t row = H5Tget_size(s.mem_type);
    for (hsize_t x : s.inner) row *= size_t(x);
    return row;
  }

  // Whether frames [first, first + n) read from every series, ticks in order.
  bool reads(uint64_t first, uint64_t n, std::string* why) {
    if (n == 0) return true;
    try {
      for (const SeriesReader* s : all()) {
        const size_t row = row_bytes(*s);
        block_.resize(size_t(n) * row);
        if (row > 0) s->read(first, n, block_.data(), r_.path);
        if (s != &frames_.tick) continue;
        for (uint64_t j = 0; j < n; ++j) {
          uint64_t t;
          std::memcpy(&t, block_.data() + 8 * j, 8);
          if (first + j > 0 && t < last_tick_) {
            *why = "frame " + std::to_string(first + j) + " has tick " + std::to_string(t) + ", below the " +
                   std::to_string(last_tick_) + " of the frame before (never written)";
            return false;
          }
          last_tick_ = t;
        }
      }
    } catch (const tofu::h5::Error& e) {
      *why = e.message;
      return false;
    }
    return true;
  }

  const tofu_recording_reader& r_;
  const FrameReader frames_;
  std::vector<unsigned char> block_;
  uint64_t last_tick_ = 0;
};

// In the child: everything a reader can later be asked for: the mesh, and
// the first `limit` frames of every series through the same datasets,
// chunks and filters as read_frame. Returns how many of them are intact.
uint64_t read_everything(tofu_recording_reader& r, uint64_t limit, std::string* note) {
  open_reader(r);
  const tofu_recording_info& i = r.info;
  std::vector<double> rest(3 * i.node_count);
  std::vector<uint32_t> springs(2 * i.spring_count), tets(4 * i.tet_count);
  std::vector<uint8_t> flags(i.node_count);
  read_mesh_into(r, rest.data(), springs.data(), tets.data(), flags.data());
  return IntactFrames(r).count(limit, note);
}

// The frames the host may read: those a child read intact. A child that
// died (libhdf5 crashed on a damaged chunk) is asked again for fewer
// frames, bisecting for the longest start it reads through; one that dies
// before any frame means the file is damaged where it cannot be read at all.
uint64_t checked_frames(tofu_recording_reader& r, std::string* note) {
  const uint64_t bytes = r.image.bytes.size();
  const auto child = [&](uint64_t limit, std::string* n, std::string* died) {
    return tofu::h5::count_in_child(
        r.path, bytes, [&](std::string* m) { return read_everything(r, limit, m); }, n, died);
  };
  std::string died;
  const uint64_t all = child(UINT64_MAX, note, &died);
  if (died.empty()) return all;
  std::string ignored;
  child(0, &ignored, nullptr);  // raises if the child dies before the frames
  open_reader(r);               // safe now: a child did the same
  uint64_t good = 0, bad = r.info.frame_count;
  std::string last_death = died;
  while (bad - good > 1) {
    const uint64_t mid = good + (bad - good) / 2;
    std::string n, d;
    const uint64_t k = child(mid, &n, &d);
    if (!d.empty()) {
      bad = mid, last_death = d;
    } else if (k < mid) {  // a clean stop before the crash: that is where the frames end
      *note = n;
      return k;
    } else {
      good = mid;
    }
  }
  *note = IntactFrames(r).describe(good, last_death);  // describe reads nothing
  return good;
}

}  // namespace

extern "C" tofu_status tofu_recording_open(const char* path, tofu_recording_reader** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL");
  TOFU_H5_BEGIN
  auto r = std::make_unique<tofu_recording_reader>();
  r->path = path;
  r->image = tofu::h5::load_image(path, true);
  std::string note;
  const uint64_t intact = checked_frames(*r, &note);
  if (r->image.missing_bytes > 0) {
    const std::string frames = note.empty() ? " (every frame read)" : "; " + note.substr(r->path.size() + 2);
    note = r->path + ": the file is cut short, " + std::to_string(r->image.missing_bytes) +
           " bytes before the end its header records" + frames;
  }
  open_reader(*r);
  r->info.frames_in_file = r->info.frame_count;
  r->info.frame_count = std::min(r->info.frame_count, intact);
  r->note = note;
  *out = r.release();
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" void tofu_recording_reader_close(tofu_recording_reader* r) {
  const std::lock_guard<std::recursive_mutex> lock(tofu::h5::io_mutex());
  delete r;
}

extern "C" tofu_status tofu_recording_get_info(const tofu_recording_reader* r, tofu_recording_info* out) {
  if (!r) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "reader is NULL");
  // A caller that leaves struct_size 0 (zero-initialised) gets the whole
  // struct, as before it grew; one that sets it gets at most that many bytes.
  if (tofu::caller_struct_size(out) == 0) {
    *out = r->info;
    return TOFU_OK;
  }
  return tofu::write_out(r->info, "tofu_recording_info", out);
}

extern "C" const char* tofu_recording_reader_note(const tofu_recording_reader* r) {
  return r ? r->note.c_str() : "";
}

extern "C" tofu_status tofu_recording_read_mesh(const tofu_recording_reader* r, double* rest_positions,
                                                uint32_t* springs, uint32_t* tets, uint8_t* surface_flags) {
  if (!r) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "reader is NULL");
  TOFU_H5_BEGIN
  read_mesh_into(*r, rest_positions, springs, tets, surface_flags);
  return TOFU_OK;
  TOFU_H5_END
}

extern "C" tofu_status tofu_recording_read_frame(const tofu_recording_reader* r, uint64_t index,
                                                 tofu_recording_frame* f) {
  using tofu::fail;
  if (!r) return fail(TOFU_E_INVALID_ARGUMENT, "reader is NULL");
  if (!f) return fail(TOFU_E_INVALID_ARGUMENT, "frame is NULL");
  // In and out: the caller's arrays from its first struct_size bytes (an
  // older, smaller frame has NULL for what it does not know), and the
  // values back into at most those bytes.
  tofu_recording_frame v{};
  if (tofu::caller_struct_size(f) < sizeof(uint32_t))
    return fail(TOFU_E_INVALID_ARGUMENT, "frame->struct_size is %u: set it to sizeof(tofu_recording_frame)",
                tofu::caller_struct_size(f));
  tofu_recording_frame none{};
  none.struct_size = sizeof none;
  if (tofu_status s = tofu::read_def(f, none, "tofu_recording_frame", &v); s != TOFU_OK) return s;
  if (index >= r->info.frame_count)
    return fail(TOFU_E_INVALID_ARGUMENT, "frame %llu does not exist: the recording has %llu",
                (unsigned long long)index, (unsigned long long)r->info.frame_count);
  TOFU_H5_BEGIN
  FrameReader(*r).read_frame(r->path, index, &v);
  return tofu::write_out(v, "tofu_recording_frame", f);
  TOFU_H5_END
}
