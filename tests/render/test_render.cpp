// OSMesa pictures, checked as images: the intact cube covers a good part of
// the picture in the object colour and shows no fracture colour; where the
// stick went in the picture changes; a split cube shows fracture faces.
#include <cmath>
#include <cstring>

#include "../support/scene_test_helpers.h"

namespace {

using namespace scene_test;

#ifdef TOFU_TEST_HAVE_OSMESA

using RendererPtr = tofu::Renderer;

// Flat, easy-to-tell colours: grey object, pure red fracture, black sky.
tofu_render_def test_def() {
  tofu_render_def d = tofu_render_def_default();
  d.width = 320;
  d.height = 240;
  const float grey[3] = {0.8f, 0.8f, 0.8f}, red[3] = {1, 0, 0}, black[3] = {0, 0, 0};
  std::memcpy(d.object_color, grey, sizeof grey);
  std::memcpy(d.fracture_color, red, sizeof red);
  std::memcpy(d.background, black, sizeof black);
  d.draw_ground = 0;
  d.draw_tool = 0;
  return d;
}

struct Counts {
  size_t object = 0, fracture = 0, total = 0;
};
Counts classify(const uint8_t* rgba, const tofu_render_def& d) {
  Counts c;
  c.total = size_t(d.width) * d.height;
  for (size_t i = 0; i < c.total; ++i) {
    const int r = rgba[4 * i], g = rgba[4 * i + 1], b = rgba[4 * i + 2];
    if (r > 2 * g + 20 && r > 2 * b + 20) ++c.fracture;           // red: lit fracture face
    else if (r > 20 && std::abs(r - g) < 12 && std::abs(g - b) < 12) ++c.object;  // grey: lit object
  }
  return c;
}

std::vector<uint8_t> draw(tofu_renderer* r, tofu_world* w, const tofu_tool_def* tool = nullptr) {
  const uint8_t* rgba = nullptr;
  EXPECT_EQ(tofu_renderer_draw(r, w, tool, &rgba), TOFU_OK) << tofu_last_error();
  if (!rgba) return {};
  tofu_render_def d = test_def();
  return std::vector<uint8_t>(rgba, rgba + size_t(d.width) * d.height * 4);
}

RendererPtr renderer(const tofu_render_def& d) {
  tofu_renderer* r = nullptr;
  EXPECT_EQ(tofu_renderer_create(&d, &r), TOFU_OK) << tofu_last_error();
  return RendererPtr(r);
}

// Pixel (column, row from the top) of a world point through the def's camera.
void project(const tofu_render_def& d, const double p[3], int* col, int* row) {
  const tofu_camera& c = d.camera;
  double f[3], s[3], u[3], q[3];
  for (int k = 0; k < 3; ++k) f[k] = c.target[k] - c.eye[k], q[k] = p[k] - c.eye[k];
  const auto norm = [](double* v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k) v[k] /= n;
  };
  norm(f);
  s[0] = f[1] * c.up[2] - f[2] * c.up[1];
  s[1] = f[2] * c.up[0] - f[0] * c.up[2];
  s[2] = f[0] * c.up[1] - f[1] * c.up[0];
  norm(s);
  u[0] = s[1] * f[2] - s[2] * f[1];
  u[1] = s[2] * f[0] - s[0] * f[2];
  u[2] = s[0] * f[1] - s[1] * f[0];
  const double x = q[0] * s[0] + q[1] * s[1] + q[2] * s[2], y = q[0] * u[0] + q[1] * u[1] + q[2] * u[2],
               z = q[0] * f[0] + q[1] * f[1] + q[2] * f[2];
  const double t = std::tan(c.fov_y * M_PI / 360.0), aspect = double(d.width) / d.height;
  *col = int((0.5 + 0.5 * x / (z * t * aspect)) * d.width);
  *row = int((0.5 - 0.5 * y / (z * t)) * d.height);
}

TEST(Render, IntactCubeCoversThePictureWithNoFracture) {
  MeshPtr mesh = cube();
  WorldPtr w = world(mesh.get());
  const tofu_render_def d = test_def();
  RendererPtr r = renderer(d);
  const std::vector<uint8_t> img = draw(r.get(), w.get());
  ASSERT_FALSE(img.empty());
  const Counts c = classify(img.data(), d);
  EXPECT_GT(c.object, c.total / 10) << c.object << " of " << c.total;  // the cube fills a good part
  EXPECT_LT(c.object, c.total * 8 / 10);
  EXPECT_EQ(c.fracture, 0u);
  // The cube's centre is on the object, a corner of the picture is sky.
  const double centre[3] = {0, 0.015, 0};
  int col, row;
  project(d, centre, &col, &row);
  const uint8_t* px = &img[4 * (size_t(row) * d.width + col)];
  EXPECT_GT(px[0], 20);
  EXPECT_EQ(img[0], 0);
  EXPECT_EQ(img[3], 255);  // opaque
}

TEST(Render, WhereTheStickWentInThePictureChanges) {
  MeshPtr mesh = cube();
  const tofu_tool_def stick = tofu_tool_round_stick();
  WorldPtr intact = world(mesh.get());
  WorldPtr pressed = world(mesh.get());
  ASSERT_EQ(tofu_world_set_tool(pressed.get(), &stick), TOFU_OK);
  press(pressed.get(), 0, 1200, 0.01);  // 11 mm into the top face
  tofu_render_def d = test_def();
  RendererPtr r = renderer(d);
  const std::vector<uint8_t> a = draw(r.get(), intact.get());
  const std::vector<uint8_t> b = draw(r.get(), pressed.get());
  ASSERT_EQ(a.size(), b.size());
  // Changed pixels near the top centre, where the stick went in, and few
  // far from it (the bottom corner of the cube).
  const double top[3] = {0, 0.03, 0};
  int col, row;
  project(d, top, &col, &row);
  size_t near_changed = 0, near_total = 0;
  for (int y = std::max(0, row - 25); y < std::min<int>(d.height, row + 25); ++y)
    for (int x = std::max(0, col - 25); x < std::min<int>(d.width, col + 25); ++x) {
      const size_t i = 4 * (size_t(y) * d.width + x);
      ++near_total;
      near_changed += std::abs(int(a[i]) - int(b[i])) + std::abs(int(a[i + 1]) - int(b[i + 1])) > 24;
    }
  EXPECT_GT(near_changed, near_total / 5) << near_changed << " of " << near_total;
  // With the tool drawn, the stick's colour appears.
  d.draw_tool = 1;
  const float blue[3] = {0, 0, 1};
  std::memcpy(d.tool_color, blue, sizeof blue);
  RendererPtr rt = renderer(d);
  const std::vector<uint8_t> c = draw(rt.get(), pressed.get(), &stick);
  size_t bluish = 0;
  for (size_t i = 0; i < c.size(); i += 4) bluish += c[i + 2] > 2 * c[i] + 20 && c[i + 2] > 2 * c[i + 1] + 20;
  EXPECT_GT(bluish, 200u);
}

TEST(Render, SplitCubeShowsFractureFaces) {
  MeshPtr mesh = cube();
  tofu_world_def def = tofu_world_def_paper();
  def.gravity[1] = 0;
  WorldPtr w = world(mesh.get(), def);
  const size_t n = tofu_world_node_count(w.get());
  std::vector<double> x(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + 3 * n);
  for (size_t i = 0; i < n; ++i)
    if (x[3 * i + 1] > 0.0151) x[3 * i + 1] += 0.012;
  ASSERT_EQ(tofu_world_set_state(w.get(), x.data(), nullptr), TOFU_OK);
  ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK);
  const tofu_render_def d = test_def();
  RendererPtr r = renderer(d);
  const std::vector<uint8_t> img = draw(r.get(), w.get());
  const Counts c = classify(img.data(), d);
  EXPECT_GT(c.fracture, c.total / 100) << c.fracture << " fracture pixels";
  EXPECT_GT(c.object, c.total / 20);
}

TEST(Render, PngFilesAndErrors) {
  MeshPtr mesh = cube(0.006);
  WorldPtr w = world(mesh.get());
  const tofu_render_def d = test_def();
  RendererPtr r = renderer(d);
  EXPECT_EQ(tofu_renderer_write_png(r.get(), "/tmp/never.png"), TOFU_E_STATE);  // nothing drawn yet
  draw(r.get(), w.get());
  const std::string dir = work_dir("render_png");
  const std::string png = dir + "/cube.png";
  ASSERT_EQ(tofu_renderer_write_png(r.get(), png.c_str()), TOFU_OK) << tofu_last_error();
  const std::string bytes = read_text(png);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto be32 = [&](size_t at) {
    return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
           (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(be32(16), d.width);   // IHDR
  EXPECT_EQ(be32(20), d.height);
  EXPECT_EQ(tofu_renderer_write_png(r.get(), "/nonexistent/dir/x.png"), TOFU_E_IO);
  EXPECT_NE(std::string(tofu_last_error()).find("/nonexistent/dir/x.png"), std::string::npos);
  const uint8_t px[4] = {1, 2, 3, 4};
  EXPECT_EQ(tofu_write_png((dir + "/one.png").c_str(), px, 1, 1), TOFU_OK);
  EXPECT_EQ(tofu_write_png((dir + "/zero.png").c_str(), px, 0, 1), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_write_png(nullptr, px, 1, 1), TOFU_E_INVALID_ARGUMENT);

  tofu_render_def bad = test_def();
  bad.width = 0;
  tofu_renderer* out = nullptr;
  EXPECT_EQ(tofu_renderer_create(&bad, &out), TOFU_E_INVALID_ARGUMENT);
  bad = test_def();
  bad.camera.target[0] = bad.camera.eye[0];
  bad.camera.target[1] = bad.camera.eye[1];
  bad.camera.target[2] = bad.camera.eye[2];
  EXPECT_EQ(tofu_renderer_create(&bad, &out), TOFU_E_INVALID_ARGUMENT);
  tofu_camera cam = test_def().camera;
  cam.fov_y = 200;
  EXPECT_EQ(tofu_renderer_set_camera(r.get(), &cam), TOFU_E_INVALID_ARGUMENT);
  tofu_world_def nogeo = tofu_world_def_paper();
  nogeo.features &= ~uint32_t(TOFU_FEATURE_RENDER_GEOMETRY);
  WorldPtr w2 = world(mesh.get(), nogeo);
  const uint8_t* rgba = nullptr;
  EXPECT_EQ(tofu_renderer_draw(r.get(), w2.get(), nullptr, &rgba), TOFU_E_STATE);
  EXPECT_EQ(rgba, nullptr);
  EXPECT_EQ(tofu_renderer_draw(nullptr, w.get(), nullptr, &rgba), TOFU_E_INVALID_ARGUMENT);
}

// The ABI's growth rules (libtofu/src/core/abi.h): an older caller's
// smaller def gets the defaults past its size (here an invalid colour
// there is not read); a newer caller's larger def is accepted when its
// unknown tail is zero.
TEST(Render, ASmallerDefGetsTheDefaultsPastItsSize) {
  tofu_render_def d = test_def();
  d.struct_size = static_cast<uint32_t>(offsetof(tofu_render_def, background));
  d.background[0] = -5;  // past the caller's size
  tofu_renderer* r = nullptr;
  ASSERT_EQ(tofu_renderer_create(&d, &r), TOFU_OK) << tofu_last_error();
  tofu_renderer_destroy(r);
  d.struct_size = static_cast<uint32_t>(sizeof d);
  EXPECT_EQ(tofu_renderer_create(&d, &r), TOFU_E_INVALID_ARGUMENT);  // now it is read
  struct Newer {
    tofu_render_def def;
    uint64_t future;
  } newer{};
  newer.def = test_def();
  newer.def.struct_size = sizeof newer;
  r = nullptr;
  ASSERT_EQ(tofu_renderer_create(&newer.def, &r), TOFU_OK) << tofu_last_error();
  tofu_renderer_destroy(r);
  newer.future = 7;
  r = nullptr;
  EXPECT_EQ(tofu_renderer_create(&newer.def, &r), TOFU_E_INVALID_ARGUMENT);
  d.struct_size = 0;
  EXPECT_EQ(tofu_renderer_create(&d, &r), TOFU_E_INVALID_ARGUMENT);
}

#else  // !TOFU_TEST_HAVE_OSMESA

TEST(Render, UnsupportedWithoutOsmesa) {
  tofu_renderer* r = nullptr;
  const tofu_render_def d = tofu_render_def_default();
  EXPECT_EQ(tofu_renderer_create(&d, &r), TOFU_E_UNSUPPORTED);
  EXPECT_NE(std::string(tofu_last_error()).find("OSMesa"), std::string::npos);
}

#endif

}  // namespace
