// Material, Tool, Report and World: tofu_world_* and the checkpoints of
// tofu_io.h (World.save / World.load).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "common.h"
#include "tofu/tofu_io.h"

namespace tofupy {

namespace {

// ---------------------------------------------------------------- models

// A world def with every field of `model` at that model's own defaults.
// -1: the library's default model (tofu_world_def_default()).
tofu_world_def model_def(int model) {
  if (model == TOFU_MODEL_PAPER) {
    tofu_world_def d = tofu_world_def_paper();
    d.material.model = TOFU_MODEL_PAPER;
    return d;
  }
  tofu_world_def d = tofu_world_def_default();
  if (model == TOFU_MODEL_SOLID && d.material.model != TOFU_MODEL_SOLID)
    fail(TOFU_E_UNSUPPORTED,
         "this libtofu has no solid model yet (tofu_world_def_default() is still the paper's): use model='paper'");
  return d;
}

// "paper", "solid", Model.PAPER or 0/1; None: -1 (the library's default).
int model_arg(py::handle obj, const char* name = "model") {
  if (obj.is_none()) return -1;
  return enum_value(obj, name, "Model");
}

// The Material fields, in the order of tofu_material, by their Python names.
struct Field {
  const char* name;
  double tofu_material::*member;
  const char* doc;
};
const Field kFields[] = {
    {"total_mass", &tofu_material::total_mass, "kg, spread over the nodes by volume; 0: from density"},
    {"spring_k", &tofu_material::spring_k, "N/m, every spring (paper model)"},
    {"damping_alpha", &tofu_material::damping_alpha, "alpha of eq 2 (paper model)"},
    {"stretch_limit", &tofu_material::stretch_limit, "l_p of eq 8, > 1 (paper model)"},
    {"friction_static", &tofu_material::friction_static, "static friction coefficient"},
    {"friction_dynamic", &tofu_material::friction_dynamic, "dynamic friction coefficient, <= friction_static"},
    {"density", &tofu_material::density, "kg/m^3, used when total_mass is 0 (solid model)"},
    {"youngs_modulus", &tofu_material::youngs_modulus, "E, Pa (solid model)"},
    {"poisson_ratio", &tofu_material::poisson_ratio, "nu, in [0, 0.5) (solid model)"},
    {"viscosity", &tofu_material::viscosity, "eta, Pa s: Kelvin-Voigt shear viscosity (solid model)"},
    {"fracture_strain", &tofu_material::fracture_strain, "an edge breaks past this tensile strain (solid model)"},
    {"crush_strain", &tofu_material::crush_strain, "... or past this compressive one, in (0, 1) (solid model)"},
    {"absolute_damping", &tofu_material::absolute_damping, "1/s: damping of absolute velocity, c_i = m_i * this"},
    {"fracture_length", &tofu_material::fracture_length,
     "m: the strains scale as sqrt(fracture_length / l0) at an edge of rest length l0 (solid model; 0: no scaling)"},
};

bool same_material(const tofu_material& a, const tofu_material& b) {
  if (a.model != b.model) return false;
  for (const Field& f : kFields)
    if (!(a.*f.member == b.*f.member) && !(std::isnan(a.*f.member) && std::isnan(b.*f.member))) return false;
  return true;
}

// Material(model=..., field=value, ...): the model's defaults, then the
// fields given (None: the model's own).
tofu_material make_material(int model, const py::dict& fields) {
  tofu_material mat = model_def(model).material;
  for (auto item : fields) {
    const std::string key = py::str(item.first);
    if (item.second.is_none()) continue;
    const Field* f = nullptr;
    for (const Field& k : kFields)
      if (key == k.name) f = &k;
    if (!f) {
      std::string names;
      for (const Field& k : kFields) names += std::string(names.empty() ? "" : ", ") + k.name;
      invalid("Material has no field '" + key + "' (its fields: model, " + names + ")");
    }
    mat.*f->member = real(item.second, f->name);
  }
  return mat;
}

[[noreturn]] void frozen(const std::string& what) {
  py::object cls = py::module_::import("libtofu._errors").attr("FrozenError");
  py::object exc = cls(py::str(what));
  PyErr_SetObject(cls.ptr(), exc.ptr());
  throw py::error_already_set();
}

std::string material_repr(const tofu_material& x) {
  std::string s = std::string("Material(model='") + model_name(x.model) + "'";
  for (const Field& f : kFields) {
    const bool paper_only = f.member == &tofu_material::spring_k || f.member == &tofu_material::damping_alpha ||
                            f.member == &tofu_material::stretch_limit;
    const bool solid_only = f.member == &tofu_material::density || f.member == &tofu_material::youngs_modulus ||
                            f.member == &tofu_material::poisson_ratio || f.member == &tofu_material::viscosity ||
                            f.member == &tofu_material::fracture_strain || f.member == &tofu_material::crush_strain ||
                            f.member == &tofu_material::fracture_length;
    if ((x.model == TOFU_MODEL_PAPER && solid_only) || (x.model == TOFU_MODEL_SOLID && paper_only)) continue;
    if (x.model == TOFU_MODEL_PAPER && f.member == &tofu_material::absolute_damping && x.absolute_damping == 0)
      continue;
    s += std::string(", ") + f.name + "=" + fmt(x.*f.member);
  }
  return s + ")";
}

// ----------------------------------------------------------------- world

void step_world(World& w, uint64_t ticks) {
  w.use();
  Busy busy(w.stepping, kSteppedElsewhere);
  if (ticks == 0) {
    check(tofu_world_step(w.world, 0));
    return;
  }
  // Chunks of ticks without the GIL, doubling while a chunk takes under
  // 2 ms, so Ctrl-C (checked between chunks) answers within ~10 ms and the
  // GIL round trip costs nothing next to the ticks.
  // World.cancel() from another thread stops the chunk in progress between
  // two of its ticks (tofu_world_cancel).
  uint64_t done = 0, chunk = 1;
  while (done < ticks) {
    const uint32_t n = uint32_t(std::min<uint64_t>({chunk, ticks - done, UINT32_MAX}));
    tofu_status s;
    std::string msg;
    tofu_step_report before{}, after{};
    before.struct_size = after.struct_size = sizeof before;
    tofu_world_get_report(w.world, &before);
    const auto t0 = std::chrono::steady_clock::now();
    {
      py::gil_scoped_release nogil;
      s = tofu_world_step(w.world, n);
      if (s != TOFU_OK) msg = last_error();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s == TOFU_E_CANCELLED) {
      tofu_world_get_report(w.world, &after);
      fail(s, "World.step cancelled after " + std::to_string(done + (after.tick - before.tick)) + " of " +
                  std::to_string(ticks) + " ticks (World.cancel)");
    }
    if (s != TOFU_OK) fail(s, msg);
    done += n;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (dt < 2e-3 && chunk < (1u << 20))
      chunk *= 2;
    else if (dt > 20e-3 && chunk > 1)
      chunk /= 2;
  }
}

// A live view of the world's state: refused while a Runner's servo thread
// writes into it (docs/python.md, "Threads").
World& live(py::handle self, const char* what) {
  World& w = self.cast<World&>();
  if (w.runner.load()) {
    const bool in_snapshot = std::strcmp(what, "velocities") != 0;
    fail(TOFU_E_STATE, std::string("world.") + what +
                           " is a live view that the running Runner's servo thread writes into: " +
                           (in_snapshot ? std::string("read Runner.snapshot().") + what +
                                              " (a copy from one tick) instead, or stop the Runner first"
                                        : std::string("snapshots carry positions and spring flags, not "
                                                      "velocities; stop the Runner to read them")));
  }
  return w;
}

// Runs a C call on the world without the GIL, the world marked busy.
template <class F>
void with_world_nogil(World& w, F&& f) {
  w.use();
  Busy busy(w.stepping, kSteppedElsewhere);
  tofu_status s;
  std::string msg;
  {
    py::gil_scoped_release nogil;
    s = f(w.world);
    if (s != TOFU_OK) msg = last_error();
  }
  if (s != TOFU_OK) fail(s, msg);
}

}  // namespace

void bind_world(py::module_& m) {
  // ---------------------------------------------------------------- Material
  const tofu_world_def W = tofu_world_def_default();
  py::class_<tofu_material> mat(
      m, "Material",
      "The material of a world, frozen (a World copies it when it is made; change a\n"
      "material with replace(), which gives a new one).\n\n"
      "Material(model=None, **fields): `model` is 'paper' (the paper's spring network,\n"
      "Table 1) or 'solid' (an elastic solid in physical units), None the library's\n"
      "default model; every field not given is that model's default.\n"
      "Material.paper(**fields) and Material.solid(**fields) say it shorter.");
  mat.def(py::init([](py::object model, py::kwargs fields) { return make_material(model_arg(model), fields); }),
          "model"_a = py::none(),
          "Material(model=None, *, total_mass=None, spring_k=None, ...): the model's defaults\n"
          "(None: the library's default model) with the fields given.")
      .def_static(
          "paper", [](py::kwargs fields) { return make_material(TOFU_MODEL_PAPER, fields); },
          "The paper's material (Table 1: 30 g, k = 30 N/m, alpha = 30, l_p = 1.3), with\n"
          "the fields given changed.")
      .def_static(
          "solid", [](py::kwargs fields) { return make_material(TOFU_MODEL_SOLID, fields); },
          "The solid model's material (tofu_world_def_default()), with the fields given\n"
          "changed. Unsupported on a libtofu without the solid model.")
      .def_property(
          "model", [](const tofu_material& x) { return package_attr("Model")(int(x.model)); },
          [](tofu_material&, py::handle) {
            frozen("Material is frozen: make another one with Material(model=...)");
          },
          "Model.PAPER or Model.SOLID");
  for (const Field& f : kFields) {
    const double tofu_material::*member = f.member;
    const std::string name = f.name;
    mat.def_property(
        f.name, [member](const tofu_material& x) { return x.*member; },
        [name](tofu_material&, py::handle) {
          frozen("Material is frozen: a World copies its material when it is made, so changing it could "
                 "not reach the world. Make a new one, m.replace(" + name +
                 "=...), and a World with it: World(mesh, material=...)");
        },
        f.doc);
  }
  mat.def(
         "replace",
         [](const tofu_material& x, py::kwargs fields) {
           if (fields.contains("model"))
             invalid("replace() keeps the model: make Material(model=...) for another one");
           tofu_material out = x;
           for (auto item : fields) {
             const std::string key = py::str(item.first);
             const Field* f = nullptr;
             for (const Field& k : kFields)
               if (key == k.name) f = &k;
             if (!f) invalid("Material has no field '" + key + "'");
             out.*f->member = real(item.second, f->name);
           }
           return out;
         },
         "A copy with the fields given changed: m.replace(spring_k=50).")
      .def("as_dict", [](const tofu_material& x) { return material_dict(x); },
           "The fields as a dict (model by name).")
      .def("__eq__",
           [](const tofu_material& a, py::handle b) {
             return py::isinstance<tofu_material>(b) && same_material(a, b.cast<const tofu_material&>());
           })
      .def("__hash__",
           [](const tofu_material& x) {
             py::list parts;
             parts.append(int(x.model));
             for (const Field& f : kFields) parts.append(x.*f.member);
             return py::hash(py::tuple(parts));
           })
      .def("__repr__", &material_repr)
      .def(py::pickle([](const tofu_material& x) { return material_dict(x); },
                      [](py::dict d) {
                        py::object model = d.attr("pop")("model");
                        return make_material(model_arg(model), d);
                      }));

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
          [](py::object radius, py::object length) {
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = decltype(t.def.shape)(TOFU_TOOL_CYLINDER);
            t.def.radius = real(radius, "radius");
            t.def.length = real(length, "length");
            return t;
          },
          "radius"_a, "length"_a, "A cylinder along +Y from its tip at the origin, m.")
      .def_static(
          "box",
          [](py::object width, py::object depth, py::object length) {
            Tool t{tofu_tool_square_stick(), {}};
            t.def.shape = decltype(t.def.shape)(TOFU_TOOL_BOX);
            t.def.width = real(width, "width");
            t.def.depth = real(depth, "depth");
            t.def.length = real(length, "length");
            return t;
          },
          "width"_a, "depth"_a, "length"_a, "A box: width along local X, depth along Z, length along +Y, m.")
      .def_static(
          "sphere",
          [](py::object radius) {
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = decltype(t.def.shape)(TOFU_TOOL_SPHERE);
            t.def.radius = real(radius, "radius");
            return t;
          },
          "radius"_a, "A sphere of `radius` with its centre at (0, radius, 0).")
      .def_static(
          "convex_hull",
          [](py::object points) {
            auto p = doubles(points, "points", -1, 3);
            Tool t{tofu_tool_round_stick(), {}};
            t.def.shape = decltype(t.def.shape)(TOFU_TOOL_CONVEX_HULL);
            t.points.assign(p.data(), p.data() + p.size());
            return t;
          },
          "points"_a, "The convex hull of points (n, 3) in the tool's local frame (needs libccd).")
      .def_property_readonly("shape", [](const Tool& t) { return package_attr("ToolShape")(int(t.def.shape)); })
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
        std::string s = std::string("Tool.") + tool_shape_name(int(t.def.shape)) + "(";
        switch (int(t.def.shape)) {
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
      .def_readonly("time_contacts", &tofu_step_report::time_contacts, "s of wall time: the tool's move and its contacts")
      .def_readonly("time_substeps", &tofu_step_report::time_substeps, "s of wall time: the integrator's substeps")
      .def_readonly("time_closing_pass", &tofu_step_report::time_closing_pass,
                    "s of wall time: the cuts, the forces and the energy")
      .def_readonly("time_guard", &tofu_step_report::time_guard, "s of wall time: the rollback copy and the tests")
      .def(
          "as_dict",
          [](const tofu_step_report& r) {
            return py::dict("time"_a = r.time, "tick"_a = r.tick, "tool_force"_a = tuple_of(r.tool_force),
                            "tool_force_filtered"_a = tuple_of(r.tool_force_filtered),
                            "contact_count"_a = r.contact_count, "ground_contact_count"_a = r.ground_contact_count,
                            "springs_cut_last_tick"_a = r.springs_cut_last_tick,
                            "springs_alive"_a = r.springs_alive, "kinetic_energy"_a = r.kinetic_energy,
                            "potential_energy"_a = r.potential_energy);
          },
          "The fields as a dict (the results: not the stage times).")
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
      .def(py::init([](py::object mesh, py::object model, py::object time_step, py::object substeps,
                       py::object material, py::object integrator, py::object gravity, py::object ground_height,
                       py::object force_filter_window, py::object features, py::object solver_iterations,
                       py::object solver_tolerance, py::object threads, py::object guard) {
             as<Mesh>(mesh, "mesh", "a Mesh (Mesh.box(), Mesh.from_file(), ...)");
             int mdl = model_arg(model);
             const tofu_material* mat = nullptr;
             if (!material.is_none()) {
               mat = &as<tofu_material>(material, "material", "a Material (Material.paper(), Material.solid())");
               if (mdl < 0)
                 mdl = mat->model;
               else if (mdl != mat->model)
                 invalid(std::string("material is a ") + model_name(mat->model) + " Material but model='" +
                         model_name(mdl) + "': give one of them, or Material(model='" + model_name(mdl) +
                         "', ...)");
             }
             tofu_world_def d = model_def(mdl);
             if (mat) d.material = *mat;
             if (!time_step.is_none()) d.time_step = real(time_step, "time_step");
             if (!substeps.is_none()) d.substeps = count32(substeps, "substeps");
             if (!integrator.is_none()) d.integrator = decltype(d.integrator)(enum_value(integrator, "integrator", "Integrator"));
             if (!gravity.is_none()) {
               const auto g = vec<3>(gravity, "gravity");
               for (int i = 0; i < 3; ++i) d.gravity[i] = g[i];
             }
             if (!ground_height.is_none()) d.ground_height = real(ground_height, "ground_height");
             if (!force_filter_window.is_none())
               d.force_filter_window = count32(force_filter_window, "force_filter_window");
             if (!features.is_none()) {
               const uint32_t f = count32(features, "features");
               if (f & ~uint32_t(TOFU_FEATURE_ALL))
                 invalid("features must be a set of Feature flags (Feature.ALL = " + std::to_string(TOFU_FEATURE_ALL) +
                         "), got " + std::to_string(f));
               d.features = f;
             }
             if (!solver_iterations.is_none()) d.solver_iterations = count32(solver_iterations, "solver_iterations");
             if (!solver_tolerance.is_none()) d.solver_tolerance = real(solver_tolerance, "solver_tolerance");
             if (!threads.is_none()) d.threads = count32(threads, "threads");
             if (!guard.is_none()) d.guard = flag(guard, "guard") ? 1 : 0;
             return create_world(mesh, d);
           }),
           "mesh"_a, py::kw_only(), "model"_a = py::none(), "time_step"_a = py::none(), "substeps"_a = py::none(),
           "material"_a = py::none(), "integrator"_a = py::none(), "gravity"_a = py::none(),
           "ground_height"_a = py::none(), "force_filter_window"_a = py::none(), "features"_a = py::none(),
           "solver_iterations"_a = py::none(), "solver_tolerance"_a = py::none(), "threads"_a = py::none(),
           "guard"_a = py::none(),
           "A world on `mesh` (which it keeps alive). model is 'paper' (the paper's spring\n"
           "network exactly, tofu_world_def_paper()) or 'solid' (tofu_world_def_default());\n"
           "None: the material's model, else the library's default. Every other keyword\n"
           "left None is that model's default: time_step is tau (s), substeps the\n"
           "integration steps per tick (0: as many as the stable step needs), material a\n"
           "Material of that model, integrator an Integrator (or its name), gravity m/s^2,\n"
           "features a Feature set; solver_iterations / solver_tolerance tune XPBD and\n"
           "implicit Euler (0: their defaults); threads: threads the tick runs on (same\n"
           "results); guard: the tick guard (True, the default: a tick that goes\n"
           "non-finite, flies apart or gains energy is rolled back, libtofu.Unstable).")
      .def_property_readonly("mesh", [](const World& w) { return w.mesh; }, "The Mesh of this world.")
      .def_property(
          "tool", [](const World& w) { return w.tool; },
          [](World& w, py::object tool) {
            if (tool.is_none()) {
              check(tofu_world_set_tool(w.use(), nullptr));
            } else {
              Tool& t = as<Tool>(tool, "world.tool",
                                 "a Tool (Tool.round_stick(), Tool.cylinder(radius, length), ...) or None");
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
      .def(
          "step", [](World& w, py::object ticks) { step_world(w, count(ticks, "ticks")); }, "ticks"_a = 1,
          "Advance `ticks` (an integer >= 0) fixed ticks of time_step. Releases the GIL while\n"
          "it runs and answers Ctrl-C (KeyboardInterrupt) between chunks of ticks, and\n"
          "World.cancel() from another thread between two ticks (Cancelled); on an error\n"
          "the ticks before the failing one stay done.")
      .def(
          "cancel", [](World& w) { check(tofu_world_cancel(w.world)); },
          "Stop a step running on another thread: it raises Cancelled between two ticks, the\n"
          "ticks before them done. Made while no step runs, it cancels the next step before\n"
          "its first tick. The one method another thread may call during a step.")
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
            World& w = live(self, "positions");
            return readonly_view(tofu_world_positions(w.world), {py::ssize_t(tofu_world_node_count(w.world)), 3},
                                 self);
          },
          "(n, 3) float64, m (read-only view on the live state; StateError while a Runner runs).")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            World& w = live(self, "velocities");
            return readonly_view(tofu_world_velocities(w.world), {py::ssize_t(tofu_world_node_count(w.world)), 3},
                                 self);
          },
          "(n, 3) float64, m/s (read-only view on the live state; StateError while a Runner runs).")
      .def_property_readonly(
          "masses",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_masses(w.world), {py::ssize_t(tofu_world_node_count(w.world))}, self);
          },
          "(n,) float64, kg: m_i (read-only view; constant for the world's life).")
      .def_property_readonly(
          "damping",
          [](py::object self) {
            World& w = self.cast<World&>();
            return readonly_view(tofu_world_damping(w.world), {py::ssize_t(tofu_world_node_count(w.world))}, self);
          },
          "(n,) float64, N s/m: c_i of eq 2 (read-only view; constant for the world's life).")
      .def_property_readonly(
          "spring_alive",
          [](py::object self) {
            World& w = live(self, "spring_alive");
            return readonly_view(tofu_world_spring_alive(w.world), {py::ssize_t(w.spring_count)}, self);
          },
          "(s,) uint8: 0 for a cut spring (read-only view on the live state; StateError while\n"
          "a Runner runs).")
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
      .def(
          "save",
          [](World& w, py::object path) {
            const std::string p = fspath(path);
            with_world_nogil(w, [&](tofu_world* tw) { return tofu_world_save(tw, p.c_str()); });
          },
          "path"_a,
          "Write a checkpoint (HDF5, tofu_io.h): the world's whole mutable state. A world\n"
          "loaded from it goes on bit for bit as this one would. Unsupported when libtofu\n"
          "was built without HDF5.")
      .def(
          "load",
          [](World& w, py::object path) {
            const std::string p = fspath(path);
            with_world_nogil(w, [&](tofu_world* tw) { return tofu_world_load(tw, p.c_str()); });
          },
          "path"_a,
          "Restore a checkpoint written by save() into this world, which must be made from\n"
          "the same mesh, with the same parameters and the same tool as the saved one (they\n"
          "are checked); on any failure the world is unchanged. Unsupported without HDF5.")
      .def_property_readonly("time_step", [](World& w) { return get_def(w).time_step; }, "tau, s")
      .def_property_readonly("integrator", [](World& w) { return package_attr("Integrator")(int(get_def(w).integrator)); })
      .def_property_readonly("model", [](World& w) { return package_attr("Model")(int(get_def(w).material.model)); },
                             "Model.PAPER or Model.SOLID")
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
          "prefetch", [](World& w, double max_seconds) { check(tofu_world_prefetch(w.use(), max_seconds)); },
          py::arg("max_seconds") = HUGE_VAL,
          "Read the memory the next tick uses into the caches, changing nothing, for at most\n"
          "max_seconds (> 0): a servo loop that sleeps between ticks calls it just before its\n"
          "deadline, so the tick starts with warm caches (tofu_world_prefetch).")
      .def(
          "fragment_count",
          [](World& w) {
            size_t n = 0;
            check(tofu_world_fragment_count(w.use(), &n));
            return n;
          },
          "Connected groups of nodes over alive springs.")
      .def(
          "fragment_sizes",
          [](World& w) {
            size_t n = 0;
            check(tofu_world_fragment_sizes(w.use(), nullptr, 0, &n));
            std::vector<size_t> sizes(n);
            check(tofu_world_fragment_sizes(w.use(), sizes.data(), sizes.size(), &n));
            return sizes;
          },
          "Node counts of the fragments (connected groups of nodes over alive springs), largest first.")
      .def(
          "tet_stats",
          [](World& w) {
            tofu_tet_stats t{};
            t.struct_size = sizeof t;
            check(tofu_world_get_tet_stats(w.use(), &t));
            return py::dict("tet_count"_a = t.tet_count, "intact_count"_a = t.intact_count,
                            "inverted_count"_a = t.inverted_count, "intact_volume_ratio"_a = t.intact_volume_ratio);
          },
          "How much of the object is still whole, as a dict: tet_count, intact_count (tets\n"
          "whose six edges are all alive), inverted_count (of those, inverted now) and\n"
          "intact_volume_ratio (their volume now over at rest; 1: the volume is kept).")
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
      .def_property_readonly("guard", [](World& w) { return get_def(w).guard != 0; },
                             "Whether the tick guard runs (World(guard=...)).")
      .def_property(
          "material", [](World& w) { return get_def(w).material; },
          [](World&, py::handle) {
            frozen("a World's material is fixed when the World is made (its masses, damping and cut "
                   "lengths come from it): make a new World(mesh, material=...)");
          },
          "The Material (frozen) the world was made with.")
      .def_property_readonly("gravity", [](World& w) { return tuple_of(get_def(w).gravity); }, "m/s^2")
      .def_property_readonly("ground_height", [](World& w) { return get_def(w).ground_height; }, "m")
      .def_property_readonly("features", [](World& w) { return package_attr("Feature")(get_def(w).features); })
      .def("__repr__", [](const World& w) {
        return "<libtofu.World nodes=" + std::to_string(tofu_world_node_count(w.world)) + ">";
      });
  made_by<Tool>(m, "Tool", "use Tool.round_stick(), Tool.square_stick(), Tool.diagonal_stick(), "
                           "Tool.cylinder(radius, length), Tool.box(width, depth, length), Tool.sphere(radius) "
                           "or Tool.convex_hull(points)");
  made_by<tofu_step_report>(m, "Report", "read world.report");
}

}  // namespace tofupy
