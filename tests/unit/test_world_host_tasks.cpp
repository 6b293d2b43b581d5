// A host's task system (tofu_world_def.enqueue_task / finish_task, as
// Box2D v3's b2WorldDef.enqueueTask / finishTask) runs the tick's passes
// in place of the internal pool: the same bits as the pool and as one
// thread, the callbacks called in pairs, and a half-set pair refused.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "test_helpers.h"

namespace {

// The simplest task system: a thread per task, joined by finish_task.
struct ThreadPerTask {
  std::atomic<int> enqueued{0}, finished{0};
};

void* enqueue_on_thread(tofu_task_fn* task, void* task_data, void* user_context) {
  static_cast<ThreadPerTask*>(user_context)->enqueued++;
  return new std::thread(task, task_data);
}

void finish_on_thread(void* user_task, void* user_context) {
  static_cast<ThreadPerTask*>(user_context)->finished++;
  auto* t = static_cast<std::thread*>(user_task);
  t->join();
  delete t;
}

// A host that runs each task at once, inside enqueue_task, and so hands
// back no task to finish (NULL).
void* enqueue_inline(tofu_task_fn* task, void* task_data, void* user_context) {
  static_cast<ThreadPerTask*>(user_context)->enqueued++;
  task(task_data);
  return nullptr;
}

struct State {
  std::vector<double> positions, velocities;
  std::vector<uint8_t> alive;
  double force[3];
  bool operator==(const State& o) const {
    return positions == o.positions && velocities == o.velocities && alive == o.alive &&
           std::memcmp(force, o.force, sizeof force) == 0;
  }
};

// The cube pressed by the round stick, off its centre, 10 um a tick from
// just above its top, for `ticks` ticks.
State press(const tofu_mesh* mesh, const tofu_world_def& def, uint32_t ticks) {
  WorldPtr w = make_world(mesh, def);
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  const double* rest = tofu_mesh_rest_positions(mesh);
  double top = rest[1];
  for (size_t i = 0; i < tofu_world_node_count(w.get()); ++i) top = std::max(top, rest[3 * i + 1]);
  for (uint32_t t = 0; t < ticks; ++t) {
    const double p[3] = {0.001, top + 5e-4 - 1e-5 * t, 0.0005};
    EXPECT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
  }
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh, &info);
  const size_t n3 = 3 * tofu_world_node_count(w.get());
  State s;
  s.positions.assign(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + n3);
  s.velocities.assign(tofu_world_velocities(w.get()), tofu_world_velocities(w.get()) + n3);
  s.alive.assign(tofu_world_spring_alive(w.get()), tofu_world_spring_alive(w.get()) + info.spring_count);
  const tofu_step_report r = report_of(w.get());
  std::memcpy(s.force, r.tool_force, sizeof s.force);
  return s;
}

// A 6 cm cube: 53,412 springs, enough for three threads.
MeshPtr large_cube() {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = 0.06;
  return build_mesh(mdef);
}

TEST(HostTasks, GiveTheSameBitsAsThePoolAndAsOneThread) {
  MeshPtr mesh = large_cube();
  tofu_world_def def = tofu_world_def_paper();
  def.threads = 1;
  const State one = press(mesh.get(), def, 120);
  def.threads = 2;
  EXPECT_TRUE(press(mesh.get(), def, 120) == one) << "the internal pool, 2 threads";
  for (uint32_t threads : {2u, 3u}) {
    ThreadPerTask host;
    def.threads = threads;
    def.enqueue_task = enqueue_on_thread;
    def.finish_task = finish_on_thread;
    def.task_context = &host;
    EXPECT_TRUE(press(mesh.get(), def, 120) == one) << "the host's tasks, " << threads << " threads";
    // threads - 1 tasks a pass, every pass of every tick, each finished.
    EXPECT_GE(host.enqueued.load(), int(threads - 1) * 120);
    EXPECT_EQ(host.enqueued.load() % int(threads - 1), 0);
    EXPECT_EQ(host.finished.load(), host.enqueued.load());
  }
}

TEST(HostTasks, ATaskRunInsideEnqueueNeedsNoFinish) {
  MeshPtr mesh = large_cube();
  tofu_world_def def = tofu_world_def_paper();
  def.threads = 1;
  const State one = press(mesh.get(), def, 40);
  ThreadPerTask host;
  def.threads = 2;
  def.enqueue_task = enqueue_inline;
  def.finish_task = finish_on_thread;  // never called: every task comes back NULL
  def.task_context = &host;
  EXPECT_TRUE(press(mesh.get(), def, 40) == one);
  EXPECT_GE(host.enqueued.load(), 40);
  EXPECT_EQ(host.finished.load(), 0);
}

// One thread, or a mesh too small for a second: the host is never asked.
TEST(HostTasks, OneThreadNeverCallsTheHost) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());  // 6,661 springs: one thread
  ThreadPerTask host;
  tofu_world_def def = tofu_world_def_paper();
  def.threads = 4;
  def.enqueue_task = enqueue_on_thread;
  def.finish_task = finish_on_thread;
  def.task_context = &host;
  press(mesh.get(), def, 10);
  EXPECT_EQ(host.enqueued.load(), 0);
}

TEST(HostTasks, AHalfSetPairIsRefused) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  for (bool enqueue_only : {true, false}) {
    tofu_world_def def = tofu_world_def_paper();
    def.threads = 2;
    if (enqueue_only) def.enqueue_task = enqueue_on_thread;
    else def.finish_task = finish_on_thread;
    tofu_world* w = nullptr;
    EXPECT_EQ(tofu_world_create(mesh.get(), &def, &w), TOFU_E_INVALID_ARGUMENT);
    EXPECT_EQ(w, nullptr);
    EXPECT_NE(std::strstr(tofu_last_error(), enqueue_only ? "finish_task is NULL" : "enqueue_task is NULL"), nullptr)
        << tofu_last_error();
  }
}

}  // namespace
