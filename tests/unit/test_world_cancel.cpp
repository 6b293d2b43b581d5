// tofu_world_cancel: a step of UINT32_MAX ticks (22 h of a small world)
// stopped from another thread returns TOFU_E_CANCELLED between two ticks,
// with the ticks before it done and whole: the world is bit for bit a
// world stepped that many ticks in one go. No assertion on when it stops.
#include <cstring>
#include <string>
#include <thread>

#include "test_helpers.h"

namespace {

tofu_world_def pressed_def() {
  tofu_world_def def = tofu_world_def_paper();
  def.features &= ~uint32_t(TOFU_FEATURE_RENDER_GEOMETRY);
  return def;
}

MeshPtr small_block() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.012;
  d.spacing = 0.004;
  return build_mesh(d);
}

TEST(WorldCancel, AnEndlessStepCancelledFromAnotherThreadStopsBetweenTicks) {
  MeshPtr mesh = small_block();
  WorldPtr w = make_world(mesh.get(), pressed_def());
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a chance to tick first; any moment is right
    EXPECT_EQ(tofu_world_cancel(w.get()), TOFU_OK);
  });
  const tofu_status s = tofu_world_step(w.get(), UINT32_MAX);
  canceller.join();
  ASSERT_EQ(s, TOFU_E_CANCELLED) << tofu_last_error();
  const uint64_t done = report_of(w.get()).tick;
  ASSERT_LT(done, uint64_t(UINT32_MAX));
  const std::string expected = "cancelled after " + std::to_string(done) + " of 4294967295 ticks";
  EXPECT_NE(std::strstr(tofu_last_error(), expected.c_str()), nullptr) << tofu_last_error();
  EXPECT_STREQ(tofu_status_string(TOFU_E_CANCELLED), "TOFU_E_CANCELLED");

  // The same ticks in one call: the same bits.
  WorldPtr straight = make_world(mesh.get(), pressed_def());
  ASSERT_EQ(tofu_world_step(straight.get(), uint32_t(done)), TOFU_OK);
  const size_t n3 = 3 * tofu_world_node_count(w.get());
  EXPECT_EQ(std::memcmp(tofu_world_positions(w.get()), tofu_world_positions(straight.get()), n3 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(tofu_world_velocities(w.get()), tofu_world_velocities(straight.get()), n3 * sizeof(double)),
            0);
  EXPECT_EQ(report_of(w.get()).time, report_of(straight.get()).time);

  // The request was taken: the world steps on.
  EXPECT_EQ(tofu_world_step(w.get(), 3), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(report_of(w.get()).tick, done + 3);
}

TEST(WorldCancel, ARequestMadeBetweenStepsCancelsTheNextBeforeItsFirstTick) {
  MeshPtr mesh = small_block();
  WorldPtr w = make_world(mesh.get(), pressed_def());
  ASSERT_EQ(tofu_world_step(w.get(), 2), TOFU_OK);
  ASSERT_EQ(tofu_world_cancel(w.get()), TOFU_OK);
  ASSERT_EQ(tofu_world_cancel(w.get()), TOFU_OK);  // twice is one request
  EXPECT_EQ(tofu_world_step(w.get(), 10), TOFU_E_CANCELLED);
  EXPECT_NE(std::strstr(tofu_last_error(), "cancelled after 0 of 10 ticks"), nullptr) << tofu_last_error();
  EXPECT_EQ(report_of(w.get()).tick, 2u);
  ASSERT_EQ(tofu_world_cancel(w.get()), TOFU_OK);
  EXPECT_EQ(tofu_world_step(w.get(), 0), TOFU_E_CANCELLED);  // even a step of no ticks takes it
  EXPECT_EQ(tofu_world_step(w.get(), 10), TOFU_OK);
  EXPECT_EQ(report_of(w.get()).tick, 12u);
  EXPECT_EQ(tofu_world_cancel(nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_STRNE(tofu_last_error(), "");
}

}  // namespace
