#!/usr/bin/env python3
"""tofu-run writes a recording; h5py reads it back (not through libtofu).

usage: test_recording_h5py.py TOFU_RUN WORK_DIR
Checks the layout of docs/scene-format.md ("Recording"), that the frames
agree with the force CSV and the summary of the same run, and that the XDMF
sidecar points at datasets that exist with the shapes it says.
"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np


def main():
    tofu_run, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene = {
        "name": "h5py check",
        "object": {"shape": "box", "size": [0.03, 0.03, 0.03], "mass": 0.03, "spacing": 0.005},
        "material": {"model": "paper"},
        "tool": {"preset": "round"},
        "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.02, "depth": 0.012},
        "outputs": {"directory": "out", "summary": "summary.json",
                    "force_csv": {"file": "force.csv", "every": 1},
                    "recording": {"file": "run.h5", "rate": 50, "compression": 4}},
    }
    with open(os.path.join(work, "scene.json"), "w") as f:
        json.dump(scene, f)
    subprocess.run([tofu_run, "-q", "scene.json"], cwd=work, check=True, stdout=subprocess.DEVNULL)
    out = os.path.join(work, "out")
    summary = json.load(open(os.path.join(out, "summary.json")))
    csv = np.genfromtxt(os.path.join(out, "force.csv"), delimiter=",", names=True)

    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        a = f.attrs
        assert a["tofu_format"] in (b"tofu-recording", "tofu-recording"), a["tofu_format"]
        assert a["format_version"] == 2
        assert a["library_version"] == summary["library_version"]
        # The def under its field paths, as in a checkpoint (docs/scene-format.md, "Attributes").
        assert a["time_step"] == 0.001 and a["material.spring_k"] == 30 and a["material.stretch_limit"] == 1.3
        assert a["gravity"].shape == (3,) and list(a["gravity"]) == [0, -9.81, 0]
        assert a["material.model"] == 0 and a["material.model_name"] in (b"paper", "paper")
        assert a["integrator"] == 0 and a["integrator_name"] in (b"exponential", "exponential")
        assert a["features"] == 31 and a["feature_names"] in (b"cutting,friction,ground,energy,render_geometry",
                                                             "cutting,friction,ground,energy,render_geometry")
        assert a["frame_rate"] == 50
        units = json.loads(a["attribute_units"])
        assert units["material.spring_k"] == "N/m" and units["gravity"] == "m/s^2" and units["frame_rate"] == "1/s"
        assert units["time_step"] == "s" and units["material.total_mass"] == "kg"
        n, s, t = summary["mesh"]["nodes"], summary["mesh"]["springs"], summary["mesh"]["tets"]
        assert f["mesh/rest_positions"].shape == (n, 3)
        assert f["mesh/springs"].shape == (s, 2) and f["mesh/tets"].shape == (t, 4)
        assert f["mesh/surface_flags"].shape == (n,)
        fr = f["frames"]
        frames = fr["time"].shape[0]
        assert frames == 31, frames  # 0.6 s at 50 frames/s, both ends
        assert fr["positions"].shape == (frames, n, 3)
        assert fr["positions"].maxshape[0] is None, "extendable"
        assert fr["positions"].chunks is not None and fr["positions"].compression == "gzip"
        assert fr["spring_alive"].shape == (frames, s)
        time = fr["time"][:]
        assert np.allclose(time, np.arange(frames) * 0.02), time
        assert np.array_equal(fr["tick"][:], np.round(time * 1000).astype(np.uint64))
        # The frames agree with the CSV rows of the same ticks.
        rows = {int(r["tick"]): r for r in csv}
        for k in range(frames):
            r = rows[int(fr["tick"][k])]
            assert np.allclose(fr["force"][k], [r["force_x_N"], r["force_y_N"], r["force_z_N"]], rtol=1e-7, atol=1e-12)
            assert np.allclose(fr["force_filtered"][k], [r["filtered_x_N"], r["filtered_y_N"], r["filtered_z_N"]],
                               rtol=1e-7, atol=1e-12)
            assert np.allclose(fr["tool_position"][k], [r["tool_x_m"], r["tool_y_m"], r["tool_z_m"]], atol=1e-12)
            assert int(fr["spring_alive"][k].sum()) == int(r["springs_alive"])
        assert np.allclose(fr["tool_orientation"][:], [1, 0, 0, 0])
        # The stick went 11 mm into the top: nodes moved, the force points up.
        assert fr["force_filtered"][-1][1] > 0
        assert np.abs(fr["positions"][-1] - f["mesh/rest_positions"][:]).max() > 1e-3

        # The XDMF sidecar references datasets that exist, with their shapes.
        tree = ET.parse(os.path.join(out, "run.h5.xmf"))
        grids = tree.getroot().findall(".//Grid[@Name='tofu']/Grid[@GridType='Uniform']")
        assert len(grids) == frames
        assert len(tree.getroot().findall(".//Grid[@Name='tool']/Grid[@GridType='Uniform']")) == frames
        for item in tree.getroot().iter("DataItem"):
            if item.get("Format") == "HDF":
                name, path = item.text.strip().split(":")
                assert name == "run.h5"
                dims = tuple(int(x) for x in item.get("Dimensions").split())
                assert f[path].shape == dims, (path, f[path].shape, dims)
    print("recording read back with h5py: %d frames, %d nodes" % (frames, n))


if __name__ == "__main__":
    main()
