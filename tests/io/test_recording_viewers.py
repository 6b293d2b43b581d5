#!/usr/bin/env python3
"""A recording opens in the tools users open it in (docs/scene-format.md,
"Recordings in ParaView, VTK and meshio"):

    test_recording_viewers.py TOFU_RUN WORK_DIR      (the project venv's python)

- VTK's vtkXdmfReader (ParaView's "XDMF Reader") reads every time step of
  the .xmf with not one line on stderr: the object (moving points, per-tet
  cut_edges and intact, per-node displacement and velocity) and the tool as
  its own block;
- meshio's XDMF TimeSeriesReader reads the same file: a fixed mesh and per
  step displacement, velocity, cut_edges, intact;
- the values agree with the HDF5 file read with h5py (cut edges recomputed
  from spring_alive), units attributes are there, and the scene's JSON and
  the model are stored.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import meshio
import numpy as np

TOFU_RUN, WORK = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what)
    if not cond:
        failures.append(what)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
scene = {
    "name": "viewers check",
    "object": {"shape": "box", "size": [0.03, 0.03, 0.03], "mass": 0.03, "spacing": 0.005},
    "tool": {"preset": "round"},
    "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.01, "depth": 0.025},
    "outputs": {"directory": "out", "recording": {"file": "run.h5", "rate": 10}},
}
with open(os.path.join(WORK, "scene.json"), "w") as f:
    json.dump(scene, f)
subprocess.run([TOFU_RUN, "-q", "scene.json"], cwd=WORK, check=True, stdout=subprocess.DEVNULL)
h5 = os.path.join(WORK, "out", "run.h5")
xmf = h5 + ".xmf"

with h5py.File(h5, "r") as f:
    fr = f["frames"]
    frames = fr["time"].shape[0]
    rest = f["mesh/rest_positions"][:]
    tets = f["mesh/tets"][:]
    springs = f["mesh/springs"][:]
    positions = fr["positions"][:]
    velocities = fr["velocities"][:]
    alive = fr["spring_alive"][:]
    filtered = fr["force_filtered"][:]
    tool_position = fr["tool_position"][:]
    check(frames == 26, "frames: %d (2.5 s at 10 frames/s, both ends)" % frames)
    # Cut edges per tet, recomputed from spring_alive.
    index = {(int(a), int(b)): i for i, (a, b) in enumerate(springs)}
    edges = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    tet_springs = np.array([[index[tuple(sorted((int(t[a]), int(t[b]))))] for a, b in edges] for t in tets])
    expect_cut = (alive[:, tet_springs] == 0).sum(axis=2)
    check(np.array_equal(fr["tet_cut_edges"][:], expect_cut), "tet_cut_edges = the cut springs of each tet's 6 edges")
    check(np.array_equal(fr["tet_intact"][:], (expect_cut == 0).astype(np.uint8)), "tet_intact = no edge cut")
    check(expect_cut[-1].sum() > 0, "the press cut something (%d tet edges)" % expect_cut[-1].sum())
    check(np.allclose(fr["displacement"][:], positions - rest, atol=1e-6), "displacement = positions - rest")
    units = {k: fr[k].attrs.get("units") for k in ("time", "positions", "velocities", "displacement", "force",
                                                   "force_filtered", "tool_position", "tool_axis")}
    units = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in units.items()}
    check(units == {"time": "s", "positions": "m", "velocities": "m/s", "displacement": "m", "force": "N",
                    "force_filtered": "N", "tool_position": "m", "tool_axis": "m"}, "units attributes: %s" % units)
    check(f["mesh/rest_positions"].attrs.get("units") in (b"m", "m"), "mesh/rest_positions in m")
    a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    expected = {"paper": "exponential", "solid": "symplectic_euler"}  # each model's integrator (docs/material.md)
    check(a.get("material.model_name") in expected and
          a.get("integrator_name") == expected[a.get("material.model_name")] and
          "cutting" in a.get("feature_names", ""), "model, integrator and features stored by name: %s, %s, %s" %
          (a.get("material.model_name"), a.get("integrator_name"), a.get("feature_names")))
    stored = json.loads(f["metadata/scene_json"][()])
    check(stored["name"] == "viewers check" and stored["motion"]["depth"] == 0.025,
          "the scene's JSON is stored in /metadata/scene_json")

# meshio: fixed mesh, per-step data.
with meshio.xdmf.TimeSeriesReader(xmf) as r:
    points, cells = r.read_points_cells()
    check(r.num_steps == frames, "meshio: %d time steps" % r.num_steps)
    check(len(cells) == 1 and cells[0].type == "tetra" and np.array_equal(cells[0].data, tets),
          "meshio: the tets, once")
    check(np.allclose(points, positions[0]), "meshio: the mesh's points are frame 0's")
    ok = True
    for k in range(r.num_steps):
        t, pd, cd = r.read_data(k)
        ok &= abs(t - k * 0.1) < 1e-9
        ok &= np.allclose(points + pd["displacement"], positions[k], atol=1e-6)
        ok &= np.allclose(pd["velocity"], velocities[k])
        ok &= np.array_equal(cd["cut_edges"][0], expect_cut[k]) and np.array_equal(cd["intact"][0], expect_cut[k] == 0)
    check(bool(ok), "meshio: every step's time, displacement, velocity, cut_edges and intact match the HDF5")

# VTK's XDMF reader, in a child: whatever it logs goes to its stderr.
VTK = r"""
import sys
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
r = vtkXdmfReader()
r.SetFileName(sys.argv[1])
r.UpdateInformation()
steps = r.GetOutputInformation(0).Get(S.TIME_STEPS())
print("steps", len(steps))
for t in steps:
    r.UpdateTimeStep(t)
    out = r.GetOutputDataObject(0)
    for b in range(out.GetNumberOfBlocks()):
        d = out.GetBlock(b)
        name = out.GetMetaData(b).Get(vtkCompositeDataSet.NAME())
        cut = d.GetCellData().GetArray("cut_edges")
        pd = d.GetPointData()
        print(name, t, d.GetNumberOfPoints(), d.GetNumberOfCells(), "%.9g" % d.GetBounds()[3],
              int(cut.GetRange()[1]) if cut else -1, int(pd.GetArray("displacement") is not None),
              int(pd.GetArray("velocity") is not None), int(d.GetCellData().GetArray("intact") is not None),
              int(d.GetCellData().GetArray("force_filtered") is not None))
"""
p = subprocess.run([sys.executable, "-c", VTK, xmf], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
err = p.stderr.decode().strip()
check(p.returncode == 0, "VTK: vtkXdmfReader ran (rc %d)" % p.returncode)
check(err == "", "VTK: not one line on stderr%s" % ("" if not err else ": " + err.splitlines()[0][:200]))
rows = [l.split() for l in p.stdout.decode().splitlines()[1:]]
obj = [r_ for r_ in rows if r_[0] == "tofu"]
tool = [r_ for r_ in rows if r_[0] == "tool"]
check(len(obj) == frames and len(tool) == frames, "VTK: %d object and %d tool steps" % (len(obj), len(tool)))
n, t = len(rest), len(tets)
check(all(int(r_[2]) == n and int(r_[3]) == t and r_[6:9] == ["1", "1", "1"] for r_ in obj),
      "VTK: every step has the %d nodes, %d tets, displacement, velocity and intact" % (n, t))
check(obj and abs(float(obj[-1][4]) - positions[-1][:, 1].max()) < 1e-9,
      "VTK: the points move (top at the last step %s m, as in the HDF5)" % (obj[-1][4] if obj else "?"))
check(obj and int(obj[-1][5]) == expect_cut[-1].max(), "VTK: cut_edges per tet at the last step, max %s" %
      (obj[-1][5] if obj else "?"))
check(all(int(r_[2]) == 2 and r_[9] == "1" for r_ in tool) and tool and
      abs(float(tool[-1][4]) - (tool_position[-1][1] + 0.05)) < 1e-9,
      "VTK: the tool is its own block, its axis from the tip, with force_filtered")

# examples/paraview/color_by_cut_edges.py, the docs' ParaView script, here
# under plain VTK (its paraview_shim.py; pvbatch is not installed: Debian's
# paraview package is 717 MB). The last step shows the torn tets in the warm
# end of "Cool to Warm" (>= 5 of 6 edges cut: red), the first none.
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "paraview",
                      "color_by_cut_edges.py")
try:
    from PIL import Image
except ImportError:
    Image = None
pictures = {}
for name, more in (("last", []), ("first", ["--time", "0"])):
    png = os.path.join(WORK, "cut_edges_%s.png" % name)
    p = subprocess.run([sys.executable, SCRIPT, xmf, png] + more, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    err = p.stderr.decode().strip()
    check(p.returncode == 0 and err == "" and os.path.exists(png),
          "ParaView script (VTK shim), %s step: ran, not one line on stderr%s" % (name, (": " + err[:200]) if err else ""))
    if Image is not None and os.path.exists(png):
        pictures[name] = np.asarray(Image.open(png).convert("RGB")).astype(int)
if Image is None:
    check(False, "PIL (Pillow, in the project venv) reads the ParaView script's pictures")
elif len(pictures) == 2:
    def count(a):
        a = a[:, : int(0.85 * a.shape[1])]  # the scalar bar on the right is left out
        r, g, b = a[..., 0], a[..., 1], a[..., 2]
        return int(((r > 120) & (g < 90) & (b < 90)).sum()), int(((b > r + 60) & (b > g + 40)).sum())
    (red0, blue0), (red1, blue1) = count(pictures["first"]), count(pictures["last"])
    check(pictures["last"].shape == (600, 800, 3), "ParaView script: an 800 x 600 picture")
    check(red0 == 0 and blue0 > 20000, "ParaView script: at t = 0 every tet in the intact colour (%d blue px, %d red)" %
          (blue0, red0))
    check(red1 > 50 and expect_cut[-1].max() >= 5,
          "ParaView script: at the last step torn tets in red (%d px; at most %d of 6 edges cut)" %
          (red1, expect_cut[-1].max()))

size = os.path.getsize(xmf)
print("note  %s: %d bytes for %d frames" % (os.path.basename(xmf), size, frames))
print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
