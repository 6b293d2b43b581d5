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
import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = os.path.join(ROOT, "examples", "scenes")
FIGURES = os.path.join(ROOT, "docs", "figures")


def arguments(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--tofu-run", default=os.environ.get("TOFU_RUN", os.path.join(ROOT, "build", "tools", "tofu-run", "tofu-run")),
                   help="the tofu-run program (default: build/tools/tofu-run/tofu-run, or $TOFU_RUN)")
    p.add_argument("--out", default=os.path.join("tofu-out", "paper"), help="where the runs write (default ./tofu-out/paper)")
    p.add_argument("--figures", default=FIGURES, help="where the figures go (default docs/figures)")
    return p.parse_args()


class Run:
    """One scene run: its summary, recording and pictures."""

    def __init__(self, args, scene):
        self.name = os.path.splitext(os.path.basename(scene))[0]
        self.dir = os.path.join(args.out, self.name)
        if not os.path.exists(args.tofu_run):
            sys.exit("tofu-run not found at %s: build first (make build) or pass --tofu-run" % args.tofu_run)
        subprocess.run([args.tofu_run, "-q", "-o", self.dir, os.path.join(SCENES, scene)], check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(self.dir, "summary.json")) as f:
            self.summary = json.load(f)
        s = self.summary
        print("ran %s: %d ticks at %.0f ticks/s, %d springs cut, peak F_b,y %.3f N" %
              (scene, s["ticks"], s["ticks_per_second"], s["springs_cut"], s["peak_force_y_N"]))
        with h5py.File(os.path.join(self.dir, "recording.h5"), "r") as h:
            fr = h["frames"]
            self.time = fr["time"][:]
            self.force = fr["force"][:]
            self.filtered = fr["force_filtered"][:]
            self.tool = fr["tool_position"][:]
            self.alive = fr["spring_alive"][:].sum(axis=1)
            self.springs = h["mesh/springs"].shape[0]
        self.pictures = [(p["file"], p["time_s"]) for p in self.summary["outputs"]["pictures"]]


def phases(run, path, title, labels):
    """The run's pictures side by side, (a) (b) (c) (d) as in the paper."""
    n = len(run.pictures)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 2.8))
    for ax, (file, t), label in zip(axes, run.pictures, labels):
        ax.imshow(mpimg.imread(file))
        ax.set_title("%s t = %.0f s" % (label, t), fontsize=9)
        ax.axis("off")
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
    path = os.path.join(args.figures, "numbers.json")
    data = {}
    if os.path.exists(path):
        with open(path) as f:
            data = json.load(f)
    data[key] = values
    with open(path, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write("\n")


def numbers_of(run):
    s = run.summary
    return {"nodes": s["mesh"]["nodes"], "surface_nodes": s["mesh"]["surface_nodes"], "springs": s["mesh"]["springs"],
            "ticks": s["ticks"], "springs_cut": s["springs_cut"],
            "first_cut_time_s": round(s["first_cut_time_s"], 3), "fragments": s["fragments"],
            "peak_force_y_N": round(s["peak_force_y_N"], 4), "final_force_N": [round(v, 4) for v in s["final_force_N"]]}
