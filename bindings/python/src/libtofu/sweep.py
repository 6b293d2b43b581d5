"""Parameter sweeps over scenes: the paper's 500-variation study as a tool.

Every point of a sweep is one full run of a scene (``libtofu.Scene``: the
C scene API, ``tofu_scene_parse`` + a World built from the scene and
stepped through its motion by the binding), with some of its keys
overridden by their key paths (``"material.spring_k"``). What is measured
comes from the per-tick record of the run; no physics is done here::

    from libtofu import sweep
    points = sweep.grid({"material.spring_k": [10, 30, 100],
                         "material.damping_alpha": [10, 30]})
    table = sweep.sweep(points, scene="examples/scenes/paper_cube_press.json",
                        overrides={"motion.depth": 0.016},
                        results="sweep.csv")          # resumable
    table = sweep.sweep(points, ..., client="tcp://scheduler:8786")   # on Dask

The table (a pandas DataFrame) has one row per point: ``point`` (its index
in ``points``), ``point_id`` (a digest of the scene, the point and the
reference: what a resumed sweep matches), one column per key path, then the
outcomes listed in :data:`OUTCOMES`. See docs/sweeps.md.
"""

from __future__ import annotations

import copy
import hashlib
import io
import itertools
import json
import math
import os
import pathlib
import random as _random
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._errors import ParseError, TofuError

__all__ = [
    "OUTCOMES",
    "TIMING_COLUMNS",
    "ForceCurve",
    "destruction_score",
    "get_path",
    "set_path",
    "apply_overrides",
    "grid",
    "random_sample",
    "run_point",
    "run",
    "sweep",
    "read_results",
]

#: Outcome columns of a sweep table, in order, with their meaning.
OUTCOMES: Dict[str, str] = {
    "status": "tofu_status name of the run: TOFU_OK, or the error that stopped it (TOFU_E_UNSTABLE, ...)",
    "stable": "True when every tick was accepted (status TOFU_OK)",
    "error": "the library's sentence when the run stopped early, else ''",
    "ticks": "ticks done",
    "sim_time": "s, simulated",
    "spring_count": "springs of the mesh",
    "springs_cut": "springs cut by the end (eq 8)",
    "cut_fraction": "springs_cut / spring_count",
    "fragments": "connected groups of nodes over alive springs at the end",
    "largest_fragment": "nodes in the largest fragment",
    "debris_nodes": "nodes outside the largest fragment",
    "fragment_sizes": "node counts of the fragments, largest first, ';'-separated",
    "first_cut_time": "s, the first tick that cut a spring (NaN: none)",
    "first_cut_depth": "m, depth of the stick's tip below the object's top at the first cut (NaN: none)",
    "peak_force": "N, the largest filtered reaction F_b,y (eq 7; a stick pressed down feels +Y)",
    "peak_force_depth": "m, the tip's depth at that peak",
    "mean_force": "N, mean F_b,y from the first contact to the end (0: never touched)",
    "final_force": "N, F_b,y at the end",
    "slope_before_cut": "N/m, least-squares slope of F_b,y over depth from the first contact to the first cut",
    "drop_at_cut": "N, F_b,y just before the first cut minus its minimum over the 50 ms after it",
    "max_drop": "N, the largest fall of F_b,y within any 50 ms of the run",
    "score": "destruction score against the sweep's reference, in (0, 1] (NaN: no reference)",
    "wall_seconds": "s of wall time of the tick loop",
    "ticks_per_second": "ticks / wall_seconds",
}

#: Columns that depend on the machine and its load, not on the point: left out
#: when two sweeps are compared.
TIMING_COLUMNS = ("wall_seconds", "ticks_per_second")

_DROP_WINDOW = 0.050  # s, for drop_at_cut and max_drop
_SCORE_SAMPLES = 256
_CUT_FLOOR = 0.01  # cut-fraction RMS below which the cut term is normalised by 1 % of the springs

Scene = _core.Scene

# ------------------------------------------------------------- key paths


def _split(path: str) -> List[Union[str, int]]:
    """'motion.start[1]' -> ['motion', 'start', 1] (ParseError for a malformed path)."""
    if not isinstance(path, str):
        raise ParseError(f"a key path must be a str such as 'material.spring_k', got {path!r}")
    parts: List[Union[str, int]] = []
    for piece in path.split("."):
        if not piece:
            raise ParseError(f"{path}: empty component in the key path")
        while "[" in piece:
            head, _, rest = piece.partition("[")
            if head:
                parts.append(head)
            index, close, piece = rest.partition("]")
            if not close or not index.isdigit():
                raise ParseError(f"{path}: [{index}{close} is not an array index such as [0]")
            parts.append(int(index))
        if piece:
            parts.append(piece)
    return parts


def _where(keys: Sequence[Union[str, int]]) -> str:
    """['motion', 'start', 1] -> 'motion.start[1]'."""
    out = ""
    for k in keys:
        out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else k)
    return out or "the scene"


def get_path(doc: Mapping[str, Any], path: str, default: Any = None) -> Any:
    """The value at key path `path` ('material.spring_k', 'motion.start[1]') or `default`."""
    node: Any = doc
    for key in _split(path):
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return default
    return node


def set_path(doc: Dict[str, Any], path: str, value: Any) -> None:
    """Set key path `path` of the JSON document `doc` in place, making missing objects.

    An array index past the end of its array, or a key under a value that is not
    an object, is a ParseError naming the path (docs/sweeps.md)."""
    keys = _split(path)
    node: Any = doc
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        if isinstance(key, int):
            if not isinstance(node, list):
                raise ParseError(f"{path}: {_where(keys[:depth])} is not an array, so it has no [{key}]")
            if key >= len(node):
                raise ParseError(f"{path}: index {key} is out of range: {_where(keys[:depth])} has "
                                 f"{len(node)} element{'' if len(node) == 1 else 's'}")
        elif not isinstance(node, dict):
            raise ParseError(f"{path}: {_where(keys[:depth])} is {json.dumps(node)}, not an object with keys")
        if last:
            node[key] = value
        else:
            if isinstance(key, str) and node.get(key) is None:
                node[key] = [] if isinstance(keys[depth + 1], int) else {}
            node = node[key]


def apply_overrides(doc: Mapping[str, Any], overrides: Mapping[str, Any]) -> Dict[str, Any]:
    """A deep copy of the scene `doc` with each key path of `overrides` set."""
    out = copy.deepcopy(dict(doc))
    for path, value in overrides.items():
        set_path(out, path, _plain(value))
    return out


def _plain(v: Any) -> Any:
    """numpy scalars to Python numbers (JSON and digests see the same value)."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _needs(module: str, extra: str) -> Any:
    """Import an optional dependency, or say which extra of the package brings it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ModuleNotFoundError(
            f"libtofu.sweep needs {module} for this: pip install 'libtofu[{extra}]' "
            f"(or pip install {module})", name=module) from e


# ------------------------------------------------------------- points


def grid(axes: Optional[Mapping[str, Sequence[Any]]] = None, **more: Sequence[Any]) -> List[Dict[str, Any]]:
    """Every combination of the values of each key path, the last path varying fastest.

    ``grid({"material.spring_k": [10, 20], "material.stretch_limit": [1.2, 1.3]})``
    """
    axes = dict(axes or {}, **more)
    keys = list(axes)
    values = [[_plain(v) for v in axes[k]] for k in keys]
    return [dict(zip(keys, combo)) for combo in itertools.product(*values)]


def random_sample(
    ranges: Mapping[str, Union[Tuple[float, float], Sequence[Any]]], n: int, *, seed: int = 0
) -> List[Dict[str, Any]]:
    """`n` points drawn with a seeded generator: a ``(low, high)`` tuple is uniform
    on that interval, a list is a uniform choice among its values."""
    rng = _random.Random(seed)
    points = []
    for _ in range(n):
        p = {}
        for key, r in ranges.items():
            if isinstance(r, tuple) and len(r) == 2:
                p[key] = rng.uniform(float(r[0]), float(r[1]))
            else:
                p[key] = _plain(rng.choice(list(r)))
        points.append(p)
    return points


# ------------------------------------------------------------- curves


@dataclass
class ForceCurve:
    """A reaction force against the depth of the stick's tip below the object's top.

    depth (m) and force (N, the downward reaction F_b,y) are 1-D arrays of the
    same length; cut_fraction (springs cut / springs, cumulative) is optional
    (a measured curve has none).
    """

    depth: np.ndarray
    force: np.ndarray
    cut_fraction: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        self.depth = np.asarray(self.depth, dtype=float)
        self.force = np.asarray(self.force, dtype=float)
        if self.cut_fraction is not None:
            self.cut_fraction = np.asarray(self.cut_fraction, dtype=float)
        if self.depth.shape != self.force.shape or self.depth.ndim != 1:
            raise ValueError("depth and force must be 1-D arrays of one length")
        if self.cut_fraction is not None and self.cut_fraction.shape != self.depth.shape:
            raise ValueError("cut_fraction must have the length of depth")

    @classmethod
    def from_trace(cls, trace: Mapping[str, Any], top: float, spring_count: int) -> "ForceCurve":
        """From Scene.drive's record: depth = top - tip y, force = filtered Y."""
        depth = top - np.asarray(trace["tool_position"])[:, 1]
        cut = np.cumsum(np.asarray(trace["springs_cut"], dtype=float)) / max(spring_count, 1)
        return cls(depth, np.asarray(trace["force_filtered"])[:, 1], cut)

    @classmethod
    def from_csv(cls, path: Union[str, os.PathLike], *, top: float = 0.03) -> "ForceCurve":
        """Read a curve: columns ``depth_m, force_N`` (and optionally ``cut_fraction``),
        or a scene's force CSV (``tool_y_m``, ``filtered_y_N``, ``springs_alive``:
        depth = top - tool_y_m)."""
        pd = _needs("pandas", "sweep")

        df = pd.read_csv(path, comment="#")
        if "depth_m" in df and "force_N" in df:
            cut = df["cut_fraction"].to_numpy(float) if "cut_fraction" in df else None
            return cls(df["depth_m"].to_numpy(float), df["force_N"].to_numpy(float), cut)
        if "tool_y_m" in df and "filtered_y_N" in df:
            cut = None
            if "springs_alive" in df:
                alive = df["springs_alive"].to_numpy(float)
                cut = (alive[0] - alive) / max(alive[0], 1.0)
            return cls(top - df["tool_y_m"].to_numpy(float), df["filtered_y_N"].to_numpy(float), cut)
        raise ValueError(f"{path}: need columns depth_m and force_N, or a scene force CSV (tool_y_m, filtered_y_N)")

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        pd = _needs("pandas", "sweep")

        cols = {"depth_m": self.depth, "force_N": self.force}
        if self.cut_fraction is not None:
            cols["cut_fraction"] = self.cut_fraction
        pd.DataFrame(cols).to_csv(path, index=False)

    def loading(self) -> "ForceCurve":
        """The samples where the tip reaches a new depth below the top (the press
        itself: no hold, no retreat), sorted by depth."""
        d = self.depth
        keep = np.zeros(d.shape, dtype=bool)
        deepest = 0.0
        for i, x in enumerate(d):  # new depth records only (d > 0)
            if x > deepest:
                keep[i] = True
                deepest = x
        cut = None if self.cut_fraction is None else self.cut_fraction[keep]
        return ForceCurve(d[keep], self.force[keep], cut)

    @property
    def max_depth(self) -> float:
        return float(self.depth.max()) if self.depth.size else 0.0


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else 0.0


def destruction_score(run: ForceCurve, reference: ForceCurve, *, samples: int = _SCORE_SAMPLES) -> float:
    """How alike two presses are, in (0, 1]; 1: the same on the reference's depths.

    Both curves are reduced to their loading part (each depth below the top
    the first time the tip reaches it) and sampled at `samples` depths evenly
    spread over (0, D], D the reference's deepest point (a run that stops
    short, e.g. unstable, is held at its last value). Then

        E_force = RMS(F - F_ref) / RMS(F_ref)
        E_cut   = RMS(c - c_ref) / max(RMS(c_ref), 0.01)   (c: fraction of springs cut;
                                                            only when both curves have it)
        score   = exp(-(E_force + E_cut))

    so a run whose force is everywhere twice the reference's, with the same
    cuts, scores exp(-1) = 0.37. Not symmetric: errors are relative to the reference.
    """
    ref = reference.loading()
    cur = run.loading()
    if ref.depth.size < 2:
        raise ValueError("the reference curve never goes below the object's top (depth > 0)")
    if cur.depth.size == 0:
        return 0.0
    x = np.linspace(ref.max_depth / samples, ref.max_depth, samples)
    f_ref = np.interp(x, ref.depth, ref.force)
    f_cur = np.interp(x, cur.depth, cur.force)
    scale = _rms(f_ref)
    if scale == 0.0:
        scale = max(float(np.max(np.abs(f_cur))), 1e-12)
    err = _rms(f_cur - f_ref) / scale
    if ref.cut_fraction is not None and cur.cut_fraction is not None:
        c_ref = np.interp(x, ref.depth, ref.cut_fraction)
        c_cur = np.interp(x, cur.depth, cur.cut_fraction)
        err += _rms(c_cur - c_ref) / max(_rms(c_ref), _CUT_FLOOR)
    return float(math.exp(-err))


# ------------------------------------------------------------- one point

_MESHES: Dict[str, Any] = {}  # per process: the last meshes built, by object section
_MESH_LOCK = threading.Lock()


def _mesh_for(scene: "_core.Scene", doc: Mapping[str, Any], base_dir: Optional[str]):
    key = json.dumps([doc.get("object"), base_dir], sort_keys=True)
    with _MESH_LOCK:
        mesh = _MESHES.get(key)
    if mesh is None:
        world = scene.make_world()
        mesh = world.mesh
        with _MESH_LOCK:
            if len(_MESHES) >= 4:
                _MESHES.pop(next(iter(_MESHES)))
            _MESHES[key] = mesh
    return mesh


def _measure(trace: Mapping[str, Any], world, top: float, time_step: float) -> Dict[str, Any]:
    mesh = world.mesh
    spring_count = int(mesh.spring_count)
    t = np.asarray(trace["time"])
    fy = np.asarray(trace["force_filtered"])[:, 1]
    depth = top - np.asarray(trace["tool_position"])[:, 1]
    cuts = np.asarray(trace["springs_cut"])
    contacts = np.asarray(trace["contacts"])
    n = t.size
    out: Dict[str, Any] = {}
    out["ticks"] = int(trace["ticks"])
    out["sim_time"] = float(t[-1]) if n else 0.0
    out["spring_count"] = spring_count
    springs_cut = int(cuts.sum())
    out["springs_cut"] = springs_cut
    out["cut_fraction"] = springs_cut / max(spring_count, 1)
    sizes = world.fragment_sizes()
    out["fragments"] = len(sizes)
    out["largest_fragment"] = sizes[0] if sizes else 0
    out["debris_nodes"] = int(sum(sizes[1:]))
    out["fragment_sizes"] = ";".join(str(s) for s in sizes)
    cut_rows = np.flatnonzero(cuts > 0)
    first = int(cut_rows[0]) if cut_rows.size else -1
    out["first_cut_time"] = float(t[first]) if first >= 0 else math.nan
    out["first_cut_depth"] = float(depth[first]) if first >= 0 else math.nan
    peak = int(np.argmax(fy)) if n else 0
    out["peak_force"] = float(fy[peak]) if n else 0.0
    out["peak_force_depth"] = float(depth[peak]) if n else math.nan
    touch_rows = np.flatnonzero(contacts > 0)
    touch = int(touch_rows[0]) if touch_rows.size else -1
    out["mean_force"] = float(fy[touch:].mean()) if touch >= 0 else 0.0
    out["final_force"] = float(fy[-1]) if n else 0.0
    slope = math.nan
    if touch >= 0:
        end = first if first >= 0 else n
        d, f = depth[touch:end], fy[touch:end]
        if d.size >= 3 and float(np.ptp(d)) > 0:
            slope = float(np.polyfit(d, f, 1)[0])
    out["slope_before_cut"] = slope
    w = max(1, int(round(_DROP_WINDOW / time_step)))
    if first >= 1:
        out["drop_at_cut"] = float(fy[first - 1] - fy[first : first + w].min())
    else:
        out["drop_at_cut"] = math.nan
    if n > 1:
        from numpy.lib.stride_tricks import sliding_window_view

        padded = np.concatenate([np.full(w, fy[0]), fy])
        before = sliding_window_view(padded[:-1], w).max(axis=1)  # max over the w ticks before each
        out["max_drop"] = float(max(0.0, (before - fy).max()))
    else:
        out["max_drop"] = 0.0
    return out


def _object_top(world) -> float:
    return float(np.asarray(world.mesh.rest_positions)[:, 1].max())


def run(
    scene: Union[None, str, os.PathLike, Mapping[str, Any]] = None,
    overrides: Optional[Mapping[str, Any]] = None,
    *,
    reference: Optional[ForceCurve] = None,
    base_dir: Optional[str] = None,
) -> Tuple[Dict[str, Any], ForceCurve]:
    """One run of `scene` (a path, a dict, or None: the paper's cube press) with
    `overrides` by key path: (the outcomes as a dict, its ForceCurve)."""
    doc, bdir = _scene_doc(scene, base_dir)
    return _run_doc(apply_overrides(doc, overrides or {}), bdir, reference, want_curve=True)


def run_point(
    doc: Mapping[str, Any],
    params: Mapping[str, Any],
    base_dir: Optional[str] = None,
    reference: Optional[ForceCurve] = None,
) -> Dict[str, Any]:
    """The outcomes of one sweep point: scene document `doc` with `params` set.

    A run stopped by a TofuError (TOFU_E_UNSTABLE: a rejected, rolled-back
    tick) is measured up to there and recorded with its status; it is not an
    exception. What runs on a worker (a process, or a Dask worker)."""
    row, _ = _run_doc(apply_overrides(doc, params), base_dir, reference, want_curve=False)
    return row


def _run_doc(doc, base_dir, reference, want_curve):
    empty = {k: math.nan for k in OUTCOMES}
    empty.update(status="", stable=False, error="", fragment_sizes="")
    scene = None
    try:
        scene = _core.Scene.parse(doc, base_dir)
        mesh = _mesh_for(scene, doc, base_dir)
        world = scene.make_world(mesh)  # the tool where the scene starts it
        trace = scene.drive(world, raise_on_error=False)  # tofu_scene_run's loop
    except TofuError as e:
        row = dict(empty, status=e.status_name, error=str(e))
        return row, None
    row = dict(empty)
    row.update(_measure(trace, world, _object_top(world), world.time_step))
    row["status"] = _core.status_string(trace["status"])
    row["stable"] = trace["status"] == 0
    row["error"] = trace["error"]
    row["wall_seconds"] = float(trace["wall_seconds"])
    row["ticks_per_second"] = float(trace["ticks_per_second"])
    curve = ForceCurve.from_trace(trace, _object_top(world), int(world.mesh.spring_count))
    if reference is not None:
        row["score"] = destruction_score(curve, reference)
    return row, (curve if want_curve else None)


def _scene_doc(scene, base_dir) -> Tuple[Dict[str, Any], Optional[str]]:
    """A scene as a JSON document without outputs, and the folder resolving object.file."""
    if scene is None:
        doc = json.loads(_core.Scene.default_json())
    elif isinstance(scene, Mapping):
        doc = copy.deepcopy(dict(scene))
    else:
        path = pathlib.Path(os.fspath(scene))
        doc = json.loads(path.read_text())
        if base_dir is None:
            base_dir = str(path.resolve().parent)
    doc.pop("outputs", None)  # a sweep point writes nothing
    return doc, base_dir


# ------------------------------------------------------------- the sweep

_META = ["point", "point_id"]


def _digest(obj: Any) -> str:
    return hashlib.sha1(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()[:16]


def read_results(path: Union[str, os.PathLike]):
    """A results file (.csv or .parquet) as a DataFrame (floats read back exactly)."""
    pd = _needs("pandas", "sweep")

    path = pathlib.Path(path)
    if not path.exists() or path.stat().st_size == 0:
        return pd.DataFrame()
    if path.suffix == ".parquet":
        return pd.read_parquet(path)
    # Floats are written as their shortest exact repr; pandas >= 3 reads them
    # back exactly by default, older ones need the round-trip parser.
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    try:
        df = pd.read_csv(path, keep_default_na=False, na_values=[""], **exact)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()
    for col in ("fragment_sizes", "error", "status"):
        if col in df:
            df[col] = _strings(df[col])
    if "stable" in df:
        df["stable"] = df["stable"].astype(str).str.lower().eq("true")
    return df


def _strings(col):
    """A text column: missing values as '', numbers read from a CSV ('365') as text."""
    return col.astype(object).where(col.notna(), "").astype(str)


class _Writer:
    """Appends finished rows: a CSV gets one line per row (flushed); a Parquet
    file is rewritten whole, atomically, after each row."""

    def __init__(self, path: Optional[Union[str, os.PathLike]], columns: List[str], old):
        self.path = pathlib.Path(path) if path is not None else None
        self.columns = columns
        self.rows = [] if old is None or old.empty else old.to_dict("records")
        if self.path and self.path.suffix not in (".csv", ".parquet"):
            raise ValueError(f"results file must end in .csv or .parquet, got {self.path}")
        if self.path:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self._csv = None
        if self.path and self.path.suffix == ".csv":
            fresh = not self.path.exists() or self.path.stat().st_size == 0
            if not fresh:
                with open(self.path) as f:
                    header = f.readline().strip().split(",")
                if header != columns:  # another sweep's file: rewrite it with these columns
                    self._rewrite_csv(old)
                    fresh = False
            self._csv = open(self.path, "a", newline="")
            if fresh:
                self._csv.write(",".join(columns) + "\n")
                self._csv.flush()

    def _rewrite_csv(self, old) -> None:
        pd = _needs("pandas", "sweep")

        tmp = self.path.with_suffix(".csv.tmp")
        pd.DataFrame(self.rows, columns=self.columns).to_csv(tmp, index=False)
        os.replace(tmp, self.path)

    def add(self, row: Dict[str, Any]) -> None:
        pd = _needs("pandas", "sweep")

        self.rows.append(row)
        if self._csv is not None:
            buf = io.StringIO()
            pd.DataFrame([row], columns=self.columns).to_csv(buf, index=False, header=False)
            self._csv.write(buf.getvalue())
            self._csv.flush()
        elif self.path is not None:
            tmp = self.path.with_suffix(".parquet.tmp")
            pd.DataFrame(self.rows, columns=self.columns).to_parquet(tmp, index=False)
            os.replace(tmp, self.path)

    def close(self) -> None:
        if self._csv is not None:
            self._csv.close()
            self._csv = None


def _progress_bar(total: int, initial: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, initial=initial, unit="point", desc="sweep", dynamic_ncols=True)


def sweep(
    points: Iterable[Mapping[str, Any]],
    scene: Union[None, str, os.PathLike, Mapping[str, Any]] = None,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    results: Optional[Union[str, os.PathLike]] = None,
    resume: bool = True,
    workers: Optional[int] = None,
    client: Any = None,
    reference: Union[None, ForceCurve, str, os.PathLike] = None,
    reference_top: float = 0.03,
    progress: bool = True,
    base_dir: Optional[str] = None,
    on_row: Optional[Callable[[Dict[str, Any]], None]] = None,
):
    """Run every point (a dict of key path -> value) as a full run of `scene`.

    scene      a scene file, a dict, or None (the paper's cube press); its
               outputs are dropped; `overrides` (key path -> value) are applied
               to every point first.
    results    a .csv (one line appended per finished point) or .parquet file
               (rewritten after each point). With resume=True the points
               already in it (same point_id) are not run again.
    workers    local processes (ProcessPoolExecutor; None: os.cpu_count();
               0 or 1: in this process, one after the other).
    client     a dask.distributed Client, or a scheduler address
               ("tcp://host:8786"): the points are run on that cluster, whose
               workers need libtofu installed. The table is the same either way
               (apart from TIMING_COLUMNS).
    reference  a ForceCurve or a CSV path (ForceCurve.from_csv, top
               `reference_top`): fills the `score` column (destruction_score).

    Returns a pandas DataFrame sorted by point; df.attrs has points_run and
    points_skipped. Ctrl-C stops the sweep, keeping every finished point in
    `results`, and raises KeyboardInterrupt.
    """
    pd = _needs("pandas", "sweep")

    doc, bdir = _scene_doc(scene, base_dir)
    doc = apply_overrides(doc, overrides or {})
    if reference is not None and not isinstance(reference, ForceCurve):
        reference = ForceCurve.from_csv(reference, top=reference_top)
    points = [{k: _plain(v) for k, v in p.items()} for p in points]
    keys: List[str] = []
    for p in points:
        keys.extend(k for k in p if k not in keys)
    columns = _META + keys + list(OUTCOMES)
    ref_id = None
    if reference is not None:
        ref_id = _digest([reference.depth.tolist(), reference.force.tolist(),
                          None if reference.cut_fraction is None else reference.cut_fraction.tolist()])
    scene_id = _digest([doc, bdir, ref_id])
    ids = [_digest([scene_id, p]) for p in points]
    if len(set(ids)) != len(ids):
        raise ValueError("the sweep has the same point twice")

    # A wrong key path or value fails here, before anything runs.
    for p in points:
        _core.Scene.parse(apply_overrides(doc, p), bdir)

    old = read_results(results) if (results is not None and resume) else None
    if results is not None and not resume and pathlib.Path(results).exists():
        pathlib.Path(results).unlink()
    done: Dict[str, Dict[str, Any]] = {}
    if old is not None and not old.empty and "point_id" in old:
        old = old.reindex(columns=columns)
        for rec in old.to_dict("records"):
            done[str(rec["point_id"])] = rec
    todo = [i for i, pid in enumerate(ids) if pid not in done]

    writer = _Writer(results, columns, old if old is not None and not old.empty else None)
    bar = _progress_bar(len(points), len(points) - len(todo), progress)
    fresh: Dict[int, Dict[str, Any]] = {}

    def finish(i: int, outcome: Dict[str, Any]) -> None:
        row = {"point": i, "point_id": ids[i], **points[i]}
        row.update({k: outcome.get(k) for k in OUTCOMES})
        fresh[i] = row
        writer.add(row)
        if on_row is not None:
            on_row(row)
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"{row.get('ticks_per_second', 0) or 0:,.0f} ticks/s")

    try:
        if todo:
            if client is not None:
                _run_dask(client, doc, points, todo, bdir, reference, finish)
            elif workers is not None and workers <= 1:
                for i in todo:
                    finish(i, run_point(doc, points[i], bdir, reference))
            else:
                _run_processes(workers, doc, points, todo, bdir, reference, finish)
    finally:
        writer.close()
        if bar is not None:
            bar.close()

    rows = []
    for i, pid in enumerate(ids):
        if i in fresh:
            rows.append(fresh[i])
        else:
            rec = dict(done[pid])
            rec["point"] = i
            rows.append(rec)
    df = pd.DataFrame(rows, columns=columns)
    df["point"] = df["point"].astype(int)
    df["stable"] = df["stable"].astype(bool)
    for col in ("fragment_sizes", "error", "status"):
        df[col] = _strings(df[col])
    df.attrs["points_run"] = len(todo)
    df.attrs["points_skipped"] = len(points) - len(todo)
    return df


def _run_processes(workers, doc, points, todo, bdir, reference, finish) -> None:
    import concurrent.futures as cf
    import multiprocessing as mp

    n = workers or os.cpu_count() or 1
    ctx = mp.get_context("spawn")  # a clean interpreter per worker: no forked threads or locks
    ex = cf.ProcessPoolExecutor(max_workers=min(n, len(todo)), mp_context=ctx)
    try:
        futures = {ex.submit(run_point, doc, points[i], bdir, reference): i for i in todo}
        for fut in cf.as_completed(futures):
            finish(futures[fut], fut.result())
    except BaseException:
        ex.shutdown(wait=False, cancel_futures=True)
        raise
    ex.shutdown(wait=True)


def _run_dask(client, doc, points, todo, bdir, reference, finish) -> None:
    _needs("distributed", "dask")
    from dask.distributed import Client, as_completed

    own = None
    if isinstance(client, str):
        own = client = Client(client)
    try:
        [doc_f] = client.scatter([doc], broadcast=True)
        futures = {}
        for i in todo:
            f = client.submit(run_point, doc_f, points[i], bdir, reference, pure=False)
            futures[f] = i
        try:
            for fut in as_completed(list(futures)):
                finish(futures[fut], fut.result())
        except BaseException:
            client.cancel(list(futures))
            raise
    finally:
        if own is not None:
            own.close()
