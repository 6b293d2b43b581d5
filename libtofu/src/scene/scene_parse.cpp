// Reading a scene file (docs/scene-format.md): every key checked, every
// error a TOFU_E_PARSE naming the key path ("tool.radius: must be > 0").
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/abi.h"
#include "core/error.h"
#include "core/json/strict_json.h"
#include "scene/scene.h"
#include "sim/integrators.h"
#include "sim/world_def_check.h"

namespace tofu::scene {
namespace {

using json = tofu::json::Value;
namespace fs = std::filesystem;

using ParseError = tofu::json::Error;
using Obj = tofu::json::Object;  // an object whose keys are all known
using tofu::json::error;
using tofu::json::fmt;
using tofu::json::type_name;

void check_quaternion(const double* q, const std::string& where) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 1e-6)) error(where, "must be a non-zero quaternion (w, x, y, z)");
}

std::string resolve(const std::string& base, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  if (path.is_absolute() || base.empty()) return path.lexically_normal().string();
  return (fs::path(base) / path).lexically_normal().string();
}

void parse_object(const json& j, tofu_scene& s) {
  const Obj o(j, "object", {"shape", "size", "radius", "height", "file", "origin", "place_on_ground",
                            "mass", "spacing", "snap_distance", "relax_iterations", "min_tet_quality"});
  tofu_mesh_def& m = s.mesh;
  const std::string shape = o.string("shape", o.has("file") ? "file" : "box");
  if (shape == "box") m.shape = TOFU_SHAPE_BOX;
  else if (shape == "sphere") m.shape = TOFU_SHAPE_SPHERE;
  else if (shape == "cylinder") m.shape = TOFU_SHAPE_CYLINDER;
  else if (shape == "file") m.shape = TOFU_SHAPE_TRIANGLES;
  else error(o.path("shape"), "must be one of box, sphere, cylinder, file, got \"" + shape + "\"");
  if (m.shape == TOFU_SHAPE_TRIANGLES) {
    if (!o.has("file")) error(o.path("file"), "is needed when object.shape is \"file\"");
    s.mesh_file = resolve(s.base_dir, o.string("file", ""));
    if (s.mesh_file.empty()) error(o.path("file"), "must not be empty");
  } else if (o.has("file")) {
    error(o.path("file"), "only with object.shape \"file\" (the shape is " + shape + ")");
  }
  if (o.has("size") && m.shape != TOFU_SHAPE_BOX) error(o.path("size"), "only for a box");
  if (o.has("radius") && m.shape != TOFU_SHAPE_SPHERE && m.shape != TOFU_SHAPE_CYLINDER)
    error(o.path("radius"), "only for a sphere or a cylinder");
  if (o.has("height") && m.shape != TOFU_SHAPE_CYLINDER) error(o.path("height"), "only for a cylinder");
  o.vector("size", m.size, 3);
  for (int k = 0; k < 3; ++k)
    if (!(m.size[k] > 0)) error(o.path("size") + "[" + std::to_string(k) + "]", "must be > 0 m, got " + fmt(m.size[k]));
  m.radius = o.positive("radius", m.radius, " m");
  m.height = o.positive("height", m.height, " m");
  o.vector("origin", m.origin, 3);
  m.place_on_ground = o.boolean("place_on_ground", m.place_on_ground != 0) ? 1 : 0;
  if (o.has("mass")) s.world.material.total_mass = o.positive("mass", s.world.material.total_mass, " kg");
  m.spacing = o.positive("spacing", m.spacing, " m");
  m.snap_distance = o.non_negative("snap_distance", m.snap_distance, " m");
  m.relax_iterations = o.integer("relax_iterations", m.relax_iterations, 0, 100000);
  m.min_tet_quality = o.in_range("min_tet_quality", m.min_tet_quality, 0.0, 1.0);
}

// "model" picks the material's model (and so the defaults of every other
// key, the integrator's included: scene_model below); each model takes only
// its own keys.
void parse_material(const json& j, tofu_scene& s) {
  const Obj o(j, "material", {"model", "spring_k", "damping_alpha", "stretch_limit", "friction_static",
                              "friction_dynamic", "density", "youngs_modulus", "poisson_ratio", "viscosity",
                              "fracture_strain", "crush_strain", "absolute_damping", "fracture_length"});
  tofu_material& m = s.world.material;
  const bool paper = m.model == TOFU_MODEL_PAPER;
  for (const char* key : {"spring_k", "damping_alpha", "stretch_limit"})
    if (!paper && o.has(key)) error(o.path(key), "is a key of material.model \"paper\" (this material is \"solid\")");
  for (const char* key : {"youngs_modulus", "poisson_ratio", "viscosity", "fracture_strain", "crush_strain",
                          "absolute_damping", "fracture_length"})
    if (paper && o.has(key)) error(o.path(key), "is a key of material.model \"solid\" (this material is \"paper\")");
  // Keys to fields only: the ranges are the world's (check_world below).
  if (paper) {
    m.spring_k = o.number("spring_k", m.spring_k);
    m.damping_alpha = o.number("damping_alpha", m.damping_alpha);
    m.stretch_limit = o.number("stretch_limit", m.stretch_limit);
  } else {
    m.youngs_modulus = o.number("youngs_modulus", m.youngs_modulus);
    m.poisson_ratio = o.number("poisson_ratio", m.poisson_ratio);
    m.viscosity = o.number("viscosity", m.viscosity);
    m.fracture_strain = o.number("fracture_strain", m.fracture_strain);
    m.crush_strain = o.number("crush_strain", m.crush_strain);
    m.absolute_damping = o.number("absolute_damping", m.absolute_damping);
    m.fracture_length = o.number("fracture_length", m.fracture_length);
  }
  if (o.has("density")) {
    m.density = o.number("density", m.density);
    m.total_mass = 0;  // the density gives the mass (object.mass, if also given, wins: parse_object runs after)
  }
  m.friction_static = o.number("friction_static", m.friction_static);
  m.friction_dynamic = o.number("friction_dynamic", m.friction_dynamic);
}

// The scene key of a tofu_world_def field: material.* are the same,
// total_mass is object.mass, the rest live under simulation.
std::string scene_key(const std::string& field) {
  if (field == "material.total_mass") return "object.mass";
  if (field.rfind("material.", 0) == 0) return field;
  return "simulation." + field;
}

// The world's rules, once: tofu_world_create's own check, its sentence
// under the scene's key ("material.youngs_modulus: must be > 0 Pa, got -1").
void check_world(const tofu_world_def& w) {
  DefProblem why;
  if (check_world_def(w, &why) != TOFU_OK) error(scene_key(why.field), why.rule);
}

// The world's defaults are the model's: tofu_world_def_paper() for
// "material": {"model": "paper"}, else tofu_world_def_default() (the solid).
tofu_world_def scene_model(const json& root) {
  if (!root.is_object() || !root.contains("material") || !root["material"].is_object() ||
      !root["material"].contains("model"))
    return tofu_world_def_default();
  const json& model = root["material"]["model"];
  if (model == "paper") return tofu_world_def_paper();
  if (model == "solid") return tofu_world_def_default();
  error("material.model", "must be \"solid\" or \"paper\", got " + model.dump());
  return tofu_world_def_default();
}

void parse_simulation(const json& j, tofu_scene& s) {
  const Obj o(j, "simulation", {"time_step", "substeps", "integrator", "solver_iterations", "solver_tolerance",
                                "gravity", "ground_height", "force_filter_window", "features", "threads",
                                "guard"});
  tofu_world_def& w = s.world;
  w.time_step = o.number("time_step", w.time_step);
  w.substeps = o.integer("substeps", w.substeps, 0, UINT32_MAX);
  const tofu::Integrator* current = tofu::find_integrator(w.integrator);
  const std::string integrator = o.string("integrator", current ? current->name : "exponential");
  if (const tofu::Integrator* row = tofu::find_integrator(integrator.c_str()))
    w.integrator = row->id;
  else
    error(o.path("integrator"), std::string("must be one of ") + tofu::integrator_names() + ", got \"" + integrator +
                                    "\"");
  w.solver_iterations = o.integer("solver_iterations", w.solver_iterations, 0, UINT32_MAX);
  w.solver_tolerance = o.number("solver_tolerance", w.solver_tolerance);
  // A scene names a thread count (the C def's 0 means 1); the upper bound is the world's.
  w.threads = o.integer("threads", w.threads, 0, UINT32_MAX);
  if (w.threads == 0) error(o.path("threads"), "must be >= 1 (the threads a tick may use), got 0");
  w.guard = o.boolean("guard", w.guard != 0) ? 1 : 0;
  o.vector("gravity", w.gravity, 3);
  w.ground_height = o.number("ground_height", w.ground_height);
  w.force_filter_window = o.integer("force_filter_window", w.force_filter_window, 0, UINT32_MAX);
  if (o.has("features")) {
    const Obj f(o.at("features"), o.path("features"), {"cutting", "friction", "ground", "energy", "render_geometry"});
    const std::pair<const char*, uint32_t> bits[] = {{"cutting", TOFU_FEATURE_CUTTING},
                                                     {"friction", TOFU_FEATURE_FRICTION},
                                                     {"ground", TOFU_FEATURE_GROUND},
                                                     {"energy", TOFU_FEATURE_ENERGY},
                                                     {"render_geometry", TOFU_FEATURE_RENDER_GEOMETRY}};
    for (const auto& [key, bit] : bits) {
      if (!f.has(key)) continue;
      if (f.boolean(key, true)) w.features |= bit;
      else w.features &= ~bit;
    }
  }
}

void parse_tool(const json& j, tofu_scene& s) {
  if (j.is_null()) {
    s.has_tool = false;
    return;
  }
  const Obj o(j, "tool", {"preset", "shape", "radius", "width", "depth", "length", "points", "position", "orientation"});
  s.has_tool = true;
  tofu_tool_def& t = s.tool;
  const std::string preset = o.string("preset", o.has("shape") ? "" : "round");
  if (preset == "round") t = tofu_tool_round_stick();
  else if (preset == "square") t = tofu_tool_square_stick();
  else if (preset == "diagonal") t = tofu_tool_diagonal_stick();
  else if (!preset.empty()) error(o.path("preset"), "must be one of round, square, diagonal, got \"" + preset + "\"");
  if (o.has("shape")) {
    const std::string shape = o.string("shape", "");
    if (shape == "cylinder") t.shape = TOFU_TOOL_CYLINDER;
    else if (shape == "box") t.shape = TOFU_TOOL_BOX;
    else if (shape == "sphere") t.shape = TOFU_TOOL_SPHERE;
    else if (shape == "convex_hull") t.shape = TOFU_TOOL_CONVEX_HULL;
    else error(o.path("shape"), "must be one of cylinder, box, sphere, convex_hull, got \"" + shape + "\"");
    if (preset.empty()) {  // a tool from scratch: the round stick's sizes as defaults
      const tofu_tool_def r = tofu_tool_round_stick();
      t.radius = r.radius;
      t.length = r.length;
      t.width = t.depth = 0.006;
    }
  }
  t.struct_size = sizeof(tofu_tool_def);
  // Sizes the shape uses get defaults; any size given must be > 0.
  const bool round = t.shape == TOFU_TOOL_CYLINDER || t.shape == TOFU_TOOL_SPHERE;
  const bool boxy = t.shape == TOFU_TOOL_BOX;
  if (round && !(t.radius > 0)) t.radius = 0.004;
  if (boxy && !(t.width > 0)) t.width = 0.006;
  if (boxy && !(t.depth > 0)) t.depth = 0.006;
  if (!(t.length > 0)) t.length = 0.05;
  if (o.has("radius")) t.radius = o.positive("radius", t.radius, " m");
  if (o.has("width")) t.width = o.positive("width", t.width, " m");
  if (o.has("depth")) t.depth = o.positive("depth", t.depth, " m");
  if (o.has("length")) t.length = o.positive("length", t.length, " m");
  if (t.shape == TOFU_TOOL_CONVEX_HULL) {
    if (!o.has("points")) error(o.path("points"), "is needed for a convex_hull tool");
    const json& p = o.at("points");
    if (!p.is_array() || p.size() < 4) error(o.path("points"), "must be an array of at least 4 points [x, y, z]");
    s.tool_points.resize(3 * p.size());
    for (size_t i = 0; i < p.size(); ++i)
      tofu::json::numbers(p[i], o.path("points") + "[" + std::to_string(i) + "]", &s.tool_points[3 * i], 3);
  } else if (o.has("points")) {
    error(o.path("points"), "only for a convex_hull tool");
  }
  o.vector("position", s.tool_start, 3);
  o.vector("orientation", s.tool_start_orientation, 4);
  check_quaternion(s.tool_start_orientation, o.path("orientation"));
}

Waypoint parse_waypoint(const json& j, const std::string& where) {
  const Obj o(j, where, {"t", "position", "orientation"});
  if (!o.has("t")) error(o.path("t"), "is needed (s)");
  if (!o.has("position")) error(o.path("position"), "is needed (m)");
  Waypoint w;
  w.t = o.non_negative("t", 0, " s");
  o.vector("position", w.position, 3);
  o.vector("orientation", w.orientation, 4);
  check_quaternion(w.orientation, o.path("orientation"));
  return w;
}

void parse_motion(const json& j, tofu_scene& s) {
  if (!j.is_object()) error("motion", std::string("must be an object, got ") + type_name(j));
  if (!j.contains("type")) error("motion.type", "is needed: press, waypoints, device or none");
  if (!j.at("type").is_string()) error("motion.type", "must be a string");
  const std::string type = j.at("type").get<std::string>();
  if (type == "press") {
    // The paper's experiment: from `start`, along `direction` (default
    // straight down) at `speed` until `depth` is covered, then hold.
    const Obj o(j, "motion", {"type", "start", "speed", "depth", "direction", "orientation"});
    Waypoint a;
    a.position[1] = 0.031;
    o.vector("start", a.position, 3);
    o.vector("orientation", a.orientation, 4);
    check_quaternion(a.orientation, o.path("orientation"));
    double dir[3] = {0, -1, 0};
    o.vector("direction", dir, 3);
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (!(len > 1e-12)) error(o.path("direction"), "must not be zero");
    const double speed = o.positive("speed", 0.001, " m/s");
    const double depth = o.non_negative("depth", a.position[1], " m");
    Waypoint b = a;
    b.t = depth / speed;
    for (int k = 0; k < 3; ++k) b.position[k] += depth * dir[k] / len;
    s.motion = TOFU_SCENE_MOTION_WAYPOINTS;
    s.waypoints = {a, b};
  } else if (type == "waypoints") {
    const Obj o(j, "motion", {"type", "waypoints"});
    if (!o.has("waypoints")) error(o.path("waypoints"), "is needed");
    const json& w = o.at("waypoints");
    if (!w.is_array() || w.empty()) error(o.path("waypoints"), "must be a non-empty array");
    for (size_t i = 0; i < w.size(); ++i) {
      const std::string where = o.path("waypoints") + "[" + std::to_string(i) + "]";
      s.waypoints.push_back(parse_waypoint(w[i], where));
      if (i > 0 && s.waypoints[i].t < s.waypoints[i - 1].t) error(where + ".t", "time goes backwards");
    }
    s.motion = TOFU_SCENE_MOTION_WAYPOINTS;
  } else if (type == "device") {
    const Obj o(j, "motion", {"type", "plugin", "config", "force_scale", "send_force"});
    s.device_plugin = o.string("plugin", "");
    if (s.device_plugin.empty()) error(o.path("plugin"), "is needed: a plugin name (\"simulated\") or path");
    // A path (it has a '/') that is relative is the scene file's, like
    // object.file, never the working directory's; made absolute so that it
    // stays a path ("./x.so" must not become the bare name "x.so").
    if (s.device_plugin.find('/') != std::string::npos && !fs::path(s.device_plugin).is_absolute()) {
      std::error_code ec;
      const fs::path base = s.base_dir.empty() ? fs::path(".") : fs::path(s.base_dir);
      const fs::path abs = fs::absolute(base / s.device_plugin, ec);
      if (ec) error(o.path("plugin"), "cannot resolve " + s.device_plugin + ": " + ec.message());
      s.device_plugin = abs.lexically_normal().string();
    }
    if (o.has("config")) {
      if (!o.at("config").is_object()) error(o.path("config"), "must be an object (the plugin's JSON config)");
      s.device_config = o.at("config").dump();
    } else {
      s.device_config = "{}";
    }
    s.force_scale = o.number("force_scale", 1.0);
    s.send_force = o.boolean("send_force", true);
    s.motion = TOFU_SCENE_MOTION_DEVICE;
  } else if (type == "none") {
    const Obj o(j, "motion", {"type"});
    s.motion = TOFU_SCENE_MOTION_NONE;
  } else {
    error("motion.type", "must be one of press, waypoints, device, none, got \"" + type + "\"");
  }
}

// "key": "file" is short for "key": {"file": "file"}.
const json* expand_file_shorthand(const json& j, json& storage) {
  if (!j.is_string()) return &j;
  storage = json::object({{"file", j.get<std::string>()}});
  return &storage;
}

void parse_camera(const json& j, const std::string& where, tofu_camera& c) {
  const Obj o(j, where, {"eye", "target", "up", "fov_y"});
  o.vector("eye", c.eye, 3);
  o.vector("target", c.target, 3);
  o.vector("up", c.up, 3);
  c.fov_y = o.in_range("fov_y", c.fov_y, 1.0, 170.0);
  const double d[3] = {c.eye[0] - c.target[0], c.eye[1] - c.target[1], c.eye[2] - c.target[2]};
  if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0)) error(where + ".eye", "must differ from the target");
}

void parse_color(const Obj& o, const char* key, float* c) {
  if (!o.has(key)) return;
  double v[3];
  o.vector(key, v, 3);
  for (int k = 0; k < 3; ++k) {
    if (!(v[k] >= 0 && v[k] <= 1)) error(o.path(key) + "[" + std::to_string(k) + "]", "must be in [0, 1]");
    c[k] = float(v[k]);
  }
}

void parse_outputs(const json& j, tofu_scene& s) {
  const Obj o(j, "outputs", {"directory", "summary", "force_csv", "recording", "pictures", "checkpoint", "movie"});
  // Outputs go under the current directory unless absolute.
  s.output_dir = resolve("", o.string("directory", "tofu-out"));
  if (s.output_dir.empty()) error(o.path("directory"), "must not be empty");
  const auto in_dir = [&](const std::string& f) { return resolve(s.output_dir, f); };
  if (o.has("summary")) {
    const std::string f = o.string("summary", "");
    if (f.empty()) error(o.path("summary"), "must not be empty");
    s.summary_file = in_dir(f);
  }
  json storage;
  if (o.has("force_csv")) {
    const Obj c(*expand_file_shorthand(o.at("force_csv"), storage), o.path("force_csv"), {"file", "every"});
    s.force_csv.on = true;
    s.force_csv.file = in_dir(c.string("file", "force.csv"));
    s.force_csv.every = c.integer("every", 10, 1, 1000000000);
  }
  if (o.has("recording")) {
    const Obj r(*expand_file_shorthand(o.at("recording"), storage), o.path("recording"),
                {"file", "rate", "compression", "flush_every", "xdmf"});
    s.recording.on = true;
    s.recording.file = in_dir(r.string("file", "recording.h5"));
    s.recording.rate = r.non_negative("rate", 100, " frames/s");
    s.recording.compression = r.integer("compression", 4, 0, 9);
    s.recording.flush_every = r.integer("flush_every", 10, 1, 1000000);
    s.recording.xdmf = r.boolean("xdmf", true);
  }
  if (o.has("pictures")) {
    const Obj p(o.at("pictures"), o.path("pictures"),
                {"prefix", "fps", "times", "first", "last", "width", "height", "camera", "draw_tool",
                 "draw_ground", "object_color", "fracture_color", "tool_color", "ground_color", "background"});
    Pictures& pic = s.pictures;
    pic.on = true;
    pic.prefix = in_dir(p.string("prefix", "frame"));
    pic.fps = p.non_negative("fps", 0, " frames/s");
    if (p.has("times")) {
      const json& t = p.at("times");
      if (!t.is_array()) error(p.path("times"), "must be an array of times (s)");
      for (size_t i = 0; i < t.size(); ++i) {
        if (!t[i].is_number() || !(t[i].get<double>() >= 0))
          error(p.path("times") + "[" + std::to_string(i) + "]", "must be a time >= 0 s");
        pic.times.push_back(t[i].get<double>());
      }
    }
    pic.first = p.boolean("first", true);
    pic.last = p.boolean("last", true);
    pic.render.width = p.integer("width", pic.render.width, 1, 8192);
    pic.render.height = p.integer("height", pic.render.height, 1, 8192);
    if (p.has("camera")) parse_camera(p.at("camera"), p.path("camera"), pic.render.camera);
    pic.render.draw_tool = p.boolean("draw_tool", true) ? 1 : 0;
    pic.render.draw_ground = p.boolean("draw_ground", true) ? 1 : 0;
    parse_color(p, "object_color", pic.render.object_color);
    parse_color(p, "fracture_color", pic.render.fracture_color);
    parse_color(p, "tool_color", pic.render.tool_color);
    parse_color(p, "ground_color", pic.render.ground_color);
    parse_color(p, "background", pic.render.background);
  }
  if (o.has("movie")) {
    const Obj m(*expand_file_shorthand(o.at("movie"), storage), o.path("movie"),
                {"file", "fps", "playback_fps", "width", "height", "camera", "draw_tool", "draw_ground"});
    Movie& mv = s.movie;
    mv.on = true;
    const std::string f = m.string("file", "movie.gif");
    if (f.size() < 5 || f.compare(f.size() - 4, 4, ".gif") != 0)
      error(m.path("file"), "must end in .gif (an animated GIF), got \"" + f + "\"");
    mv.file = in_dir(f);
    mv.fps = m.positive("fps", 2, " frames per simulated second");
    mv.playback_fps = m.in_range("playback_fps", 10, 1, 100);
    mv.render.width = m.integer("width", 320, 16, 4096);
    mv.render.height = m.integer("height", 240, 16, 4096);
    if (m.has("camera")) parse_camera(m.at("camera"), m.path("camera"), mv.render.camera);
    mv.render.draw_tool = m.boolean("draw_tool", true) ? 1 : 0;
    mv.render.draw_ground = m.boolean("draw_ground", true) ? 1 : 0;
  }
  if (o.has("checkpoint")) {
    const Obj c(*expand_file_shorthand(o.at("checkpoint"), storage), o.path("checkpoint"), {"file", "time"});
    s.checkpoint.on = true;
    s.checkpoint.file = in_dir(c.string("file", "checkpoint.h5"));
    s.checkpoint.time = c.has("time") ? c.non_negative("time", 0, " s") : -1;
  }
}

// Two outputs on one path would overwrite each other (the summary over the
// CSV, the CSV over the recording): refused, naming both keys.
void check_output_paths(const tofu_scene& s) {
  std::vector<std::pair<std::string, std::string>> files;  // key, path
  if (!s.summary_file.empty()) files.push_back({"outputs.summary", s.summary_file});
  if (s.force_csv.on) files.push_back({"outputs.force_csv", s.force_csv.file});
  if (s.recording.on) {
    files.push_back({"outputs.recording", s.recording.file});
    if (s.recording.xdmf) files.push_back({"outputs.recording (its XDMF sidecar)", s.recording.file + ".xmf"});
  }
  if (s.checkpoint.on) files.push_back({"outputs.checkpoint", s.checkpoint.file});
  if (s.movie.on) files.push_back({"outputs.movie", s.movie.file});
  for (size_t i = 0; i < files.size(); ++i) {
    for (size_t j = i + 1; j < files.size(); ++j)
      if (files[i].second == files[j].second)
        error(files[j].first, "writes " + files[j].second + ", the same file as " + files[i].first +
                                  ": give each output its own file");
    if (s.pictures.on) {
      // <prefix>_NNNN.png
      const std::string& f = files[i].second;
      const std::string& pre = s.pictures.prefix;
      if (f.size() == pre.size() + 9 && f.compare(0, pre.size(), pre) == 0 && f.compare(f.size() - 4, 4, ".png") == 0 &&
          f[pre.size()] == '_')
        error(files[i].first, "writes " + f + ", a file of outputs.pictures: give each output its own file");
    }
  }
}

json parse_json(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParseError(TOFU_E_PARSE, std::string("scene is not valid JSON: ") + e.what());
  }
}

// One "key.path=value" override (tofu_scene_parse_with): the value is JSON,
// or a string when it does not parse as JSON. Objects on the way are made;
// an index must name an element that exists.
void apply_override(json& root, const std::string& set) {
  const size_t eq = set.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParseError(TOFU_E_PARSE, "override \"" + set + "\": must be key.path=value");
  const std::string key = set.substr(0, eq), text = set.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;
  }
  json* at = &root;
  std::string where;
  size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '[') {
      const size_t close = key.find(']', i);
      const std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        throw ParseError(TOFU_E_PARSE, "override " + key + ": a bad index after " + (where.empty() ? "the start" : where));
      const size_t n = std::stoul(digits);
      if (!at->is_array())
        throw ParseError(TOFU_E_PARSE, "override " + key + ": " + where + " is not an array");
      if (n >= at->size())
        throw ParseError(TOFU_E_PARSE, "override " + key + ": " + where + "[" + digits + "] is out of range (" +
                                           std::to_string(at->size()) + " elements)");
      where += "[" + digits + "]";
      at = &(*at)[n];
      i = close + 1;
      if (i < key.size() && key[i] == '.') ++i;
      continue;
    }
    size_t end = key.find_first_of(".[", i);
    if (end == std::string::npos) end = key.size();
    const std::string name = key.substr(i, end - i);
    if (name.empty()) throw ParseError(TOFU_E_PARSE, "override " + key + ": an empty key");
    if (at->is_null()) *at = json::object();
    if (!at->is_object())
      throw ParseError(TOFU_E_PARSE, "override " + key + ": " + where + " is not an object");
    where = where.empty() ? name : where + "." + name;
    at = &(*at)[name];
    i = end < key.size() && key[end] == '.' ? end + 1 : end;
  }
  *at = value;
}

std::unique_ptr<tofu_scene> parse(const std::string& text, const std::string& base_dir,
                                  const char* const* sets = nullptr, size_t set_count = 0) {
  json root = parse_json(text);
  for (size_t k = 0; k < set_count; ++k) {
    if (!sets[k]) throw ParseError(TOFU_E_PARSE, "override " + std::to_string(k) + " is NULL");
    if (!root.is_object()) break;  // reported below as "scene: must be an object"
    apply_override(root, sets[k]);
  }
  auto s = std::make_unique<tofu_scene>();
  s->base_dir = base_dir;
  s->mesh = tofu_mesh_def_default();
  s->world = scene_model(root);
  s->pictures.render = tofu_render_def_default();
  s->movie.render = tofu_render_def_default();
  s->output_dir = "tofu-out";
  const Obj o(root, "", {"$schema", "format", "version", "name", "description", "object", "material",
                         "simulation", "tool", "motion", "duration", "outputs"});
  if (o.has("format") && o.string("format", "") != "tofu-scene")
    error("format", "must be \"tofu-scene\"");
  if (o.has("version") && o.integer("version", 1, 0, 1000) != 1)
    error("version", "this library reads scene version 1");
  s->name = o.string("name", "scene");
  (void)o.string("description", "");
  (void)o.string("$schema", "");
  if (o.has("material")) parse_material(o.at("material"), *s);
  if (o.has("object")) parse_object(o.at("object"), *s);
  if (o.has("simulation")) parse_simulation(o.at("simulation"), *s);
  check_world(s->world);
  if (o.has("tool")) parse_tool(o.at("tool"), *s);
  else s->has_tool = false;
  if (o.has("motion")) parse_motion(o.at("motion"), *s);
  if (s->motion != TOFU_SCENE_MOTION_NONE && !s->has_tool) error("motion", "needs a tool (the scene has none)");
  if (s->motion == TOFU_SCENE_MOTION_WAYPOINTS) s->duration = s->waypoints.back().t;
  if (o.has("duration")) s->duration = o.positive("duration", 0, " s");
  else if (s->motion != TOFU_SCENE_MOTION_WAYPOINTS) error("duration", "is needed (s) unless the motion is scripted");
  if (!(s->duration > 0)) error("duration", "must be > 0 s (the scripted motion takes no time)");
  if (s->duration / s->world.time_step > 4e9) error("duration", "is more than 4e9 ticks");
  if (o.has("outputs")) parse_outputs(o.at("outputs"), *s);
  check_output_paths(*s);
  if (s->checkpoint.on && s->checkpoint.time > s->duration + 1e-9)
    error("outputs.checkpoint.time", fmt(s->checkpoint.time) + " s is after the end of the run (duration " +
                                         fmt(s->duration) + " s): the checkpoint would never be written");
  if (s->pictures.on && !(s->world.features & TOFU_FEATURE_RENDER_GEOMETRY))
    error("outputs.pictures", "need simulation.features.render_geometry");
  if (s->movie.on && !(s->world.features & TOFU_FEATURE_RENDER_GEOMETRY))
    error("outputs.movie", "needs simulation.features.render_geometry");
  if (s->movie.on && s->movie.fps * s->duration > 20000)
    error("outputs.movie.fps", "would make " + fmt(s->movie.fps * s->duration) + " frames in " + fmt(s->duration) +
                                   " s (at most 20000)");
  if (s->pictures.on && s->pictures.fps * s->duration > 100000)
    error("outputs.pictures.fps", "would make " + fmt(s->pictures.fps * s->duration) +
                                      " pictures in " + fmt(s->duration) + " s (at most 100000)");
  if (s->has_tool) {
    s->tool.points = s->tool_points.empty() ? nullptr : s->tool_points.data();
    s->tool.point_count = s->tool_points.size() / 3;
  }
  // Only now: every key has been checked, so the nesting is the schema's
  // (dump recurses; a hostile file may nest 100000 deep).
  s->json_text = root.dump(2);
  return s;
}

tofu_status finish(std::unique_ptr<tofu_scene> s, tofu_scene** out) {
  *out = s.release();
  return TOFU_OK;
}

}  // namespace

void pose_at(const tofu_scene& s, double t, double position[3], double orientation[4]) {
  const auto& w = s.waypoints;
  if (w.empty()) {
    for (int k = 0; k < 3; ++k) position[k] = s.tool_start[k];
    for (int k = 0; k < 4; ++k) orientation[k] = s.tool_start_orientation[k];
    return;
  }
  size_t i = 0;
  while (i + 1 < w.size() && w[i + 1].t <= t) ++i;
  const Waypoint& a = w[i];
  if (i + 1 == w.size() || t <= a.t) {
    for (int k = 0; k < 3; ++k) position[k] = a.position[k];
    for (int k = 0; k < 4; ++k) orientation[k] = a.orientation[k];
    return;
  }
  const Waypoint& b = w[i + 1];
  const double u = (t - a.t) / (b.t - a.t);
  for (int k = 0; k < 3; ++k) position[k] = a.position[k] + u * (b.position[k] - a.position[k]);
  // Slerp on normalised quaternions, the short way.
  double qa[4], qb[4], na = 0, nb = 0, dot = 0;
  for (int k = 0; k < 4; ++k) na += a.orientation[k] * a.orientation[k], nb += b.orientation[k] * b.orientation[k];
  na = std::sqrt(na);
  nb = std::sqrt(nb);
  for (int k = 0; k < 4; ++k) qa[k] = a.orientation[k] / na, qb[k] = b.orientation[k] / nb, dot += qa[k] * qb[k];
  if (dot < 0) {
    for (double& q : qb) q = -q;
    dot = -dot;
  }
  double wa = 1 - u, wb = u;
  if (dot < 0.9995) {
    const double theta = std::acos(dot), st = std::sin(theta);
    wa = std::sin((1 - u) * theta) / st;
    wb = std::sin(u * theta) / st;
  }
  for (int k = 0; k < 4; ++k) orientation[k] = wa * qa[k] + wb * qb[k];
}

}  // namespace tofu::scene

namespace {
using tofu::scene::ParseError;

// A scene is a few kB; this bounds what a damaged or hostile path can cost.
constexpr long long kMaxSceneBytes = 16ll << 20;

// The paper's experiment (section 3.2) on the default material: the 3 cm
// cube of soft tofu (the solid model, docs/material.md), the 8 mm round
// stick at 1 mm/s from 1 mm above the top to the bottom.
// examples/scenes/paper_cube_press.json is the same press on the paper's model.
const char kDefaultScene[] = R"json({
  "format": "tofu-scene",
  "version": 1,
  "name": "cube press, soft tofu (the paper's section 3.2 on the solid model)",
  "object": {"shape": "box", "size": [0.03, 0.03, 0.03], "spacing": 0.0034},
  "material": {"model": "solid"},
  "simulation": {"time_step": 0.001},
  "tool": {"preset": "round"},
  "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.001, "depth": 0.031},
  "outputs": {
    "directory": "tofu-out",
    "summary": "summary.json",
    "force_csv": {"file": "force.csv", "every": 10},
    "recording": {"file": "recording.h5", "rate": 20},
    "pictures": {"prefix": "cube", "times": [0, 5, 16, 31], "first": false, "last": false,
                 "width": 640, "height": 480},
    "movie": {"file": "press.gif", "fps": 2, "playback_fps": 10, "width": 320, "height": 240}
  }
}
)json";
}  // namespace

extern "C" const char* tofu_scene_default_json(void) { return kDefaultScene; }

extern "C" tofu_status tofu_scene_parse(const char* json, const char* base_dir, tofu_scene** out) {
  return tofu_scene_parse_with(json, base_dir, nullptr, 0, out);
}

extern "C" tofu_status tofu_scene_parse_with(const char* json, const char* base_dir, const char* const* sets,
                                             size_t set_count, tofu_scene** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!json) return fail(TOFU_E_INVALID_ARGUMENT, "json is NULL");
  if (set_count > 0 && !sets) return fail(TOFU_E_INVALID_ARGUMENT, "sets is NULL with set_count %zu", set_count);
  try {
    return tofu::scene::finish(tofu::scene::parse(json, base_dir ? base_dir : "", sets, set_count), out);
  } catch (const ParseError& e) {
    return fail(e.status, "%s", e.what());
  } catch (const std::bad_alloc&) {
    return fail(TOFU_E_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(TOFU_E_PARSE, "scene: %s", e.what());
  }
}

extern "C" tofu_status tofu_scene_load(const char* path, tofu_scene** out) {
  return tofu_scene_load_with(path, nullptr, 0, out);
}

extern "C" tofu_status tofu_scene_load_with(const char* path, const char* const* sets, size_t set_count,
                                            tofu_scene** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL");
  TOFU_GUARD_BEGIN
  // A FIFO would block the open, /dev/zero would be read until memory runs
  // out: only a regular file, of a size checked before it is read.
  struct stat st;
  if (::stat(path, &st) != 0) return fail(TOFU_E_IO, "cannot open scene file %s: %s", path, std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return fail(TOFU_E_IO, "scene file %s is not a regular file", path);
  if (st.st_size > kMaxSceneBytes)
    return fail(TOFU_E_IO, "scene file %s is %lld bytes, more than the %lld a scene may have", path,
                (long long)st.st_size, (long long)kMaxSceneBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(TOFU_E_IO, "cannot open scene file %s: %s", path, std::strerror(errno));
  std::string text(size_t(st.st_size), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  if (in.gcount() != std::streamsize(text.size()))
    return fail(TOFU_E_IO, "cannot read scene file %s (it changed while being read?)", path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  const tofu_status s = tofu_scene_parse_with(text.c_str(), base.empty() ? "." : base.c_str(), sets, set_count, out);
  if (s != TOFU_OK) {
    const std::string why = tofu_last_error();
    return fail(s, "%s: %s", path, why.c_str());
  }
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" void tofu_scene_destroy(tofu_scene* scene) { delete scene; }

extern "C" tofu_status tofu_scene_get_info(const tofu_scene* s, tofu_scene_info* out) {
  using tofu::fail;
  if (!s) return fail(TOFU_E_INVALID_ARGUMENT, "scene is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  tofu_scene_info i{};
  i.struct_size = sizeof i;
  i.name = s->name.c_str();
  i.mesh = s->mesh;
  i.mesh_file = s->mesh_file.empty() ? nullptr : s->mesh_file.c_str();
  i.world = s->world;
  i.has_tool = s->has_tool;
  i.tool = s->tool;
  i.motion = s->motion;
  i.device_plugin = s->device_plugin.empty() ? nullptr : s->device_plugin.c_str();
  i.duration = s->duration;
  i.ticks = uint64_t(std::llround(s->duration / s->world.time_step));
  i.output_directory = s->output_dir.c_str();
  i.has_force_csv = s->force_csv.on;
  i.has_recording = s->recording.on;
  i.has_pictures = s->pictures.on;
  i.has_checkpoint = s->checkpoint.on;
  return tofu::write_out_or_whole(i, "tofu_scene_info", out);
}

extern "C" tofu_status tofu_scene_tool_pose(const tofu_scene* s, double t, double position[3],
                                            double orientation[4]) {
  using tofu::fail;
  if (!s) return fail(TOFU_E_INVALID_ARGUMENT, "scene is NULL");
  if (!position || !orientation) return fail(TOFU_E_INVALID_ARGUMENT, "position or orientation is NULL");
  if (!std::isfinite(t)) return fail(TOFU_E_INVALID_ARGUMENT, "t must be finite");
  if (s->motion != TOFU_SCENE_MOTION_WAYPOINTS)
    return fail(TOFU_E_STATE, "the scene's motion is not scripted (no waypoints)");
  tofu::scene::pose_at(*s, t, position, orientation);
  return TOFU_OK;
}
