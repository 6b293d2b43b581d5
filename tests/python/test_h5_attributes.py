"""A recording and a checkpoint opened with h5py (the [io] extra), not through
libtofu: the world def under the same names in both (its field paths:
material.spring_k, time_step, gravity as one attribute of 3 values), the enum
and the bits also as words, the units of every attribute (attribute_units)
and of every dataset of a physical quantity (units), and, from a scene, the
scene's JSON and the model."""

import json

import numpy as np
import pytest

import libtofu

h5py = pytest.importorskip("h5py")
pytestmark = pytest.mark.skipif(not libtofu.has_part("io"), reason="libtofu built without HDF5")

ALL_FEATURES = "cutting,friction,ground,energy,render_geometry"


def text(v):
    return v.decode() if isinstance(v, bytes) else v


def def_attributes(f):
    """The def's attributes of a file: those attribute_units names, the words and the unitless ones."""
    return {k: v for k, v in f.attrs.items() if k not in
            ("tofu_format", "format_version", "library_version", "frame_rate", "node_count", "spring_count",
             "tet_count", "mesh_fingerprint", "force_history_count", "force_history_head", "attribute_units")}


@pytest.fixture(scope="module")
def mesh():
    return libtofu.Mesh.box(size=(0.01, 0.01, 0.01), spacing=0.0034)


@pytest.mark.parametrize("model", ["paper", "solid"])
def test_recording_and_checkpoint_name_the_def_alike(mesh, tmp_path, model):
    world = libtofu.World(mesh, model=model, gravity=(0.25, -9.5, 0.0), integrator=libtofu.Integrator.SYMPLECTIC_EULER,
                          features=libtofu.Feature.ALL & ~libtofu.Feature.FRICTION)
    world.step(3)
    world.save(tmp_path / "ck.h5")
    with libtofu.Recording(tmp_path / "rec.h5", world, rate=0) as rec:
        rec.add_frame()
    with h5py.File(tmp_path / "ck.h5", "r") as ck, h5py.File(tmp_path / "rec.h5", "r") as rec:
        assert ck.attrs["format_version"] == 4 and rec.attrs["format_version"] == 2
        a, b = def_attributes(ck), def_attributes(rec)
        assert sorted(a) == sorted(b), set(a) ^ set(b)
        for name in a:
            assert np.array_equal(a[name], b[name]), name
        # Field paths, vectors whole, integers as integers.
        assert a["gravity"].shape == (3,) and list(a["gravity"]) == [0.25, -9.5, 0.0]
        assert a["time_step"] == world.time_step and a["substeps"] == world.substeps
        m = world.material
        assert a["material.total_mass"] == m.total_mass and a["material.spring_k"] == m.spring_k
        assert a["material.youngs_modulus"] == m.youngs_modulus and a["material.poisson_ratio"] == m.poisson_ratio
        assert a["integrator"].dtype == np.int64 and a["integrator"] == int(libtofu.Integrator.SYMPLECTIC_EULER)
        assert a["features"] == int(libtofu.Feature.ALL & ~libtofu.Feature.FRICTION)
        # The words beside the numbers.
        assert text(a["material.model_name"]) == model and a["material.model"] == int(world.model)
        assert text(a["integrator_name"]) == "symplectic_euler"
        assert text(a["feature_names"]) == "cutting,ground,energy,render_geometry"
        assert not any(k.startswith("def.") or "[" in k for k in a), "no format-2 names"
        # Units: every attribute with one, as JSON; the datasets each their own.
        units = json.loads(rec.attrs["attribute_units"])
        assert units == {**json.loads(ck.attrs["attribute_units"]), "frame_rate": "1/s"}
        assert {k: units[k] for k in ("time_step", "gravity", "ground_height", "material.total_mass",
                                      "material.spring_k", "material.damping_alpha", "material.youngs_modulus",
                                      "material.density", "material.viscosity", "material.fracture_length")} == {
            "time_step": "s", "gravity": "m/s^2", "ground_height": "m", "material.total_mass": "kg",
            "material.spring_k": "N/m", "material.damping_alpha": "1/s", "material.youngs_modulus": "Pa",
            "material.density": "kg/m^3", "material.viscosity": "Pa s", "material.fracture_length": "m"}
        assert set(units) <= set(a) | {"frame_rate"}
        assert not {"material.stretch_limit", "material.poisson_ratio", "integrator", "features"} & set(units)
        dataset_units = {k: text(rec["frames"][k].attrs["units"]) for k in
                         ("time", "positions", "velocities", "displacement", "force", "force_filtered",
                          "tool_position", "tool_axis")}
        assert dataset_units == {"time": "s", "positions": "m", "velocities": "m/s", "displacement": "m",
                                 "force": "N", "force_filtered": "N", "tool_position": "m", "tool_axis": "m"}
        assert text(rec["mesh/rest_positions"].attrs["units"]) == "m"
        assert text(rec["mesh/rest_lengths"].attrs["units"]) == "m"
    # The checkpoint loads back into the same world, and a changed vector is named.
    again = libtofu.World(mesh, model=model, gravity=(0.25, -9.5, 0.0), integrator=libtofu.Integrator.SYMPLECTIC_EULER,
                          features=libtofu.Feature.ALL & ~libtofu.Feature.FRICTION)
    again.load(tmp_path / "ck.h5")
    assert again.report.tick == 3
    other = libtofu.World(mesh, model=model, gravity=(0.0, -9.5, 0.0), integrator=libtofu.Integrator.SYMPLECTIC_EULER,
                          features=libtofu.Feature.ALL & ~libtofu.Feature.FRICTION)
    with pytest.raises(libtofu.StateError, match=r"saved with gravity\[0\] = 0.25"):
        other.load(tmp_path / "ck.h5")


def test_a_scene_recording_stores_the_scene_and_the_model(tmp_path):
    doc = {"name": "attributes check",
           "object": {"shape": "box", "size": [0.01, 0.01, 0.01], "spacing": 0.0034},
           "material": {"model": "solid", "youngs_modulus": 9000},
           "duration": 0.01,
           "outputs": {"recording": {"file": "run.h5", "rate": 0}}}
    libtofu.Scene.parse(doc).run(output_directory=tmp_path)
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert json.loads(f["metadata/scene_json"][()]) == doc
        assert text(f.attrs["material.model_name"]) == "solid" and f.attrs["material.youngs_modulus"] == 9000
        assert text(f.attrs["integrator_name"]) == "symplectic_euler" and text(f.attrs["feature_names"]) == ALL_FEATURES
