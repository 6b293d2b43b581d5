// Determinism and a soak: the same scene, build and thread count give
// bit-identical states, and a long run of random (seeded) tool motion with
// every feature on stays finite, bounded and allocation-free.
// TOFU_SOAK_TICKS=N lengthens the soak (CI: 3,000 ticks; one hour at 1 kHz:
// TOFU_SOAK_TICKS=3600000).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "test_helpers.h"

namespace {

uint64_t fnv1a(uint64_t h, const void* data, size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

uint64_t state_hash(const tofu_world* w, const tofu_mesh* m) {
  tofu_mesh_info info{};
  tofu_mesh_get_info(m, &info);
  const size_t n3 = 3 * tofu_world_node_count(w);
  uint64_t h = 1469598103934665603ull;
  h = fnv1a(h, tofu_world_positions(w), n3 * sizeof(double));
  h = fnv1a(h, tofu_world_velocities(w), n3 * sizeof(double));
  h = fnv1a(h, tofu_world_spring_alive(w), info.spring_count);
  return h;
}

// The stick wanders through and around the cube: a seeded random walk of
// its tip and a slow tilt.
struct Wander {
  std::mt19937_64 rng;
  double pos[3] = {0, 0.032, 0};
  double angle = 0;
  explicit Wander(uint64_t seed) : rng(seed) {}
  void next(double* p, double* q) {
    std::uniform_real_distribution<double> step(-2e-5, 2e-5);
    pos[0] = std::clamp(pos[0] + step(rng), -0.02, 0.02);
    pos[1] = std::clamp(pos[1] + step(rng) - 4e-6, -0.002, 0.04);
    pos[2] = std::clamp(pos[2] + step(rng), -0.02, 0.02);
    angle = std::clamp(angle + 0.02 * step(rng) / 2e-5 * 1e-2, -0.5, 0.5);
    std::memcpy(p, pos, sizeof pos);
    q[0] = std::cos(angle / 2), q[1] = std::sin(angle / 2), q[2] = 0, q[3] = 0;
  }
};

uint64_t run_press(const tofu_mesh* mesh, tofu_world_def def, uint32_t ticks) {
  WorldPtr w = make_world(mesh, def);
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  Wander wander(42);
  for (uint32_t t = 0; t < ticks; ++t) {
    double p[3], q[4];
    wander.next(p, q);
    EXPECT_EQ(tofu_world_set_tool_pose(w.get(), p, q), TOFU_OK);
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
  }
  const tofu_step_report r = report_of(w.get());
  uint64_t h = state_hash(w.get(), mesh);
  h = fnv1a(h, r.tool_force, sizeof r.tool_force);
  h = fnv1a(h, &r.kinetic_energy, sizeof r.kinetic_energy);
  return fnv1a(h, &r.potential_energy, sizeof r.potential_energy);
}

uint64_t run_press(const tofu_mesh* mesh, tofu_integrator integrator, uint32_t ticks, uint32_t threads = 1) {
  tofu_world_def def = tofu_world_def_paper();
  def.integrator = integrator;
  def.threads = threads;
  return run_press(mesh, def, ticks);
}

TEST(Determinism, SameSceneGivesBitIdenticalStates) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = 0.015;
  MeshPtr mesh = build_mesh(mdef);
  for (tofu_integrator integrator : {TOFU_INTEGRATOR_EXPONENTIAL, TOFU_INTEGRATOR_SYMPLECTIC_EULER,
                                     TOFU_INTEGRATOR_IMPLICIT_EULER, TOFU_INTEGRATOR_XPBD}) {
    const uint64_t a = run_press(mesh.get(), integrator, 1500), b = run_press(mesh.get(), integrator, 1500);
    EXPECT_EQ(a, b) << "integrator " << int(integrator);
  }
}

// The spring and node passes cut their work into parts that do not depend
// on the thread count (tofu_world_def.threads): a 6 cm cube (53,412
// springs: 27 blocks, enough for three threads) pressed by the stick gives
// the same bits on 1, 2 and 3 threads.
TEST(Determinism, AnyThreadCountGivesTheSameBits) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = 0.06;
  MeshPtr mesh = build_mesh(mdef);
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh.get(), &info);
  ASSERT_GE(info.spring_count, 3 * 16384u);
  for (tofu_integrator integrator : {TOFU_INTEGRATOR_EXPONENTIAL, TOFU_INTEGRATOR_SYMPLECTIC_EULER}) {
    const uint64_t one = run_press(mesh.get(), integrator, 300, 1);
    EXPECT_EQ(run_press(mesh.get(), integrator, 300, 2), one) << "integrator " << int(integrator);
    EXPECT_EQ(run_press(mesh.get(), integrator, 300, 3), one) << "integrator " << int(integrator);
  }
}

// Past a tick's first substep the spring and node passes run as one sweep
// over the nodes (sim/wavefront_pass.h), whose parts first make the springs
// that reach into the next part: the same bits on 1, 2 and 3 threads.
TEST(Determinism, OneSweepGivesTheSameBitsOnAnyThreadCount) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = 0.06;
  MeshPtr mesh = build_mesh(mdef);
  tofu_world_def def = tofu_world_def_paper();
  def.substeps = 3;
  def.threads = 1;
  const uint64_t one = run_press(mesh.get(), def, 100);
  def.threads = 2;
  EXPECT_EQ(run_press(mesh.get(), def, 100), one);
  def.threads = 3;
  EXPECT_EQ(run_press(mesh.get(), def, 100), one);
}

// More threads than springs or nodes: the extra parts have no work.
TEST(Determinism, MoreThreadsThanWork) {
  MeshPtr pair = springs_mesh({0, 0.01, 0, 0.012, 0.01, 0}, {0, 1});
  std::vector<double> positions[2];
  for (uint32_t threads : {1u, 8u}) {
    tofu_world_def def = tofu_world_def_paper();
    def.threads = threads;
    WorldPtr w = make_world(pair.get(), def);
    ASSERT_EQ(tofu_world_step(w.get(), 200), TOFU_OK) << tofu_last_error();
    const double* x = tofu_world_positions(w.get());
    positions[threads == 8].assign(x, x + 6);
  }
  EXPECT_EQ(positions[0], positions[1]);
}

TEST(Determinism, TooManyThreadsAreRefused) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  tofu_world_def def = tofu_world_def_paper();
  def.threads = 65;
  tofu_world* w = nullptr;
  EXPECT_EQ(tofu_world_create(mesh.get(), &def, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(w, nullptr);
  EXPECT_NE(std::strstr(tofu_last_error(), "threads"), nullptr) << tofu_last_error();
}

TEST(Determinism, TwoMeshBuildsAreIdentical) {
  const tofu_mesh_def mdef = tofu_mesh_def_default();
  MeshPtr a = build_mesh(mdef), b = build_mesh(mdef);
  tofu_mesh_info ia{}, ib{};
  tofu_mesh_get_info(a.get(), &ia);
  tofu_mesh_get_info(b.get(), &ib);
  ASSERT_EQ(ia.node_count, ib.node_count);
  ASSERT_EQ(ia.spring_count, ib.spring_count);
  EXPECT_EQ(std::memcmp(tofu_mesh_rest_positions(a.get()), tofu_mesh_rest_positions(b.get()), 3 * ia.node_count * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(tofu_mesh_springs(a.get()), tofu_mesh_springs(b.get()), 2 * ia.spring_count * sizeof(uint32_t)), 0);
}

TEST(Soak, RandomToolMotionStaysFiniteBoundedAndAllocationFree) {
  const char* env = std::getenv("TOFU_SOAK_TICKS");
  const uint64_t ticks = env ? std::strtoull(env, nullptr, 10) : 3000;
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  WorldPtr w = make_world(mesh.get(), tofu_world_def_paper());
  const tofu_tool_def stick = tofu_tool_square_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  Wander wander(7);
  const size_t n3 = 3 * tofu_world_node_count(w.get());
  size_t memory = 0;
  for (uint64_t t = 0; t < ticks; ++t) {
    double p[3], q[4];
    wander.next(p, q);
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), p, q), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << "tick " << t << ": " << tofu_last_error();
    const tofu_step_report r = report_of(w.get());
    ASSERT_TRUE(std::isfinite(r.kinetic_energy) && std::isfinite(r.potential_energy)) << t;
    ASSERT_LT(r.kinetic_energy, 1e-2) << "tick " << t;  // a 30 g cube at 0.8 m/s: far beyond any stick's doing
    for (int d = 0; d < 3; ++d) ASSERT_TRUE(std::isfinite(r.tool_force_filtered[d])) << t;
    if (t % 97 == 0) {
      for (size_t i = 0; i < n3; ++i) ASSERT_TRUE(std::isfinite(tofu_world_positions(w.get())[i])) << t;
    }
    if (t == 500) memory = tofu_world_memory_bytes(w.get());
    if (t > 500) {
      ASSERT_EQ(tofu_world_memory_bytes(w.get()), memory) << "tick " << t;
    }
  }
}

}  // namespace

// The solid model's element passes on a large mesh run in fixed chunks of
// tets that the threads share out, each summed into the nodes in chunk
// order (sim/solid.h): the 6 cm cube (41,472 tets: 5 chunks) gives the
// same bits on 1, 2 and 3 threads.
TEST(Determinism, AnyThreadCountGivesTheSameBitsOnTheSolidModel) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = 0.06;
  MeshPtr mesh = build_mesh(mdef);
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh.get(), &info);
  ASSERT_GE(info.tet_count, 2 * 8192u);
  tofu_world_def def = tofu_world_def_default();
  def.threads = 1;
  const uint64_t one = run_press(mesh.get(), def, 60);
  def.threads = 2;
  EXPECT_EQ(run_press(mesh.get(), def, 60), one);
  def.threads = 3;
  EXPECT_EQ(run_press(mesh.get(), def, 60), one);
}
