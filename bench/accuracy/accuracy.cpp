// Error against run time for the four integrators (docs/accuracy.md), public C API only.
//
// Two scenes, each run to a fixed simulated time T by every integrator over
// a range of tick lengths tau and substeps s (h = tau / s), and compared
// with a reference: the same model (exponential integrator) at a much
// smaller step, checked converged against a run at twice that step (their
// difference bounds the reference's own error; it is written out).
//
//  press      the paper's cube (3 cm, 3.4 mm spacing, Table 1) pressed by the
//             round stick at 1 mm/s from touching the top, to a time T
//             before the first spring cut (found by a probe run), so every
//             run has the same topology. Haptic features (cutting, friction,
//             ground). Errors: RMS node position error at T, and the RMS over
//             time (every 20 ms) of the tool force error |F - F_ref| (eq 6,
//             unfiltered), relative to the RMS of |F_ref|.
//             Two sweeps: tau with s = 1, against the tau -> 0 reference
//             (the whole tick converging: contact and tool motion included);
//             and s at tau = 1 ms (the haptic tick), against both that
//             reference and the tau = 1 ms, s -> inf one (the integrator
//             alone converging at a fixed contact step).
//  vibration  a stiff 1.2 cm block at the paper's spacing and density
//             (87 nodes, 382 springs), spring_k 3000, alpha 0.01, no gravity,
//             ground or cutting, kicked by a smooth deterministic velocity
//             field (low-passed, see vibration_scene), to T = 10 ms at
//             tau = 1 ms and s = 1 .. 8192. Error: RMS node position error
//             at T (no tool, no force).
//
// CPU time is CLOCK_THREAD_CPUTIME_ID around the ticks only (not the world's
// creation); a run shorter than 0.3 s of CPU is repeated and the fastest
// kept (the results are bit-identical, only the machine's noise differs).
//
//   tofu_accuracy [--quick] [--scene press|vibration|all] > accuracy.csv
//
// Writes CSV on stdout (one row per run, then `reference` rows), progress
// on stderr. --quick: a coarser sweep and cheaper references (seconds).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tofu/tofu.h"

namespace {

const tofu_integrator kIntegrators[] = {TOFU_INTEGRATOR_EXPONENTIAL, TOFU_INTEGRATOR_SYMPLECTIC_EULER,
                                        TOFU_INTEGRATOR_IMPLICIT_EULER, TOFU_INTEGRATOR_XPBD};

const char* integrator_name(tofu_integrator i) {
  switch (i) {
    case TOFU_INTEGRATOR_EXPONENTIAL: return "exponential";
    case TOFU_INTEGRATOR_SYMPLECTIC_EULER: return "symplectic_euler";
    case TOFU_INTEGRATOR_IMPLICIT_EULER: return "implicit_euler";
    case TOFU_INTEGRATOR_XPBD: return "xpbd";
  }
  return "?";
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

[[noreturn]] void die(const char* what) {
  std::fprintf(stderr, "tofu_accuracy: %s: %s\n", what, tofu_last_error());
  std::exit(1);
}

// ------------------------------------------------------------------ scenes

struct Scene {
  std::string name;
  tofu_mesh* mesh = nullptr;
  tofu_world_def def{};
  bool tool = false;          // press: the round stick at 1 mm/s
  double top = 0;             // highest rest y (press)
  double speed = 1e-3;        // m/s, down
  std::vector<double> start_x, kick;  // vibration: initial state
  double sample_dt = 0.02;    // s, force samples (a multiple of every tau)
};

tofu_mesh* paper_cube() {
  tofu_mesh_def d = tofu_mesh_def_default();
  tofu_mesh* m = nullptr;
  if (tofu_mesh_build(&d, &m) != TOFU_OK) die("tofu_mesh_build");
  return m;
}

Scene press_scene(tofu_mesh* mesh) {
  Scene s;
  s.name = "press";
  s.mesh = mesh;
  s.def = tofu_world_def_paper();  // Table 1: k 30, alpha 30, l_p 1.3, mu 3 / 1.5
  s.def.features = TOFU_FEATURE_CUTTING | TOFU_FEATURE_FRICTION | TOFU_FEATURE_GROUND;
  s.tool = true;
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh, &info);
  const double* x = tofu_mesh_rest_positions(mesh);
  s.top = x[1];
  for (size_t i = 0; i < info.node_count; ++i) s.top = std::max(s.top, x[3 * i + 1]);
  return s;
}

tofu_mesh* vibration_block() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.012;  // 87 nodes, 382 springs at 3.4 mm
  tofu_mesh* m = nullptr;
  if (tofu_mesh_build(&d, &m) != TOFU_OK) die("tofu_mesh_build");
  return m;
}

Scene vibration_scene(tofu_mesh* mesh) {
  Scene s;
  s.name = "vibration";
  s.mesh = mesh;
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh, &info);
  s.def = tofu_world_def_paper();
  s.def.material.total_mass = 0.030 / 2.7e-5 * info.volume;  // the paper's density
  s.def.material.spring_k = 3000;
  s.def.material.damping_alpha = 0.01;
  s.def.gravity[0] = s.def.gravity[1] = s.def.gravity[2] = 0;
  s.def.features = TOFU_FEATURE_ENERGY;  // no ground, no cutting; the guard's energy test on
  const double* x = tofu_mesh_rest_positions(mesh);
  // A smooth field of a few low and middle modes (bending, twist, shear)...
  const double L = 0.012, pi = 3.14159265358979323846;
  std::vector<double> kick(3 * info.node_count);
  for (size_t i = 0; i < info.node_count; ++i) {
    const double u = x[3 * i] / L, w = x[3 * i + 1] / L - 0.5, z = x[3 * i + 2] / L;  // each in [-0.5, 0.5]
    kick[3 * i + 0] = std::sin(2 * pi * w) + 0.3 * std::cos(3 * pi * z) - 0.4 * w;
    kick[3 * i + 1] = 0.5 * std::sin(2 * pi * z) + 0.2 * std::sin(5 * pi * u);
    kick[3 * i + 2] = std::sin(2 * pi * u) + 0.4 * u * std::cos(pi * w);
  }
  // ...low-passed: a smooth field on an irregular mesh still holds some of
  // the fastest modes, which the dissipative schemes erase (an O(1) error
  // in them until h ~ 1e-8 s). Five implicit Euler steps of 0.2 ms damp the
  // modes with omega h >> 1 by 1e-5 and more and keep the slow ones; the
  // filtered state (displacement and velocity) is scaled to 5 cm/s RMS.
  tofu_world_def f = s.def;
  f.integrator = TOFU_INTEGRATOR_IMPLICIT_EULER;
  f.time_step = 2e-4;
  f.features = 0;
  tofu_world* w = nullptr;
  if (tofu_world_create(mesh, &f, &w) != TOFU_OK) die("tofu_world_create (filter)");
  if (tofu_world_set_state(w, nullptr, kick.data()) != TOFU_OK) die("tofu_world_set_state (filter)");
  if (tofu_world_step(w, 5) != TOFU_OK) die("tofu_world_step (filter)");
  const size_t n3 = 3 * info.node_count;
  const double* fx = tofu_world_positions(w);
  const double* fv = tofu_world_velocities(w);
  double sum = 0;
  for (size_t i = 0; i < n3; ++i) sum += fv[i] * fv[i];
  const double scale = 0.05 / std::sqrt(sum / double(info.node_count));
  s.start_x.resize(n3);
  s.kick.resize(n3);
  for (size_t i = 0; i < n3; ++i) {
    s.start_x[i] = x[i] + scale * (fx[i] - x[i]);
    s.kick[i] = scale * fv[i];
  }
  tofu_world_destroy(w);
  return s;
}

// -------------------------------------------------------------------- runs

struct Run {
  tofu_integrator integrator = TOFU_INTEGRATOR_EXPONENTIAL;
  double tau = 1e-3;
  uint32_t substeps = 1;
  double T = 0;
  // results
  tofu_status status = TOFU_OK;
  std::string error;
  uint64_t ticks_done = 0;
  double cpu = 0;                      // s, best of the repetitions
  size_t cuts = 0;                     // springs cut up to T (must be 0)
  uint64_t first_cut_tick = 0;         // probe: tick of the first cut (0: none)
  std::vector<double> x, v;            // at T
  std::vector<double> force;           // 3 per sample
  double stable_tau = 0;               // tofu_world_stable_time_step at creation
};

// Ticks of tau in T (T is chosen a multiple of every tau used).
uint64_t ticks_in(double T, double tau) { return uint64_t(std::llround(T / tau)); }

void run_once(const Scene& sc, Run& r, bool stop_at_first_cut) {
  tofu_world_def def = sc.def;
  def.integrator = r.integrator;
  def.time_step = r.tau;
  def.substeps = r.substeps;
  tofu_world* w = nullptr;
  if (tofu_world_create(sc.mesh, &def, &w) != TOFU_OK) die("tofu_world_create");
  tofu_world_stable_time_step(w, &r.stable_tau);
  if (!sc.kick.empty() && tofu_world_set_state(w, sc.start_x.data(), sc.kick.data()) != TOFU_OK)
    die("tofu_world_set_state");
  if (sc.tool) {
    const tofu_tool_def stick = tofu_tool_round_stick();
    if (tofu_world_set_tool(w, &stick) != TOFU_OK) die("tofu_world_set_tool");
    const double start[3] = {0, sc.top, 0};  // touching the top face at t = 0
    if (tofu_world_set_tool_pose(w, start, nullptr) != TOFU_OK) die("tofu_world_set_tool_pose");
  }
  const uint64_t n = ticks_in(r.T, r.tau);
  const uint64_t every = std::max<uint64_t>(1, uint64_t(std::llround(sc.sample_dt / r.tau)));
  r.force.clear();
  r.force.reserve(3 * (n / every + 1));
  r.cuts = 0;
  r.first_cut_tick = 0;
  r.status = TOFU_OK;
  r.ticks_done = 0;
  tofu_step_report rep{};
  rep.struct_size = sizeof rep;
  const double t0 = thread_cpu_seconds();
  for (uint64_t k = 0; k < n; ++k) {
    if (sc.tool) {
      const double pos[3] = {0, sc.top - sc.speed * double(k + 1) * r.tau, 0};
      tofu_world_set_tool_pose(w, pos, nullptr);
    }
    const tofu_status s = tofu_world_step(w, 1);
    if (s != TOFU_OK) {
      r.status = s;
      r.error = tofu_last_error();
      break;
    }
    r.ticks_done = k + 1;
    if (sc.tool || stop_at_first_cut) {
      tofu_world_get_report(w, &rep);
      if (rep.springs_cut_last_tick) {
        if (!r.cuts) r.first_cut_tick = k + 1;
        r.cuts += rep.springs_cut_last_tick;
        if (stop_at_first_cut) break;
      }
      if ((k + 1) % every == 0) r.force.insert(r.force.end(), rep.tool_force, rep.tool_force + 3);
    }
  }
  const double cpu = thread_cpu_seconds() - t0;
  r.cpu = r.cpu > 0 ? std::min(r.cpu, cpu) : cpu;
  const size_t n3 = 3 * tofu_world_node_count(w);
  r.x.assign(tofu_world_positions(w), tofu_world_positions(w) + n3);
  r.v.assign(tofu_world_velocities(w), tofu_world_velocities(w) + n3);
  tofu_world_destroy(w);
}

void run(const Scene& sc, Run& r) {
  r.cpu = 0;
  double spent = 0;
  for (int rep = 0; rep < 3; ++rep) {
    run_once(sc, r, false);
    spent += r.cpu;
    if (r.status != TOFU_OK || r.cpu >= 0.3 || spent >= 0.6) break;
  }
}

// ----------------------------------------------------------------- errors

double rms_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  const size_t n = std::min(a.size(), b.size()) / 3;
  for (size_t i = 0; i < 3 * n; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return n ? std::sqrt(sum / double(n)) : NAN;
}

double rms_norm(const std::vector<double>& a) {
  double sum = 0;
  for (double v : a) sum += v * v;
  return a.size() >= 3 ? std::sqrt(sum / double(a.size() / 3)) : NAN;
}

// RMS over the samples of |F - F_ref| (absolute, N).
double force_error(const Run& r, const Run& ref) {
  if (r.force.size() != ref.force.size() || r.force.empty()) return NAN;
  return rms_diff(r.force, ref.force);
}

// ------------------------------------------------------------------ output

void csv_header() {
  std::printf("scene,sweep,integrator,tau,substeps,h,T,status,ticks,cpu_s,cpu_per_tick_us,cpu_per_sim_s,"
              "stable_tau,cuts,pos_rms_m,pos_rel,force_rms_N,force_rel,pos_rms_vs_tick_ref_m,force_rel_vs_tick_ref\n");
}

void csv_row(const Scene& sc, const char* sweep, const Run& r, const Run& ref, const Run* tick_ref,
             double pos_scale, double force_scale) {
  const bool ok = r.status == TOFU_OK;
  const double pos = ok ? rms_diff(r.x, ref.x) : NAN;
  const double force = ok && sc.tool ? force_error(r, ref) : NAN;
  const double pos_t = ok && tick_ref ? rms_diff(r.x, tick_ref->x) : NAN;
  const double force_t = ok && tick_ref && sc.tool ? force_error(r, *tick_ref) / force_scale : NAN;
  // guarded: the tick guard refused a tick (TOFU_E_UNSTABLE); diverged: it
  // ran, but the error is larger than the motion itself (an unstable run the
  // guard let through: symplectic Euler is exempt from its energy test).
  const char* status = !ok ? (r.status == TOFU_E_UNSTABLE ? "guarded" : "error")
                           : r.cuts ? "cut" : pos > pos_scale ? "diverged" : "ok";
  const double ticks = double(r.ticks_done);
  std::printf("%s,%s,%s,%.9g,%u,%.9g,%.9g,%s,%llu,%.6g,%.6g,%.6g,%.6g,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
              sc.name.c_str(), sweep, integrator_name(r.integrator), r.tau, r.substeps, r.tau / r.substeps, r.T,
              status, (unsigned long long)r.ticks_done, r.cpu, ticks > 0 ? 1e6 * r.cpu / ticks : NAN,
              ticks > 0 ? r.cpu / (ticks * r.tau) : NAN, r.stable_tau, r.cuts, pos, pos / pos_scale, force,
              force / force_scale, pos_t, force_t);
  std::fflush(stdout);
  std::fprintf(stderr, "  %-9s %-16s tau %-9.4g s %-4u %-8s cpu/tick %8.2f us  pos %.3g m  force %.3g\n",
               sc.name.c_str(), integrator_name(r.integrator), r.tau, r.substeps, status,
               ticks > 0 ? 1e6 * r.cpu / ticks : 0.0, pos, force / force_scale);
}

// reference,<scene>,<which>,<h>,<h of the check>,<difference in position>,<difference in force>
void reference_row(const Scene& sc, const char* which, const Run& ref, const Run& check, double pos_scale,
                   double force_scale) {
  const double pos = rms_diff(ref.x, check.x);
  const double force = sc.tool ? force_error(ref, check) / force_scale : NAN;
  std::printf("reference,%s,%s,%.9g,%.9g,%.9g,%s,%.6g,%.6g,%.6g,%.6g,%zu,%zu\n", sc.name.c_str(), which,
              ref.tau / ref.substeps, check.tau / check.substeps, ref.T, ref.status == TOFU_OK ? "ok" : "failed",
              pos, pos / pos_scale, force, ref.cpu, ref.cuts, check.cuts);
  std::fprintf(stderr, "  reference %s %s: h %.4g s vs %.4g s: position %.3g m (%.3g rel), force %.3g rel, %zu/%zu cuts\n",
               sc.name.c_str(), which, ref.tau / ref.substeps, check.tau / check.substeps, pos, pos / pos_scale,
               force, ref.cuts, check.cuts);
}

Run make_run(tofu_integrator i, double tau, uint32_t s, double T) {
  Run r;
  r.integrator = i;
  r.tau = tau;
  r.substeps = s;
  r.T = T;
  return r;
}

void reference_or_die(const Scene& sc, Run& r, const char* what) {
  std::fprintf(stderr, "  reference %s: %s tau %.4g s, %u substeps, to %.3g s...\n", sc.name.c_str(), what, r.tau,
               r.substeps, r.T);
  run_once(sc, r, false);
  if (r.status != TOFU_OK) {
    std::fprintf(stderr, "tofu_accuracy: the %s reference failed: %s\n", what, r.error.c_str());
    std::exit(1);
  }
}

// ------------------------------------------------------------------ sweeps

void press(bool quick) {
  tofu_mesh* mesh = paper_cube();
  Scene sc = press_scene(mesh);

  // The time of the first cut, from a probe at the finest tested tick.
  const double tau_fine = quick ? 5e-4 : 2.5e-4;
  Run probe = make_run(TOFU_INTEGRATOR_EXPONENTIAL, tau_fine, 1, 20.0);
  run_once(sc, probe, true);
  if (!probe.first_cut_tick) die("the probe press never cut a spring in 20 s");
  const double t_cut = double(probe.first_cut_tick) * tau_fine;
  // T: 90% of it, down to a multiple of 20 ms (so of every tau), so no run
  // cuts (each run checks it).
  const double T = std::floor(0.9 * t_cut / 0.02) * 0.02;
  std::fprintf(stderr, "press: first cut at %.4f s (depth %.2f mm below the top); runs stop at T = %.2f s\n", t_cut,
               1e3 * sc.speed * t_cut, T);
  std::printf("probe,press,first_cut_s,%.6g,T,%.6g,tau,%.6g\n", t_cut, T, tau_fine);

  // References (the exponential integrator): the tick converging (tau -> 0,
  // s = 1) and the integrator converging at tau = 1 ms (s -> inf), each
  // checked against a run at twice its step. A press tick costs ~50 us
  // here, so the references are 64 (tau) and 32 (s) times finer than the
  // finest tested run, not more; the check rows say how converged they are.
  std::vector<double> taus = quick ? std::vector<double>{2e-3, 1e-3, 5e-4}
                                   : std::vector<double>{4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4};
  std::vector<uint32_t> subs = quick ? std::vector<uint32_t>{1, 2, 4} : std::vector<uint32_t>{1, 2, 4, 8};
  const uint32_t s_max = subs.back();
  const double fine = quick ? 16 : 64;
  const uint32_t sfine = quick ? 16 : 32;
  Run ref = make_run(TOFU_INTEGRATOR_EXPONENTIAL, tau_fine / fine, 1, T);
  Run ref_check = make_run(TOFU_INTEGRATOR_EXPONENTIAL, tau_fine / fine * 2, 1, T);
  Run tick_ref = make_run(TOFU_INTEGRATOR_EXPONENTIAL, 1e-3, sfine * s_max, T);
  Run tick_check = make_run(TOFU_INTEGRATOR_EXPONENTIAL, 1e-3, sfine * s_max / 2, T);
  reference_or_die(sc, ref, "tau -> 0");
  reference_or_die(sc, ref_check, "tau -> 0 (check, twice the step)");
  reference_or_die(sc, tick_ref, "tau = 1 ms, s -> inf");
  reference_or_die(sc, tick_check, "tau = 1 ms, s -> inf (check, twice the step)");
  const double pos_scale = rms_diff(ref.x, std::vector<double>(tofu_mesh_rest_positions(mesh),
                                                              tofu_mesh_rest_positions(mesh) + ref.x.size()));
  const double force_scale = rms_norm(ref.force);
  std::printf("scale,press,pos_rms_displacement_m,%.6g,force_rms_N,%.6g,final_force_y_N,%.6g\n", pos_scale,
              force_scale, ref.force.empty() ? NAN : ref.force[ref.force.size() - 2]);
  reference_row(sc, "tau", ref, ref_check, pos_scale, force_scale);
  reference_row(sc, "substeps", tick_ref, tick_check, pos_scale, force_scale);

  for (tofu_integrator integ : kIntegrators) {
    for (double tau : taus) {
      Run r = make_run(integ, tau, 1, T);
      run(sc, r);
      csv_row(sc, "tau", r, ref, nullptr, pos_scale, force_scale);
    }
    for (uint32_t s : subs) {
      Run r = make_run(integ, 1e-3, s, T);
      run(sc, r);
      csv_row(sc, "substeps", r, ref, &tick_ref, pos_scale, force_scale);
    }
  }
  tofu_mesh_destroy(mesh);
}

void vibration(bool quick) {
  tofu_mesh* mesh = vibration_block();
  Scene sc = vibration_scene(mesh);
  const double T = 0.01, tau = 1e-3;
  // The explicit schemes need small steps here (symplectic Euler h < 4e-5 s;
  // the exponential one, nearly undamped, h < 2a/omega_max^2 ~ 5e-7 s), and
  // the dissipative ones reach their first order only below ~1e-6 s: the
  // sweep goes down to h = 0.12 us (cheap: 10 ticks of a small block).
  const uint32_t s_max = quick ? 1024 : 8192;
  // (no tool: a tick of tau / 64 with s substeps is the same as 64 s substeps)
  Run ref = make_run(TOFU_INTEGRATOR_EXPONENTIAL, tau / 64, s_max, T);
  Run check = make_run(TOFU_INTEGRATOR_EXPONENTIAL, tau / 32, s_max, T);
  reference_or_die(sc, ref, "h -> 0");
  reference_or_die(sc, check, "h -> 0 (check, twice the step)");
  const double pos_scale = rms_diff(ref.x, sc.start_x);
  std::printf("scale,vibration,pos_rms_displacement_m,%.6g,force_rms_N,nan,final_force_y_N,nan\n", pos_scale);
  reference_row(sc, "substeps", ref, check, pos_scale, 1.0);
  for (tofu_integrator integ : kIntegrators) {
    for (uint32_t s = 1; s <= s_max; s *= 2) {
      Run r = make_run(integ, tau, s, T);
      run(sc, r);
      csv_row(sc, "substeps", r, ref, nullptr, pos_scale, 1.0);
    }
  }
  tofu_mesh_destroy(mesh);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string scene = "all";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--scene") && i + 1 < argc) {
      scene = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--scene press|vibration|all]\n", argv[0]);
      return 2;
    }
  }
  csv_header();
  if (scene == "all" || scene == "press") press(quick);
  if (scene == "all" || scene == "vibration") vibration(quick);
  return 0;
}
