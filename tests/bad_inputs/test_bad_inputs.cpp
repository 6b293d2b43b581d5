// The bad input catalogue (docs/reliability.md): every row of catalogue.tsv is one
// malformed input, loaded by the reader of its kind in a child process
// (so a crash or a hang is reported as such, not lost with the test
// binary), and compared with the status and message substring it must
// produce. Rows marked xfail are known to misbehave: they are skipped
// while they still do (and pass with a note once fixed: mark them pass).
//
// Kinds: obj, stl (tofu_mesh_build_from_file, default spacing), scene
// (tofu_scene_load), device_config (tofu_device_open("simulated") then
// start, read, write, close), checkpoint (tofu_world_load into a small
// world; a failed load must leave the world unchanged; a successful one is
// ticked and its force must stay finite), recording (open, info, mesh,
// first frame). "gen:<name>" files are HDF5 files made here from a valid
// checkpoint or recording (see make_generated()); "special:<name>" files
// are what git cannot hold, made here (see make_special()): a FIFO, a link
// to /dev/zero, a directory, a sparse file over the size limit.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/stat.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tofu/tofu.h"
#include "../support/world_snapshot.h"
#include "tofu/tofu_device.h"
#include "tofu/tofu_io.h"
#include "tofu/tofu_scene.h"

#ifdef TOFU_TEST_HAVE_HDF5
#include <hdf5.h>
#endif

namespace {

struct Row {
  std::string kind, file, status, message, expect, note;
  int line = 0;
};

// What gtest prints for a row (instead of its bytes).
void PrintTo(const Row& r, std::ostream* os) { *os << r.kind << " " << r.file; }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<Row> load_catalogue() {
  std::vector<Row> rows;
  std::ifstream in(TOFU_BAD_INPUTS_DIR "/catalogue.tsv");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(trim(c));
    if (cols.size() < 5 || cols[0] == "kind") continue;
    Row r;
    r.kind = cols[0];
    r.file = cols[1];
    r.status = cols[2];
    r.message = cols[3] == "-" ? "" : cols[3];
    r.expect = cols[4];
    r.note = cols.size() > 5 ? cols[5] : "";
    r.line = n;
    rows.push_back(r);
  }
  return rows;
}

std::string test_name(const Row& r) {
  std::string f = r.file;
  if (f.rfind("gen:", 0) == 0) f = "gen_" + f.substr(4);
  if (f.rfind("special:", 0) == 0) f = "special_" + f.substr(8);
  const size_t slash = f.rfind('/');
  if (slash != std::string::npos) f = f.substr(slash + 1);
  std::string name = r.kind + "_" + f;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

std::string work_dir() {
  static const std::string dir = [] {
    const std::string d = std::string(TOFU_BAD_INPUTS_WORK_DIR) + "/" + std::to_string(getpid());
    std::string cmd = "mkdir -p '" + d + "'";
    if (std::system(cmd.c_str()) != 0) std::abort();
    return d;
  }();
  return dir;
}

// ------------------------------------------------- the small world of the checkpoint rows

tofu_mesh* small_mesh() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.01;
  tofu_mesh* m = nullptr;
  return tofu_mesh_build(&d, &m) == TOFU_OK ? m : nullptr;
}

tofu_world* small_world(const tofu_mesh* m) {
  tofu_world_def d = tofu_world_def_paper();
  tofu_world* w = nullptr;
  if (tofu_world_create(m, &d, &w) != TOFU_OK) return nullptr;
  const tofu_tool_def stick = tofu_tool_round_stick();
  const double top[3] = {0, 0.0101, 0};
  tofu_world_set_tool(w, &stick);
  tofu_world_set_tool_pose(w, top, nullptr);
  return w;
}

[[maybe_unused]] void press(tofu_world* w, int ticks) {  // used only with TOFU_WITH_HDF5
  for (int i = 0; i < ticks; ++i) {
    const double p[3] = {0, 0.0101 - 0.0001 * i, 0};
    tofu_world_set_tool_pose(w, p, nullptr);
    tofu_world_step(w, 1);
  }
}

std::vector<unsigned char> snapshot(const tofu_world* w) { return tofu_test::world_snapshot(w); }

bool finite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// ------------------------------------------------------------ generated HDF5 inputs

#ifdef TOFU_TEST_HAVE_HDF5
struct H5File {
  hid_t id;
  explicit H5File(const std::string& path) : id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

void copy_file(const std::string& from, const std::string& to, long keep = -1) {
  std::ifstream in(from, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (keep >= 0 && size_t(keep) < data.size()) data.resize(size_t(keep));
  std::ofstream(to, std::ios::binary).write(data.data(), std::streamsize(data.size()));
}
long file_size(const std::string& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  return long(in.tellg());
}

void del_attr(hid_t f, const char* obj, const char* name) { H5Adelete_by_name(f, obj, name, H5P_DEFAULT); }
void del_link(hid_t f, const char* name) { H5Ldelete(f, name, H5P_DEFAULT); }
void set_attr(hid_t f, const char* obj, const char* name, hid_t type, const void* v, hsize_t n = 1) {
  del_attr(f, obj, name);
  hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  hid_t a = H5Acreate_by_name(f, obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, v);
  H5Aclose(a);
  H5Sclose(sp);
}
void set_string_attr(hid_t f, const char* name, const std::string& v) {
  del_attr(f, "/", name);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, v.size() + 1);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, v.c_str());
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}
// Replaces a dataset by one of the given type and dimensions; data may be
// NULL (then it is chunked and left unwritten: any size, no storage).
void put_dataset(hid_t f, const char* name, hid_t type, std::vector<hsize_t> dims, const void* data) {
  if (H5Lexists(f, name, H5P_DEFAULT) > 0) del_link(f, name);
  hid_t sp = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (!data) {
    std::vector<hsize_t> chunk(dims.size(), 1);
    chunk.back() = dims.back() ? dims.back() : 1;
    H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
  }
  hid_t d = H5Dcreate2(f, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (data) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(sp);
}
template <class T>
std::vector<T> get_dataset(hid_t f, const char* name, hid_t type) {
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  std::vector<T> v(size_t(H5Sget_simple_extent_npoints(sp)));
  H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}
std::vector<hsize_t> dims_of(hid_t f, const char* name) {
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  std::vector<hsize_t> dims(size_t(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  return dims;
}

// A valid checkpoint of the small world pressed for 20 ticks (contacts).
std::string valid_checkpoint() {
  const std::string p = work_dir() + "/valid_checkpoint.h5";
  tofu_mesh* m = small_mesh();
  tofu_world* w = small_world(m);
  press(w, 20);
  if (tofu_world_save(w, p.c_str()) != TOFU_OK) std::abort();
  tofu_world_destroy(w);
  tofu_mesh_destroy(m);
  return p;
}
// A valid recording of it, three frames.
std::string valid_recording() {
  const std::string p = work_dir() + "/valid_recording.h5";
  tofu_mesh* m = small_mesh();
  tofu_world* w = small_world(m);
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = 0;
  d.write_xdmf = 0;
  tofu_recording* rec = nullptr;
  if (tofu_recording_create(p.c_str(), w, &d, &rec) != TOFU_OK) std::abort();
  for (int i = 0; i < 3; ++i) {
    press(w, 5);
    tofu_recording_add_frame(rec, w, 1, nullptr);
  }
  tofu_recording_close(rec);
  tofu_world_destroy(w);
  tofu_mesh_destroy(m);
  return p;
}

// Makes gen:<name> for a kind; returns its path ("" when the name is unknown).
std::string make_generated(const std::string& kind, const std::string& name) {
  const std::string out = work_dir() + "/" + kind + "_" + name + ".h5";
  const bool ckpt = kind == "checkpoint";
  const std::string valid = ckpt ? valid_checkpoint() : valid_recording();
  const long size = file_size(valid);
  if (name == "truncated_header") return copy_file(valid, out, 100), out;
  if (name == "truncated_half") return copy_file(valid, out, size / 2), out;
  if (name == "truncated_last_byte") return copy_file(valid, out, size - 1), out;
  if (name == "truncated_to_a_fifth") return copy_file(valid, out, size / 5), out;
  if (name == "damaged_frame_chunk") {  // a killed writer's: garbage over the last frame's compressed positions
    haddr_t at = HADDR_UNDEF;
    hsize_t bytes = 0;
    {
      H5File f(valid);
      const hid_t d = H5Dopen2(f.id, "frames/positions", H5P_DEFAULT);
      hsize_t coord[3] = {dims_of(f.id, "frames/time")[0] - 1, 0, 0};
      unsigned mask = 0;
      if (d < 0 || H5Dget_chunk_info_by_coord(d, coord, &mask, &at, &bytes) < 0 || at == HADDR_UNDEF) return "";
      H5Dclose(d);
    }
    copy_file(valid, out);
    std::fstream f(out, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(std::streamoff(at + bytes / 4));
    const std::string junk(size_t(bytes / 2), '\x5a');
    f.write(junk.data(), std::streamsize(junk.size()));
    return out;
  }
  copy_file(valid, out);
  if (name == "bitflip_superblock" || name == "bitflip_everywhere") {
    std::fstream f(out, std::ios::binary | std::ios::in | std::ios::out);
    for (long at = name == "bitflip_superblock" ? 20 : 97; at < (name == "bitflip_superblock" ? 40 : size);
         at += name == "bitflip_superblock" ? 5 : 211) {
      f.seekg(at);
      char c = 0;
      f.read(&c, 1);
      c = char(c ^ 0x5a);
      f.seekp(at);
      f.write(&c, 1);
    }
    return out;
  }
  H5File f(out);
  if (f.id < 0) return "";
  const hid_t id = f.id;
  const uint32_t u99 = 99, one = 1;
  const double nan = std::nan(""), inf = INFINITY;
  if (name == "wrong_format") return set_string_attr(id, "tofu_format", ckpt ? "tofu-recording" : "tofu-checkpoint"), out;
  if (name == "format_not_a_string") return set_attr(id, "/", "tofu_format", H5T_NATIVE_UINT32, &one), out;
  if (name == "format_string_too_long") return set_string_attr(id, "tofu_format", std::string(5000, 'x')), out;
  if (name == "future_version") return set_attr(id, "/", "format_version", H5T_NATIVE_UINT32, &u99), out;
  if (name == "version_wrong_type") {
    const double v = 1.0;
    return set_attr(id, "/", "format_version", H5T_NATIVE_DOUBLE, &v), out;
  }
  if (name == "format_attr_missing") return del_attr(id, "/", "tofu_format"), out;
  if (ckpt) {
    const std::vector<hsize_t> pd = dims_of(id, "positions");
    const hsize_t n = pd[0];
    if (name == "other_mesh") {
      const uint64_t v = n + 1;
      return set_attr(id, "/", "node_count", H5T_NATIVE_UINT64, &v), out;
    }
    if (name == "other_def") {
      const double k = 31;
      return set_attr(id, "/", "material.spring_k", H5T_NATIVE_DOUBLE, &k), out;
    }
    if (name == "nan_positions" || name == "inf_velocities") {
      const char* ds = name == "nan_positions" ? "positions" : "velocities";
      auto v = get_dataset<double>(id, ds, H5T_NATIVE_DOUBLE);
      v[4] = name == "nan_positions" ? nan : inf;
      return put_dataset(id, ds, H5T_NATIVE_DOUBLE, {n, 3}, v.data()), out;
    }
    if (name == "alive_value_2" || name == "hold_unknown") {
      const char* ds = name == "alive_value_2" ? "spring_alive" : "hold";
      auto v = get_dataset<uint8_t>(id, ds, H5T_NATIVE_UINT8);
      v[0] = name == "alive_value_2" ? 2 : 7;
      return put_dataset(id, ds, H5T_NATIVE_UINT8, {hsize_t(v.size())}, v.data()), out;
    }
    if (name == "positions_missing") return del_link(id, "positions"), out;
    if (name == "positions_wrong_rank") {
      auto v = get_dataset<double>(id, "positions", H5T_NATIVE_DOUBLE);
      return put_dataset(id, "positions", H5T_NATIVE_DOUBLE, {3 * n}, v.data()), out;
    }
    if (name == "positions_wrong_type") {
      std::vector<int32_t> v(3 * n, 0);
      return put_dataset(id, "positions", H5T_NATIVE_INT32, {n, 3}, v.data()), out;
    }
    if (name == "positions_wrong_shape") {
      std::vector<double> v(3 * (n + 1), 0.0);
      return put_dataset(id, "positions", H5T_NATIVE_DOUBLE, {n + 1, 3}, v.data()), out;
    }
    if (name == "billion_positions") return put_dataset(id, "positions", H5T_NATIVE_DOUBLE, {1000000000, 3}, nullptr), out;
    if (name == "contacts_missing") return del_link(id, "contacts"), out;
    const hsize_t c = dims_of(id, "contacts/node")[0];
    if (name == "contact_node_out_of_range") {
      if (c == 0) return "";
      auto v = get_dataset<uint32_t>(id, "contacts/node", H5T_NATIVE_UINT32);
      v[0] = uint32_t(n + 5);
      return put_dataset(id, "contacts/node", H5T_NATIVE_UINT32, {c}, v.data()), out;
    }
    if (name == "contacts_more_than_nodes") {
      std::vector<uint32_t> v(n + 1, 0);
      return put_dataset(id, "contacts/node", H5T_NATIVE_UINT32, {n + 1}, v.data()), out;
    }
    if (name == "billion_contacts") return put_dataset(id, "contacts/node", H5T_NATIVE_UINT32, {1000000000}, nullptr), out;
    if (name == "contacts_short_anchor") {
      if (c == 0) return "";
      std::vector<double> v(3 * (c - 1), 0.0);
      return put_dataset(id, "contacts/anchor", H5T_NATIVE_DOUBLE, {c - 1, 3}, v.data()), out;
    }
    if (name == "contact_anchor_nan") {
      if (c == 0) return "";
      auto v = get_dataset<double>(id, "contacts/anchor", H5T_NATIVE_DOUBLE);
      v[0] = nan;
      return put_dataset(id, "contacts/anchor", H5T_NATIVE_DOUBLE, {c, 3}, v.data()), out;
    }
    if (name == "contacts_duplicate_node") {
      if (c < 2) return "";
      auto v = get_dataset<uint32_t>(id, "contacts/node", H5T_NATIVE_UINT32);
      v[1] = v[0];
      return put_dataset(id, "contacts/node", H5T_NATIVE_UINT32, {c}, v.data()), out;
    }
    if (name == "force_history_head_out_of_range")
      return set_attr(id, "/", "force_history_head", H5T_NATIVE_UINT32, &u99), out;
    if (name == "force_history_nan") {
      auto v = get_dataset<double>(id, "force_history", H5T_NATIVE_DOUBLE);
      v[1] = nan;
      return put_dataset(id, "force_history", H5T_NATIVE_DOUBLE, {hsize_t(v.size() / 3), 3}, v.data()), out;
    }
    if (name == "tool_missing") return del_link(id, "tool"), out;
    if (name == "tool_nan_pose") {
      const double p[3] = {0, nan, 0};
      return set_attr(id, "/tool", "pose_position", H5T_NATIVE_DOUBLE, p, 3), out;
    }
    if (name == "tool_zero_quaternion") {
      const double q[4] = {0, 0, 0, 0};
      return set_attr(id, "/tool", "target_orientation", H5T_NATIVE_DOUBLE, q, 4), out;
    }
    if (name == "report_attr_missing") return del_attr(id, "/report", "tick"), out;
    if (name == "report_nan_force") {
      const double fv[3] = {nan, 0, 0};
      return set_attr(id, "/report", "tool_force_filtered", H5T_NATIVE_DOUBLE, fv, 3), out;
    }
    if (name == "guard_missing") return del_link(id, "guard"), out;
    if (name == "guard_nan_budget") return set_attr(id, "/guard", "energy_budget", H5T_NATIVE_DOUBLE, &nan), out;
    if (name == "guard_negative_floor") {
      const double v = -1;
      return set_attr(id, "/guard", "energy_floor", H5T_NATIVE_DOUBLE, &v), out;
    }
    return "";
  }
  // recordings
  const hsize_t n = dims_of(id, "mesh/rest_positions")[0];
  const hsize_t frames = dims_of(id, "frames/time")[0];
  if (name == "mesh_missing") return del_link(id, "mesh"), out;
  if (name == "frames_missing") return del_link(id, "frames"), out;
  if (name == "frames_time_missing") return del_link(id, "frames/time"), out;
  if (name == "rest_positions_wrong_rank") {
    std::vector<double> v(3 * n, 0.0);
    return put_dataset(id, "mesh/rest_positions", H5T_NATIVE_DOUBLE, {3 * n}, v.data()), out;
  }
  if (name == "surface_flags_wrong_length") {
    std::vector<uint8_t> v(n + 1, 0);
    return put_dataset(id, "mesh/surface_flags", H5T_NATIVE_UINT8, {n + 1}, v.data()), out;
  }
  if (name == "frame_positions_wrong_shape") {
    std::vector<double> v(frames * (n + 1) * 3, 0.0);
    return put_dataset(id, "frames/positions", H5T_NATIVE_DOUBLE, {frames, n + 1, 3}, v.data()), out;
  }
  if (name == "tick_wrong_type") {
    std::vector<double> v(frames, 0.0);
    return put_dataset(id, "frames/tick", H5T_NATIVE_DOUBLE, {frames}, v.data()), out;
  }
  if (name == "series_of_unequal_length") {
    std::vector<double> v(frames + 5, 0.0);
    return put_dataset(id, "frames/time", H5T_NATIVE_DOUBLE, {frames + 5}, v.data()), out;
  }
  if (name == "billion_nodes") {
    const hsize_t big = 1000000000;
    put_dataset(id, "mesh/rest_positions", H5T_NATIVE_DOUBLE, {big, 3}, nullptr);
    put_dataset(id, "mesh/surface_flags", H5T_NATIVE_UINT8, {big}, nullptr);
    put_dataset(id, "frames/positions", H5T_NATIVE_DOUBLE, {frames, big, 3}, nullptr);
    return out;
  }
  if (name == "trillion_frames") {
    const hsize_t big = 1000000000000ull;
    const char* series[] = {"frames/time", "frames/tick", "frames/tool_position", "frames/tool_orientation",
                            "frames/force", "frames/force_filtered", "frames/positions", "frames/spring_alive"};
    for (const char* s : series) {
      std::vector<hsize_t> d = dims_of(id, s);
      hid_t t = H5Dopen2(id, s, H5P_DEFAULT);
      hid_t tt = H5Dget_type(t);
      hid_t native = H5Tget_native_type(tt, H5T_DIR_DEFAULT);
      H5Tclose(tt);
      H5Dclose(t);
      d[0] = big;
      put_dataset(id, s, native, d, nullptr);
      H5Tclose(native);
    }
    return out;
  }
  return "";
}
#endif

// ------------------------------------------------------------------- loaders

struct Result {
  std::string status;  // tofu_status_string, or CRASH/HANG/WORLD_CHANGED/NAN_FORCE
  std::string message;
};

Result ok_or(tofu_status s) { return {tofu_status_string(s), s == TOFU_OK ? "" : tofu_last_error()}; }

Result load_mesh(const std::string& path) {
  tofu_mesh_def def = tofu_mesh_def_default();
  tofu_mesh* m = nullptr;
  const tofu_status s = tofu_mesh_build_from_file(path.c_str(), &def, &m);
  Result r = ok_or(s);
  tofu_mesh_destroy(m);
  return r;
}

Result load_scene(const std::string& path) {
  tofu_scene* sc = nullptr;
  const tofu_status s = tofu_scene_load(path.c_str(), &sc);
  Result r = ok_or(s);
  if (s == TOFU_OK) {
    tofu_scene_info info{};
    info.struct_size = sizeof info;
    r = ok_or(tofu_scene_get_info(sc, &info));
  }
  tofu_scene_destroy(sc);
  return r;
}

Result load_device_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tofu_device* dev = nullptr;
  tofu_status s = tofu_device_open("simulated", text.c_str(), &dev);
  if (s != TOFU_OK) return ok_or(s);
  Result r = ok_or(tofu_device_start(dev));
  for (int i = 0; i < 3 && r.status == "TOFU_OK"; ++i) {
    tofu_device_state st{};
    st.struct_size = sizeof st;
    r = ok_or(tofu_device_read_state(dev, &st));
    const double f[3] = {0, 1, 0};
    if (r.status == "TOFU_OK") r = ok_or(tofu_device_write_force(dev, f));
  }
  tofu_device_close(dev);
  return r;
}

Result load_checkpoint(const std::string& path) {
  tofu_mesh* m = small_mesh();
  tofu_world* w = small_world(m);
  const std::vector<unsigned char> before = snapshot(w);
  const tofu_status s = tofu_world_load(w, path.c_str());
  Result r = ok_or(s);
  if (s != TOFU_OK && snapshot(w) != before) r = {"WORLD_CHANGED", "a failed tofu_world_load changed the world"};
  if (s == TOFU_OK) {
    for (int i = 0; i < 6 && r.status == "TOFU_OK"; ++i) {
      r = ok_or(tofu_world_step(w, 1));
      tofu_step_report rep{};
      rep.struct_size = sizeof rep;
      tofu_world_get_report(w, &rep);
      if (!finite(rep.tool_force, 3) || !finite(rep.tool_force_filtered, 3))
        r = {"NAN_FORCE", "the loaded world reports a non-finite force after a tick"};
    }
  }
  tofu_world_destroy(w);
  tofu_mesh_destroy(m);
  return r;
}

Result load_recording(const std::string& path) {
  tofu_recording_reader* rd = nullptr;
  tofu_status s = tofu_recording_open(path.c_str(), &rd);
  if (s != TOFU_OK) return ok_or(s);
  tofu_recording_info info{};
  info.struct_size = sizeof info;
  Result r = ok_or(tofu_recording_get_info(rd, &info));
  const bool small = info.node_count < 10000000 && info.spring_count < 10000000 && info.tet_count < 10000000;
  std::vector<double> rest, pos;
  std::vector<uint32_t> springs, tets;
  std::vector<uint8_t> flags, alive;
  if (small) {
    rest.resize(3 * info.node_count);
    pos.resize(3 * info.node_count);
    springs.resize(2 * info.spring_count);
    tets.resize(4 * info.tet_count);
    flags.resize(info.node_count);
    alive.resize(info.spring_count);
    if (r.status == "TOFU_OK")
      r = ok_or(tofu_recording_read_mesh(rd, rest.data(), springs.data(), tets.data(), flags.data()));
  }
  if (r.status == "TOFU_OK" && info.frame_count > 0) {
    tofu_recording_frame f{};
    f.struct_size = sizeof f;
    f.positions = small ? pos.data() : nullptr;
    f.spring_alive = small ? alive.data() : nullptr;
    r = ok_or(tofu_recording_read_frame(rd, info.frame_count - 1, &f));
  }
  if (r.status == "TOFU_OK") r.message = tofu_recording_reader_note(rd);  // where a damaged file's frames stop
  tofu_recording_reader_close(rd);
  return r;
}

Result run_row(const Row& row, const std::string& path) {
  if (row.kind == "obj" || row.kind == "stl") return load_mesh(path);
  if (row.kind == "scene") return load_scene(path);
  if (row.kind == "device_config") return load_device_config(path);
  if (row.kind == "checkpoint") return load_checkpoint(path);
  if (row.kind == "recording") return load_recording(path);
  return {"UNKNOWN_KIND", row.kind};
}

// Runs the row in a child: a crash or a hang is a result, not the end of the suite.
Result run_isolated(const Row& row, const std::string& path, int timeout_s) {
  int fds[2];
  if (pipe(fds) != 0) return {"HARNESS", "pipe failed"};
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const Result r = run_row(row, path);
    const std::string out = r.status + "\n" + r.message;
    size_t done = 0;
    while (done < out.size()) {
      const ssize_t k = write(fds[1], out.data() + done, out.size() - done);
      if (k <= 0) break;
      done += size_t(k);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  bool hung = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      hung = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, int(left.count())) <= 0) continue;
    char buf[4096];
    const ssize_t k = read(fds[0], buf, sizeof buf);
    if (k <= 0) break;
    text.append(buf, size_t(k));
  }
  close(fds[0]);
  if (hung) kill(pid, SIGKILL);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  if (hung) return {"HANG", "no result after " + std::to_string(timeout_s) + " s"};
  if (WIFSIGNALED(wstatus)) return {"CRASH", "killed by signal " + std::to_string(WTERMSIG(wstatus))};
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
    return {"CRASH", "exit status " + std::to_string(WEXITSTATUS(wstatus)) + " (a sanitizer report?)"};
  const size_t nl = text.find('\n');
  if (nl == std::string::npos) return {"CRASH", "the child said nothing"};
  return {text.substr(0, nl), text.substr(nl + 1)};
}

bool matches(const Row& row, const Result& r) {
  const bool status_ok = row.status == "ANY_ERROR"
                             ? r.status.rfind("TOFU_E_", 0) == 0 && r.status != "TOFU_E_UNSUPPORTED"
                             : r.status == row.status;
  // 'a | b': either substring.
  for (size_t at = 0;;) {
    const size_t bar = row.message.find(" | ", at);
    const std::string want = row.message.substr(at, bar == std::string::npos ? std::string::npos : bar - at);
    if (status_ok && r.message.find(want) != std::string::npos) return true;
    if (bar == std::string::npos) return false;
    at = bar + 3;
  }
}

// Makes special:<name> (the name keeps its extension, which picks the
// reader); returns its path ("" when the name is unknown).
std::string make_special(const std::string& name) {
  const std::string out = work_dir() + "/special_" + name;
  std::remove(out.c_str());
  rmdir(out.c_str());
  const std::string stem = name.substr(0, name.rfind('.'));
  if (stem == "fifo") return mkfifo(out.c_str(), 0644) == 0 ? out : "";
  if (stem == "dev_zero") return symlink("/dev/zero", out.c_str()) == 0 ? out : "";
  if (stem == "directory") return mkdir(out.c_str(), 0755) == 0 ? out : "";
  if (stem == "prism_32000_gon_caps") {  // a valid OBJ of 4.4 MB: two 32,000-gon faces and 32,000 quads
    const int n = 32000;
    FILE* f = std::fopen(out.c_str(), "w");
    if (!f) return "";
    for (double y : {0.0, 0.01})
      for (int i = 0; i < n; ++i)
        std::fprintf(f, "v %.17g %.17g %.17g\n", 0.01 * std::cos(2 * M_PI * i / n), y, 0.01 * std::sin(2 * M_PI * i / n));
    std::fputs("f", f);
    for (int i = 0; i < n; ++i) std::fprintf(f, " %d", i + 1);
    std::fputs("\nf", f);
    for (int i = n - 1; i >= 0; --i) std::fprintf(f, " %d", n + i + 1);
    std::fputs("\n", f);
    for (int i = 0; i < n; ++i) std::fprintf(f, "f %d %d %d %d\n", i + 1, n + i + 1, n + (i + 1) % n + 1, (i + 1) % n + 1);
    return std::fclose(f) == 0 ? out : "";
  }
  if (stem == "prism_8000_gon_fan") {  // the same prism (8,000-gon), caps as fans of slivers, binary STL
    const int n = 8000;
    std::vector<float> tri;
    auto corner = [&](int i, double y) {
      tri.push_back(float(0.01 * std::cos(2 * M_PI * i / n)));
      tri.push_back(float(y));
      tri.push_back(float(0.01 * std::sin(2 * M_PI * i / n)));
    };
    for (int i = 1; i + 1 < n; ++i) corner(0, 0), corner(i, 0), corner(i + 1, 0);
    for (int i = 1; i + 1 < n; ++i) corner(n - 1, 0.01), corner(n - 1 - i, 0.01), corner(n - 2 - i, 0.01);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      corner(i, 0), corner(i, 0.01), corner(j, 0.01);
      corner(i, 0), corner(j, 0.01), corner(j, 0);
    }
    FILE* f = std::fopen(out.c_str(), "wb");
    if (!f) return "";
    const char header[80] = {0};
    const uint32_t count = uint32_t(tri.size() / 9);
    const float normal[3] = {0, 0, 0};
    const uint16_t attr = 0;
    std::fwrite(header, 1, 80, f);
    std::fwrite(&count, 4, 1, f);
    for (uint32_t t = 0; t < count; ++t) {
      std::fwrite(normal, 4, 3, f);
      std::fwrite(&tri[9 * t], 4, 9, f);
      std::fwrite(&attr, 2, 1, f);
    }
    return std::fclose(f) == 0 ? out : "";
  }
  if (stem == "over_limit") {  // sparse: 1 GiB + 1 byte, no block written
    FILE* f = std::fopen(out.c_str(), "wb");
    if (!f) return "";
    const bool ok = ftruncate(fileno(f), (off_t(1) << 30) + 1) == 0;
    std::fclose(f);
    return ok ? out : "";
  }
  return "";
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, GivesItsStatusAndMessage) {
  const Row& row = GetParam();
  std::string path = std::string(TOFU_BAD_INPUTS_DIR) + "/" + row.file;
  if (row.kind == "checkpoint" || row.kind == "recording") {
    tofu_recording_reader* probe = nullptr;
    if (tofu_recording_open("/nonexistent.h5", &probe) == TOFU_E_UNSUPPORTED)
      GTEST_SKIP() << "the HDF5 part is not built";
  }
  if ((row.kind == "scene") && tofu_scene_parse("{}", nullptr, nullptr) == TOFU_E_UNSUPPORTED)
    GTEST_SKIP() << "the scene part is not built";
  if (row.file.rfind("gen:", 0) == 0) {
#ifdef TOFU_TEST_HAVE_HDF5
    path = make_generated(row.kind, row.file.substr(4));
    ASSERT_FALSE(path.empty()) << "catalogue.tsv:" << row.line << ": no recipe for " << row.file;
#else
    GTEST_SKIP() << "generated HDF5 inputs need HDF5";
#endif
  }
  if (row.file.rfind("special:", 0) == 0) {
    path = make_special(row.file.substr(8));
    ASSERT_FALSE(path.empty()) << "catalogue.tsv:" << row.line << ": cannot make " << row.file << ": "
                               << std::strerror(errno);
  }
  const char* t = std::getenv("TOFU_BAD_INPUT_TIMEOUT");
  const Result r = run_isolated(row, path, t ? std::atoi(t) : 120);
  if (row.file.rfind("special:", 0) == 0 && std::remove(path.c_str()) != 0) rmdir(path.c_str());  // a 1 GiB sparse file, a FIFO, ...
  const bool ok = matches(row, r);
  std::ostringstream what;
  what << "catalogue.tsv:" << row.line << " " << row.kind << " " << row.file << "\n  expected " << row.status
       << " with \"" << row.message << "\"\n  got      " << r.status << ": " << r.message;
  if (row.expect == "xfail") {
    if (!ok) GTEST_SKIP() << "expected failure (" << row.note << ")\n" << what.str();
    // Not strict: some rows misbehave only under a sanitizer (make asan).
    std::printf("note: xfail row passes in this build; mark it pass once fixed\n%s\n", what.str().c_str());
    return;
  }
  EXPECT_TRUE(ok) << what.str();
  // A sentence for every failure, and never a crash or a NaN force.
  if (r.status != "TOFU_OK") {
    EXPECT_FALSE(r.message.empty()) << what.str();
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(load_catalogue()),
                         [](const ::testing::TestParamInfo<Row>& i) { return test_name(i.param); });

TEST(BadInputCatalogue, RowsAreWellFormed) {
  const std::vector<Row> rows = load_catalogue();
  ASSERT_GT(rows.size(), 50u);
  // Every row names a kind the test knows and a mark it understands.
  for (const Row& r : rows) {
    EXPECT_TRUE(r.kind == "obj" || r.kind == "stl" || r.kind == "scene" || r.kind == "device_config" ||
                r.kind == "checkpoint" || r.kind == "recording")
        << "line " << r.line;
    EXPECT_TRUE(r.expect == "pass" || r.expect == "xfail") << "line " << r.line;
    if (r.expect == "xfail") {
      EXPECT_FALSE(r.note.empty()) << "line " << r.line << ": an xfail needs a note";
    }
  }
}

}  // namespace
