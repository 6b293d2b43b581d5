// The fidelity table of docs/material.md: the paper's press and a few
// material checks, on the paper's model and on the solid model side by
// side, as a materials scientist would measure them. Not a benchmark of
// speed: every figure is a physical outcome.
//
//   build/bench/tofu_fidelity [--quick]       (markdown table on stdout)
//   build/bench/tofu_fidelity --accuracy      (the solid model's error against its run time)
//
// --quick skips the 0.5 mm/s press and the 2.4 mm mesh (about a minute).
#include <tofu/tofu.h>
#include <tofu/tofu.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

namespace {

// The paper's box at `spacing` (the RAII owners of bindings/cpp/tofu.hpp:
// a failing call throws tofu::Error, which main reports).
tofu::Mesh box_mesh(double spacing) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.spacing = spacing;
  return tofu::Mesh::build(d);
}

tofu_tet_stats tet_stats(const tofu::World& w) {
  tofu_tet_stats s{};
  s.struct_size = sizeof s;
  tofu::check(tofu_world_get_tet_stats(w.get(), &s));
  return s;
}

tofu_world_def model(bool solid) { return solid ? tofu_world_def_default() : tofu_world_def_paper(); }

// The 8 mm stick pressed from 0.1 mm above the top to `depth` at `speed`;
// F_b's Y per tick.
std::vector<double> press(tofu::World& w, double speed, double depth, const std::function<void()>& each = nullptr) {
  tofu_tool_def stick = tofu_tool_round_stick();
  tofu_world_set_tool(w.get(), &stick);
  std::vector<double> f;
  const size_t ticks = size_t(std::lround((depth + 1e-4) / (speed * 1e-3)));
  for (size_t t = 0; t <= ticks; ++t) {
    const double p[3] = {0, 0.0301 - speed * 1e-3 * double(t), 0};
    tofu_world_set_tool_pose(w.get(), p, nullptr);
    if (tofu_world_step(w.get(), 1) != TOFU_OK) {
      std::fprintf(stderr, "press: %s\n", tofu_last_error());
      break;
    }
    f.push_back(w.report().tool_force_filtered[1]);
    if (each) each();
  }
  return f;
}

double depth_at(size_t t, double speed) { return speed * 1e-3 * double(t) - 1e-4; }

struct Row {
  std::string what, paper, solid, real;
};

std::string fmt(const char* f, double a) {
  char b[128];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

// Press rows: volume, inversions, the column, the force build-up.
void press_rows(std::vector<Row>& rows) {
  Row volume{"volume of the intact tets after the 20 mm press (least during it)", "", "", "~1.0"};
  Row inverted{"intact tets inverted (most at once)", "", "", "0"};
  Row column{"upper column under the stick carried down with it (ends under it, 5 mm or more lower)", "", "", "none: a hole"};
  Row buildup{"force at 18-22 mm / force at the first yield", "", "", "about 1-2x"};
  for (bool solid : {false, true}) {
    const tofu::Mesh mesh = box_mesh(0.0034);
    tofu::World w(mesh, model(solid));
    double least = 1;
    size_t most = 0;
    const double speed = 0.001;
    const std::vector<double> f = press(w, speed, 0.022, [&] {
      const tofu_tet_stats s = tet_stats(w);
      least = std::min(least, s.intact_volume_ratio), most = std::max(most, s.inverted_count);
    });
    // First yield: the first drop of F_b by a fifth below its running peak.
    size_t yield = 0;
    double peak = 0;
    for (size_t t = 0; t < f.size(); ++t) {
      if (f[t] > peak) peak = f[t], yield = t;
      if (f[t] < 0.8 * peak && peak > 0.05) break;
    }
    double deep = 0;
    int n = 0;
    for (size_t t = 0; t < f.size(); ++t)
      if (depth_at(t, speed) >= 0.018 && depth_at(t, speed) <= 0.022) deep += f[t], ++n;
    deep /= std::max(1, n);
    const double* x0 = tofu_mesh_rest_positions(mesh.get());
    const double* x = tofu_world_positions(w.get());
    size_t col = 0, carried = 0;
    for (size_t i = 0; i < tofu_world_node_count(w.get()); ++i) {
      if (std::hypot(x0[3 * i], x0[3 * i + 2]) > 0.0035 || x0[3 * i + 1] < 0.018) continue;
      ++col;
      carried += x[3 * i + 1] < x0[3 * i + 1] - 0.005 && std::hypot(x[3 * i], x[3 * i + 2]) < 0.005;
    }
    const tofu_tet_stats end = tet_stats(w);
    (solid ? volume.solid : volume.paper) = fmt("%.3f", end.intact_volume_ratio) + fmt(" (%.3f)", least);
    (solid ? inverted.solid : inverted.paper) = fmt("%.0f", double(end.inverted_count)) + fmt(" (%.0f)", double(most));
    (solid ? column.solid : column.paper) = fmt("%.0f", double(carried)) + fmt(" of %.0f", double(col));
    (solid ? buildup.solid : buildup.paper) =
        fmt("%.2fx", deep / f[yield]) + fmt(" (%.2f N", deep) + fmt(" / %.2f N", f[yield]) + fmt(" at %.1f mm)", depth_at(yield, speed) * 1e3);
  }
  rows.push_back(volume), rows.push_back(inverted), rows.push_back(column), rows.push_back(buildup);
}

void speed_rows(std::vector<Row>& rows, bool quick) {
  Row r{"springs cut, 20 mm deep, stick at 0.5 / 1 / 2 mm/s; volume", "", "", "about the same at all three"};
  for (bool solid : {false, true}) {
    std::string cut, vol;
    for (double speed : {0.0005, 0.001, 0.002}) {
      if (quick && speed < 0.001) continue;
      const tofu::Mesh mesh = box_mesh(0.0034);
      tofu::World w(mesh, model(solid));
      press(w, speed, 0.020);
      cut += (cut.empty() ? "" : " / ") + fmt("%.0f", double(mesh.spring_count() - w.report().springs_alive));
      vol += (vol.empty() ? "" : " / ") + fmt("%.2f", tet_stats(w).intact_volume_ratio);
    }
    (solid ? r.solid : r.paper) = cut + "; " + vol;
  }
  rows.push_back(r);
}

// Uniaxial compression of the cube turned so that lattice axis `axis` is
// vertical: frictionless ground and plate, no gravity, 3 % strain.
double plate_force(bool solid, int axis) {
  const tofu::Mesh base = box_mesh(0.0034);
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(base.get(), &info);
  std::vector<double> x(tofu_mesh_rest_positions(base.get()), tofu_mesh_rest_positions(base.get()) + 3 * info.node_count);
  for (size_t i = 0; i < info.node_count; ++i) {
    double* p = &x[3 * i];
    const double a = p[0], b = p[1], c = p[2];
    if (axis == 0) p[0] = -b + 0.015, p[1] = a + 0.015, p[2] = c;
    if (axis == 2) p[0] = a, p[1] = c + 0.015, p[2] = -b + 0.015;
  }
  tofu_mesh* raw = nullptr;
  if (tofu_mesh_from_tets(x.data(), info.node_count, tofu_mesh_tets(base.get()), info.tet_count, &raw) != TOFU_OK)
    return NAN;
  const tofu::Mesh m(raw);
  tofu_world_def d = model(solid);
  d.gravity[1] = 0;
  d.features &= ~uint32_t(TOFU_FEATURE_FRICTION | TOFU_FEATURE_CUTTING);
  if (solid) d.material.absolute_damping = 300;
  double force = NAN;
  {
    tofu::World w(m, d);
    tofu_tool_def plate = tofu_tool_square_stick();
    plate.width = plate.depth = 0.1;
    tofu_world_set_tool(w.get(), &plate);
    // The mean over the last 200 ticks: the paper model's contacts come and
    // go every few ticks (the chatter of the next row).
    double sum = 0;
    int count = 0;
    for (int t = 0; t <= 600; ++t) {
      const double p[3] = {0, 0.03001 - std::min(1.0, t / 200.0) * (0.03001 - 0.0291), 0};
      tofu_world_set_tool_pose(w.get(), p, nullptr);
      if (tofu_world_step(w.get(), 1) != TOFU_OK) break;
      if (t > 400) sum += w.report().tool_force[1], ++count;
    }
    force = count ? sum / count : NAN;
  }
  return force;
}

void isotropy_rows(std::vector<Row>& rows) {
  Row r{"plate force at 3% strain (mean of 200 ticks), pressed along y / x / z (max/min)", "", "", "the same along every axis"};
  for (bool solid : {false, true}) {
    const double y = plate_force(solid, 1), xx = plate_force(solid, 0), z = plate_force(solid, 2);
    (solid ? r.solid : r.paper) = fmt("%.3f", y) + fmt(" / %.3f", xx) + fmt(" / %.3f N", z) +
                                  fmt(" (%.2fx)", std::max({y, xx, z}) / std::min({y, xx, z}));
  }
  rows.push_back(r);
}

void plate_rest_rows(std::vector<Row>& rows) {
  Row r{"frictionless plate resting on half the top: count changes in 200 ticks; worst force change a tick; tangential force", "", "",
        "steady; no tangential force"};
  for (bool solid : {false, true}) {
    const tofu::Mesh mesh = box_mesh(0.0034);
    tofu_world_def d = model(solid);
    d.features &= ~uint32_t(TOFU_FEATURE_FRICTION);
    tofu::World w(mesh, d);
    tofu_tool_def plate = tofu_tool_square_stick();
    plate.width = 0.03, plate.depth = 0.04;
    tofu_world_set_tool(w.get(), &plate);
    std::vector<tofu_step_report> held;
    for (int t = 0; t < 900; ++t) {
      const double p[3] = {0.015, 0.0301 - std::min(1.0, t / 200.0) * 0.0006, 0};
      tofu_world_set_tool_pose(w.get(), p, nullptr);
      if (tofu_world_step(w.get(), 1) != TOFU_OK) break;
      if (t >= 700) held.push_back(w.report());
    }
    size_t changes = 0;
    double jump = 0, tangential = 0;
    for (size_t k = 1; k < held.size(); ++k) {
      changes += held[k].contact_count != held[k - 1].contact_count;
      jump = std::max(jump, std::abs(held[k].tool_force[1] - held[k - 1].tool_force[1]) / std::abs(held[k - 1].tool_force[1]));
      tangential = std::max({tangential, std::abs(held[k].tool_force[0]), std::abs(held[k].tool_force[2])});
    }
    (solid ? r.solid : r.paper) = fmt("%.0f", double(changes)) + fmt("; %.1f%%", 100 * jump) + fmt("; %.3g N", tangential);
  }
  rows.push_back(r);
}

void fall_rows(std::vector<Row>& rows) {
  Row r{"a free cube, no ground, after 0.2 s: falling at", "", "", "1.96 m/s (g t)"};
  for (bool solid : {false, true}) {
    const tofu::Mesh mesh = box_mesh(0.0034);
    tofu_world_def d = model(solid);
    d.features &= ~uint32_t(TOFU_FEATURE_GROUND);
    tofu::World w(mesh, d);
    tofu_world_step(w.get(), 200);
    const double* v = tofu_world_velocities(w.get());
    const double* m = tofu_world_masses(w.get());
    double p = 0, total = 0;
    for (size_t i = 0; i < tofu_world_node_count(w.get()); ++i) p += m[i] * v[3 * i + 1], total += m[i];
    (solid ? r.solid : r.paper) = fmt("%.4f m/s", -p / total);
  }
  rows.push_back(r);
}

void sweep_rows(std::vector<Row>& rows) {
  Row r{"stick sweeping sideways at 10 m/s: nodes in its path never touched", "", "", "none"};
  for (bool solid : {false, true}) {
    const tofu::Mesh mesh = box_mesh(0.0034);
    tofu::World w(mesh, model(solid));
    tofu_tool_def stick = tofu_tool_round_stick();
    tofu_world_set_tool(w.get(), &stick);
    for (int t = 0; t <= 6; ++t) {
      const double p[3] = {-0.030 + 0.010 * t, 0.004, 0};
      tofu_world_set_tool_pose(w.get(), p, nullptr);
      tofu_world_step(w.get(), 1);
    }
    const double* x0 = tofu_mesh_rest_positions(mesh.get());
    const double* x = tofu_world_positions(w.get());
    size_t path = 0, untouched = 0;
    for (size_t i = 0; i < tofu_world_node_count(w.get()); ++i) {
      if (std::abs(x0[3 * i + 2]) > 0.002 || x0[3 * i + 1] < 0.006) continue;
      ++path;
      untouched += std::abs(x[3 * i] - x0[3 * i]) < 0.001;
    }
    (solid ? r.solid : r.paper) = fmt("%.0f%%", 100.0 * double(untouched) / double(std::max<size_t>(1, path))) +
                                  fmt(" of %.0f", double(path));
  }
  rows.push_back(r);
}

void spacing_rows(std::vector<Row>& rows, bool quick) {
  Row r{"peak force to 12 mm, spacing 3.4 mm vs 2.4 mm", "", "", "the same material at any spacing"};
  for (bool solid : {false, true}) {
    std::vector<double> peaks;
    for (double spacing : {0.0034, 0.0024}) {
      if (quick && spacing < 0.003) continue;
      const tofu::Mesh mesh = box_mesh(spacing);
      tofu::World w(mesh, model(solid));
      const std::vector<double> f = press(w, 0.002, 0.012);
      peaks.push_back(*std::max_element(f.begin(), f.end()));
    }
    std::string s = fmt("%.2f", peaks[0]);
    if (peaks.size() > 1) s += fmt(" vs %.2f N", peaks[1]) + fmt(" (%.2fx)", peaks[1] / peaks[0]);
    (solid ? r.solid : r.paper) = s;
  }
  rows.push_back(r);
}

// The solid model's error against its run time (docs/accuracy.md): the
// press to 8 mm at 2 mm/s with 5 (the automatic choice), 10, 20 and 40
// substeps a tick, against 80 as the reference: the force at 2 mm (elastic)
// and the yield force, and the CPU time of a tick.
void accuracy_table() {
  const tofu::Mesh mesh = box_mesh(0.0034);
  struct Run {
    uint32_t substeps;
    double elastic, yield, us;
  };
  std::vector<Run> runs;
  for (uint32_t s : {80u, 5u, 10u, 20u, 40u}) {
    tofu_world_def d = tofu_world_def_default();
    d.substeps = s;
    tofu::World w(mesh, d);
    const double c0 = double(std::clock());
    const std::vector<double> f = press(w, 0.002, 0.008);
    const double cpu = (double(std::clock()) - c0) / CLOCKS_PER_SEC;
    runs.push_back({s, f[size_t((0.002 + 1e-4) / 2e-6)], *std::max_element(f.begin(), f.end()),
                    1e6 * cpu / double(f.size())});
  }
  const Run& ref = runs[0];
  std::printf("| substeps a tick | CPU a tick | force at 2 mm | its error | yield force | its error |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const Run& r : runs)
    std::printf("| %u%s | %.0f us | %.5f N | %s | %.5f N | %s |\n", r.substeps, r.substeps == 5 ? " (automatic)" : "",
                r.us, r.elastic, &r == &ref ? "reference" : fmt("%.2e", std::abs(r.elastic - ref.elastic) / ref.elastic).c_str(),
                r.yield, &r == &ref ? "reference" : fmt("%.2e", std::abs(r.yield - ref.yield) / ref.yield).c_str());
}

}  // namespace

int run(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--accuracy") == 0) {
    accuracy_table();
    return 0;
  }
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::vector<Row> rows;
  press_rows(rows);
  speed_rows(rows, quick);
  isotropy_rows(rows);
  plate_rest_rows(rows);
  fall_rows(rows);
  sweep_rows(rows);
  spacing_rows(rows, quick);
  std::printf("| check | paper model (`tofu_world_def_paper`) | solid model (`tofu_world_def_default`) | a real soft tofu |\n");
  std::printf("|---|---|---|---|\n");
  for (const Row& r : rows) std::printf("| %s | %s | %s | %s |\n", r.what.c_str(), r.paper.c_str(), r.solid.c_str(), r.real.c_str());
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "tofu_fidelity: %s (%s)\n", e.what(), e.status_name());
    return 1;
  }
}
