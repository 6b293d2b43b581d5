#!/usr/bin/env python3
"""Work-precision plots, convergence orders and the 1 ms recommendation from
tofu_accuracy's CSV (the figures through bench/plotting.py: matplotlib).

    plot.py --csv accuracy.csv [--meta meta.json] [--svg-dir docs/figures]
            [--doc docs/accuracy.md] [--budget-us 500]

Prints the generated Markdown on stdout; with --svg-dir writes
accuracy_press.svg and accuracy_vibration.svg; with --doc replaces the part
of the document between <!-- BEGIN GENERATED --> and <!-- END GENERATED -->.
bench/accuracy/run.sh runs tofu_accuracy and then this.
"""
import argparse
import csv
import io
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plotting  # noqa: E402
from doc_section import replace_generated  # noqa: E402

INTEGRATORS = ["exponential", "symplectic_euler", "implicit_euler", "xpbd"]
LABEL = {
    "exponential": "exponential (paper)",
    "symplectic_euler": "symplectic Euler",
    "implicit_euler": "implicit Euler",
    "xpbd": "XPBD",
}
COLOR = {"exponential": "#1f77b4", "symplectic_euler": "#2ca02c", "implicit_euler": "#d62728", "xpbd": "#9467bd"}


# ------------------------------------------------------------------ input


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def load(path):
    runs, refs, scales, probes = [], [], {}, {}
    with open(path) as f:
        lines = f.read().splitlines()
    header = None
    for line in lines:
        if not line.strip():
            continue
        cells = next(csv.reader(io.StringIO(line)))
        kind = cells[0]
        if kind == "scene":
            header = cells
        elif kind == "reference":
            refs.append(
                {
                    "scene": cells[1],
                    "sweep": cells[2],
                    "h": num(cells[3]),
                    "h_check": num(cells[4]),
                    "T": num(cells[5]),
                    "status": cells[6],
                    "pos_diff": num(cells[7]),
                    "pos_rel": num(cells[8]),
                    "force_rel": num(cells[9]),
                    "cpu": num(cells[10]),
                }
            )
        elif kind == "scale":
            scales[cells[1]] = {"pos": num(cells[3]), "force": num(cells[5]), "force_y": num(cells[7])}
        elif kind == "probe":
            probes[cells[1]] = {"first_cut": num(cells[3]), "T": num(cells[5]), "tau": num(cells[7])}
        elif header:
            row = dict(zip(header, cells))
            for k in list(row):
                if k not in ("scene", "sweep", "integrator", "status"):
                    row[k] = num(row[k])
            runs.append(row)
    return runs, refs, scales, probes


def finite(x):
    return x is not None and isinstance(x, float) and math.isfinite(x) and x > 0


# ----------------------------------------------------------------- format


def fmt(x, digits=3):
    if x is None or not math.isfinite(x):
        return "n/a"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def fmt_h(h):
    if h >= 1e-3:
        return f"{h * 1e3:.3g} ms"
    if h >= 1e-6:
        return f"{h * 1e6:.3g} us"
    return f"{h * 1e9:.3g} ns"


table = plotting.markdown_table


# ----------------------------------------------------------------- orders


def slope(points):
    """Least-squares slope of log y against log x."""
    if len(points) < 2:
        return float("nan")
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return float("nan")
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def order(runs, scene, sweep, integ, key, finest=4):
    """Order over the `finest` smallest ok steps, and the local order of the two finest."""
    pts = sorted(
        [(r["h"], r[key]) for r in runs
         if r["scene"] == scene and r["sweep"] == sweep and r["integrator"] == integ
         and r["status"] == "ok" and finite(r[key])]
    )
    pts = pts[:finest]
    if len(pts) < 2:
        return float("nan"), float("nan"), pts
    return slope(pts), slope(pts[:2]), pts


# ----------------------------------------------------------------- plot


SWEEP_NOTE = "solid: tau = 1 ms, substeps 1, 2, 4, 8; dashed: substeps 1, tau 4 ms .. 0.25 ms"


def plot_press(runs, path, budget_us):
    fig, axes = plotting.figure(
        1000, 500, "Cube press (paper's cube, round stick, 1 mm/s, to before the first cut): error against CPU time", 2)
    vlines = [(1.0, "real time"), (budget_us * 1e-6 / 1e-3, f"{budget_us:g} us per 1 ms tick")]
    for ax, (key, title, ylabel) in zip(axes, [
            ("pos_rel", "node positions at T", "RMS node position error / RMS displacement"),
            ("force_rel", "tool force (eq 6), over time", "RMS tool force error / RMS force")]):
        series = []
        for integ in INTEGRATORS:
            for sweep, style in (("substeps", plotting.SOLID), ("tau", plotting.DASHED)):
                # points in the order of the step h, so a curve joins
                # neighbouring steps even where timing noise crosses it
                pts = [(r["cpu_per_sim_s"], r[key]) for r in sorted(runs, key=lambda r: -r["h"])
                       if r["scene"] == "press" and r["sweep"] == sweep and r["integrator"] == integ
                       and r["status"] == "ok" and finite(r[key]) and finite(r["cpu_per_sim_s"])]
                series.append((LABEL[integ] if sweep == "substeps" else "_nolegend_", COLOR[integ], style, pts))
        plotting.loglog_panel(ax, title, series, "CPU seconds per simulated second (log)", ylabel, vlines)
    plotting.save(fig, path, SWEEP_NOTE)


def plot_vibration(runs, path):
    fig, (work, conv) = plotting.figure(
        1000, 470, "Free vibration of a stiff block (k 3000 N/m, alpha 0.01, 10 ms): error against CPU time and step", 2)
    series_cpu, series_h = [], []
    for integ in INTEGRATORS:
        ok = [r for r in sorted(runs, key=lambda r: -r["h"]) if r["scene"] == "vibration" and r["integrator"] == integ
              and r["status"] == "ok" and finite(r["pos_rel"])]
        series_cpu.append((LABEL[integ], COLOR[integ], plotting.SOLID, [(r["cpu_per_sim_s"], r["pos_rel"]) for r in ok]))
        series_h.append((LABEL[integ], COLOR[integ], plotting.SOLID, [(r["h"], r["pos_rel"]) for r in ok]))
    plotting.loglog_panel(work, "work-precision", series_cpu, "CPU seconds per simulated second (log)",
                          "RMS position error / RMS displacement", [(1.0, "real time")])
    plotting.loglog_panel(conv, "convergence (tau 1 ms, h = tau / substeps)", series_h, "h, s (log)",
                          "RMS position error / RMS displacement")
    plotting.save(fig, path, "missing points: the run was refused by the tick guard or diverged")


# ----------------------------------------------------------------- report


def build(runs, refs, scales, probes, meta, budget_us):
    L = []
    m = meta or {}
    L.append(
        f"Measured {m.get('date', '?')} on {m.get('cpu', '?')} ({m.get('cores', '?')} cores, shared: load average "
        f"{m.get('load', '?')} at the start), libtofu at `{m.get('git', '?')}`. CPU time is the thread's "
        f"(CLOCK_THREAD_CPUTIME_ID) around the ticks only, best of up to 3 repetitions for short runs. "
        f"Regenerate with `{m.get('command', 'bench/accuracy/run.sh')}` ({m.get('elapsed', '?')})."
    )
    L.append("")
    pr = probes.get("press", {})
    sc = scales.get("press", {})
    if pr:
        L.append(
            f"Press: first spring cut at t = {fmt(pr['first_cut'], 4)} s ({fmt(pr['first_cut'], 3)} mm below the top, "
            f"found by a probe at tau = {fmt_h(pr['tau'])}); every run stops at T = {fmt(pr['T'], 3)} s and none cut a spring. "
            f"At T the reference's RMS node displacement from rest is {fmt(sc.get('pos'))} m and the RMS tool force over the "
            f"run {fmt(sc.get('force'))} N (F_y = {fmt(sc.get('force_y'))} N at T)."
        )
    sv = scales.get("vibration", {})
    if sv:
        L.append(f"Vibration: RMS node displacement at T = 10 ms: {fmt(sv.get('pos'))} m.")
    L.append("")

    # references
    L.append("### References (exponential integrator) and how converged they are")
    L.append("")
    rows = []
    for r in refs:
        what = {"tau": "press, tau -> 0 (s = 1)", "substeps": "press, tau = 1 ms, s -> inf"}[r["sweep"]] \
            if r["scene"] == "press" else "vibration, h -> 0"
        smallest = [x[k] for x in runs if x["scene"] == r["scene"] and x["sweep"] == r["sweep"] and x["status"] == "ok"
                    for k in ["pos_rel"] if finite(x[k])]
        if r["scene"] == "press" and r["sweep"] == "substeps":
            smallest = [x["pos_rms_vs_tick_ref_m"] / sc.get("pos", 1) for x in runs if x["scene"] == "press"
                        and x["sweep"] == "substeps" and x["status"] == "ok" and finite(x["pos_rms_vs_tick_ref_m"])]
        rows.append([what, fmt_h(r["h"]), fmt_h(r["h_check"]), fmt(r["pos_rel"]), fmt(r["force_rel"]),
                     fmt(min(smallest)) if smallest else "n/a", fmt(r["cpu"], 3) + " s"])
    L.append(table(["reference", "h", "check at", "position difference (rel)", "force difference (rel)",
                    "smallest measured position error (rel)", "CPU"], rows))
    L.append("")
    L.append("The difference between the reference and the run at twice its step bounds the reference's own error "
             "(first order): it should be well below the smallest error measured against it.")
    L.append("")

    # orders
    L.append("### Measured convergence order (slope of log error against log h)")
    L.append("")
    rows = []
    for integ in INTEGRATORS:
        cells = [LABEL[integ]]
        for scene, sweep, key in [("press", "tau", "pos_rel"), ("press", "tau", "force_rel"),
                                  ("press", "substeps", "pos_rms_vs_tick_ref_m"),
                                  ("press", "substeps", "force_rel_vs_tick_ref"), ("vibration", "substeps", "pos_rel")]:
            p, local, pts = order(runs, scene, sweep, integ, key)
            if pts:
                cells.append(f"{fmt(p, 2)} ({fmt(local, 2)}) over h {fmt_h(pts[-1][0])} .. {fmt_h(pts[0][0])}")
            else:
                cells.append("no stable run")
        rows.append(cells)
    L.append(table(["integrator", "press, tau sweep: positions", "press, tau sweep: force",
                    "press, substeps at 1 ms: positions", "press, substeps at 1 ms: force",
                    "vibration: positions"], rows))
    L.append("")
    L.append("Each cell: the least-squares slope over the (up to) four finest stable steps, in brackets the slope "
             "between the two finest. The tau sweep is measured against the tau -> 0 reference (the whole tick "
             "converging: tool motion and contact too); the substep sweep against the tau = 1 ms, s -> inf reference "
             "(the integrator alone, at the haptic tick's contact step).")
    L.append("")

    # recommendation
    L.append(f"### The 1 ms haptic tick: every cube-press setting at tau = 1 ms")
    L.append("")
    cand = [r for r in runs if r["scene"] == "press" and r["sweep"] == "substeps"]
    rows = []
    for r in sorted(cand, key=lambda r: (INTEGRATORS.index(r["integrator"]), r["substeps"])):
        fits = r["status"] == "ok" and r["cpu_per_tick_us"] <= budget_us
        rows.append([LABEL[r["integrator"]], int(r["substeps"]), r["status"], fmt(r["cpu_per_tick_us"], 3),
                     fmt(r["pos_rel"]), fmt(r["force_rel"]), fmt(r["force_rel_vs_tick_ref"]),
                     "yes" if fits else "no"])
    L.append(table(["integrator", "substeps", "status", "CPU per tick (us)", "position error (rel)",
                    "force error (rel)", "force error vs s -> inf (rel)", f"fits {budget_us:g} us"], rows))
    L.append("")
    fits = [r for r in cand if r["status"] == "ok" and r["cpu_per_tick_us"] <= budget_us and finite(r["force_rel"])]
    if fits:
        best = min(r["force_rel"] for r in fits)
        # within 2% of the best force error: the cheapest of those
        near = [r for r in fits if r["force_rel"] <= best * 1.02]
        pick = min(near, key=lambda r: r["cpu_per_tick_us"])
        L.append(
            f"**Recommendation** (rule: the smallest tool force error among the settings whose CPU time per 1 ms tick "
            f"is at most {budget_us:g} us, half the tick, on this machine; of those within 2% of it, the cheapest): "
            f"**{LABEL[pick['integrator']]}, tau = 1 ms, {int(pick['substeps'])} substep(s)**: "
            f"{fmt(pick['cpu_per_tick_us'], 3)} us per tick, tool force error {fmt(pick['force_rel'])} and position "
            f"error {fmt(pick['pos_rel'])} (relative, against the tau -> 0 reference)."
        )
        others = [r for r in near if r is not pick]
        if others:
            L.append("")
            L.append("Equivalent settings (force error within 2%; which of them is cheapest is within this shared "
                     "machine's timing noise): " + "; ".join(
                         f"{LABEL[r['integrator']]} with {int(r['substeps'])} substep(s), "
                         f"{fmt(r['cpu_per_tick_us'], 3)} us per tick, force error {fmt(r['force_rel'])}"
                         for r in sorted(others, key=lambda r: r["cpu_per_tick_us"])) + ".")
    else:
        L.append(f"No setting at tau = 1 ms fits {budget_us:g} us per tick on this machine.")
    L.append("")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--meta", default="")
    ap.add_argument("--svg-dir", default="")
    ap.add_argument("--doc", default="")
    ap.add_argument("--budget-us", type=float, default=500.0)
    a = ap.parse_args()
    runs, refs, scales, probes = load(a.csv)
    meta = {}
    if a.meta:
        try:
            with open(a.meta) as f:
                meta = json.load(f)
        except (OSError, ValueError):
            meta = {}
    text = build(runs, refs, scales, probes, meta, a.budget_us)
    print(text)
    if a.svg_dir:
        if any(r["scene"] == "press" for r in runs):
            plot_press(runs, f"{a.svg_dir}/accuracy_press.svg", a.budget_us)
        if any(r["scene"] == "vibration" for r in runs):
            plot_vibration(runs, f"{a.svg_dir}/accuracy_vibration.svg")
    if a.doc:
        replace_generated(a.doc, text)


if __name__ == "__main__":
    main()
