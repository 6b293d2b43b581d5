// Running a scene: build only what it names (mesh, world, tool, device,
// recording, renderer), tick from start to end, write the outputs. The one
// tick loop of scenes: tofu-run, Python's Scene.run and Scene.drive, and the
// sweeps all run it (a host keeps its own record through on_tick).
#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/abi.h"
#include "core/error.h"
#include "tofu.hpp"
#include "scene/gif.h"
#include "scene/scene.h"
#include "tofu/tofu_device.h"
#include "tofu/tofu_io.h"
#include "tofu/tofu_render.h"

namespace tofu::scene {
namespace {

struct FileClose {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Prefixes the last error with what was being done, keeps the status.
tofu_status context(tofu_status s, const char* what) {
  if (s == TOFU_OK) return s;
  const std::string why = tofu_last_error();
  return fail(s, "%s: %s", what, why.c_str());
}

// The scene's world on `mesh` with the scene's tool set (not yet placed).
tofu_status new_world(const tofu_scene& s, const tofu_mesh* mesh, tofu::World& out) {
  tofu_world* w = nullptr;
  tofu_status st = tofu_world_create(mesh, &s.world, &w);
  if (st != TOFU_OK) return context(st, "simulation");
  out = tofu::World(w);
  if (s.has_tool && (st = tofu_world_set_tool(w, &s.tool)) != TOFU_OK) return context(st, "tool");
  return TOFU_OK;
}

// Where a run starts the tool: the scripted pose at t = 0, else tool.position.
tofu_status place_tool(const tofu_scene& s, tofu_world* w) {
  if (!s.has_tool) return TOFU_OK;
  double p[3], q[4];
  pose_at(s, 0.0, p, q);
  return context(tofu_world_set_tool_pose(w, p, q), "tool pose");
}

tofu_status build_mesh(const tofu_scene& s, tofu_mesh** out) {
  const tofu_status st = s.mesh_file.empty() ? tofu_mesh_build(&s.mesh, out)
                                             : tofu_mesh_build_from_file(s.mesh_file.c_str(), &s.mesh, out);
  return context(st, "object");
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

tofu_status make_parent(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec) return fail(TOFU_E_IO, "cannot create the directory %s: %s", dir.string().c_str(), ec.message().c_str());
  return TOFU_OK;
}

class Run {
 public:
  Run(const tofu_scene& s, const tofu_scene_run_def& def, tofu_scene_summary& sum)
      : s_(s), def_(def), sum_(sum) {}

  tofu_status go() {
    if (tofu_status st = build(); st != TOFU_OK) return st;
    return loop();
  }

 private:
  std::string out_path(const std::string& resolved) const {
    // A run directory given at run time replaces the scene's directory.
    if (!def_.output_directory) return resolved;
    const std::filesystem::path rel = std::filesystem::path(resolved).lexically_relative(s_.output_dir);
    return (std::filesystem::path(def_.output_directory) / rel).lexically_normal().string();
  }

  tofu_status build() {
    tofu_status st;
    if (def_.world) {  // the caller's world, from where it is
      world_ = def_.world;
    } else {
      tofu_mesh* m = nullptr;
      if ((st = build_mesh(s_, &m)) != TOFU_OK) return st;
      mesh_ = tofu::Mesh(m);
      if ((st = new_world(s_, mesh_.get(), owned_world_)) != TOFU_OK) return st;
      world_ = owned_world_.get();
    }
    tofu_mesh_info info{};
    info.struct_size = sizeof info;
    tofu_mesh_get_info(tofu_world_mesh(world_), &info);
    sum_.node_count = info.node_count;
    sum_.surface_node_count = info.surface_node_count;
    sum_.spring_count = info.spring_count;
    sum_.tet_count = info.tet_count;

    if (s_.has_tool) {
      double p[3], q[4];
      pose_at(s_, 0.0, p, q);
      bool place = !def_.world;
      if (s_.motion == TOFU_SCENE_MOTION_DEVICE) {
        tofu_device* d = nullptr;
        if ((st = tofu_device_open(s_.device_plugin.c_str(), s_.device_config.c_str(), &d)) != TOFU_OK)
          return context(st, "motion.plugin");
        device_ = tofu::Device(d);
        if ((st = tofu_device_start(device_.get())) != TOFU_OK) return context(st, "motion: device start");
        tofu_device_state ds{};
        ds.struct_size = sizeof ds;
        if ((st = tofu_device_read_state(device_.get(), &ds)) != TOFU_OK && st != TOFU_E_DEVICE)
          return context(st, "motion: device read");
        // Until the device gives a good pose the tool stays at the scene's
        // tool.position, as the runner leaves it (docs/devices.md).
        if (st == TOFU_OK) {
          have_device_pose_ = place = true;
          std::memcpy(p, ds.position, sizeof p);
          std::memcpy(q, ds.orientation, sizeof q);
        }
      }
      if (place && (st = tofu_world_set_tool_pose(world_, p, q)) != TOFU_OK) return context(st, "tool pose");
    }
    if (def_.no_outputs) return TOFU_OK;
    if (s_.force_csv.on) {
      const std::string f = out_path(s_.force_csv.file);
      if ((st = make_parent(f)) != TOFU_OK) return context(st, "outputs.force_csv");
      csv_.reset(std::fopen(f.c_str(), "w"));
      if (!csv_) return fail(TOFU_E_IO, "outputs.force_csv: cannot create %s: %s", f.c_str(), std::strerror(errno));
      std::fprintf(csv_.get(),
                   "time_s,tick,tool_x_m,tool_y_m,tool_z_m,force_x_N,force_y_N,force_z_N,"
                   "filtered_x_N,filtered_y_N,filtered_z_N,contacts,springs_alive\n");
    }
    if (s_.recording.on) {
      const std::string f = out_path(s_.recording.file);
      if ((st = make_parent(f)) != TOFU_OK) return context(st, "outputs.recording");
      tofu_recording_def rd = tofu_recording_def_default();
      rd.rate = s_.recording.rate;
      rd.compression = s_.recording.compression;
      rd.flush_every = s_.recording.flush_every;
      rd.write_xdmf = s_.recording.xdmf;
      tofu_recording* r = nullptr;
      st = tofu_recording_create(f.c_str(), world_, &rd, &r);
      if (st == TOFU_E_UNSUPPORTED && def_.skip_unsupported_outputs) sum_.recording_skipped = 1;
      else if (st != TOFU_OK) return context(st, "outputs.recording");
      recording_ = tofu::Recording(r);
      if (r && (st = tofu_recording_set_text(r, "scene_json", s_.json_text.c_str())) != TOFU_OK)
        return context(st, "outputs.recording");
    }
    tofu_renderer* renderer = nullptr;
    if (s_.pictures.on) {
      st = tofu_renderer_create(&s_.pictures.render, &renderer);
      if (st == TOFU_E_UNSUPPORTED && def_.skip_unsupported_outputs) sum_.pictures_skipped = 1;
      else if (st != TOFU_OK) return context(st, "outputs.pictures");
    }
    if (renderer) {
      renderer_ = tofu::Renderer(renderer);
      if ((st = make_parent(out_path(s_.pictures.prefix) + "_")) != TOFU_OK) return context(st, "outputs.pictures");
      if (s_.pictures.first) picture_times_.push_back(0.0);
      for (double t : s_.pictures.times)
        if (t <= s_.duration + 1e-9) picture_times_.push_back(t);
      if (s_.pictures.fps > 0)
        for (uint64_t k = 0; double(k) / s_.pictures.fps <= s_.duration + 1e-9; ++k)
          picture_times_.push_back(double(k) / s_.pictures.fps);
      std::sort(picture_times_.begin(), picture_times_.end());
    }
    if (s_.movie.on) {
      tofu_renderer* mr = nullptr;
      st = tofu_renderer_create(&s_.movie.render, &mr);
      if (st == TOFU_E_UNSUPPORTED && def_.skip_unsupported_outputs) sum_.pictures_skipped = 1;
      else if (st != TOFU_OK) return context(st, "outputs.movie");
      if (mr) {
        movie_renderer_ = tofu::Renderer(mr);
        const std::string f = out_path(s_.movie.file);
        if ((st = make_parent(f)) != TOFU_OK) return context(st, "outputs.movie");
        movie_ = std::make_unique<GifWriter>();
        const uint32_t delay = uint32_t(std::lround(100.0 / s_.movie.playback_fps));
        st = movie_->open(f, s_.movie.render.width, s_.movie.render.height, std::max<uint32_t>(delay, 2));
        if (st == TOFU_E_UNSUPPORTED && def_.skip_unsupported_outputs) {  // built without giflib
          movie_.reset();
          movie_renderer_.reset();
          sum_.pictures_skipped = 1;
        } else if (st != TOFU_OK) {
          return context(st, "outputs.movie");
        }
      }
    }
    if (s_.summary_file.size() && (st = make_parent(out_path(s_.summary_file))) != TOFU_OK)
      return context(st, "outputs.summary");
    return TOFU_OK;
  }

  // A movie frame when its time has come (at most one per tick), and the last tick.
  tofu_status due_movie_frame(double t, bool last) {
    if (!movie_) return TOFU_OK;
    const double next = double(movie_->frames()) / s_.movie.fps;
    const bool due = t + 1e-9 >= next || last;
    if (!due || t <= last_movie_time_) return TOFU_OK;
    last_movie_time_ = t;
    const uint8_t* rgba = nullptr;
    tofu_status st = tofu_renderer_draw(movie_renderer_.get(), world_, s_.has_tool ? &s_.tool : nullptr, &rgba);
    if (st != TOFU_OK) return context(st, "outputs.movie");
    if ((st = movie_->add(rgba)) != TOFU_OK) return context(st, "outputs.movie");
    sum_.movie_frames = movie_->frames();
    return TOFU_OK;
  }

  tofu_status picture(double t) {
    const uint8_t* rgba = nullptr;
    tofu_status st = tofu_renderer_draw(renderer_.get(), world_, s_.has_tool ? &s_.tool : nullptr, &rgba);
    if (st != TOFU_OK) return context(st, "outputs.pictures");
    char name[32];
    std::snprintf(name, sizeof name, "_%04llu.png", (unsigned long long)sum_.pictures_written);
    const std::string f = out_path(s_.pictures.prefix) + name;
    if ((st = tofu_renderer_write_png(renderer_.get(), f.c_str())) != TOFU_OK) return context(st, "outputs.pictures");
    pictures_.push_back({f, t});
    ++sum_.pictures_written;
    return TOFU_OK;
  }

  // Pictures whose time has come (one picture for several times in one tick).
  tofu_status due_pictures(double t, bool last) {
    bool due = false;
    while (next_picture_ < picture_times_.size() && picture_times_[next_picture_] <= t + 1e-9) {
      due = true;
      ++next_picture_;
    }
    if (last && s_.pictures.last && !(due || last_picture_time_ == t)) due = true;
    if (!due) return TOFU_OK;
    last_picture_time_ = t;
    return picture(t);
  }

  // A float column always reads back as a float: "0.0", never "0" (which
  // pandas and friends would take for an integer column).
  static void put_float(std::string& line, double v) {
    char b[40];
    int n = std::snprintf(b, sizeof b, "%.9g", v);
    if (n > 0 && std::isfinite(v) && !std::strpbrk(b, ".eE")) std::snprintf(b + n, sizeof b - size_t(n), ".0");
    line += b;
    line += ',';
  }

  void csv_row(const tofu_step_report& r) {
    double p[3] = {0, 0, 0};
    if (s_.has_tool) tofu_world_get_tool_pose(world_, p, nullptr);
    char head[64];
    std::snprintf(head, sizeof head, "%.6f,%llu,", r.time, (unsigned long long)r.tick);
    std::string line = head;
    for (double v : {p[0], p[1], p[2]}) put_float(line, v);
    for (int k = 0; k < 3; ++k) put_float(line, r.tool_force[k]);
    for (int k = 0; k < 3; ++k) put_float(line, r.tool_force_filtered[k]);
    char tail[64];
    std::snprintf(tail, sizeof tail, "%zu,%zu\n", r.contact_count, r.springs_alive);
    line += tail;
    std::fputs(line.c_str(), csv_.get());
    ++sum_.csv_rows;
  }

  // After the tick that stopped a run early: its last frame recorded, its
  // CSV row written, as at the end.
  tofu_status close_early(uint64_t k, uint64_t ticks, const tofu_step_report& r, double t0) {
    tofu_status st;
    if (recording_ && (st = tofu_recording_add_frame(recording_.get(), world_, 1, nullptr)) != TOFU_OK)
      return context(st, "outputs.recording");
    if (csv_ && k % s_.force_csv.every != 0) csv_row(r);
    if (def_.progress) def_.progress(def_.user, k, ticks, r.time, double(k) / std::max(now() - t0, 1e-9));
    return TOFU_OK;
  }

  tofu_status loop() {
    tofu_world_def wd{};
    wd.struct_size = sizeof wd;
    tofu_world_get_def(world_, &wd);
    const double tau = wd.time_step;  // the world's: a caller's world may be a checkpoint's
    const uint64_t ticks = def_.ticks ? def_.ticks : uint64_t(std::llround(s_.duration / tau));
    tofu_status st;
    tofu_step_report r{};
    r.struct_size = sizeof r;
    tofu_world_get_report(world_, &r);
    const uint64_t tick0 = r.tick;  // 0 for the run's own world
    tofu_status stopped = TOFU_OK;  // what on_tick returned to stop the run
    if (recording_ && (st = tofu_recording_add_frame(recording_.get(), world_, 1, nullptr)) != TOFU_OK)
      return context(st, "outputs.recording");
    if (renderer_ && (st = due_pictures(0.0, false)) != TOFU_OK) return st;
    if ((st = due_movie_frame(0.0, false)) != TOFU_OK) return st;
    if (csv_) csv_row(r);
    bool checkpoint_done = !s_.checkpoint.on || def_.no_outputs;
    double peak_norm = -1;
    const double t0 = now();
    double last_progress = t0;
    for (uint64_t k = 1; k <= ticks; ++k) {
      const double t = double(tick0 + k) * tau;
      if (s_.motion == TOFU_SCENE_MOTION_WAYPOINTS) {
        double p[3], q[4];
        pose_at(s_, t, p, q);
        if ((st = tofu_world_set_tool_pose(world_, p, q)) != TOFU_OK) return context(st, "motion");
      } else if (s_.motion == TOFU_SCENE_MOTION_DEVICE) {
        tofu_device_state ds{};
        ds.struct_size = sizeof ds;
        st = tofu_device_read_state(device_.get(), &ds);
        if (st != TOFU_OK && st != TOFU_E_DEVICE) return context(st, "motion: device read");
        if (st == TOFU_OK) have_device_pose_ = true;
        // A rejected read returns the last good pose; before the first one
        // there is none, and the tool is left where it is.
        if (have_device_pose_ && (st = tofu_world_set_tool_pose(world_, ds.position, ds.orientation)) != TOFU_OK)
          return context(st, "motion: device pose");
      }
      if ((st = tofu_world_step(world_, 1)) != TOFU_OK) {
        const std::string why = tofu_last_error();
        return fail(st, "at t = %.3f s: %s", t, why.c_str());
      }
      tofu_world_get_report(world_, &r);
      sum_.ticks = k;
      sum_.sim_time = r.time;
      if (r.springs_cut_last_tick) {
        if (sum_.springs_cut == 0) sum_.first_cut_time = r.time;
        sum_.springs_cut += r.springs_cut_last_tick;
      }
      const double* f = r.tool_force_filtered;
      const double norm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      if (norm > peak_norm) {
        peak_norm = norm;
        std::memcpy(sum_.peak_force, f, sizeof sum_.peak_force);
      }
      sum_.peak_force_y = std::max(sum_.peak_force_y, f[1]);
      if (device_ && s_.send_force) {
        const double out[3] = {f[0] * s_.force_scale, f[1] * s_.force_scale, f[2] * s_.force_scale};
        tofu_device_write_force(device_.get(), out);  // safety is the host's; errors are counted there
      }
      if (csv_ && (k % s_.force_csv.every == 0 || k == ticks)) csv_row(r);
      if (recording_ && (st = tofu_recording_add_frame(recording_.get(), world_, k == ticks, nullptr)) != TOFU_OK)
        return context(st, "outputs.recording");
      if (renderer_ && (st = due_pictures(r.time, k == ticks)) != TOFU_OK) return st;
      if ((st = due_movie_frame(r.time, k == ticks)) != TOFU_OK) return st;
      if (!checkpoint_done && (s_.checkpoint.time >= 0 ? r.time + 1e-9 >= s_.checkpoint.time : k == ticks)) {
        checkpoint_done = true;
        const std::string cf = out_path(s_.checkpoint.file);
        if ((st = make_parent(cf)) == TOFU_OK) st = tofu_world_save(world_, cf.c_str());
        if (st == TOFU_E_UNSUPPORTED && def_.skip_unsupported_outputs) sum_.checkpoint_skipped = 1;
        else if (st != TOFU_OK) return context(st, "outputs.checkpoint");
      }
      // Stopped early (by on_tick or the cancel flag): the last tick is
      // recorded, then everything is closed and written as at the end.
      if (def_.on_tick && (stopped = def_.on_tick(def_.user, world_, &r)) != TOFU_OK) {
        stopped_at_ = k;
        if (k < ticks && (st = close_early(k, ticks, r, t0)) != TOFU_OK) return st;
        break;
      }
      if (def_.cancel && *def_.cancel && k < ticks) {
        sum_.cancelled = 1;
        if ((st = close_early(k, ticks, r, t0)) != TOFU_OK) return st;
        break;
      }
      if (def_.progress && (k % 64 == 0 || k == ticks)) {
        const double wall = now();
        if (wall - last_progress >= def_.progress_interval || k == ticks) {
          last_progress = wall;
          def_.progress(def_.user, k, ticks, r.time, double(k) / std::max(wall - t0, 1e-9));
        }
      }
    }
    sum_.wall_seconds = now() - t0;
    sum_.ticks_per_second = sum_.wall_seconds > 0 ? double(sum_.ticks) / sum_.wall_seconds : 0;
    std::memcpy(sum_.final_force, r.tool_force_filtered, sizeof sum_.final_force);
    tofu_world_fragment_count(world_, &sum_.fragments);
    if (recording_) {
      sum_.frames_recorded = tofu_recording_frame_count(recording_.get());
      st = tofu_recording_close(recording_.release());
      if (st != TOFU_OK) return context(st, "outputs.recording");
    }
    if (movie_) {
      st = movie_->close();
      movie_.reset();
      if (st != TOFU_OK) return context(st, "outputs.movie");
    }
    if (csv_) {
      // Checked through the close: a full disk shows at the flush or close.
      std::FILE* f = csv_.release();
      const bool bad = std::ferror(f) != 0;
      const int flushed = std::fflush(f);
      const int flush_errno = errno;
      const int closed = std::fclose(f);
      if (bad || flushed != 0 || closed != 0)
        return fail(TOFU_E_IO, "outputs.force_csv: cannot write %s: %s", out_path(s_.force_csv.file).c_str(),
                    std::strerror(flushed != 0 ? flush_errno : errno ? errno : EIO));
    }
    if (!s_.summary_file.empty() && !def_.no_outputs && (st = write_summary()) != TOFU_OK) return st;
    if (stopped != TOFU_OK)
      return fail(stopped, "stopped by on_tick at tick %llu (t = %.3f s) with %s", (unsigned long long)stopped_at_,
                  r.time, tofu_status_string(stopped));
    return TOFU_OK;
  }

  tofu_status write_summary() {
    using json = nlohmann::ordered_json;  // keys in the order written
    json j;
    j["scene"] = s_.name;
    j["library_version"] = tofu_version();
    j["mesh"] = {{"nodes", sum_.node_count}, {"surface_nodes", sum_.surface_node_count},
                 {"springs", sum_.spring_count}, {"tets", sum_.tet_count}};
    j["ticks"] = sum_.ticks;
    j["sim_time_s"] = sum_.sim_time;
    j["wall_seconds"] = sum_.wall_seconds;
    j["ticks_per_second"] = sum_.ticks_per_second;
    j["springs_cut"] = sum_.springs_cut;
    j["first_cut_time_s"] = sum_.first_cut_time;
    j["fragments"] = sum_.fragments;
    j["cancelled"] = sum_.cancelled != 0;
    j["peak_force_N"] = {sum_.peak_force[0], sum_.peak_force[1], sum_.peak_force[2]};
    j["peak_force_y_N"] = sum_.peak_force_y;
    j["final_force_N"] = {sum_.final_force[0], sum_.final_force[1], sum_.final_force[2]};
    json outputs = json::object();
    if (s_.force_csv.on) outputs["force_csv"] = out_path(s_.force_csv.file);
    if (recording_ || sum_.frames_recorded) outputs["recording"] = out_path(s_.recording.file);
    if (s_.checkpoint.on && !sum_.checkpoint_skipped) outputs["checkpoint"] = out_path(s_.checkpoint.file);
    if (sum_.movie_frames)
      outputs["movie"] = {{"file", out_path(s_.movie.file)}, {"frames", sum_.movie_frames},
                          {"frames_per_simulated_second", s_.movie.fps}, {"playback_fps", s_.movie.playback_fps}};
    json pics = json::array();
    for (const auto& p : pictures_) pics.push_back({{"file", p.first}, {"time_s", p.second}});
    outputs["pictures"] = pics;
    j["outputs"] = outputs;
    const std::string f = out_path(s_.summary_file);
    const std::string text = j.dump(2) + "\n";
    // Checked through the close: a full disk shows at the flush or close.
    std::FILE* o = std::fopen(f.c_str(), "w");
    if (!o) return fail(TOFU_E_IO, "outputs.summary: cannot create %s: %s", f.c_str(), std::strerror(errno));
    const size_t written = std::fwrite(text.data(), 1, text.size(), o);
    int why = written == text.size() ? 0 : errno;
    if (std::fflush(o) != 0 && !why) why = errno;
    if (std::fclose(o) != 0 && !why) why = errno;
    if (written != text.size() || why)
      return fail(TOFU_E_IO, "outputs.summary: cannot write %s: %s", f.c_str(), std::strerror(why ? why : EIO));
    return TOFU_OK;
  }

  const tofu_scene& s_;
  const tofu_scene_run_def& def_;
  tofu_scene_summary& sum_;
  // The owners are tofu.hpp's, over the public ABI like the rest of this file.
  tofu::Mesh mesh_;
  tofu::World owned_world_;  // destroyed before the mesh
  tofu_world* world_ = nullptr;  // owned_world_, or the caller's run_def.world
  uint64_t stopped_at_ = 0;
  tofu::Device device_;
  tofu::Recording recording_;
  tofu::Renderer renderer_;
  std::unique_ptr<std::FILE, FileClose> csv_;
  tofu::Renderer movie_renderer_;
  std::unique_ptr<GifWriter> movie_;
  double last_movie_time_ = -1;
  bool have_device_pose_ = false;
  std::vector<double> picture_times_;
  size_t next_picture_ = 0;
  double last_picture_time_ = -1;
  std::vector<std::pair<std::string, double>> pictures_;
};

}  // namespace
}  // namespace tofu::scene

extern "C" tofu_scene_run_def tofu_scene_run_def_default(void) {
  tofu_scene_run_def d{};
  d.struct_size = sizeof d;
  d.progress_interval = 0.1;
  return d;
}

extern "C" tofu_status tofu_scene_build_mesh(const tofu_scene* scene, tofu_mesh** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!scene) return fail(TOFU_E_INVALID_ARGUMENT, "scene is NULL");
  TOFU_GUARD_BEGIN
  return tofu::scene::build_mesh(*scene, out);
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_scene_create_world(const tofu_scene* scene, const tofu_mesh* mesh, tofu_world** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!scene) return fail(TOFU_E_INVALID_ARGUMENT, "scene is NULL");
  if (!mesh) return fail(TOFU_E_INVALID_ARGUMENT, "mesh is NULL: build it with tofu_scene_build_mesh");
  TOFU_GUARD_BEGIN
  tofu::World w;
  if (tofu_status st = tofu::scene::new_world(*scene, mesh, w); st != TOFU_OK) return st;
  if (tofu_status st = tofu::scene::place_tool(*scene, w.get()); st != TOFU_OK) return st;
  *out = w.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_scene_run(const tofu_scene* scene, const tofu_scene_run_def* def,
                                      tofu_scene_summary* out) {
  using tofu::fail;
  if (!scene) return fail(TOFU_E_INVALID_ARGUMENT, "scene is NULL");
  tofu_scene_run_def d{};  // NULL: the defaults; an older caller's smaller def: the defaults past its size
  if (tofu_status s = tofu::read_def(def, tofu_scene_run_def_default(), "tofu_scene_run_def", &d); s != TOFU_OK)
    return s;
  if (!(d.progress_interval >= 0)) return fail(TOFU_E_INVALID_ARGUMENT, "progress_interval must be >= 0 s");
  if (out && tofu::caller_struct_size(out) != 0 && tofu::caller_struct_size(out) < sizeof(uint32_t))
    return fail(TOFU_E_INVALID_ARGUMENT, "tofu_scene_summary.struct_size is %u: set it to sizeof(tofu_scene_summary)",
                tofu::caller_struct_size(out));
  tofu_scene_summary sum{};
  sum.struct_size = sizeof sum;
  sum.first_cut_time = -1;
  tofu_status st;
  TOFU_GUARD_BEGIN
  tofu::scene::Run run(*scene, d, sum);
  st = run.go();
  TOFU_GUARD_END
  if (out) tofu::write_out_or_whole(sum, "tofu_scene_summary", out);
  return st;
}
