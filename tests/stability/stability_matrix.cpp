// The stability matrix (docs/stability.md): extreme cases, every integrator. Each
// case either runs with finite values and bounded motion, or is refused
// with a clear status: TOFU_E_UNSTABLE from the tick guard ("guarded"), or
// TOFU_E_INVALID_ARGUMENT when the mesh or world is created ("refused").
// Never a NaN reaching a getter: positions, velocities and the report are
// checked after every step call, refused or not.
//
// Outcomes: ran | guarded | refused | BUG. A BUG fails the test: a
// non-finite value reached a getter, an unexpected status, a refusal
// without a sentence, or "unbounded": every tick was accepted and every
// value finite, but a node went faster than ten times the fastest thing
// the case drives (its kick, the stick, the energy it stores; each case
// says), or farther than 100 m: the energy grew without the guard
// refusing a tick; or a "spurious refusal": a tick refused, and every
// retry, at a step tofu_world_stable_time_step calls stable, in a case
// that does nothing violent (the world is then stuck for good).
//
// With TOFU_STABILITY_TABLE=path the whole table (case, integrator,
// outcome, note; tab separated) is written to path when the binary exits;
// tests/stability/make_table.sh runs it so and writes docs/stability.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "tofu.hpp"
#include "tofu/tofu.h"
#include "../support/integrators.h"

namespace {

const auto& kAll = tofu_test::kAllIntegrators;
const char* name(tofu_integrator i) { return tofu_test::integrator_name(i); }

constexpr double kMaxDistance = 100;  // m from the origin

using Mesh = tofu::Mesh;  // the owners are tofu.hpp's
using World = tofu::World;

// ------------------------------------------------------------- the table

struct Cell {
  std::string outcome, note;
  double cpu = 0;  // s of this thread's CPU for the cell
};

double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
// case -> integrator -> cell, in the order the cases ran
std::vector<std::string> g_case_order;
std::map<std::string, std::map<std::string, Cell>> g_table;

void record(const std::string& c, tofu_integrator i, const Cell& cell) {
  if (!g_table.count(c)) g_case_order.push_back(c);
  g_table[c][name(i)] = cell;
}

class TableWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("TOFU_STABILITY_TABLE");
    if (!path || !*path) return;
    FILE* f = std::fopen(path, "w");
    if (!f) {
      std::fprintf(stderr, "stability_matrix: cannot write %s\n", path);
      return;
    }
    std::fprintf(f, "case\tintegrator\toutcome\tcpu_s\tnote\n");
    for (const std::string& c : g_case_order)
      for (tofu_integrator i : kAll) {
        const auto it = g_table[c].find(name(i));
        if (it == g_table[c].end()) continue;
        std::fprintf(f, "%s\t%s\t%s\t%.3f\t%s\n", c.c_str(), name(i), it->second.outcome.c_str(), it->second.cpu,
                     it->second.note.c_str());
      }
    std::fclose(f);
  }
};
[[maybe_unused]] const auto* const g_writer = ::testing::AddGlobalTestEnvironment(new TableWriter);

// ------------------------------------------------------------ the runner

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// One cell: a world being stepped, checked after every step call.
struct Probe {
  const tofu_mesh* mesh = nullptr;
  World world;
  Cell cell;
  bool done = false;      // outcome decided (guarded or a failure)
  uint64_t ticks = 0;     // accepted ticks
  double max_speed = 0;   // over the run, m/s
  double max_ke = 0;      // J (when the energy feature is on)
  double v_bound = 1e3;   // m/s: faster is "unbounded" (10x the case's own scale)
  double cpu_start = thread_cpu();
  bool violent = false;   // the case throws the state about (a refusal may be right at any step)

  // Creates the world; a refusal decides the cell.
  bool create(const tofu_mesh* m, const tofu_world_def& def) {
    mesh = m;
    tofu_world* w = nullptr;
    const tofu_status s = tofu_world_create(m, &def, &w);
    if (s != TOFU_OK) {
      refused("tofu_world_create", s);
      return false;
    }
    world = World(w);
    return check("after tofu_world_create");
  }

  void refused(const char* what, tofu_status s) {
    done = true;
    const std::string why = tofu_last_error();
    if (s != TOFU_E_INVALID_ARGUMENT || why.empty())
      cell = {"BUG", fmt("%s returned %s with \"%s\"", what, tofu_status_string(s), why.c_str())};
    else
      cell = {"refused", fmt("%s: %s: %s", what, tofu_status_string(s), why.c_str())};
  }

  void fail(const std::string& why) {
    done = true;
    cell = {"BUG", why};
  }

  // Every getter finite, and the motion bounded.
  bool check(const char* when) {
    tofu_world* w = world.get();
    const size_t n = tofu_world_node_count(w);
    const double* x = tofu_world_positions(w);
    const double* v = tofu_world_velocities(w);
    for (size_t i = 0; i < 3 * n; ++i) {
      if (!std::isfinite(x[i]) || !std::isfinite(v[i])) {
        fail(fmt("%s (tick %llu): node %zu has x = %g, v = %g", when, (unsigned long long)ticks, i / 3, x[i], v[i]));
        return false;
      }
    }
    tofu_step_report r{};
    r.struct_size = sizeof r;
    if (tofu_world_get_report(w, &r) != TOFU_OK) {
      fail(fmt("%s: tofu_world_get_report failed: %s", when, tofu_last_error()));
      return false;
    }
    const double vals[] = {r.time, r.tool_force[0], r.tool_force[1], r.tool_force[2], r.tool_force_filtered[0],
                           r.tool_force_filtered[1], r.tool_force_filtered[2], r.kinetic_energy, r.potential_energy};
    for (double d : vals)
      if (!std::isfinite(d)) {
        fail(fmt("%s (tick %llu): the report holds a non-finite value (force %g %g %g, filtered %g %g %g, "
                 "energy %g %g)",
                 when, (unsigned long long)ticks, r.tool_force[0], r.tool_force[1], r.tool_force[2],
                 r.tool_force_filtered[0], r.tool_force_filtered[1], r.tool_force_filtered[2], r.kinetic_energy,
                 r.potential_energy));
        return false;
      }
    if (r.tick != ticks) {
      fail(fmt("%s: the report says tick %llu, %llu were accepted", when, (unsigned long long)r.tick,
               (unsigned long long)ticks));
      return false;
    }
    double far = 0, fast = 0;
    for (size_t i = 0; i < n; ++i) {
      far = std::max(far, std::sqrt(x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1] + x[3 * i + 2] * x[3 * i + 2]));
      fast = std::max(fast, std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]));
    }
    max_speed = std::max(max_speed, fast);
    max_ke = std::max(max_ke, r.kinetic_energy);
    if (fast > v_bound || far > kMaxDistance) {
      done = true;
      cell = {"BUG", fmt("unbounded: tick %llu accepted with a node at %.3g m/s (bound %.3g) and %.3g m from the "
                         "origin, no tick refused",
                         (unsigned long long)ticks, fast, v_bound, far)};
      return false;
    }
    return true;
  }

  // Steps `count` ticks one by one; false once the cell is decided.
  bool step(uint32_t count = 1) {
    for (uint32_t k = 0; k < count && !done; ++k) {
      const tofu_status s = tofu_world_step(world.get(), 1);
      if (s == TOFU_OK) {
        ++ticks;
        if (!check("after an accepted tick")) return false;
        continue;
      }
      const std::string why = tofu_last_error();
      if (!check("after a refused tick")) return false;
      done = true;
      if (s != TOFU_E_UNSTABLE || why.empty()) {
        cell = {"BUG", fmt("tofu_world_step returned %s: \"%s\"", tofu_status_string(s), why.c_str())};
        return false;
      }
      // Refused: does the world ever get going again, and did the library
      // itself call this step stable?
      int retries_refused = 0;
      for (int retry = 0; retry < 5; ++retry) {
        const bool accepted = tofu_world_step(world.get(), 1) == TOFU_OK;
        retries_refused += !accepted;
        ticks += accepted;
        done = false;
        if (!check("after a retry")) return false;
        done = true;
      }
      double stable = 0;
      tofu_world_stable_time_step(world.get(), &stable);
      tofu_world_def d{};
      d.struct_size = sizeof d;
      tofu_world_get_def(world.get(), &d);
      const std::string tail = fmt("; %d of 5 retries refused; tofu_world_stable_time_step %.3g s", retries_refused,
                                   stable);
      if (retries_refused == 5 && stable >= 1.1 * d.time_step && !violent)
        cell = {"BUG", fmt("spurious refusal: tick %llu refused at a step the library calls stable, and the world "
                           "is stuck: %s%s",
                           (unsigned long long)(ticks + 1), why.c_str(), tail.c_str())};
      else
        cell = {"guarded", fmt("tick %llu: %s%s", (unsigned long long)(ticks + 1), why.c_str(), tail.c_str())};
      return false;
    }
    return !done;
  }

  bool set_state(const std::vector<double>* x, const std::vector<double>* v) {
    const tofu_status s = tofu_world_set_state(world.get(), x ? x->data() : nullptr, v ? v->data() : nullptr);
    if (s != TOFU_OK) {
      fail(fmt("tofu_world_set_state: %s", tofu_last_error()));
      return false;
    }
    return check("after tofu_world_set_state");
  }

  bool pose(double x, double y, double z) {
    const double p[3] = {x, y, z};
    const tofu_status s = tofu_world_set_tool_pose(world.get(), p, nullptr);
    if (s != TOFU_OK) {
      fail(fmt("tofu_world_set_tool_pose: %s", tofu_last_error()));
      return false;
    }
    return true;
  }

  // The cell when nothing went wrong.
  Cell finish(const std::string& extra = "") {
    if (!done)
      cell = {"ran", fmt("%llu ticks, max speed %.3g m/s%s%s", (unsigned long long)ticks, max_speed,
                         extra.empty() ? "" : ", ", extra.c_str())};
    cell.cpu = thread_cpu() - cpu_start;
    return cell;
  }

  std::vector<double> positions() const {
    const double* x = tofu_world_positions(world.get());
    return std::vector<double>(x, x + 3 * tofu_world_node_count(world.get()));
  }
};

void expect_acceptable(const std::string& c, tofu_integrator i, const Cell& cell) {
  record(c, i, cell);
  EXPECT_TRUE(cell.outcome == "ran" || cell.outcome == "guarded" || cell.outcome == "refused")
      << c << ", " << name(i) << ": " << cell.outcome << ": " << cell.note;
}

// ------------------------------------------------------------- the scenes

Mesh box(double edge, double spacing) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = edge;
  d.spacing = spacing;
  tofu_mesh* m = nullptr;
  EXPECT_EQ(tofu_mesh_build(&d, &m), TOFU_OK) << tofu_last_error();
  return Mesh(m);
}
const tofu_mesh* small_block() {  // 1.2 cm, 4 mm spacing: a few dozen nodes
  static Mesh m = box(0.012, 0.004);
  return m.get();
}
const tofu_mesh* paper_cube() {  // 3 cm, 3.4 mm: the paper's
  static Mesh m = box(0.03, 0.0034);
  return m.get();
}
double density_mass(const tofu_mesh* m) {
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(m, &info);
  return 0.030 / 2.7e-5 * info.volume;
}

// A deterministic velocity field touching every mode, `speed` m/s.
std::vector<double> kick(size_t node_count, double speed) {
  std::vector<double> v(3 * node_count);
  for (size_t i = 0; i < v.size(); ++i) v[i] = speed * std::sin(1.7 * double(i) + 0.3);
  return v;
}

tofu_world_def base_def(const tofu_mesh* m, tofu_integrator i) {
  tofu_world_def d = tofu_world_def_paper();  // every feature on: the guard's energy test too
  d.integrator = i;
  d.material.total_mass = density_mass(m);
  return d;
}

// The small block resting on the ground under gravity, kicked at 5 cm/s;
// speed scale: falling its own height, sqrt(2 g 1.2 cm) = 0.49 m/s.
Cell resting_block(tofu_world_def def, uint32_t ticks) {
  const tofu_mesh* m = small_block();
  Probe r;
  r.v_bound = 10 * 0.49;
  if (!r.create(m, def)) return r.cell;
  const auto v = kick(tofu_world_node_count(r.world.get()), 0.05);
  if (!r.set_state(nullptr, &v)) return r.cell;
  r.step(ticks);
  return r.finish();
}

// ---------------------------------------------------------------- cases

TEST(StabilityMatrix, SpringStiffness) {
  for (double k : {30.0, 3e3, 3e5, 3e7})
    for (tofu_integrator i : kAll) {
      tofu_world_def d = base_def(small_block(), i);
      d.material.spring_k = k;
      expect_acceptable(fmt("spring_k %g N/m (tau 1 ms, alpha 30)", k), i, resting_block(d, 200));
    }
}

TEST(StabilityMatrix, TimeStep) {
  for (double tau : {1e-5, 1e-4, 1e-3, 1e-2})
    for (tofu_integrator i : kAll) {
      tofu_world_def d = base_def(small_block(), i);
      d.time_step = tau;
      expect_acceptable(fmt("tau %g s (k 30, alpha 30)", tau), i, resting_block(d, 200));
    }
}

TEST(StabilityMatrix, Damping) {
  for (double alpha : {0.0, 0.01, 1e3})
    for (tofu_integrator i : kAll) {
      tofu_world_def d = base_def(small_block(), i);
      d.material.damping_alpha = alpha;
      expect_acceptable(fmt("alpha %g (k 30, tau 1 ms)", alpha), i, resting_block(d, 1000));
    }
}

// Mass ratio 1e4 between nodes: two tets on one face, the second 1e4 times
// flatter (node 4 very near the shared face), so node 4 has 1e-4 of node
// 3's mass; and a spring chain whose lengths differ 1e4-fold.
Cell uneven(const tofu_mesh* m, tofu_integrator i, double ratio_expected) {
  tofu_world_def d = tofu_world_def_paper();
  d.integrator = i;
  d.gravity[1] = 0;
  d.features &= ~uint32_t(TOFU_FEATURE_GROUND);
  Probe r;
  r.v_bound = 10 * 0.0175;  // the kick: 1 cm/s a component
  if (!r.create(m, d)) return r.cell;
  const size_t n = tofu_world_node_count(r.world.get());
  const double* mass = tofu_world_masses(r.world.get());
  double lo = mass[0], hi = mass[0];
  for (size_t k = 0; k < n; ++k) lo = std::min(lo, mass[k]), hi = std::max(hi, mass[k]);
  const auto v = kick(n, 0.01);
  if (!r.set_state(nullptr, &v)) return r.cell;
  r.step(1000);
  Cell c = r.finish(fmt("mass ratio %.3g", hi / lo));
  if (std::abs(hi / lo / ratio_expected - 1) > 0.2 && c.outcome != "BUG")
    c = {"BUG", fmt("test rig: mass ratio %g, not %g", hi / lo, ratio_expected)};
  return c;
}

TEST(StabilityMatrix, MassRatio) {
  const double s = 0.004, e = 1e-4;  // tet B is e times as tall as tet A
  // tet A (0,1,2,3) above the face z = 0, tet B (0,2,1,4) a sliver below it
  const std::vector<double> nodes = {0, 0, 0, s, 0, 0, 0, s, 0, 0.3 * s, 0.3 * s, s, 0.3 * s, 0.3 * s, -e * s};
  const std::vector<uint32_t> tets = {0, 1, 2, 3, 0, 2, 1, 4};
  tofu_mesh* tm = nullptr;
  const tofu_status ts = tofu_mesh_from_tets(nodes.data(), 5, tets.data(), 2, &tm);
  Mesh tet_mesh(tm);
  // Chain 0 - 1 - 2 - 3 - 4, lengths 1e-4, 1, 1e-4, 1 m: node 0 gets half of
  // the first, node 1 half of the first two: a ratio of 1e4
  const std::vector<double> chain = {0, 0, 0, 1e-4, 0, 0, 1.0001, 0, 0, 1.0002, 0, 0, 2.0002, 0, 0};
  const std::vector<uint32_t> links = {0, 1, 1, 2, 2, 3, 3, 4};
  tofu_mesh* cm = nullptr;
  const tofu_status cs = tofu_mesh_from_springs(chain.data(), 5, links.data(), 4, &cm);
  Mesh chain_mesh(cm);
  for (tofu_integrator i : kAll) {
    Cell a = ts == TOFU_OK ? uneven(tet_mesh.get(), i, 1.0 / e)
                           : Cell{"refused", fmt("tofu_mesh_from_tets: %s", tofu_last_error())};
    expect_acceptable("mass ratio 1e4 (two tets, tofu_mesh_from_tets)", i, a);
    Cell b = cs == TOFU_OK ? uneven(chain_mesh.get(), i, 1e4)
                           : Cell{"refused", fmt("tofu_mesh_from_springs: %s", tofu_last_error())};
    expect_acceptable("mass ratio 1e4 (spring chain, 1e-4 m and 1 m springs)", i, b);
  }
}

// The round stick at 10 m/s through the paper's cube, sideways at mid
// height (1 cm per tick), and on for 40 ticks after.
TEST(StabilityMatrix, FastStick) {
  for (tofu_integrator i : kAll) {
    Probe r;
    r.v_bound = 10 * 10.0;  // the stick
    r.violent = true;
    const tofu_mesh* m = paper_cube();
    if (r.create(m, base_def(m, i))) {
      const tofu_tool_def stick = tofu_tool_round_stick();
      ASSERT_EQ(tofu_world_set_tool(r.world.get(), &stick), TOFU_OK);
      for (int t = 0; t <= 50 && !r.done; ++t) {
        const double x = std::min(-0.05 + 0.01 * t, 0.05);
        if (!r.pose(x, 0.005, 0)) break;
        r.step(1);
      }
    }
    expect_acceptable("stick at 10 m/s through the cube", i, r.finish());
  }
}

// The stick's first pose inside the cube: its tip at the centre.
TEST(StabilityMatrix, TeleportedStick) {
  for (tofu_integrator i : kAll) {
    Probe r;
    r.v_bound = 10 * 0.004 / 1e-3;  // a node pushed out by the stick's radius in one tick
    r.violent = true;
    const tofu_mesh* m = paper_cube();
    if (r.create(m, base_def(m, i))) {
      const tofu_tool_def stick = tofu_tool_round_stick();
      ASSERT_EQ(tofu_world_set_tool(r.world.get(), &stick), TOFU_OK);
      if (r.pose(0, 0.015, 0)) r.step(100);
    }
    tofu_step_report rep{};
    rep.struct_size = sizeof rep;
    if (r.world) tofu_world_get_report(r.world.get(), &rep);
    expect_acceptable("stick teleported into the cube's middle", i,
                      r.finish(fmt("%zu contacts", rep.contact_count)));
  }
}

// Every spring across the plane y = 1.5 cm cut in one tick: the top half of
// the cube is set 1 cm higher, then 200 ticks.
TEST(StabilityMatrix, PlaneCutInOneTick) {
  for (tofu_integrator i : kAll) {
    Probe r;
    r.violent = true;
    const tofu_mesh* m = paper_cube();
    std::string extra;
    if (r.create(m, base_def(m, i))) {
      std::vector<double> x = r.positions();
      const uint32_t* sp = tofu_mesh_springs(m);
      tofu_mesh_info info{};
      info.struct_size = sizeof info;
      tofu_mesh_get_info(m, &info);
      size_t crossing = 0;
      for (size_t e = 0; e < info.spring_count; ++e)
        crossing += (x[3 * sp[2 * e] + 1] > 0.015) != (x[3 * sp[2 * e + 1] + 1] > 0.015);
      for (size_t k = 0; k < x.size(); k += 3)
        if (x[k + 1] > 0.015) x[k + 1] += 0.01;
      // Speed scale: the energy stored by the pull, all in motion.
      tofu_step_report e0{}, e1{};
      e0.struct_size = e1.struct_size = sizeof e0;
      tofu_world_get_report(r.world.get(), &e0);
      const bool set = r.set_state(&x, nullptr);
      tofu_world_get_report(r.world.get(), &e1);
      r.v_bound = 10 * std::sqrt(2 * std::max(0.0, e1.potential_energy - e0.potential_energy) / 0.030);
      if (set && r.step(1)) {
        tofu_step_report rep{};
        rep.struct_size = sizeof rep;
        tofu_world_get_report(r.world.get(), &rep);
        extra = fmt("%zu of %zu crossing springs cut in tick 1", rep.springs_cut_last_tick, crossing);
        if (rep.springs_cut_last_tick < crossing) r.fail("not every crossing spring was cut: " + extra);
        r.step(200);
      }
    }
    expect_acceptable("every spring of a plane cut in one tick", i, r.finish(extra));
  }
}

// A chain of 10,001 nodes along X (1 mm springs): each tick the end of what
// is left is pulled 0.6 mm further out (1.6 l0 > l_p l0), so exactly one
// spring is cut per tick, 10,000 ticks; the freed nodes fly on, alone.
void one_cut_per_tick(tofu_integrator i) {
  const size_t n = 10001;
  std::vector<double> nodes(3 * n, 0.0);
  std::vector<uint32_t> links(2 * (n - 1));
  for (size_t k = 0; k < n; ++k) nodes[3 * k] = 1e-3 * double(k);
  for (size_t k = 0; k + 1 < n; ++k) links[2 * k] = uint32_t(k), links[2 * k + 1] = uint32_t(k + 1);
  tofu_mesh* cm = nullptr;
  ASSERT_EQ(tofu_mesh_from_springs(nodes.data(), n, links.data(), n - 1, &cm), TOFU_OK) << tofu_last_error();
  Mesh chain(cm);
  {
    tofu_world_def d = tofu_world_def_paper();
    d.integrator = i;
    d.material.total_mass = 3.0;  // 0.3 g a node
    d.features &= ~uint32_t(TOFU_FEATURE_GROUND | TOFU_FEATURE_RENDER_GEOMETRY);
    Probe r;
    r.v_bound = 10 * 0.6e-3 / 1e-3;  // the pull: 0.6 mm in a tick
    r.violent = true;
    size_t cut = 0, wrong = 0;
    if (r.create(chain.get(), d)) {
      std::vector<double> x;
      for (size_t t = 0; t + 1 < n && !r.done; ++t) {
        x = r.positions();
        x[3 * t] = x[3 * (t + 1)] - 1.6e-3;  // node t, the end, pulled away from node t+1
        if (!r.set_state(&x, nullptr) || !r.step(1)) break;
        tofu_step_report rep{};
        rep.struct_size = sizeof rep;
        tofu_world_get_report(r.world.get(), &rep);
        cut += rep.springs_cut_last_tick;
        wrong += rep.springs_cut_last_tick != 1;
      }
      if (!r.done && wrong) r.fail(fmt("%zu ticks did not cut exactly one spring (%zu cut in all)", wrong, cut));
    }
    expect_acceptable("one spring cut per tick, 10,000 ticks (chain)", i, r.finish(fmt("%zu springs cut", cut)));
  }
}

// One test per integrator (implicit Euler's is the longest of the suite:
// 10,000 conjugate-gradient solves on 30,000 unknowns), so ctest -j spreads them.
TEST(StabilityMatrix, OneCutPerTick_Exponential) { one_cut_per_tick(TOFU_INTEGRATOR_EXPONENTIAL); }
TEST(StabilityMatrix, OneCutPerTick_SymplecticEuler) { one_cut_per_tick(TOFU_INTEGRATOR_SYMPLECTIC_EULER); }
TEST(StabilityMatrix, OneCutPerTick_ImplicitEuler) { one_cut_per_tick(TOFU_INTEGRATOR_IMPLICIT_EULER); }
TEST(StabilityMatrix, OneCutPerTick_Xpbd) { one_cut_per_tick(TOFU_INTEGRATOR_XPBD); }

// A node that lost every spring keeps flying: node 0 of the small block
// thrown 5 cm out at 1 m/s, no ground, gravity on, 1000 ticks. The block
// weighs 1 kg: XPBD's projection is not damped within a substep, and with
// the light nodes of tofu it pulls the node back inside the tick (the
// springs then never reach l_p l0), which tests nothing here.
TEST(StabilityMatrix, IsolatedNode) {
  for (tofu_integrator i : kAll) {
    Probe r;
    r.v_bound = 10 * 1.0;  // the throw
    r.violent = true;
    const tofu_mesh* m = small_block();
    tofu_world_def d = base_def(m, i);
    d.material.total_mass = 1.0;
    d.features &= ~uint32_t(TOFU_FEATURE_GROUND);
    std::string extra;
    if (r.create(m, d)) {
      std::vector<double> x = r.positions();
      std::vector<double> v(x.size(), 0.0);
      x[0] += 0.05;
      v[0] = 1.0;
      size_t fragments = 0;
      if (r.set_state(&x, &v) && r.step(1000)) {
        tofu_world_fragment_count(r.world.get(), &fragments);
        const double* p = tofu_world_positions(r.world.get());
        extra = fmt("%zu fragments, node 0 at x = %.3g m", fragments, p[0]);
        if (fragments < 2) r.fail("node 0 was not isolated: " + extra);
      }
    }
    expect_acceptable("isolated node keeps flying", i, r.finish(extra));
  }
}

// Zero-length springs in an imported mesh are refused at import.
TEST(StabilityMatrix, ZeroLengthSpringsRefusedAtImport) {
  const double s = 0.004;
  // tets: node 4 on top of node 3 (a zero-length edge 3-4 in tet 2)
  const std::vector<double> nodes = {0, 0, 0, s, 0, 0, 0, s, 0, 0, 0, s, 0, 0, s};
  const std::vector<uint32_t> tets = {0, 1, 2, 3, 1, 2, 3, 4};
  tofu_mesh* m = nullptr;
  const tofu_status a = tofu_mesh_from_tets(nodes.data(), 5, tets.data(), 2, &m);
  const std::string why_a = tofu_last_error();
  tofu_mesh_destroy(m);
  // springs: 0-1 of zero length
  const std::vector<double> pts = {0, 0, 0, 0, 0, 0, s, 0, 0};
  const std::vector<uint32_t> links = {0, 1, 1, 2};
  tofu_mesh* m2 = nullptr;
  const tofu_status b = tofu_mesh_from_springs(pts.data(), 3, links.data(), 2, &m2);
  const std::string why_b = tofu_last_error();
  tofu_mesh_destroy(m2);
  for (tofu_integrator i : kAll) {
    for (auto [label, status, why] : {std::make_tuple("zero-length spring (tofu_mesh_from_tets)", a, why_a),
                                      std::make_tuple("zero-length spring (tofu_mesh_from_springs)", b, why_b)}) {
      Cell c;
      if (status == TOFU_E_INVALID_ARGUMENT && !why.empty())
        c = {"refused", fmt("%s: %s", tofu_status_string(status), why.c_str())};
      else
        c = {"BUG", fmt("import returned %s (\"%s\"): a zero-length spring must be refused", tofu_status_string(status),
                        why.c_str())};
      expect_acceptable(label, i, c);
    }
  }
}

// ------------------------------------------------- the solid model's cases

// The solid model (docs/material.md) runs on symplectic Euler with
// automatic substeps; its cases are in the table under that integrator.
tofu_world_def solid_def() { return tofu_world_def_default(); }
const tofu_integrator kSolid = TOFU_INTEGRATOR_SYMPLECTIC_EULER;

TEST(StabilityMatrix, SolidStiffness) {
  for (double E : {1.2e3, 1.2e4, 1.2e5, 1.2e6}) {
    tofu_world_def d = solid_def();
    d.material.youngs_modulus = E;
    expect_acceptable(fmt("solid model: E %g Pa (auto substeps)", E), kSolid, resting_block(d, 200));
  }
  for (double nu : {0.0, 0.49, 0.499}) {
    tofu_world_def d = solid_def();
    d.material.poisson_ratio = nu;
    expect_acceptable(fmt("solid model: nu %g", nu), kSolid, resting_block(d, 200));
  }
  for (double eta : {0.0, 200.0}) {
    tofu_world_def d = solid_def();
    d.material.viscosity = eta;
    expect_acceptable(fmt("solid model: viscosity %g Pa s", eta), kSolid, resting_block(d, 500));
  }
  for (double tau : {1e-5, 1e-2}) {
    tofu_world_def d = solid_def();
    d.time_step = tau;
    expect_acceptable(fmt("solid model: tau %g s", tau), kSolid, resting_block(d, 200));
  }
  {
    tofu_world_def d = solid_def();
    d.substeps = 1;  // far past the stable step: refused at creation
    expect_acceptable("solid model: one substep at tau 1 ms", kSolid, resting_block(d, 200));
  }
}

TEST(StabilityMatrix, SolidViolentCases) {
  const tofu_mesh* m = paper_cube();
  const tofu_tool_def stick = tofu_tool_round_stick();
  {
    Probe r;
    r.v_bound = 10 * 10.0;
    r.violent = true;
    if (r.create(m, solid_def())) {
      EXPECT_EQ(tofu_world_set_tool(r.world.get(), &stick), TOFU_OK);
      for (int t = 0; t <= 50 && !r.done; ++t) {
        if (!r.pose(std::min(-0.05 + 0.01 * t, 0.05), 0.005, 0)) break;
        r.step(1);
      }
    }
    expect_acceptable("solid model: stick at 10 m/s through the cube", kSolid, r.finish());
  }
  {
    Probe r;
    r.v_bound = 10 * 0.004 / 1e-3;
    r.violent = true;
    if (r.create(m, solid_def())) {
      EXPECT_EQ(tofu_world_set_tool(r.world.get(), &stick), TOFU_OK);
      if (r.pose(0, 0.015, 0)) r.step(100);
    }
    expect_acceptable("solid model: stick teleported into the cube's middle", kSolid, r.finish());
  }
  {
    Probe r;
    r.violent = true;
    if (r.create(m, solid_def())) {
      const auto v = kick(tofu_world_node_count(r.world.get()), 1.0);  // 1 m/s a component
      r.v_bound = 10 * 1.75;
      if (r.set_state(nullptr, &v)) r.step(200);
    }
    expect_acceptable("solid model: every node kicked at 1 m/s", kSolid, r.finish());
  }
}

}  // namespace
