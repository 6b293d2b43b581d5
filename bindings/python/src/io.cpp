// Recording, RecordingReader (tofu_io.h) and Renderer, Camera, write_png
// (tofu_render.h). Both parts are optional in libtofu: without them every
// call raises Unsupported with the library's sentence saying how to build
// them; has_part("io") / has_part("render") tell beforehand.
#include "common.h"
#include "tofu/tofu_io.h"
#include "tofu/tofu_render.h"

namespace tofupy {

namespace {

// Runs `f` without the GIL, then raises its failure.
template <class F>
void nogil(F&& f) {
  tofu_status s;
  std::string msg;
  {
    py::gil_scoped_release release;
    s = f();
    if (s != TOFU_OK) msg = last_error();
  }
  if (s != TOFU_OK) fail(s, msg);
}

// --------------------------------------------------------------- recording

struct Recording {
  tofu_recording* rec = nullptr;
  py::object world_obj;
  std::string path;
  Recording() = default;
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;
  ~Recording() {
    if (rec) tofu_recording_close(rec);
  }
  tofu_recording* use() {
    if (!rec) fail(TOFU_E_STATE, "the recording is closed");
    return rec;
  }
  void close() {
    if (!rec) return;
    tofu_recording* r = rec;
    rec = nullptr;
    nogil([&] { return tofu_recording_close(r); });
  }
};

struct Reader {
  tofu_recording_reader* reader = nullptr;
  tofu_recording_info info{};
  std::string path;
  Reader() = default;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() { tofu_recording_reader_close(reader); }
  const tofu_recording_reader* use() const {
    if (!reader) fail(TOFU_E_STATE, "the recording reader is closed");
    return reader;
  }
};

py::dict read_frame(const Reader& r, uint64_t index, bool positions, bool spring_alive) {
  const tofu_recording_reader* rd = r.use();
  tofu_recording_frame f{};
  f.struct_size = sizeof f;
  py::array_t<double> x;
  py::array_t<uint8_t> alive;
  if (positions) {
    x = py::array_t<double>({py::ssize_t(r.info.node_count), py::ssize_t(3)});
    f.positions = x.mutable_data();
  }
  if (spring_alive) {
    alive = py::array_t<uint8_t>(py::ssize_t(r.info.spring_count));
    f.spring_alive = alive.mutable_data();
  }
  nogil([&] { return tofu_recording_read_frame(rd, index, &f); });
  py::dict out("index"_a = index, "time"_a = f.time, "tick"_a = f.tick,
               "tool_position"_a = tuple_of(f.tool_position), "tool_orientation"_a = tuple_of(f.tool_orientation),
               "force"_a = tuple_of(f.force), "force_filtered"_a = tuple_of(f.force_filtered));
  out["positions"] = positions ? py::object(x) : py::object(py::none());
  out["spring_alive"] = spring_alive ? py::object(alive) : py::object(py::none());
  return out;
}

// ---------------------------------------------------------------- renderer

struct Renderer {
  tofu_renderer* renderer = nullptr;
  tofu_render_def def{};
  std::atomic<int> busy{0};
  bool drawn = false;
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer() { tofu_renderer_destroy(renderer); }
  tofu_renderer* use() {
    if (!renderer) fail(TOFU_E_STATE, "the renderer is closed");
    return renderer;
  }
};

std::array<float, 3> color(py::handle obj, const char* name) {
  const auto c = vec<3>(obj, name);
  for (double v : c)
    if (!(v >= 0 && v <= 1)) invalid(std::string(name) + " must be linear RGB values in [0, 1], got " + fmt(v));
  return {float(c[0]), float(c[1]), float(c[2])};
}

tofu_camera camera_of(py::handle eye, py::handle target, py::handle up, py::handle fov_y,
                      const tofu_camera& base) {
  tofu_camera c = base;
  if (!eye.is_none()) {
    const auto v = vec<3>(eye, "eye");
    std::copy(v.begin(), v.end(), c.eye);
  }
  if (!target.is_none()) {
    const auto v = vec<3>(target, "target");
    std::copy(v.begin(), v.end(), c.target);
  }
  if (!up.is_none()) {
    const auto v = vec<3>(up, "up");
    std::copy(v.begin(), v.end(), c.up);
  }
  if (!fov_y.is_none()) c.fov_y = real(fov_y, "fov_y");
  return c;
}

// An image as the (height, width, 3 or 4) uint8 array write_png wants.
py::array_t<uint8_t, py::array::c_style> image_arg(py::handle obj) {
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    invalid("image must be an array of shape (height, width, 3 or 4), got " + describe(obj));
  }
  if (a.dtype().kind() != 'u' || a.itemsize() != 1)
    invalid("image must be uint8 (0..255), got dtype " + py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
    invalid("image must have shape (height, width, 3 or 4)");
  return py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

void write_png(const std::string& path, py::handle image) {
  auto a = image_arg(image);
  const size_t h = size_t(a.shape(0)), w = size_t(a.shape(1)), ch = size_t(a.shape(2));
  std::vector<uint8_t> rgba;
  const uint8_t* data = a.data();
  if (ch == 3) {
    rgba.resize(h * w * 4);
    for (size_t i = 0; i < h * w; ++i) {
      std::memcpy(&rgba[4 * i], data + 3 * i, 3);
      rgba[4 * i + 3] = 255;
    }
    data = rgba.data();
  }
  if (h > UINT32_MAX || w > UINT32_MAX) invalid("image is too large for a PNG");
  nogil([&] { return tofu_write_png(path.c_str(), data, uint32_t(w), uint32_t(h)); });
}

py::dict camera_dict(const tofu_camera& c) {
  return py::dict("eye"_a = tuple_of(c.eye), "target"_a = tuple_of(c.target), "up"_a = tuple_of(c.up),
                  "fov_y"_a = c.fov_y);
}

}  // namespace

void bind_io(py::module_& m) {
  m.def(
      "has_part",
      [](py::object name_obj) {
        const std::string name = py::isinstance<py::str>(name_obj) ? name_obj.cast<std::string>() : "";
        tofu_status s;
        if (name == "io") {
          tofu_recording_reader* r = nullptr;
          s = tofu_recording_open(nullptr, &r);
        } else if (name == "render") {
          s = tofu_write_png(nullptr, nullptr, 0, 0);
        } else if (name == "scene") {
          tofu_scene* sc = nullptr;
          s = tofu_scene_parse(nullptr, nullptr, &sc);
        } else {
          invalid("has_part: name must be 'io' (HDF5 recordings and checkpoints), 'render' (the "
                  "off-screen renderer) or 'scene' (JSON scenes), got " + describe(name_obj));
        }
        return s != TOFU_E_UNSUPPORTED;
      },
      "name"_a,
      "Whether this libtofu was built with an optional part: 'io' (HDF5 recordings and\n"
      "checkpoints, TOFU_WITH_HDF5), 'render' (the off-screen renderer, TOFU_WITH_OSMESA)\n"
      "or 'scene' (JSON scenes). Without it, its calls raise Unsupported.");

  // --------------------------------------------------------------- Recording
  const tofu_recording_def RD = tofu_recording_def_default();
  py::class_<Recording>(m, "Recording",
                        "An HDF5 recording being written (tofu_io.h): the mesh and the world's\n"
                        "parameters, then one frame per add_frame() when the rate asks for one.\n"
                        "A context manager that closes it (which writes the XDMF sidecar that\n"
                        "ParaView opens). Read it back with RecordingReader.")
      .def(py::init([](py::object path, py::object world, py::object rate, py::object compression,
                       py::object flush_every, py::object xdmf) {
             World& w = as<World>(world, "world", "a World");
             auto r = std::make_unique<Recording>();
             r->path = fspath(path);
             tofu_recording_def d = tofu_recording_def_default();
             d.rate = real(rate, "rate");
             d.compression = count32(compression, "compression", 0, 9);
             d.flush_every = count32(flush_every, "flush_every", 1);
             d.write_xdmf = flag(xdmf, "xdmf") ? 1 : 0;
             tofu_world* tw = w.use();
             Busy busy(w.stepping, kSteppedElsewhere);
             nogil([&] { return tofu_recording_create(r->path.c_str(), tw, &d, &r->rec); });
             r->world_obj = world;
             return r;
           }),
           "path"_a, "world"_a, py::kw_only(), "rate"_a = RD.rate, "compression"_a = RD.compression,
           "flush_every"_a = RD.flush_every, "xdmf"_a = bool(RD.write_xdmf),
           "Create (truncate) `path` and write the mesh and parameters of `world`. rate:\n"
           "frames per simulated second (0: every add_frame); compression: gzip level 0..9;\n"
           "flush_every: frames between flushes to disk; xdmf: also write <path>.xmf.")
      .def(
          "add_frame",
          [](Recording& r, py::object force) {
            tofu_recording* rec = r.use();
            World& w = r.world_obj.cast<World&>();
            tofu_world* tw = w.use();
            const int f = flag(force, "force") ? 1 : 0;
            Busy busy(w.stepping, kSteppedElsewhere);
            int written = 0;
            nogil([&] { return tofu_recording_add_frame(rec, tw, f, &written); });
            return written != 0;
          },
          "force"_a = false,
          "Append the world's current state as a frame if the rate asks for one (the\n"
          "first call always does; force=True always). Returns whether a frame was added.")
      .def(
          "set_text",
          [](Recording& r, py::object name, py::object text) {
            tofu_recording* rec = r.use();
            if (!py::isinstance<py::str>(name)) invalid("name must be a str, got " + describe(name));
            if (!py::isinstance<py::str>(text)) invalid("text must be a str, got " + describe(text));
            const std::string n = name.cast<std::string>(), t = text.cast<std::string>();
            nogil([&] { return tofu_recording_set_text(rec, n.c_str(), t.c_str()); });
          },
          "name"_a, "text"_a,
          "Store a text as the dataset /metadata/<name> (letters, digits, '_', '-', '.'),\n"
          "once per name; a scene run stores its scene as /metadata/scene_json.")
      .def("flush", [](Recording& r) { tofu_recording* rec = r.use(); nogil([&] { return tofu_recording_flush(rec); }); })
      .def_property_readonly("frame_count", [](Recording& r) { return tofu_recording_frame_count(r.use()); })
      .def_property_readonly("path", [](const Recording& r) { return py::module_::import("os").attr("fsdecode")(py::bytes(r.path)); })
      .def_property_readonly("world", [](const Recording& r) { return r.world_obj; })
      .def_property_readonly("closed", [](const Recording& r) { return r.rec == nullptr; })
      .def("close", &Recording::close, "Flush, write the XDMF sidecar and close (again: nothing).")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Recording& r, py::args) { r.close(); })
      .def("__repr__", [](const Recording& r) {
        return "<libtofu.Recording " + r.path + (r.rec ? "" : " closed") + ">";
      });

  py::class_<Reader>(m, "RecordingReader",
                     "A recording read back (tofu_io.h): info, mesh(), and frames by index\n"
                     "(reader[i], negative from the end; iterating gives every frame). Each frame\n"
                     "is a dict: index, time, tick, positions (n, 3), spring_alive (s,),\n"
                     "tool_position, tool_orientation, force (eq 6), force_filtered (eq 7).")
      .def(py::init([](py::object path) {
             auto r = std::make_unique<Reader>();
             r->path = fspath(path);
             nogil([&] { return tofu_recording_open(r->path.c_str(), &r->reader); });
             r->info.struct_size = sizeof r->info;
             check(tofu_recording_get_info(r->reader, &r->info));
             return r;
           }),
           "path"_a, "Open a recording written by Recording or by a scene's outputs.recording.")
      .def_property_readonly(
          "info",
          [](const Reader& r) {
            const tofu_recording_info& i = r.info;
            return py::dict("node_count"_a = i.node_count, "spring_count"_a = i.spring_count,
                            "tet_count"_a = i.tet_count, "frame_count"_a = i.frame_count, "rate"_a = i.rate,
                            "time_step"_a = i.time_step, "library_version"_a = i.library_version,
                            "format_version"_a = i.format_version, "frames_in_file"_a = i.frames_in_file);
          },
          "node_count, spring_count, tet_count, frame_count, rate (frames per simulated s),\n"
          "time_step, library_version, format_version, frames_in_file (more than frame_count when\n"
          "the frames stop at one a killed writer left damaged: see note).")
      .def_property_readonly("frame_count", [](const Reader& r) { return r.info.frame_count; })
      .def_property_readonly(
          "note", [](const Reader& r) { return std::string(tofu_recording_reader_note(r.use())); },
          "Where and why the frames stop short of those the file declares ('' if they do not).")
      .def(
          "mesh",
          [](const Reader& r) {
            const tofu_recording_reader* rd = r.use();
            const tofu_recording_info& i = r.info;
            py::array_t<double> x({py::ssize_t(i.node_count), py::ssize_t(3)});
            py::array_t<uint32_t> springs({py::ssize_t(i.spring_count), py::ssize_t(2)});
            py::array_t<uint32_t> tets({py::ssize_t(i.tet_count), py::ssize_t(4)});
            py::array_t<uint8_t> surface(py::ssize_t(i.node_count));
            double* px = x.mutable_data();
            uint32_t *ps = springs.mutable_data(), *pt = tets.mutable_data();
            uint8_t* pf = surface.mutable_data();
            nogil([&] { return tofu_recording_read_mesh(rd, px, ps, pt, pf); });
            return py::dict("rest_positions"_a = x, "springs"_a = springs, "tets"_a = tets, "surface_flags"_a = surface);
          },
          "The recorded mesh as a dict of arrays: rest_positions (n, 3), springs (s, 2),\n"
          "tets (t, 4), surface_flags (n,).")
      .def(
          "frame",
          [](const Reader& r, py::object index, py::object positions, py::object spring_alive) {
            const int64_t n = int64_t(r.info.frame_count);
            if (n == 0) invalid("the recording has no frames");
            int64_t i = integer(index, "index", -n, n - 1);
            if (i < 0) i += n;
            return read_frame(r, uint64_t(i), flag(positions, "positions"), flag(spring_alive, "spring_alive"));
          },
          "index"_a, py::kw_only(), "positions"_a = true, "spring_alive"_a = true,
          "Frame `index` (negative: from the end) as a dict; positions=False or\n"
          "spring_alive=False skip reading those arrays (None in the dict).")
      .def("__len__", [](const Reader& r) { return r.info.frame_count; })
      .def("__getitem__",
           [](const Reader& r, py::object index) {
             const int64_t n = int64_t(r.info.frame_count);
             PyObject* o = index.ptr();
             if (PyBool_Check(o) || !PyIndex_Check(o))
               invalid("a recording is indexed by an integer frame number, got " + describe(index));
             int overflow = 0;
             long long i = PyLong_AsLongLongAndOverflow(py::reinterpret_steal<py::object>(PyNumber_Index(o)).ptr(),
                                                        &overflow);
             if (overflow || i < -n || i >= n) {
               py::object cls = py::module_::import("libtofu._errors").attr("OutOfRange");
               py::object exc = cls(py::str("frame " + py::str(index).cast<std::string>() +
                                            " is out of range: the recording has " + std::to_string(n) + " frames"));
               PyErr_SetObject(cls.ptr(), exc.ptr());
               throw py::error_already_set();
             }
             if (i < 0) i += n;
             return read_frame(r, uint64_t(i), true, true);
           })
      .def_property_readonly("path", [](const Reader& r) { return py::module_::import("os").attr("fsdecode")(py::bytes(r.path)); })
      .def_property_readonly("closed", [](const Reader& r) { return r.reader == nullptr; })
      .def("close", [](Reader& r) {
        tofu_recording_reader_close(r.reader);
        r.reader = nullptr;
      })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Reader& r, py::args) {
        tofu_recording_reader_close(r.reader);
        r.reader = nullptr;
      })
      .def("__repr__", [](const Reader& r) {
        return "<libtofu.RecordingReader " + r.path + " frames=" + std::to_string(r.info.frame_count) + ">";
      });

  // ---------------------------------------------------------------- Renderer
  const tofu_render_def RDEF = tofu_render_def_default();
  py::class_<tofu_camera>(m, "Camera",
                          "Where a Renderer looks from (read-only; make another to move it): eye and\n"
                          "target (m, world frame), up, fov_y (degrees, vertical).")
      .def(py::init([](py::object eye, py::object target, py::object up, py::object fov_y) {
             return camera_of(eye, target, up, fov_y, tofu_render_def_default().camera);
           }),
           py::kw_only(), "eye"_a = py::none(), "target"_a = py::none(), "up"_a = py::none(), "fov_y"_a = py::none(),
           "Any field left None is the default camera's (front, right and above the paper's\n"
           "3 cm cube).")
      .def_property_readonly("eye", [](const tofu_camera& c) { return tuple_of(c.eye); })
      .def_property_readonly("target", [](const tofu_camera& c) { return tuple_of(c.target); })
      .def_property_readonly("up", [](const tofu_camera& c) { return tuple_of(c.up); })
      .def_property_readonly("fov_y", [](const tofu_camera& c) { return c.fov_y; })
      .def("as_dict", &camera_dict)
      .def("__repr__", [](const tofu_camera& c) {
        return "Camera(eye=(" + fmt(c.eye[0]) + ", " + fmt(c.eye[1]) + ", " + fmt(c.eye[2]) + "), target=(" +
               fmt(c.target[0]) + ", " + fmt(c.target[1]) + ", " + fmt(c.target[2]) + "), fov_y=" + fmt(c.fov_y) +
               ")";
      });

  py::class_<Renderer>(m, "Renderer",
                       "An off-screen renderer (OSMesa, tofu_render.h), like mujoco.Renderer:\n"
                       "render(world) draws the world's visible surface (outer and fracture faces),\n"
                       "its tool and the ground, and returns the picture as a numpy array\n"
                       "(height, width, 3) uint8, top row first. A context manager that frees it.")
      .def(py::init([](py::object width, py::object height, py::object camera, py::object object_color,
                       py::object fracture_color, py::object tool_color, py::object ground_color,
                       py::object background, py::object draw_tool, py::object draw_ground) {
             auto r = std::make_unique<Renderer>();
             tofu_render_def d = tofu_render_def_default();
             d.width = count32(width, "width", 1, 8192);
             d.height = count32(height, "height", 1, 8192);
             if (!camera.is_none()) d.camera = as<tofu_camera>(camera, "camera", "a Camera");
             auto set = [](py::handle o, const char* name, float* dst) {
               if (o.is_none()) return;
               const auto c = color(o, name);
               std::copy(c.begin(), c.end(), dst);
             };
             set(object_color, "object_color", d.object_color);
             set(fracture_color, "fracture_color", d.fracture_color);
             set(tool_color, "tool_color", d.tool_color);
             set(ground_color, "ground_color", d.ground_color);
             set(background, "background", d.background);
             d.draw_tool = flag(draw_tool, "draw_tool") ? 1 : 0;
             d.draw_ground = flag(draw_ground, "draw_ground") ? 1 : 0;
             r->def = d;
             nogil([&] { return tofu_renderer_create(&d, &r->renderer); });
             return r;
           }),
           "width"_a = RDEF.width, "height"_a = RDEF.height, py::kw_only(), "camera"_a = py::none(),
           "object_color"_a = py::none(), "fracture_color"_a = py::none(), "tool_color"_a = py::none(),
           "ground_color"_a = py::none(), "background"_a = py::none(), "draw_tool"_a = bool(RDEF.draw_tool),
           "draw_ground"_a = bool(RDEF.draw_ground),
           "width and height in pixels (1..8192); camera a Camera (None: the default view\n"
           "of the paper's cube); the colours linear RGB in [0, 1] (None: the defaults).\n"
           "Unsupported when libtofu was built without OSMesa.")
      .def_property_readonly("width", [](const Renderer& r) { return r.def.width; })
      .def_property_readonly("height", [](const Renderer& r) { return r.def.height; })
      .def_property(
          "camera", [](const Renderer& r) { return r.def.camera; },
          [](Renderer& r, py::object camera) {
            const tofu_camera& c = as<tofu_camera>(camera, "camera", "a Camera(eye=..., target=..., up=..., fov_y=...)");
            check(tofu_renderer_set_camera(r.use(), &c));
            r.def.camera = c;
          },
          "The Camera; set a new one to move the view.")
      .def(
          "render",
          [](Renderer& r, py::object world, py::object tool, py::object alpha) {
            tofu_renderer* tr = r.use();
            World& w = as<World>(world, "world", "a World");
            const bool rgba = flag(alpha, "alpha");
            // The tool drawn: the world's own by default, None for none.
            py::object t = tool;
            if (py::isinstance<py::ellipsis>(t)) t = w.tool;
            Tool* shape = t.is_none() ? nullptr : &as<Tool>(t, "tool", "a Tool or None");
            const tofu_tool_def* td = shape ? shape->c_def() : nullptr;
            tofu_world* tw = w.use();
            Busy world_busy(w.stepping, kSteppedElsewhere);
            Busy busy(r.busy, "the renderer is drawing in another thread");
            const uint8_t* pixels = nullptr;
            nogil([&] { return tofu_renderer_draw(tr, tw, td, &pixels); });
            r.drawn = true;
            const py::ssize_t h = r.def.height, wd = r.def.width, ch = rgba ? 4 : 3;
            py::array_t<uint8_t> img({h, wd, ch});
            uint8_t* out = img.mutable_data();
            if (rgba) {
              std::memcpy(out, pixels, size_t(h * wd * 4));
            } else {
              for (py::ssize_t i = 0; i < h * wd; ++i) std::memcpy(out + 3 * i, pixels + 4 * i, 3);
            }
            return img;
          },
          "world"_a, "tool"_a = py::ellipsis(), py::kw_only(), "alpha"_a = false,
          "Draw `world` (made with Feature.RENDER_GEOMETRY, as by default) and return the\n"
          "picture: a new (height, width, 3) uint8 RGB array, top row first ((height,\n"
          "width, 4) RGBA with alpha=True). tool: the Tool drawn at the world's tool pose\n"
          "(default: the world's own; None: none).")
      .def(
          "write_png",
          [](Renderer& r, py::object path) {
            const std::string p = fspath(path);
            tofu_renderer* tr = r.use();
            nogil([&] { return tofu_renderer_write_png(tr, p.c_str()); });
          },
          "path"_a, "Write the last picture drawn as a PNG.")
      .def_property_readonly("closed", [](const Renderer& r) { return r.renderer == nullptr; })
      .def("close", [](Renderer& r) {
        tofu_renderer_destroy(r.renderer);
        r.renderer = nullptr;
      })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Renderer& r, py::args) {
        tofu_renderer_destroy(r.renderer);
        r.renderer = nullptr;
      })
      .def("__repr__", [](const Renderer& r) {
        return "<libtofu.Renderer " + std::to_string(r.def.width) + "x" + std::to_string(r.def.height) +
               (r.renderer ? "" : " closed") + ">";
      });

  m.def(
      "write_png", [](py::object path, py::object image) { write_png(fspath(path), image); }, "path"_a, "image"_a,
      "Write an image, a (height, width, 3 or 4) uint8 array top row first (what\n"
      "Renderer.render returns), as a PNG. Unsupported without OSMesa/libpng.");
}

}  // namespace tofupy
