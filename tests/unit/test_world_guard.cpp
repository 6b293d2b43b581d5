// The tick guard: a tick that goes non-finite, flies apart, or gains far
// more energy than the tool, the ground and gravity put in, is refused with
// TOFU_E_UNSTABLE, and the world is exactly as it was before that tick.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "test_helpers.h"

namespace {

MeshPtr small_block() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.012;
  d.spacing = 0.004;
  return build_mesh(d);
}

struct State {
  std::vector<double> x, v;
  std::vector<uint8_t> alive;
  tofu_step_report report;
};

State state_of(const tofu_world* w, const tofu_mesh* m) {
  tofu_mesh_info info{};
  tofu_mesh_get_info(m, &info);
  const size_t n3 = 3 * tofu_world_node_count(w);
  return {std::vector<double>(tofu_world_positions(w), tofu_world_positions(w) + n3),
          std::vector<double>(tofu_world_velocities(w), tofu_world_velocities(w) + n3),
          std::vector<uint8_t>(tofu_world_spring_alive(w), tofu_world_spring_alive(w) + info.spring_count),
          report_of(w)};
}

std::vector<double> positions_of(const tofu_world* w) {
  const double* x = tofu_world_positions(w);
  return std::vector<double>(x, x + 3 * tofu_world_node_count(w));
}

void expect_same(const State& a, const State& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.alive, b.alive);
  EXPECT_EQ(a.report.tick, b.report.tick);
  EXPECT_EQ(a.report.kinetic_energy, b.report.kinetic_energy);
}

// The paper model at three times its stable step, with no ground and no
// gravity: a small kick then grows into a blow-up the guard refuses.
tofu_world_def blow_up_def(const tofu_mesh* mesh) {
  tofu_world_def def = tofu_world_def_paper();
  def.material.damping_alpha = 0.05;
  def.features &= ~uint32_t(TOFU_FEATURE_GROUND);
  def.gravity[1] = 0;
  WorldPtr probe = make_world(mesh, def);
  double limit = 0;
  EXPECT_EQ(tofu_world_stable_time_step(probe.get(), &limit), TOFU_OK);
  def.time_step = 3 * limit;
  return def;
}

// Velocities of 0.1 mm/s or less, the same for every world of the mesh.
std::vector<double> small_kick(const tofu_world* w) {
  std::vector<double> kick(3 * tofu_world_node_count(w));
  for (size_t i = 0; i < kick.size(); ++i) kick[i] = 1e-4 * std::sin(1.7 * double(i));
  return kick;
}

// Steps until refused; returns the refused tick's status with the state
// just before it in *before.
tofu_status run_until_refused(tofu_world* w, const tofu_mesh* m, State* before, int max_ticks) {
  for (int t = 0; t < max_ticks; ++t) {
    *before = state_of(w, m);
    const tofu_status s = tofu_world_step(w, 1);
    if (s != TOFU_OK) return s;
  }
  return TOFU_OK;
}

TEST(TickGuard, EnergyBlowUpIsRefusedAndRolledBack) {
  MeshPtr mesh = small_block();
  const tofu_world_def def = blow_up_def(mesh.get());
  WorldPtr w = make_world(mesh.get(), def);
  const std::vector<double> kick = small_kick(w.get());
  ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, kick.data()), TOFU_OK);
  State before;
  ASSERT_EQ(run_until_refused(w.get(), mesh.get(), &before, 2000), TOFU_E_UNSTABLE);
  EXPECT_NE(std::strstr(tofu_last_error(), "rolled back"), nullptr) << tofu_last_error();
  expect_same(state_of(w.get(), mesh.get()), before);
  for (double x : before.x) ASSERT_TRUE(std::isfinite(x));
  // Refused again from the same state: nothing changes, however often.
  EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_E_UNSTABLE);
  expect_same(state_of(w.get(), mesh.get()), before);
}

// The blow-up above on a world whose positions and velocities are past the
// size from which the guard's snapshot copies them by non-temporal stores
// (512 KiB, 21,846 nodes: sim/snapshot_copy.h): the refused tick is put
// back exactly there too.
TEST(TickGuard, BigWorldIsRolledBackExactly) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.04;
  d.spacing = 0.0015;
  MeshPtr mesh = build_mesh(d);
  const tofu_world_def def = blow_up_def(mesh.get());
  WorldPtr w = make_world(mesh.get(), def);
  ASSERT_GT(3 * sizeof(double) * tofu_world_node_count(w.get()), size_t(512) * 1024);
  std::vector<double> kick = small_kick(w.get());
  for (double& k : kick) k *= 100;  // refused sooner
  ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, kick.data()), TOFU_OK);
  State before;
  ASSERT_EQ(run_until_refused(w.get(), mesh.get(), &before, 2000), TOFU_E_UNSTABLE);
  EXPECT_GT(before.report.tick, 0u);  // at least one accepted tick's snapshot was written over
  expect_same(state_of(w.get(), mesh.get()), before);
  EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_E_UNSTABLE);
  expect_same(state_of(w.get(), mesh.get()), before);
}

// The blow-up above, with TOFU_FEATURE_ENERGY off (the report holds no
// energies): the guard's own setting keeps its energy test on, so the same
// tick is refused by the same test and rolled back exactly; the report's
// energies stay at zero.
TEST(TickGuard, EnergyBlowUpIsRefusedWithTheEnergyFeatureOff) {
  MeshPtr mesh = small_block();
  const tofu_world_def def = blow_up_def(mesh.get());
  tofu_world_def quiet = def;
  quiet.features &= ~uint32_t(TOFU_FEATURE_ENERGY);
  ASSERT_EQ(quiet.guard, 1u);  // on by default
  WorldPtr on = make_world(mesh.get(), def), off = make_world(mesh.get(), quiet);
  const std::vector<double> kick = small_kick(on.get());
  ASSERT_EQ(tofu_world_set_state(on.get(), nullptr, kick.data()), TOFU_OK);
  ASSERT_EQ(tofu_world_set_state(off.get(), nullptr, kick.data()), TOFU_OK);
  State before_on, before_off;
  ASSERT_EQ(run_until_refused(on.get(), mesh.get(), &before_on, 2000), TOFU_E_UNSTABLE);
  ASSERT_EQ(run_until_refused(off.get(), mesh.get(), &before_off, 2000), TOFU_E_UNSTABLE);
  EXPECT_NE(std::strstr(tofu_last_error(), "energy grew"), nullptr) << tofu_last_error();
  EXPECT_EQ(before_off.report.tick, before_on.report.tick);  // the same tick refused
  EXPECT_EQ(before_off.x, before_on.x);                      // from the same state
  expect_same(state_of(off.get(), mesh.get()), before_off);
  EXPECT_EQ(report_of(off.get()).kinetic_energy, 0.0);
  EXPECT_EQ(report_of(off.get()).potential_energy, 0.0);
}

// The blow-up with the ground, gravity and the stick pressing into the top,
// on one and on three substeps: the contacts move held nodes before the
// substeps do (and read the stored forces for their friction), and the
// refused tick still leaves the state, the contacts included, exactly as it
// was.
TEST(TickGuard, BlowUpWithHeldNodesIsRolledBackExactly) {
  MeshPtr mesh = small_block();
  for (uint32_t substeps : {1u, 3u}) {
    tofu_world_def def = tofu_world_def_paper();
    def.material.damping_alpha = 0.05;
    def.substeps = substeps;
    WorldPtr probe = make_world(mesh.get(), def);
    double limit = 0;
    ASSERT_EQ(tofu_world_stable_time_step(probe.get(), &limit), TOFU_OK);
    def.time_step = 5.5 * limit;  // refused after a few hundred ticks, the stick and the ground holding nodes
    WorldPtr w = make_world(mesh.get(), def);
    const std::vector<double> x = positions_of(w.get());
    double top = -HUGE_VAL;
    for (size_t i = 1; i < x.size(); i += 3) top = std::max(top, x[i]);
    const tofu_tool_def stick = tofu_tool_round_stick();
    ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
    const double pos[3] = {0, top - 0.001, 0};
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), pos, nullptr), TOFU_OK);
    const std::vector<double> kick = small_kick(w.get());
    ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, kick.data()), TOFU_OK);
    State before;
    ASSERT_EQ(run_until_refused(w.get(), mesh.get(), &before, 2000), TOFU_E_UNSTABLE) << "substeps " << substeps;
    EXPECT_GT(before.report.contact_count, 0u) << "substeps " << substeps;  // the stick holds nodes
    EXPECT_GT(before.report.ground_contact_count, 0u) << "substeps " << substeps;
    const State after = state_of(w.get(), mesh.get());
    expect_same(after, before);
    EXPECT_EQ(after.report.contact_count, before.report.contact_count);
    EXPECT_EQ(after.report.ground_contact_count, before.report.ground_contact_count);
    // Refused again from there: nothing changes.
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_E_UNSTABLE);
    expect_same(state_of(w.get(), mesh.get()), before);
  }
}

// With tofu_world_def.guard 0 nothing is tested or rolled back: the run
// above, unguarded, follows the guarded one bit for bit up to the tick the
// guard refuses, then goes through it (TOFU_OK) although its energy grows
// with nothing putting any in (no tool, ground or gravity), and on through
// 2000 ticks.
TEST(TickGuard, GuardOffLetsTheBlowUpRun) {
  MeshPtr mesh = small_block();
  const tofu_world_def def = blow_up_def(mesh.get());
  tofu_world_def unguarded = def;
  unguarded.guard = 0;
  WorldPtr on = make_world(mesh.get(), def), off = make_world(mesh.get(), unguarded);
  const std::vector<double> kick = small_kick(on.get());
  ASSERT_EQ(tofu_world_set_state(on.get(), nullptr, kick.data()), TOFU_OK);
  ASSERT_EQ(tofu_world_set_state(off.get(), nullptr, kick.data()), TOFU_OK);
  State refused_at;
  ASSERT_EQ(run_until_refused(on.get(), mesh.get(), &refused_at, 2000), TOFU_E_UNSTABLE);
  const uint64_t refused_tick = refused_at.report.tick;
  for (uint64_t t = 0; t < refused_tick; ++t) ASSERT_EQ(tofu_world_step(off.get(), 1), TOFU_OK);
  expect_same(state_of(off.get(), mesh.get()), refused_at);
  const tofu_step_report before = report_of(off.get());
  ASSERT_EQ(tofu_world_step(off.get(), 1), TOFU_OK) << tofu_last_error();
  const tofu_step_report after = report_of(off.get());
  EXPECT_GT(after.kinetic_energy + after.potential_energy, before.kinetic_energy + before.potential_energy);
  for (uint64_t t = refused_tick + 1; t < 2000; ++t)
    ASSERT_EQ(tofu_world_step(off.get(), 1), TOFU_OK) << "tick " << t << ": " << tofu_last_error();
  EXPECT_EQ(report_of(off.get()).tick, 2000u);
}

TEST(TickGuard, GuardOtherThanZeroOrOneIsRefused) {
  MeshPtr mesh = small_block();
  tofu_world_def def = tofu_world_def_paper();
  def.guard = 2;
  tofu_world* w = nullptr;
  EXPECT_EQ(tofu_world_create(mesh.get(), &def, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(w, nullptr);
  EXPECT_NE(std::strstr(tofu_last_error(), "guard must be 1"), nullptr) << tofu_last_error();
}

TEST(TickGuard, NonFiniteTickIsRefusedAndRolledBack) {
  MeshPtr mesh = small_block();
  tofu_world_def def = tofu_world_def_paper();
  def.material.spring_k = 1e306;  // finite, but eq 5 overflows once a spring stretches
  def.material.damping_alpha = 0;  // (damping this stiff would freeze every node)
  def.features &= ~uint32_t(TOFU_FEATURE_ENERGY);  // only the finiteness test
  WorldPtr w = make_world(mesh.get(), def);
  // A node 1 km out: eq 5 overflows in the first tick, before the state
  // could fly apart by steps (the kinematic test would refuse that first).
  std::vector<double> x = positions_of(w.get());
  x[0] += 1e3;
  ASSERT_EQ(tofu_world_set_state(w.get(), x.data(), nullptr), TOFU_OK);
  State before;
  ASSERT_EQ(run_until_refused(w.get(), mesh.get(), &before, 100), TOFU_E_UNSTABLE);
  EXPECT_NE(std::strstr(tofu_last_error(), "non-finite"), nullptr) << tofu_last_error();
  expect_same(state_of(w.get(), mesh.get()), before);
}

TEST(TickGuard, NonFiniteTickIsRefusedWithTheEnergyOnToo) {
  // With TOFU_FEATURE_ENERGY the arrays are scanned only when the energy
  // sums go non-finite: the refusal and the rollback must not change.
  MeshPtr mesh = small_block();
  tofu_world_def def = tofu_world_def_paper();
  def.material.spring_k = 1e306;
  def.material.damping_alpha = 0;
  WorldPtr w = make_world(mesh.get(), def);
  State before;
  ASSERT_EQ(run_until_refused(w.get(), mesh.get(), &before, 100), TOFU_E_UNSTABLE);
  expect_same(state_of(w.get(), mesh.get()), before);
  for (double x : before.x) ASSERT_TRUE(std::isfinite(x));
  for (double v : before.v) ASSERT_TRUE(std::isfinite(v));
}

// XPBD on stiff, undamped springs (k 3e5, alpha 0, tau 0.1 ms): the stick
// comes down at 1 m/s, then is teleported into the cube's middle. XPBD's
// energy may grow with what the contacts put in (no budget holds it), and
// before the kinematic test every tick was accepted while the nodes flew
// past 10 m at up to 1.8 km/s. Now a tick is refused, and rolled back
// exactly, before anything leaves the object's neighbourhood; with the
// energy feature off too.
TEST(TickGuard, XpbdRunawayAfterATeleportIsRefusedAndRolledBack) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  for (bool energy : {true, false}) {
    SCOPED_TRACE(energy ? "energy on" : "energy off");
    tofu_world_def def = tofu_world_def_paper();
    def.integrator = TOFU_INTEGRATOR_XPBD;
    def.material.spring_k = 3e5;
    def.material.damping_alpha = 0;
    def.time_step = 1e-4;
    if (!energy) def.features &= ~uint32_t(TOFU_FEATURE_ENERGY);
    WorldPtr w = make_world(mesh.get(), def);
    const tofu_tool_def stick = tofu_tool_round_stick();
    ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
    State before;
    tofu_status s = TOFU_OK;
    int t = 0;
    for (; t < 400 && s == TOFU_OK; ++t) {
      const double pos[3] = {0, t < 20 ? 0.035 - 1e-4 * t : 0.015, 0};  // 1 m/s, then into the middle
      ASSERT_EQ(tofu_world_set_tool_pose(w.get(), pos, nullptr), TOFU_OK);
      before = state_of(w.get(), mesh.get());
      s = tofu_world_step(w.get(), 1);
      for (double x : positions_of(w.get())) ASSERT_LT(std::abs(x), 1.0) << "tick " << t;
    }
    ASSERT_EQ(s, TOFU_E_UNSTABLE) << "every one of " << t << " ticks accepted";
    EXPECT_GT(t, 20);  // not before the teleport
    EXPECT_NE(std::strstr(tofu_last_error(), "flies apart"), nullptr) << tofu_last_error();
    expect_same(state_of(w.get(), mesh.get()), before);
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_E_UNSTABLE);  // the same tick again, refused the same way
    expect_same(state_of(w.get(), mesh.get()), before);
  }
}

// The kinematic test counts how the free nodes' velocities spread, not how
// fast they go: a block falling with no ground under it for 2 s at tau
// 10 ms (20 m/s, 20 cm a tick: ten times its size) is never refused.
TEST(TickGuard, FreeFallIsNeverRefused) {
  MeshPtr mesh = small_block();
  for (tofu_integrator integrator : {TOFU_INTEGRATOR_IMPLICIT_EULER, TOFU_INTEGRATOR_XPBD}) {
    tofu_world_def def = tofu_world_def_paper();
    def.integrator = integrator;
    def.material.damping_alpha = 0;  // eq 2's damping of absolute velocity would stop the fall
    def.time_step = 0.01;
    def.features &= ~uint32_t(TOFU_FEATURE_GROUND);
    WorldPtr w = make_world(mesh.get(), def);
    ASSERT_EQ(tofu_world_step(w.get(), 200), TOFU_OK) << tofu_last_error();
    EXPECT_LT(tofu_world_velocities(w.get())[1], -19.0);
  }
}

TEST(TickGuard, PaperPressIsNeverRefused) {
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  WorldPtr w = make_world(mesh.get(), tofu_world_def_paper());
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  for (int t = 0; t < 12000; ++t) {  // 12 mm deep at 1 mm/s, cutting on the way
    const double pos[3] = {0, 0.031 - 1e-6 * t, 0};
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), pos, nullptr), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
  }
}

}  // namespace
