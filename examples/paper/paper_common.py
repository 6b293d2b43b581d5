"""Shared by the paper reproductions (examples/paper/*.py): run a scene with
tofu-run, read what it wrote (summary, recording through h5py, pictures),
and save figures into docs/figures/.

Needs python3 with h5py, numpy and matplotlib (Debian: python3-h5py
python3-matplotlib python3-numpy, or a venv with pip install h5py numpy
matplotlib)."""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from puncture import first_yield  # noqa: E402  (examples/paper/puncture.py)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = os.path.join(ROOT, "examples", "scenes")
FIGURES = os.path.join(ROOT, "docs", "figures")
# The paper model's scenes (Table 1); the solid model's are tofu_*.json.
PAPER_SCENES = ("paper_", "cube_square", "cube_diagonal")
MODEL_LABEL = {"paper": "paper model (Table 1 springs)", "solid": "solid model (neo-Hookean tofu)"}
MODEL_COLOR = {"paper": "C0", "solid": "C3"}


def arguments(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--tofu-run", default=os.environ.get("TOFU_RUN", os.path.join(ROOT, "build", "tools", "tofu-run", "tofu-run")),
                   help="the tofu-run program (default: build/tools/tofu-run/tofu-run, or $TOFU_RUN)")
    p.add_argument("--out", default=os.path.join("tofu-out", "paper"), help="where the runs write (default ./tofu-out/paper)")
    p.add_argument("--figures", default=FIGURES, help="where the figures go (default docs/figures)")
    return p.parse_args()


# A recording's attribute names in format 1 and (since) format 2.
RECORDING_V1_NAMES = {"material_model": "material.model_name", "total_mass": "material.total_mass",
                      "density": "material.density", "youngs_modulus": "material.youngs_modulus",
                      "poisson_ratio": "material.poisson_ratio"}


class Run:
    """One scene run: its summary, recording and pictures."""

    def __init__(self, args, scene):
        self.name = os.path.splitext(os.path.basename(scene))[0]
        self.dir = os.path.join(args.out, self.name)
        if not os.path.exists(args.tofu_run):
            sys.exit("tofu-run not found at %s: build first (make build) or pass --tofu-run" % args.tofu_run)
        self.scene = scene
        # reproduce_all.sh sets TOFU_PAPER_RUN_TOKEN: a scene run once in that
        # invocation (the cube by fig10 and sticks.py) is read, not run again.
        token = os.environ.get("TOFU_PAPER_RUN_TOKEN")
        stamp = os.path.join(self.dir, "reproduce.token")
        reuse = False
        if token and os.path.exists(stamp):
            with open(stamp) as f:
                reuse = f.read().strip() == token
        if not reuse:
            subprocess.run([args.tofu_run, "-q", "-o", self.dir, os.path.join(SCENES, scene)], check=True,
                           stdout=subprocess.DEVNULL)
            if token:
                with open(stamp, "w") as f:
                    f.write(token + "\n")
        with open(os.path.join(self.dir, "summary.json")) as f:
            self.summary = json.load(f)
        s = self.summary
        print("%s %s: %d ticks at %.0f ticks/s, %d springs cut, peak F_b,y %.3f N" %
              ("read" if reuse else "ran", scene, s["ticks"], s["ticks_per_second"], s["springs_cut"], s["peak_force_y_N"]))
        with h5py.File(os.path.join(self.dir, "recording.h5"), "r") as h:
            fr = h["frames"]
            self.time = fr["time"][:]
            self.force = fr["force"][:]
            self.filtered = fr["force_filtered"][:]
            self.tool = fr["tool_position"][:]
            self.alive = fr["spring_alive"][:].sum(axis=1)
            self.springs = h["mesh/springs"].shape[0]
            self.rest = h["mesh/rest_positions"][:]
            self.tets = h["mesh/tets"][:].astype(np.int64)
            self.positions = fr["positions"][:]
            self.intact = fr["tet_intact"][:].astype(bool)
            self.attrs = {k: (v.item() if getattr(v, "size", 0) == 1 else v) for k, v in h.attrs.items()}
        # Recording format 1 named the def's attributes without their path.
        for old, new in RECORDING_V1_NAMES.items():
            if old in self.attrs and new not in self.attrs:
                self.attrs[new] = self.attrs[old]
        model = self.attrs.get("material.model_name")
        model = model.decode() if isinstance(model, bytes) else model
        self.model = model if model in MODEL_LABEL else ("paper" if scene.startswith(PAPER_SCENES) else "solid")
        self.top = float(self.rest[:, 1].max())
        self.pictures = [(p["file"], p["time_s"]) for p in self.summary["outputs"]["pictures"]]


def phases(runs, path, title, labels):
    """Each run's pictures side by side, (a) (b) (c) (d) as in the paper; a
    row per run (the paper model above the solid one)."""
    if not isinstance(runs, (list, tuple)):
        runs = [runs]
    n = max(len(r.pictures) for r in runs)
    fig, axes = plt.subplots(len(runs), n, figsize=(3.2 * n, 2.75 * len(runs)), squeeze=False)
    for row, run in zip(axes, runs):
        for ax, (file, t), label in zip(row, run.pictures, labels):
            ax.imshow(mpimg.imread(file))
            ax.set_title("%s t = %.0f s" % (label, t), fontsize=9)
            ax.axis("off")
        if len(runs) > 1:
            row[0].text(-0.04, 0.5, MODEL_LABEL[run.model], transform=row[0].transAxes, rotation=90,
                        ha="right", va="center", fontsize=9, color=MODEL_COLOR[run.model])
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save(fig, path)


def save(fig, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", os.path.relpath(path, ROOT))


def write_numbers(args, key, values):
    """Numbers quoted by docs/paper-reproduction.md, in docs/figures/numbers.json."""
    os.makedirs(args.figures, exist_ok=True)
    path = os.path.join(args.figures, "numbers.json")
    data = {}
    if os.path.exists(path):
        with open(path) as f:
            data = json.load(f)
    data[key] = values
    with open(path, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write("\n")


def mass_of(run):
    """The object's mass (g): the paper model's total_mass, or the solid's density times the mesh volume."""
    m = float(run.attrs.get("material.total_mass", 0) or 0)
    if m <= 0:
        m = float(run.attrs.get("material.density", 0)) * float(tet_volumes(run.rest, run.tets).sum())
    return round(m * 1e3, 2)


def numbers_of(run):
    s = run.summary
    return {"model": run.model, "mass_g": mass_of(run), "substeps": int(run.attrs.get("substeps", 1)),
            "wall_seconds": round(s["wall_seconds"], 1), "nodes": s["mesh"]["nodes"], "surface_nodes": s["mesh"]["surface_nodes"], "springs": s["mesh"]["springs"],
            "ticks": s["ticks"], "springs_cut": s["springs_cut"],
            "first_cut_time_s": round(s["first_cut_time_s"], 3), "fragments": s["fragments"],
            "peak_force_y_N": round(s["peak_force_y_N"], 4), "final_force_N": [round(v, 4) for v in s["final_force_N"]]}


def tet_volumes(x, tets):
    """Signed volumes of the tets (m^3) for node positions x (n, 3)."""
    a, b, c, d = (x[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0


def frame_at_depth(run, depth):
    """The recording frame where the tip is nearest `depth` below the top."""
    return int(np.argmin(abs((run.top - run.tool[:, 1]) - depth)))


def press_numbers(run, radius=0.004):
    """How the press deformed the object, from the recording: the intact tets'
    volume (their volume over their rest volume: least over the run and at the
    end), the intact tets inverted (most at any frame), and, for the cube, the
    hole: of the nodes that start in the column under the stick's middle
    (within 3.5 mm of its axis) in the upper 40 % (y >= 18 mm), how many ride
    on the tip (within 5 mm of the axis, at most 0.5 mm above the tip) when it
    is 20 mm deep, and how many are in the bottom 5 mm within 5 mm of the axis
    at the end (the check of tests/unit/test_solid_press.cpp)."""
    v0 = tet_volumes(run.rest, run.tets)
    ratio, inverted = [], []
    for x, ok in zip(run.positions, run.intact):
        v = tet_volumes(x, run.tets)
        ratio.append(float(v[ok].sum() / v0[ok].sum()) if ok.any() else 1.0)
        inverted.append(int((v[ok] <= 0).sum()))
    run.volume_ratio = np.array(ratio)
    out = {"intact_volume_least": round(min(ratio), 4), "intact_volume_final": round(ratio[-1], 4),
           "intact_tets_inverted_most": max(inverted), "tets": int(len(v0)),
           "intact_tets_final": int(run.intact[-1].sum())}
    # Nodes that started above 5 mm and lie on the ground (y < 1 mm) at the end.
    out["nodes_from_above_5mm_on_ground_at_end"] = int(((run.rest[:, 1] > 0.005) &
                                                        (run.positions[-1][:, 1] < 0.001)).sum())
    # Before the stick arrives: how far the top has settled under gravity by
    # t = 1 s, and when the stick first feels the object.
    k = int(np.argmin(abs(run.time - 1.0)))
    out["top_drop_at_1s_mm"] = round(float(run.top - run.positions[k][:, 1].max()) * 1e3, 2)
    touch = np.flatnonzero(run.filtered[:, 1] > 1e-4)
    out["first_contact_time_s"] = round(float(run.time[touch[0]]), 2) if touch.size else None
    r0 = np.hypot(run.rest[:, 0], run.rest[:, 2])
    column = (r0 <= 0.0035) & (run.rest[:, 1] >= 0.6 * run.top)
    if run.top > 0.02 and column.sum() > 5:
        out["upper_column_nodes"] = int(column.sum())
        k = frame_at_depth(run, 0.020)
        x, tip = run.positions[k], run.tool[k, 1]
        near = np.hypot(x[:, 0], x[:, 2]) < 0.005
        out["upper_column_under_tip_at_20mm"] = int((column & near & (x[:, 1] < tip + 0.0005)).sum())
        x = run.positions[-1]
        near = np.hypot(x[:, 0], x[:, 2]) < 0.005
        out["upper_column_in_bottom_5mm_at_end"] = int((column & near & (x[:, 1] < 0.005)).sum())
    return out


def puncture_numbers(run, radius=0.004, modulus=None, poisson=None):
    """The force curve read as a puncture test (docs/material.md): the elastic
    slope between 1 and 2 mm deep, the yield (first_yield), the least force in the 1 mm after it, the plateau
    (the mean force from 10 to 20 mm deep) and the force at 20-25 mm. With
    modulus and poisson, Sneddon's flat-punch stiffness 2 a E / (1 - nu^2)."""
    depth = run.top - run.tool[:, 1]
    f = run.filtered[:, 1]

    def at(d):
        return float(np.interp(d, depth[::-1], f[::-1])) if depth[0] > depth[-1] else float(np.interp(d, depth, f))

    out = {"elastic_slope_1_2mm_N_per_m": round((at(0.002) - at(0.001)) / 0.001, 2)}
    i = first_yield(depth, f)
    if i is not None:
        after = (depth > depth[i]) & (depth <= depth[i] + 0.001)
        out.update(yield_force_N=round(float(f[i]), 4), yield_depth_mm=round(float(depth[i]) * 1e3, 2),
                   least_force_1mm_after_yield_N=round(float(f[after].min()), 4))
    else:
        out["yield_force_N"] = None  # the force never gives way by a quarter
    for name, (a, b) in (("plateau_force_10_20mm_N", (0.010, 0.020)), ("mean_force_20_25mm_N", (0.020, 0.025))):
        sel = (depth >= a) & (depth < b)
        if sel.any():
            out[name] = round(float(f[sel].mean()), 4)
    if out.get("yield_force_N") and "plateau_force_10_20mm_N" in out:
        out["plateau_over_yield"] = round(out["plateau_force_10_20mm_N"] / out["yield_force_N"], 3)
    cut = run.summary["first_cut_time_s"]
    if cut >= 0 and (run.time < cut).any():
        k = int(np.flatnonzero(run.time < cut)[-1])
        out["force_before_first_cut_N"] = round(float(f[k]), 4)
        out["first_cut_depth_mm"] = round(float(np.interp(cut, run.time, depth)) * 1e3, 2)
    if modulus is not None:
        out["sneddon_slope_N_per_m"] = round(2 * radius * modulus / (1 - poisson ** 2), 2)
    return out


def force_plot(ax, runs, component=1, **kw):
    """F_b (eq 7) of each run against time, coloured by model."""
    for run in runs:
        ax.plot(run.time, run.filtered[:, component], color=MODEL_COLOR[run.model], lw=1.3,
                label=kw.get("label", "%s: %d of %d springs cut" % (MODEL_LABEL[run.model], run.summary["springs_cut"],
                                                                    run.springs)))


def elastic_of(run):
    """The solid model's E and nu from the recording's attributes (none for the paper model)."""
    if run.model != "solid" or "material.youngs_modulus" not in run.attrs:
        return {}
    return {"modulus": float(run.attrs["material.youngs_modulus"]), "poisson": float(run.attrs["material.poisson_ratio"])}
