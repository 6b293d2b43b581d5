// Helpers for the mesh tests (public API only). Kept in their own namespace
// so they never collide with the other test files' helpers in this binary.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "tofu.hpp"
#include "tofu/tofu.h"

namespace mesh_test {

using Mesh = tofu::Mesh;

constexpr double kPi = 3.14159265358979323846;

inline Mesh build(const tofu_mesh_def& def) {
  tofu_mesh* m = nullptr;
  const tofu_status s = tofu_mesh_build(&def, &m);
  EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
  return Mesh(m);
}

inline tofu_mesh_info info_of(const tofu_mesh* m) {
  tofu_mesh_info info;
  std::memset(&info, 0, sizeof info);
  EXPECT_EQ(tofu_mesh_get_info(m, &info), TOFU_OK) << tofu_last_error();
  return info;
}

inline tofu_mesh_def box_def(double x, double y, double z) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = TOFU_SHAPE_BOX;
  d.size[0] = x;
  d.size[1] = y;
  d.size[2] = z;
  return d;
}

inline tofu_mesh_def sphere_def(double r) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = TOFU_SHAPE_SPHERE;
  d.radius = r;
  return d;
}

inline tofu_mesh_def cylinder_def(double r, double h) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = TOFU_SHAPE_CYLINDER;
  d.radius = r;
  d.height = h;
  return d;
}

inline double tet_volume(const double* x, const uint32_t* t) {
  const double* a = x + 3 * size_t(t[0]);
  const double* b = x + 3 * size_t(t[1]);
  const double* c = x + 3 * size_t(t[2]);
  const double* d = x + 3 * size_t(t[3]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}

inline double ideal_tet_volume(double spacing) { return spacing * spacing * spacing / (6.0 * std::sqrt(2.0)); }

inline double distance(const double* x, uint32_t a, uint32_t b) {
  const double* p = x + 3 * size_t(a);
  const double* q = x + 3 * size_t(b);
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

// A call that must fail: the status, a message naming `needle`, and no mesh.
#define EXPECT_MESH_FAILS(call, out, status, needle)                                   \
  do {                                                                                 \
    (out) = nullptr;                                                                   \
    const tofu_status got_status_ = (call);                                            \
    EXPECT_EQ(got_status_, (status)) << tofu_status_string(got_status_);               \
    EXPECT_NE(std::string(tofu_last_error()).find(needle), std::string::npos)          \
        << "message: " << tofu_last_error() << "\nexpected to mention: " << (needle);  \
    EXPECT_EQ((out), nullptr);                                                         \
    if (out) tofu_mesh_destroy(out);                                                   \
  } while (0)

inline std::string data_path(const char* name) { return std::string(TOFU_TEST_DATA_DIR) + "/" + name; }

}  // namespace mesh_test
