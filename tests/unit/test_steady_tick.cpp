// A tick allocates nothing once the world is made (docs/performance.md,
// "The servo loop's tail"): every array a tick writes, the contacts and the
// cuts among them, is sized when the world is created, so a servo loop
// never waits on the allocator. Counted by replacing the global operator
// new in this test program, which the library's allocations go through.
// tofu_world_prefetch, which a servo loop calls before its deadline,
// changes no bit of the state.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "test_helpers.h"

namespace {
std::atomic<uint64_t> g_allocations{0};

void* counted(size_t n, size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align)
                                              : std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(size_t n) { return counted(n, 0); }
void* operator new[](size_t n) { return counted(n, 0); }
void* operator new(size_t n, std::align_val_t a) { return counted(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return counted(n, size_t(a)); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  try { return counted(n, 0); } catch (...) { return nullptr; }
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  try { return counted(n, 0); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

// The stick pressed into the cube at 20 mm/s from its top: new contacts
// every few ticks, then springs cut under it. Returns the allocations made
// by the ticks after the first `settle`, and the springs they cut.
struct Pressed {
  uint64_t allocations = 0;
  size_t cut = 0;
};
Pressed press(const tofu_world_def& def, uint32_t settle, uint32_t ticks,
              const tofu_mesh_def& shape = tofu_mesh_def_default()) {
  Pressed out;
  MeshPtr mesh = build_mesh(shape);
  const uint64_t before_world = g_allocations.load();
  WorldPtr w = make_world(mesh.get(), def);
  EXPECT_GT(g_allocations.load(), before_world);  // the count sees the library's allocations
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  uint64_t before = 0;
  for (uint32_t t = 0; t < settle + ticks; ++t) {
    if (t == settle) before = g_allocations.load();
    const double pos[3] = {0, 0.0305 - 2e-5 * t, 0};
    EXPECT_EQ(tofu_world_set_tool_pose(w.get(), pos, nullptr), TOFU_OK);
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
    tofu_step_report r{};
    r.struct_size = sizeof r;
    tofu_world_get_report(w.get(), &r);
    if (t >= settle) out.cut += r.springs_cut_last_tick;
  }
  out.allocations = g_allocations.load() - before;
  return out;
}

TEST(SteadyTick, ThePaperPressAllocatesNothingWhileItHoldsAndCuts) {
  const Pressed p = press(tofu_world_def_paper(), 2, 700);
  EXPECT_GT(p.cut, 0u);  // the press reached the cuts
  EXPECT_EQ(p.allocations, 0u);
}

// A slab of 7 x 3 x 7 cm: enough springs (about 36,000) for the worker pool.
TEST(SteadyTick, TwoThreadsAllocateNothingEither) {
  tofu_world_def d = tofu_world_def_paper();
  d.threads = 2;
  tofu_mesh_def slab = tofu_mesh_def_default();
  slab.size[0] = slab.size[2] = 0.07;
  const Pressed p = press(d, 2, 200, slab);
  EXPECT_EQ(p.allocations, 0u);
}

TEST(SteadyTick, TheSolidPressAllocatesNothing) {
  const Pressed p = press(tofu_world_def_default(), 2, 150);
  EXPECT_EQ(p.allocations, 0u);
}

// The positions and velocities, bit for bit.
std::vector<double> state_of(const tofu_world* w) {
  const size_t n3 = 3 * tofu_world_node_count(w);
  std::vector<double> s(tofu_world_positions(w), tofu_world_positions(w) + n3);
  s.insert(s.end(), tofu_world_velocities(w), tofu_world_velocities(w) + n3);
  return s;
}

TEST(SteadyTick, PrefetchChangesNoBit) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  WorldPtr plain = make_world(mesh.get(), tofu_world_def_paper());
  WorldPtr warmed = make_world(mesh.get(), tofu_world_def_paper());
  const tofu_tool_def stick = tofu_tool_round_stick();
  for (tofu_world* w : {plain.get(), warmed.get()}) ASSERT_EQ(tofu_world_set_tool(w, &stick), TOFU_OK);
  for (uint32_t t = 0; t < 300; ++t) {
    const double pos[3] = {0, 0.0305 - 2e-5 * t, 0};
    for (tofu_world* w : {plain.get(), warmed.get()}) {
      if (w == warmed.get()) {
        ASSERT_EQ(tofu_world_prefetch(w, INFINITY), TOFU_OK);
      }
      ASSERT_EQ(tofu_world_set_tool_pose(w, pos, nullptr), TOFU_OK);
      ASSERT_EQ(tofu_world_step(w, 1), TOFU_OK) << tofu_last_error();
    }
  }
  const std::vector<double> a = state_of(plain.get()), b = state_of(warmed.get());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(SteadyTick, PrefetchOfNoWorldOrNoTimeIsRefused) {
  EXPECT_EQ(tofu_world_prefetch(nullptr, INFINITY), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(std::string(tofu_last_error()), "world is NULL");
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  WorldPtr w = make_world(mesh.get(), tofu_world_def_paper());
  for (double t : {0.0, -1e-4, double(NAN)}) {
    EXPECT_EQ(tofu_world_prefetch(w.get(), t), TOFU_E_INVALID_ARGUMENT) << t;
    EXPECT_NE(std::string(tofu_last_error()).find("max_seconds must be > 0"), std::string::npos)
        << tofu_last_error();
  }
  EXPECT_EQ(tofu_world_prefetch(w.get(), 1e-9), TOFU_OK);  // out of time at once: reads what it can
}

}  // namespace
