// Two nodes and one spring along X. The stretch u = |x2 - x1| - l0 obeys
// m u'' + c u' + 2k u = 0 (each node is damped against the world, eq 1), a
// damped oscillator with omega0^2 = 2k/m and zeta = c / (2 m omega0).
#include <cmath>

#include "test_helpers.h"

namespace {

constexpr double kRest = 0.01;    // l0, m
constexpr double kStretch = 1e-3; // initial u, m

struct Pair {
  MeshPtr mesh;
  WorldPtr world;
};

Pair make_pair(double alpha, double tau, uint32_t substeps) {
  Pair p;
  p.mesh = springs_mesh({0, 0, 0, kRest, 0, 0}, {0, 1});
  tofu_world_def def = bare_world_def();
  def.material.damping_alpha = alpha;
  def.time_step = tau;
  def.substeps = substeps;
  p.world = make_world(p.mesh.get(), def);
  const double x[6] = {-kStretch / 2, 0, 0, kRest + kStretch / 2, 0, 0};
  EXPECT_EQ(tofu_world_set_state(p.world.get(), x, nullptr), TOFU_OK);
  return p;
}

double stretch(const tofu_world* w) {
  const double* x = tofu_world_positions(w);
  return (x[3] - x[0]) - kRest;
}

// u(t) for u(0) = u0, u'(0) = 0, underdamped.
double exact_stretch(double m, double c, double k, double t) {
  const double w0 = std::sqrt(2 * k / m), zeta = c / (2 * m * w0);
  const double wd = w0 * std::sqrt(1 - zeta * zeta);
  return kStretch * std::exp(-zeta * w0 * t) * (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
}

// Largest deviation from the closed form over two periods.
double max_error(double alpha, double tau, uint32_t substeps) {
  Pair p = make_pair(alpha, tau, substeps);
  const double m = tofu_world_masses(p.world.get())[0], c = tofu_world_damping(p.world.get())[0];
  tofu_world_def def{};
  def.struct_size = sizeof def;
  tofu_world_get_def(p.world.get(), &def);
  const double period = 2 * M_PI / std::sqrt(2 * def.material.spring_k / m);
  const uint32_t ticks = uint32_t(2 * period / tau);
  double worst = 0;
  for (uint32_t t = 1; t <= ticks; ++t) {
    EXPECT_EQ(tofu_world_step(p.world.get(), 1), TOFU_OK);
    worst = std::max(worst, std::abs(stretch(p.world.get()) - exact_stretch(m, c, def.material.spring_k, t * tau)));
  }
  return worst;
}

TEST(SpringPair, MassesAreHalfEachAndDampingFollowsEq2) {
  Pair p = make_pair(0.1, 1e-4, 1);
  const double m0 = tofu_world_masses(p.world.get())[0], m1 = tofu_world_masses(p.world.get())[1];
  EXPECT_DOUBLE_EQ(m0, 0.015);
  EXPECT_DOUBLE_EQ(m1, 0.015);
  EXPECT_DOUBLE_EQ(tofu_world_damping(p.world.get())[0], 2 * 0.1 * std::sqrt(30.0 * 0.015));
}

TEST(SpringPair, DampedOscillationMatchesClosedForm) {
  // h = 1e-5 s against a period of ~0.1 s.
  EXPECT_LT(max_error(0.1, 1e-4, 10), 0.01 * kStretch);
}

TEST(SpringPair, ErrorIsFirstOrderInTheSubstep) {
  const double coarse = max_error(0.1, 1e-4, 2), fine = max_error(0.1, 1e-4, 8);
  const double order = std::log(coarse / fine) / std::log(4.0);
  EXPECT_GT(order, 0.85);
  EXPECT_LT(order, 1.25);
}

TEST(SpringPair, EnergyNeverRisesWithDamping) {
  for (double alpha : {0.05, 1.0, 30.0}) {
    Pair p = make_pair(alpha, 1e-4, 4);
    double last = report_of(p.world.get()).potential_energy;
    EXPECT_NEAR(last, 0.5 * 30.0 * kStretch * kStretch, 1e-15);
    for (int t = 0; t < 3000; ++t) {
      ASSERT_EQ(tofu_world_step(p.world.get(), 1), TOFU_OK);
      const tofu_step_report r = report_of(p.world.get());
      const double e = r.kinetic_energy + r.potential_energy;
      ASSERT_LE(e, last * (1 + 1e-12)) << "alpha " << alpha << " tick " << t;
      last = e;
    }
    EXPECT_LT(last, 0.5 * 30.0 * kStretch * kStretch);
  }
}

}  // namespace
