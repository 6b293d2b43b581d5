"""libtofu.Scene and libtofu.sweep: the scene binding, the sweep's table on
local processes and on Dask, resuming, unstable points, the destruction score."""

import importlib.util
import json
import math

import numpy as np
import pytest

import libtofu

pd = pytest.importorskip("pandas")
from libtofu import sweep  # noqa: E402

from conftest import REPO, bare_world  # noqa: E402

SCENE = REPO / "examples" / "scenes" / "paper_cube_press.json"
# A coarse cube (5 mm spacing, 365 nodes) pressed 7 mm in (8 s, 8000 ticks): fast points.
FAST = {"object.spacing": 0.005, "motion.depth": 0.008}
POINTS = sweep.grid({"material.spring_k": [30.0, 60.0], "material.stretch_limit": [1.1, 1.3]})


def fast_doc(**more):
    doc = json.loads(SCENE.read_text())
    doc.pop("outputs")
    return sweep.apply_overrides(doc, {**FAST, **more})


def comparable(df):
    return df.drop(columns=list(sweep.TIMING_COLUMNS)).reset_index(drop=True)


# ---------------------------------------------------------------- binding


def test_scene_parse_info_and_errors():
    sc = libtofu.Scene.parse(fast_doc())
    info = sc.info
    assert info["motion"] == "waypoints" and info["ticks"] == 8000
    assert info["world"]["material"]["spring_k"] == 30.0
    pos, quat = sc.tool_pose(0.0)
    assert pos == pytest.approx((0.0, 0.031, 0.0)) and quat == (1.0, 0.0, 0.0, 0.0)
    with pytest.raises(libtofu.ParseError, match="material.sprin_k|sprin_k"):
        libtofu.Scene.parse(fast_doc(**{"material.sprin_k": 3}))
    assert json.loads(libtofu.Scene.default_json())["motion"]["type"] == "press"


def test_drive_matches_scene_run():
    """make_world + drive tick exactly as tofu_scene_run: same cuts, forces, fragments."""
    sc = libtofu.Scene.parse(fast_doc(**{"material.stretch_limit": 1.1}))
    summary = sc.run()
    world = sc.make_world()
    trace = sc.drive(world)
    assert trace["status"] == 0 and trace["ticks"] == summary["ticks"]
    assert int(trace["springs_cut"].sum()) == summary["springs_cut"] > 0
    first = int(np.flatnonzero(trace["springs_cut"])[0])
    assert trace["time"][first] == summary["first_cut_time"]
    assert trace["force_filtered"][:, 1].max() == summary["peak_force_y"]
    assert tuple(trace["force_filtered"][-1]) == summary["final_force"]
    assert world.fragment_count() == summary["fragments"]


def test_run_raises_with_summary_and_drive_records_unstable():
    sc = libtofu.Scene.parse(fast_doc(**{"material.spring_k": 1e5}))
    with pytest.raises(libtofu.Unstable) as e:
        sc.run()
    assert e.value.summary["ticks"] < 10
    trace = sc.drive(sc.make_world(), raise_on_error=False)
    assert libtofu.status_string(trace["status"]) == "TOFU_E_UNSTABLE"
    assert trace["ticks"] == e.value.summary["ticks"] and "rolled back" in trace["error"]


# ---------------------------------------------------------------- key paths


def test_key_paths_grid_and_random_sample():
    doc = {"material": {"spring_k": 30}, "motion": {"start": [0, 0.031, 0]}}
    out = sweep.apply_overrides(doc, {"material.spring_k": np.float64(50), "motion.start[1]": 0.04,
                                      "simulation.features.energy": True})
    assert out["material"]["spring_k"] == 50 and type(out["material"]["spring_k"]) is float
    assert out["motion"]["start"] == [0, 0.04, 0] and out["simulation"]["features"]["energy"] is True
    assert doc["material"]["spring_k"] == 30  # a copy
    assert sweep.get_path(out, "motion.start[1]") == 0.04 and sweep.get_path(out, "no.such") is None
    g = sweep.grid({"a": [1, 2], "b": [3, 4, 5]})
    assert len(g) == 6 and g[0] == {"a": 1, "b": 3} and g[1] == {"a": 1, "b": 4}
    r1 = sweep.random_sample({"material.spring_k": (10.0, 100.0), "x": [1, 2]}, 5, seed=3)
    assert r1 == sweep.random_sample({"material.spring_k": (10.0, 100.0), "x": [1, 2]}, 5, seed=3)
    assert all(10 <= p["material.spring_k"] <= 100 for p in r1)


def test_bad_key_fails_before_running(tmp_path):
    with pytest.raises(libtofu.ParseError):
        sweep.sweep([{"material.sprin_k": 3.0}], SCENE, overrides=FAST, workers=1, progress=False,
                    results=tmp_path / "r.csv")
    assert not (tmp_path / "r.csv").exists() or len(sweep.read_results(tmp_path / "r.csv")) == 0


def test_key_path_out_of_range_is_a_parse_error(tmp_path):
    with pytest.raises(libtofu.ParseError, match=r"motion\.start\[5\]: index 5 is out of range: motion\.start has 3"):
        sweep.sweep([{"motion.start[5]": 0.0}], SCENE, overrides=FAST, workers=1, progress=False,
                    results=tmp_path / "r.csv")
    assert not (tmp_path / "r.csv").exists() or len(sweep.read_results(tmp_path / "r.csv")) == 0
    for path in ("motion.speed.x", "motion.start[x]", "motion..speed", "motion[0]"):
        with pytest.raises(libtofu.ParseError, match=path.replace(".", r"\.").replace("[", r"\[")):
            sweep.apply_overrides(fast_doc(), {path: 1.0})
    e = pytest.raises(libtofu.ParseError, sweep.set_path, {"a": [1]}, "a[1]", 2).value
    assert not isinstance(e, IndexError) and "a has 1 element" in e.message


# ---------------------------------------------------------------- the sweep


@pytest.fixture(scope="module")
def serial_table():
    return sweep.sweep(POINTS, SCENE, overrides=FAST, workers=1, progress=False)


def test_table_columns_and_outcomes(serial_table):
    df = serial_table
    assert list(df["point"]) == [0, 1, 2, 3]
    assert set(sweep.OUTCOMES) <= set(df.columns)
    assert df["stable"].all() and (df["status"] == "TOFU_OK").all()
    soft = df[(df["material.spring_k"] == 30.0) & (df["material.stretch_limit"] == 1.1)].iloc[0]
    assert soft["springs_cut"] > 0 and soft["first_cut_depth"] > 0 and soft["first_cut_time"] > 0
    assert soft["slope_before_cut"] > 0 and soft["peak_force"] > soft["mean_force"] > 0
    assert soft["drop_at_cut"] >= 0 and soft["max_drop"] >= 0
    sizes = [int(s) for s in soft["fragment_sizes"].split(";")]
    assert len(sizes) == soft["fragments"] and sizes[0] == soft["largest_fragment"]
    assert sum(sizes) - sizes[0] == soft["debris_nodes"]
    stiff = df[(df["material.spring_k"] == 60.0) & (df["material.stretch_limit"] == 1.1)].iloc[0]
    assert stiff["peak_force"] > soft["peak_force"]  # stiffer springs push back harder


def test_local_processes_and_dask_give_the_same_table(serial_table):
    distributed = pytest.importorskip("distributed")
    local = sweep.sweep(POINTS, SCENE, overrides=FAST, workers=2, progress=False)
    pd.testing.assert_frame_equal(comparable(local), comparable(serial_table))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        on_dask = sweep.sweep(POINTS, SCENE, overrides=FAST, client=client, progress=False)
        by_address = sweep.sweep(POINTS[:1], SCENE, overrides=FAST, client=cluster.scheduler_address,
                                 progress=False)
    pd.testing.assert_frame_equal(comparable(on_dask), comparable(serial_table))
    pd.testing.assert_frame_equal(comparable(by_address), comparable(serial_table.iloc[:1]))


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_resumed_sweep_skips_points_done(tmp_path, serial_table, suffix):
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    results = tmp_path / ("results" + suffix)
    first = sweep.sweep(POINTS[:2], SCENE, overrides=FAST, workers=1, progress=False, results=results)
    assert first.attrs == {"points_run": 2, "points_skipped": 0}
    assert len(sweep.read_results(results)) == 2
    full = sweep.sweep(POINTS, SCENE, overrides=FAST, workers=1, progress=False, results=results)
    assert full.attrs == {"points_run": 2, "points_skipped": 2}
    pd.testing.assert_frame_equal(comparable(full), comparable(serial_table))
    # The timings of the points read back are those of the first sweep: they were not run again.
    assert list(full["wall_seconds"][:2]) == list(first["wall_seconds"])
    again = sweep.sweep(POINTS, SCENE, overrides=FAST, workers=1, progress=False, results=results)
    assert again.attrs == {"points_run": 0, "points_skipped": 4}
    # Another scene is another sweep: nothing is skipped.
    other = sweep.sweep(POINTS[:1], SCENE, overrides={**FAST, "motion.depth": 0.006}, workers=1,
                        progress=False, results=results)
    assert other.attrs["points_run"] == 1


def test_interrupted_sweep_keeps_finished_points(tmp_path, serial_table):
    results = tmp_path / "results.csv"
    seen = []

    def stop_after_two(row):
        seen.append(row["point"])
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep.sweep(POINTS, SCENE, overrides=FAST, workers=1, progress=False, results=results,
                    on_row=stop_after_two)
    kept = sweep.read_results(results)
    assert sorted(kept["point"]) == [0, 1]
    resumed = sweep.sweep(POINTS, SCENE, overrides=FAST, workers=2, progress=False, results=results)
    assert resumed.attrs == {"points_run": 2, "points_skipped": 2}
    pd.testing.assert_frame_equal(comparable(resumed), comparable(serial_table))


def test_unstable_point_is_recorded_not_fatal():
    pts = [{"material.spring_k": 30.0}, {"material.spring_k": 1e5}]
    df = sweep.sweep(pts, SCENE, overrides=FAST, workers=1, progress=False)
    ok, bad = df.iloc[0], df.iloc[1]
    assert ok["stable"] and ok["status"] == "TOFU_OK" and ok["ticks"] == 8000
    assert not bad["stable"] and bad["status"] == "TOFU_E_UNSTABLE" and bad["ticks"] < 10
    assert "rolled back" in bad["error"]


# ---------------------------------------------------------------- the score


def test_destruction_score(tmp_path):
    row, ref = sweep.run(SCENE, {**FAST, "material.stretch_limit": 1.1})
    assert row["springs_cut"] > 0
    assert sweep.destruction_score(ref, ref) == 1.0
    doubled = sweep.ForceCurve(ref.depth, 2 * ref.force, ref.cut_fraction)
    assert sweep.destruction_score(doubled, ref) == pytest.approx(math.exp(-1.0), rel=1e-9)
    # A measured curve (no cuts) from CSV: only the force term.
    measured = tmp_path / "measured.csv"
    pd.DataFrame({"depth_m": ref.depth, "force_N": ref.force}).to_csv(measured, index=False)
    assert sweep.destruction_score(ref, sweep.ForceCurve.from_csv(measured)) == pytest.approx(1.0, abs=1e-12)
    ref.to_csv(tmp_path / "ref.csv")
    assert sweep.destruction_score(ref, sweep.ForceCurve.from_csv(tmp_path / "ref.csv")) > 0.999999
    # Other parameters score lower, and the sweep fills the column with the same numbers.
    row2, other = sweep.run(SCENE, {**FAST, "material.stretch_limit": 1.3, "material.spring_k": 60.0})
    s = sweep.destruction_score(other, ref)
    assert 0 < s < 0.9
    df = sweep.sweep([{"material.stretch_limit": 1.1}, {"material.stretch_limit": 1.3, "material.spring_k": 60.0}],
                     SCENE, overrides=FAST, workers=1, progress=False, reference=ref)
    assert df["score"].tolist() == [1.0, s]
    # A scene's own force CSV is a reference too.
    sc = libtofu.Scene.parse(fast_doc(**{"material.stretch_limit": 1.1,
                                         "outputs": {"directory": str(tmp_path), "force_csv": {"every": 1}}}))
    sc.run()
    from_scene = sweep.ForceCurve.from_csv(tmp_path / "force.csv")
    assert sweep.destruction_score(ref, from_scene) > 0.999


# ---------------------------------------------------------------- the example


def test_paper_sweep_grid_and_heat_maps(tmp_path, serial_table):
    pytest.importorskip("matplotlib")
    spec = importlib.util.spec_from_file_location("paper_sweep", REPO / "examples" / "paper_sweep.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    grid = mod.paper_grid(short=False)
    assert len(grid) == 500 and mod.TABLE1 in grid
    assert len(mod.paper_grid(short=True)) == 8
    df = serial_table.copy()
    df["material.damping_alpha"] = 30.0
    df.loc[0, "stable"] = False
    maps = mod.heat_maps(df, tmp_path)
    assert (tmp_path / "sweep_springs_cut.png").stat().st_size > 1000 and len(maps) >= 8


def test_fragment_sizes_of_a_chain_pulled_apart():
    """World.fragment_sizes (tofu_world_fragment_sizes): a chain of five nodes
    1 cm apart whose last two are pulled 5 cm away is two pieces, of 3 and 2."""
    nodes = [[0.01 * i, 0.0, 0.0] for i in range(5)]
    world = bare_world(libtofu.Mesh.from_springs(nodes, [[i, i + 1] for i in range(4)]))
    assert world.fragment_sizes() == [5]
    x = np.array(nodes)
    x[3:, 0] += 0.05
    world.set_state(positions=x)
    world.step(1)
    assert world.fragment_sizes() == [3, 2]
    assert world.fragment_count() == 2
