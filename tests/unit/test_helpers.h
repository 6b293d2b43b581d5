// Builders shared by the unit tests; the owners are tofu.hpp's.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "tofu.hpp"
#include "tofu/tofu.h"

using MeshPtr = tofu::Mesh;
using WorldPtr = tofu::World;

inline MeshPtr build_mesh(const tofu_mesh_def& def) {
  tofu_mesh* m = nullptr;
  const tofu_status s = tofu_mesh_build(&def, &m);
  EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
  return MeshPtr(m);
}

inline MeshPtr springs_mesh(const std::vector<double>& nodes, const std::vector<uint32_t>& springs) {
  tofu_mesh* m = nullptr;
  const tofu_status s = tofu_mesh_from_springs(nodes.data(), nodes.size() / 3, springs.data(),
                                               springs.size() / 2, &m);
  EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
  return MeshPtr(m);
}

inline WorldPtr make_world(const tofu_mesh* mesh, const tofu_world_def& def) {
  tofu_world* w = nullptr;
  const tofu_status s = tofu_world_create(mesh, &def, &w);
  EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
  return WorldPtr(w);
}

// A world with no gravity, no ground: only the springs act.
inline tofu_world_def bare_world_def() {
  tofu_world_def d = tofu_world_def_paper();
  d.gravity[0] = d.gravity[1] = d.gravity[2] = 0.0;
  d.features &= ~uint32_t(TOFU_FEATURE_GROUND);
  return d;
}

inline tofu_step_report report_of(const tofu_world* w) {
  tofu_step_report r{};
  EXPECT_EQ(tofu_world_get_report(w, &r), TOFU_OK);
  return r;
}

inline double spring_length(const tofu_world* w, const tofu_mesh* m, size_t e) {
  const uint32_t* s = tofu_mesh_springs(m);
  const double* x = tofu_world_positions(w);
  const double* a = x + 3 * size_t(s[2 * e]);
  const double* b = x + 3 * size_t(s[2 * e + 1]);
  return std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
}
