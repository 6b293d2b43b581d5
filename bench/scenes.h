// Scenes shared by the benchmarks (tofu_bench, tofu_bench_capacity,
// tofu_peak_memory): the paper's cube and boxes of a given edge, all at the
// paper's 3.4 mm spacing and the paper's density (30 g per 27 cm^3), so a
// bigger box is the same tofu, only more of it. Public C API only, its
// handles held by the RAII owners of bindings/cpp/tofu.hpp.
#pragma once

#include <cstdint>
#include <string>

#include "tofu/tofu.h"
#include "tofu/tofu.hpp"

namespace tofu_bench {

// The paper's density: 0.030 kg in the 3 cm cube.
constexpr double kDensity = 0.030 / (0.03 * 0.03 * 0.03);
constexpr double kPaperTicksPerSecond = 350.0;  // 2.9 ms per tick, 8,000 springs, 2005 dual Xeon

// Features a haptic scene typically uses: the stick cuts and rubs, the
// object lies on a table; no energies, no render triangles in the servo loop.
constexpr uint32_t kHapticFeatures = TOFU_FEATURE_CUTTING | TOFU_FEATURE_FRICTION | TOFU_FEATURE_GROUND;
// The features that match the reference loop and its check: gravity and
// cutting, no ground, no tool.
constexpr uint32_t kReferenceFeatures = TOFU_FEATURE_CUTTING;

// A cube of edge `edge` m (0.03: the paper's cube), bottom on y = 0.
tofu::Mesh build_box(double edge);  // empty (message on stderr) on failure

// The world def for that box: Table 1 of the paper, total mass by density.
tofu_world_def world_def(const tofu_mesh* mesh, uint32_t features, uint32_t substeps = 1);

// Edge lengths of the named boxes (~10k, ~100k, ~1M springs at 3.4 mm).
constexpr double kEdgeCube = 0.03;
constexpr double kEdge10k = 0.034;
constexpr double kEdge100k = 0.072;
constexpr double kEdge1M = 0.158;

tofu_mesh_info info(const tofu_mesh* mesh);

// A world pressed by the round stick at the centre of the top face. The
// stick comes down from 1 mm above the top at `approach` m per tick (the
// paper's 1 mm/s is 1e-6; 0 places it at `depth` at once), then tick()
// moves it between depth and depth + 2 mm and back at 1 mm/s: always in
// contact, and the same scene however many iterations a harness runs.
struct Press {
  tofu::World world;
  double top = 0, depth = 0;
  uint64_t t = 0;
  void tick();  // set the tool pose of the next tick and step one tick
};
// Creates the world and the tool, lowers it, runs `settle` ticks of tick().
// false (message on stderr) on failure.
bool make_press(const tofu::Mesh& mesh, const tofu_world_def& def, double depth, double approach,
                uint32_t settle, Press* out);

}  // namespace tofu_bench
