#!/usr/bin/env python3
"""What the solid model's destruction depends on: a sweep of the cube press
(examples/scenes/tofu_cube_press.json, the stick pressed 16 mm into the
cube at 2 mm/s) over

    youngs_modulus   6, 12, 24 kPa      (material.youngs_modulus)
    fracture_strain  0.1, 0.2, 0.3      (material.fracture_strain)
    viscosity        2, 20 Pa s         (material.viscosity)

18 points, each one run of libtofu.sweep.run (the scene through the C scene
API, driven tick by tick), measured as a puncture test (docs/material.md):

    elastic slope    F_b,y rise between 1 and 2 mm deep (N/m), against
                     Sneddon's flat punch 2 a E / (1 - nu^2)
    yield            the first force peak that falls by a quarter within the
                     next 1 mm of depth (the surface breaks), and its depth
    plateau          the mean force from 10 to 16 mm deep
    springs cut      by the end (16 mm)

No measured tofu puncture curve is available to this repository, so no
point is scored against data (--reference curve.csv scores every point
against a measured curve with sweep.destruction_score); the targets are closed-form (see
docs/sweeps.md): Sneddon's stiffness for the elastic rise, and for a
quasi-static, rate-independent elastic-brittle solid, forces proportional
to E at fixed strains (E is the only stress in the problem), cuts and the
yield depth independent of E and of the viscosity.

    build/venv/bin/python examples/solid_sweep.py                        # ~5-10 min on 2 cores
    build/venv/bin/python examples/solid_sweep.py --figures docs/figures  # rewrite docs/sweeps.md's figures

Writes under --out (default tofu-out/solid_sweep/): sweep.csv (one line a
point; a point already there is not run again), curves.npz (every force
curve), and under --figures (default <out>/figures) solid_sweep.png,
solid_sweep_curves.png and solid_sweep.json (the numbers docs/sweeps.md
quotes).
"""

import argparse
import concurrent.futures as cf
import json
import math
import multiprocessing as mp
import pathlib
import sys
import time

import numpy as np

from libtofu import sweep

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "paper"))
from puncture import first_yield  # noqa: E402  (examples/paper/puncture.py)

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from paper_sweep import machine  # noqa: E402  (the run's machine line, as the paper sweep writes it)

REPO = pathlib.Path(__file__).resolve().parents[1]
SCENE = REPO / "examples" / "scenes" / "tofu_cube_press.json"
E, EPS, ETA = "material.youngs_modulus", "material.fracture_strain", "material.viscosity"
GRID = {E: [6000.0, 12000.0, 24000.0], EPS: [0.1, 0.2, 0.3], ETA: [2.0, 20.0]}
DEFAULT = {E: 12000.0, EPS: 0.2, ETA: 2.0}
# The stick from 1 mm above the top to 16 mm into the cube, at 2 mm/s (the
# outcome does not depend on the speed from 0.5 to 2 mm/s: docs/material.md).
OVERRIDES = {"motion.speed": 0.002, "motion.depth": 0.017}
RADIUS, NU = 0.004, 0.45  # the round stick's radius, the default Poisson ratio
OUTCOMES = ["elastic_slope", "sneddon_slope", "slope_over_sneddon", "yield_force", "yield_depth",
            "least_after_yield", "plateau_force", "springs_cut", "spring_count", "first_cut_depth",
            "peak_force", "score", "stable", "status", "wall_seconds", "ticks_per_second"]


def puncture_of(d, f):
    """A force curve (depth-sorted loading part) read as a puncture test."""
    out = {"elastic_slope": float((np.interp(0.002, d, f) - np.interp(0.001, d, f)) / 0.001)}
    i = first_yield(d, f)
    if i is None:
        out.update(yield_force=math.nan, yield_depth=math.nan, least_after_yield=math.nan)
    else:
        out["yield_force"] = float(f[i])
        out["yield_depth"] = float(d[i])
        out["least_after_yield"] = float(f[(d > d[i]) & (d <= d[i] + 0.001)].min())
    late = (d >= 0.010) & (d <= 0.016)
    out["plateau_force"] = float(f[late].mean()) if late.any() else math.nan
    return out


def puncture(curve: "sweep.ForceCurve"):
    c = curve.loading()
    return puncture_of(c.depth, c.force)


def run_point(point, reference=None):
    row, curve = sweep.run(str(SCENE), {**OVERRIDES, **point}, reference=reference)
    out = {k: row.get(k) for k in ("score", "springs_cut", "spring_count", "first_cut_depth", "peak_force", "stable",
                                   "status", "wall_seconds", "ticks_per_second")}
    out.update(puncture(curve))
    out["sneddon_slope"] = 2 * RADIUS * point[E] / (1 - NU ** 2)
    out["slope_over_sneddon"] = out["elastic_slope"] / out["sneddon_slope"]
    c = curve.loading()
    return point, out, (c.depth.astype(np.float32), c.force.astype(np.float32))


def plain(v):
    """A table value for JSON: floats rounded, NaN as null."""
    if isinstance(v, (float, np.floating)):
        return None if math.isnan(v) else round(float(v), 5)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def key_of(point):
    return "E=%g eps=%g eta=%g" % (point[E], point[EPS], point[ETA])


def exponents(df, col):
    """Least-squares power law col ~ E^a eps^b eta^c over the points where col > 0."""
    sub = df[df[col] > 0]
    if len(sub) < 4:
        return None
    A = np.column_stack([np.ones(len(sub))] + [np.log(sub[k].to_numpy(float)) for k in (E, EPS, ETA)])
    coef, *_ = np.linalg.lstsq(A, np.log(sub[col].to_numpy(float)), rcond=None)
    return {"E": round(float(coef[1]), 3), "fracture_strain": round(float(coef[2]), 3),
            "viscosity": round(float(coef[3]), 3), "points": int(len(sub))}


def pair_differences(df):
    """For each (E, fracture strain): how far apart the two viscosities' outcomes are,
    |a - b| / max(a, b); the largest over the grid."""
    out = {}
    for col in ("yield_force", "plateau_force", "springs_cut", "yield_depth"):
        worst = 0.0
        for e in GRID[E]:
            for eps in GRID[EPS]:
                v = [float(df[np.isclose(df[E], e) & np.isclose(df[EPS], eps) & np.isclose(df[ETA], eta)][col].iloc[0])
                     for eta in GRID[ETA]]
                if max(v) > 0:
                    worst = max(worst, abs(v[0] - v[1]) / max(v))
        out[col] = round(worst, 4)
    return out


def figures(df, curves, out_dir: pathlib.Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    panels = [("springs_cut", "springs cut by 16 mm", 1.0, ""),
              ("yield_force", "yield force (first peak, -25 % in 1 mm)", 1.0, "N"),
              ("plateau_force", "plateau force (mean, 10-16 mm)", 1.0, "N"),
              ("yield_depth", "yield depth", 1e3, "mm"),
              ("slope_over_sneddon", "elastic slope / Sneddon 2aE/(1-nu^2)", 1.0, "")]
    from matplotlib.ticker import NullFormatter, NullLocator

    fig, grid = plt.subplots(2, 3, figsize=(11.5, 6.6), constrained_layout=True)
    axes = grid.ravel()
    for ax, (col, title, scale, unit) in zip(axes, panels):
        for j, eps in enumerate(GRID[EPS]):
            for eta, ls, mk in ((GRID[ETA][0], "-", "o"), (GRID[ETA][1], "--", "s")):
                sub = df[np.isclose(df[EPS], eps) & np.isclose(df[ETA], eta)].sort_values(E)
                ax.plot(sub[E] / 1e3, sub[col] * scale, ls=ls, marker=mk, ms=4, color="C%d" % j,
                        label="$\\varepsilon_f$ = %g, $\\eta$ = %g Pa s" % (eps, eta))
        ax.set_xscale("log")
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xticks([6, 12, 24])
        ax.set_xticklabels(["6", "12", "24"])
        ax.set_xlabel("Young's modulus E (kPa)")
        ax.set_title(title + (" (%s)" % unit if unit else ""), fontsize=9)
        ax.grid(alpha=0.3)
        if col in ("yield_force", "plateau_force"):
            ax.set_yscale("log")
            ax.yaxis.set_minor_formatter(NullFormatter())
    axes[len(panels) - 1].axhline(1.0, color="k", lw=0.8, ls=":")
    axes[len(panels) - 1].set_ylim(0.9, 1.25)
    handles, labels = axes[0].get_legend_handles_labels()
    axes[-1].axis("off")
    axes[-1].legend(handles, labels, fontsize=8, loc="center", title="fracture strain, viscosity")
    fig.suptitle("Solid model, cube press 16 mm deep at 2 mm/s: what the destruction depends on "
                 "(solid: eta = 2 Pa s, dashed: 20 Pa s)", fontsize=10)
    path1 = out_dir / "solid_sweep.png"
    fig.savefig(path1, dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(len(GRID[E]), len(GRID[EPS]), figsize=(9.5, 7.2), sharex=True, sharey="row",
                             constrained_layout=True)
    for i, e in enumerate(GRID[E]):
        for j, eps in enumerate(GRID[EPS]):
            ax = axes[i][j]
            for eta, ls in ((GRID[ETA][0], "-"), (GRID[ETA][1], "--")):
                d, f = curves[key_of({E: e, EPS: eps, ETA: eta})]
                ax.plot(d * 1e3, f, ls=ls, lw=1.1, color="C3" if eta == GRID[ETA][0] else "k",
                        label="$\\eta$ = %g Pa s" % eta)
            # Sneddon's line from where the stick first touches (the cube's top
            # has settled a little under its own weight by then).
            d0 = float(d[np.flatnonzero(f > 1e-4)[0]]) if (f > 1e-4).any() else 0.0
            dd = np.linspace(0, 0.004, 20)
            ax.plot((d0 + dd) * 1e3, 2 * RADIUS * e / (1 - NU ** 2) * dd, color="C0", lw=0.8, ls=":",
                    label="Sneddon 2aE$\\delta$/(1-$\\nu^2$)")
            ax.set_title("E = %g kPa, $\\varepsilon_f$ = %g" % (e / 1e3, eps), fontsize=9)
            ax.grid(alpha=0.3)
            if i == len(GRID[E]) - 1:
                ax.set_xlabel("depth of the tip (mm)")
            if j == 0:
                ax.set_ylabel("F$_{b,y}$ (N)")
    axes[0][0].legend(fontsize=7, loc="upper left")
    fig.suptitle("The 18 force curves of the sweep (solid model, cube, 2 mm/s)", fontsize=10)
    path2 = out_dir / "solid_sweep_curves.png"
    fig.savefig(path2, dpi=110)
    plt.close(fig)
    return [path1, path2]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="tofu-out/solid_sweep", help="output folder (default tofu-out/solid_sweep)")
    ap.add_argument("--figures", default=None, help="figures and solid_sweep.json (default <out>/figures)")
    ap.add_argument("--workers", type=int, default=2, help="local processes (default 2)")
    ap.add_argument("--no-resume", action="store_true", help="run every point again")
    ap.add_argument("--reference", default=None,
                    help="a measured force curve (CSV: depth_m, force_N) to score every point against "
                         "(sweep.destruction_score); none ships with libtofu, so by default no point is scored")
    args = ap.parse_args(argv)
    import pandas as pd

    out = pathlib.Path(args.out)
    if args.reference and args.out == ap.get_default("out"):
        out = pathlib.Path(args.out + "_scored")  # a scored table is not mixed with an unscored one
    out.mkdir(parents=True, exist_ok=True)
    reference = sweep.ForceCurve.from_csv(args.reference) if args.reference else None
    figs = pathlib.Path(args.figures) if args.figures else out / "figures"
    csv, npz = out / "sweep.csv", out / "curves.npz"
    points = sweep.grid(GRID)
    done, curves = {}, {}
    if csv.exists() and npz.exists() and not args.no_resume:
        for rec in pd.read_csv(csv).to_dict("records"):
            done[key_of(rec)] = rec
        with np.load(npz) as z:
            for k in z.files:
                if k.endswith("|d"):
                    curves[k[:-2]] = (z[k], z[k[:-2] + "|f"])
    todo = [p for p in points if key_of(p) not in done or key_of(p) not in curves]
    print("%d points, %d to run" % (len(points), len(todo)))

    def save():
        rows = [dict(point, **{k: rec.get(k) for k in OUTCOMES}) for point in points
                for rec in [done.get(key_of(point))] if rec is not None]
        pd.DataFrame(rows, columns=[E, EPS, ETA] + OUTCOMES).to_csv(csv, index=False)
        np.savez_compressed(npz, **{k + "|" + w: v[i] for k, v in curves.items() for i, w in enumerate("df")})

    t0 = time.time()
    if todo:
        ex = cf.ProcessPoolExecutor(max_workers=max(1, args.workers), mp_context=mp.get_context("spawn"))
        try:
            futures = [ex.submit(run_point, p, reference) for p in todo]
            for fut in cf.as_completed(futures):
                point, outcome, curve = fut.result()
                done[key_of(point)] = dict(point, **outcome)
                curves[key_of(point)] = curve
                save()
                print("%-28s cut %4d  yield %.3f N at %4.1f mm  plateau %.3f N  slope/Sneddon %.2f  (%.0f s)" %
                      (key_of(point), outcome["springs_cut"], outcome["yield_force"], outcome["yield_depth"] * 1e3,
                       outcome["plateau_force"], outcome["slope_over_sneddon"], outcome["wall_seconds"]), flush=True)
        except BaseException:
            ex.shutdown(wait=False, cancel_futures=True)
            raise
        ex.shutdown(wait=True)
    wall = time.time() - t0
    # The wall time spent running points, summed over resumed runs.
    info_path = out / "run_info.json"
    spent = 0.0
    if info_path.exists() and not args.no_resume:
        spent = float(json.loads(info_path.read_text()).get("wall_seconds_running_points", 0.0))
    spent += wall if todo else 0.0
    info_path.write_text(json.dumps({"wall_seconds_running_points": round(spent, 1)}) + "\n")
    # The puncture outcomes from the stored curves (so a change of their
    # definition needs no new runs).
    for k, rec in done.items():
        d, f = (np.asarray(v, dtype=float) for v in curves[k])
        rec.update(puncture_of(d, f))
        rec["slope_over_sneddon"] = rec["elastic_slope"] / rec["sneddon_slope"]
    save()
    df = pd.read_csv(csv)
    written = figures(df, curves, figs)

    base = df[np.isclose(df[E], DEFAULT[E]) & np.isclose(df[EPS], DEFAULT[EPS]) & np.isclose(df[ETA], DEFAULT[ETA])]
    yield_per_E = df["yield_force"] / df[E]
    info = {
        "points": int(len(df)), "points_run_now": len(todo), "unstable": int((~df["stable"].astype(bool)).sum()),
        "press": "examples/scenes/tofu_cube_press.json with " + json.dumps(OVERRIDES),
        "grid": GRID,
        "wall_seconds_this_run": round(wall, 1),
        "wall_seconds_running_points": round(spent, 1),
        "point_wall_seconds": [round(float(df["wall_seconds"].min()), 1), round(float(df["wall_seconds"].max()), 1)],
        "machine": machine(), "workers": args.workers,
        "exponents": {c: exponents(df, c) for c in ("yield_force", "plateau_force", "springs_cut", "elastic_slope",
                                                    "yield_depth")},
        "viscosity_pairs_max_relative_difference": pair_differences(df),
        "slope_over_sneddon_range": [round(float(df["slope_over_sneddon"].min()), 3),
                                     round(float(df["slope_over_sneddon"].max()), 3)],
        "yield_force_over_E_range_N_per_kPa": [round(float(yield_per_E.min() * 1e3), 4),
                                               round(float(yield_per_E.max() * 1e3), 4)],
        "default_point": {k: plain(v) for k, v in base.iloc[0].to_dict().items()} if len(base) else None,
        "table": [{k: plain(v) for k, v in r.items()}
                  for r in df[[E, EPS, ETA, "springs_cut", "yield_force", "yield_depth", "least_after_yield",
                               "plateau_force", "elastic_slope", "slope_over_sneddon", "score"]].to_dict("records")],
        "reference": args.reference,
    }
    figs.mkdir(parents=True, exist_ok=True)
    (figs / "solid_sweep.json").write_text(json.dumps(info, indent=2) + "\n")
    print(json.dumps({k: info[k] for k in info if k != "table"}, indent=2))
    print("table: %s; figures: %s" % (csv, ", ".join(str(p) for p in written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
