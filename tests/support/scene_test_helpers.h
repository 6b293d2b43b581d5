// Shared helpers of the scene, io and render tests (tests/scene, tests/io,
// tests/render).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tofu.hpp"
#include "tofu/tofu.h"
#include "tofu/tofu_io.h"
#include "tofu/tofu_render.h"
#include "tofu/tofu_scene.h"

namespace scene_test {

// The owners are tofu.hpp's.
using MeshPtr = tofu::Mesh;
using WorldPtr = tofu::World;
using ScenePtr = tofu::Scene;

// A fresh, empty folder under the build tree for one test.
inline std::string work_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(TOFU_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's cube (coarser spacing keeps the tests quick when asked).
inline MeshPtr cube(double spacing = 0.0034) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.spacing = spacing;
  tofu_mesh* m = nullptr;
  EXPECT_EQ(tofu_mesh_build(&d, &m), TOFU_OK) << tofu_last_error();
  return MeshPtr(m);
}

inline WorldPtr world(const tofu_mesh* m, const tofu_world_def& d = tofu_world_def_paper()) {
  tofu_world* w = nullptr;
  EXPECT_EQ(tofu_world_create(m, &d, &w), TOFU_OK) << tofu_last_error();
  return WorldPtr(w);
}

// Presses the round stick down from 1 mm above the 3 cm cube at `speed`.
inline void press(tofu_world* w, uint32_t from_tick, uint32_t to_tick, double speed = 0.01) {
  for (uint32_t t = from_tick; t < to_tick; ++t) {
    const double p[3] = {0.0, 0.031 - speed * 0.001 * (t + 1), 0.0};
    ASSERT_EQ(tofu_world_set_tool_pose(w, p, nullptr), TOFU_OK) << tofu_last_error();
    ASSERT_EQ(tofu_world_step(w, 1), TOFU_OK) << tofu_last_error();
  }
}

// Whether the optional parts are built: their stubs say TOFU_E_UNSUPPORTED
// even to a call the real part refuses as an invalid argument.
inline bool hdf5_built() { return tofu_recording_open("/nonexistent.h5", nullptr) != TOFU_E_UNSUPPORTED; }
inline bool osmesa_built() { return tofu_renderer_create(nullptr, nullptr) != TOFU_E_UNSUPPORTED; }

}  // namespace scene_test
