// tofu_mesh_build_from_file on any bytes, as an OBJ (TOFU_FUZZ_EXT ".obj")
// or an STL, ASCII or binary (".stl"). Built twice by fuzz/CMakeLists.txt.
//
// Whatever the shape's size, the build stays coarse: a first call with a
// tiny spacing runs the whole reader and the surface checks, then stops at
// the node estimate, whose sentence gives the shape's extent; the second
// call builds the network at a spacing of a quarter of that extent (a few
// hundred nodes), then a world on it ticks a few times.
#include <cstdio>
#include <cstring>

#include "fuzz_common.h"

#ifndef TOFU_FUZZ_EXT
#error "define TOFU_FUZZ_EXT (\".obj\" or \".stl\")"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::write_input("input" TOFU_FUZZ_EXT, data, size);
  tofu_mesh_def def = tofu_mesh_def_default();
  def.spacing = 1e-300;
  def.relax_iterations = 3;
  tofu_mesh* mesh = nullptr;
  tofu_status s = tofu_mesh_build_from_file(path.c_str(), &def, &mesh);
  fuzz::check_status(s);
  FUZZ_CHECK(s != TOFU_OK, "a mesh at spacing 1e-300 was built");
  FUZZ_CHECK(mesh == nullptr, "a failed build returned a mesh");
  const char* e = tofu_last_error();
  const char* shape = std::strstr(e, "(shape ");
  double x = 0, y = 0, z = 0;
  if (s != TOFU_E_INVALID_ARGUMENT || !shape || std::sscanf(shape, "(shape %lg x %lg x %lg", &x, &y, &z) != 3)
    return 0;  // the reader or the surface checks refused it: done
  double extent = x > y ? x : y;
  extent = extent > z ? extent : z;
  if (!(extent > 0) || !std::isfinite(extent)) return 0;
  def.spacing = extent / 4;
  s = tofu_mesh_build_from_file(path.c_str(), &def, &mesh);
  fuzz::check_status(s);
  if (s == TOFU_OK) {
    const tofu::Mesh owner(mesh);
    fuzz::check_mesh(mesh);
    fuzz::tick_world(mesh, 3);
  } else {
    FUZZ_CHECK(mesh == nullptr, "a failed build returned a mesh");
  }
  return 0;
}
