"""Type stubs of libtofu._core, the pybind11 module over libtofu's C ABI.

Import the names from ``libtofu``, which re-exports them.
"""

import enum
import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
VERSION: int

Vec3 = Tuple[float, float, float]
Quat = Tuple[float, float, float, float]
ArrayLike = npt.ArrayLike
PathLike = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]

def version() -> int:
    """MAJOR*10000 + MINOR*100 + PATCH of the loaded libtofu."""

def status_string(status: int) -> str:
    """The C name of a tofu_status code, e.g. status_string(-1) == 'TOFU_E_INVALID_ARGUMENT'."""

def has_part(name: str) -> bool:
    """Whether libtofu was built with an optional part: 'io' (HDF5), 'render' (OSMesa) or 'scene'."""

def write_png(path: PathLike, image: ArrayLike) -> None:
    """Write a (height, width, 3 or 4) uint8 image, top row first, as a PNG (needs 'render')."""

class Feature(enum.IntFlag):
    """Parts of the tick a world may switch off (World(features=Feature.ALL & ~Feature.GROUND))."""

    CUTTING = 1
    FRICTION = 2
    GROUND = 4
    ENERGY = 8
    RENDER_GEOMETRY = 16
    ALL = 31

class Integrator(enum.IntEnum):
    """Time integration of a world: EXPONENTIAL is the paper's eqs 3-4."""

    EXPONENTIAL = 0
    SYMPLECTIC_EULER = 1
    IMPLICIT_EULER = 2
    XPBD = 3

class Model(enum.IntEnum):
    """The material model: PAPER is the paper's spring network, SOLID an elastic solid."""

    PAPER = 0
    SOLID = 1

ModelLike = Union[Model, str, int]

class ToolShape(enum.IntEnum):
    """Shape of a Tool."""

    CYLINDER = 0
    BOX = 1
    SPHERE = 2
    CONVEX_HULL = 3

class MeshInfo:
    """Counts and edge statistics of a Mesh (read-only)."""

    @property
    def node_count(self) -> int: ...
    @property
    def surface_node_count(self) -> int: ...
    @property
    def spring_count(self) -> int: ...
    @property
    def tet_count(self) -> int: ...
    @property
    def edge_length_min(self) -> float:
        """m"""
    @property
    def edge_length_mean(self) -> float:
        """m"""
    @property
    def edge_length_max(self) -> float:
        """m"""
    @property
    def volume(self) -> float:
        """m^3, the sum of the tet volumes"""

class Mesh:
    """An immutable tetrahedral spring network, shared by any number of Worlds.

    The array properties are read-only numpy views on the library's memory
    that keep the mesh alive.
    """

    @staticmethod
    def box(
        size: Sequence[float] = (0.03, 0.03, 0.03),
        spacing: float = 0.0034,
        *,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        snap_distance: float = 0.0,
        relax_iterations: int = 40,
        min_tet_quality: float = 0.05,
    ) -> "Mesh":
        """A box of full extents `size` (m), bottom centre at `origin`, FCC lattice at `spacing` (m).

        The default is the paper's 3 cm cube at 3.4 mm. snap_distance 0 means spacing / 2.
        """
    @staticmethod
    def sphere(
        radius: float = 0.02,
        spacing: float = 0.0034,
        *,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        snap_distance: float = 0.0,
        relax_iterations: int = 40,
        min_tet_quality: float = 0.05,
    ) -> "Mesh":
        """A sphere of `radius` (m) resting with its bottom at `origin`."""
    @staticmethod
    def cylinder(
        radius: float = 0.02,
        height: float = 0.03,
        spacing: float = 0.0034,
        *,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        snap_distance: float = 0.0,
        relax_iterations: int = 40,
        min_tet_quality: float = 0.05,
    ) -> "Mesh":
        """An upright cylinder (axis along +Y) with the centre of its bottom at `origin`."""
    @staticmethod
    def from_file(
        path: PathLike,
        spacing: float = 0.0034,
        *,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        place_on_ground: bool = True,
        snap_distance: float = 0.0,
        relax_iterations: int = 40,
        min_tet_quality: float = 0.05,
    ) -> "Mesh":
        """The shape of a closed triangle surface from a .obj or .stl file (raises TofuIOError, ParseError)."""
    @staticmethod
    def from_triangles(
        vertices: ArrayLike,
        triangles: ArrayLike,
        spacing: float = 0.0034,
        *,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        place_on_ground: bool = True,
        snap_distance: float = 0.0,
        relax_iterations: int = 40,
        min_tet_quality: float = 0.05,
    ) -> "Mesh":
        """The shape of a closed triangle surface: vertices (n, 3), triangles (t, 3)."""
    @staticmethod
    def from_tets(nodes: ArrayLike, tets: ArrayLike) -> "Mesh":
        """Import a tetrahedral mesh: nodes (n, 3) in m, tets (t, 4) positively oriented node indices."""
    @staticmethod
    def from_springs(nodes: ArrayLike, springs: ArrayLike) -> "Mesh":
        """A bare spring network: nodes (n, 3), springs (s, 2); masses spread by rest length."""
    @property
    def info(self) -> MeshInfo: ...
    @property
    def node_count(self) -> int: ...
    @property
    def spring_count(self) -> int: ...
    @property
    def tet_count(self) -> int: ...
    @property
    def rest_positions(self) -> npt.NDArray[np.float64]:
        """(n, 3) float64, m: the nodes at rest (read-only view)."""
    @property
    def springs(self) -> npt.NDArray[np.uint32]:
        """(s, 2) uint32: the node indices of each spring (read-only view)."""
    @property
    def rest_lengths(self) -> npt.NDArray[np.float64]:
        """(s,) float64, m: l0 of each spring (read-only view)."""
    @property
    def tets(self) -> npt.NDArray[np.uint32]:
        """(t, 4) uint32 (read-only view)."""
    @property
    def tet_springs(self) -> npt.NDArray[np.uint32]:
        """(t, 6) uint32: spring of tet edges (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) (read-only view)."""
    @property
    def surface_flags(self) -> npt.NDArray[np.uint8]:
        """(n,) uint8: 1 for a surface node (read-only view)."""

class Material:
    """The material of a world, frozen: change it with replace(), which gives a new one.

    Material(model=None, **fields): `model` is 'paper' (Table 1) or 'solid', None the
    library's default model; every field not given is that model's default. Setting a
    field raises FrozenError (an InvalidArgument and an AttributeError).
    """

    def __init__(
        self,
        model: Optional[ModelLike] = None,
        *,
        total_mass: Optional[float] = None,
        spring_k: Optional[float] = None,
        damping_alpha: Optional[float] = None,
        stretch_limit: Optional[float] = None,
        friction_static: Optional[float] = None,
        friction_dynamic: Optional[float] = None,
        density: Optional[float] = None,
        youngs_modulus: Optional[float] = None,
        poisson_ratio: Optional[float] = None,
        viscosity: Optional[float] = None,
        fracture_strain: Optional[float] = None,
        crush_strain: Optional[float] = None,
        absolute_damping: Optional[float] = None,
        fracture_length: Optional[float] = None,
    ) -> None: ...
    @staticmethod
    def paper(**fields: float) -> "Material":
        """The paper's material (Table 1: 30 g, k = 30 N/m, alpha = 30, l_p = 1.3), fields changed."""
    @staticmethod
    def solid(**fields: float) -> "Material":
        """The solid model's material, fields changed (Unsupported on a libtofu without it)."""
    def replace(self, **fields: float) -> "Material":
        """A copy with the fields given changed (the model stays)."""
    def as_dict(self) -> Dict[str, Any]: ...
    @property
    def model(self) -> Model: ...
    @property
    def total_mass(self) -> float:
        """kg; 0: from density"""
    @property
    def spring_k(self) -> float:
        """N/m (paper model)"""
    @property
    def damping_alpha(self) -> float:
        """alpha of eq 2 (paper model)"""
    @property
    def stretch_limit(self) -> float:
        """l_p of eq 8 (paper model)"""
    @property
    def friction_static(self) -> float: ...
    @property
    def friction_dynamic(self) -> float: ...
    @property
    def density(self) -> float:
        """kg/m^3 (solid model)"""
    @property
    def youngs_modulus(self) -> float:
        """E, Pa (solid model)"""
    @property
    def poisson_ratio(self) -> float:
        """nu (solid model)"""
    @property
    def viscosity(self) -> float:
        """eta, Pa s (solid model)"""
    @property
    def fracture_strain(self) -> float:
        """tensile strain that breaks an edge (solid model)"""
    @property
    def crush_strain(self) -> float:
        """compressive strain that breaks an edge (solid model)"""
    @property
    def absolute_damping(self) -> float:
        """1/s: c_i = m_i * this"""
    @property
    def fracture_length(self) -> float:
        """m: the strains scale as sqrt(fracture_length / l0) (solid model)"""

class Tool:
    """A convex rigid tool: axis along +Y, tip at the origin of its local frame."""

    @staticmethod
    def round_stick() -> "Tool":
        """8 mm diameter, 50 mm long."""
    @staticmethod
    def square_stick() -> "Tool":
        """6 x 6 mm, 50 mm long."""
    @staticmethod
    def diagonal_stick() -> "Tool":
        """3 x 10 mm, 50 mm long."""
    @staticmethod
    def cylinder(radius: float, length: float) -> "Tool": ...
    @staticmethod
    def box(width: float, depth: float, length: float) -> "Tool": ...
    @staticmethod
    def sphere(radius: float) -> "Tool":
        """Centre at (0, radius, 0)."""
    @staticmethod
    def convex_hull(points: ArrayLike) -> "Tool":
        """The convex hull of points (n, 3), local frame (needs libccd)."""
    @property
    def shape(self) -> ToolShape: ...
    @property
    def radius(self) -> float: ...
    @property
    def width(self) -> float: ...
    @property
    def depth(self) -> float: ...
    @property
    def length(self) -> float: ...
    @property
    def points(self) -> Optional[npt.NDArray[np.float64]]: ...

class Report:
    """What the last tick produced (read-only)."""

    @property
    def time(self) -> float:
        """s, simulated"""
    @property
    def tick(self) -> int: ...
    @property
    def tool_force(self) -> Vec3:
        """N, eq 6: the force the object exerts on the tool this tick (pressed down: +Y)."""
    @property
    def tool_force_filtered(self) -> Vec3:
        """N, eq 7: the mean over the filter window; what a device renders."""
    @property
    def contact_count(self) -> int: ...
    @property
    def ground_contact_count(self) -> int: ...
    @property
    def springs_cut_last_tick(self) -> int: ...
    @property
    def springs_alive(self) -> int: ...
    @property
    def kinetic_energy(self) -> float: ...
    @property
    def potential_energy(self) -> float: ...
    @property
    def time_contacts(self) -> float:
        """s of wall time: the tool's move and its contacts"""
    @property
    def time_substeps(self) -> float:
        """s of wall time: the integrator's substeps"""
    @property
    def time_closing_pass(self) -> float:
        """s of wall time: the cuts, the forces and the energy"""
    @property
    def time_guard(self) -> float:
        """s of wall time: the rollback copy and the tests"""
    def as_dict(self) -> Dict[str, Any]: ...

class World:
    """The mutable state of one simulation on a Mesh (which it keeps alive).

    positions, velocities, masses, damping and spring_alive are read-only
    numpy views on the live state that keep the world alive.
    """

    def __init__(
        self,
        mesh: Mesh,
        *,
        model: Optional[ModelLike] = None,
        time_step: Optional[float] = None,
        substeps: Optional[int] = None,
        material: Optional[Material] = None,
        integrator: Union[None, Integrator, str, int] = None,
        gravity: Optional[Sequence[float]] = None,
        ground_height: Optional[float] = None,
        force_filter_window: Optional[int] = None,
        features: Optional[int] = None,
        solver_iterations: Optional[int] = None,
        solver_tolerance: Optional[float] = None,
        threads: Optional[int] = None,
        guard: Optional[bool] = None,
    ) -> None:
        """model 'paper' or 'solid' (None: the material's, else the library's default);
        every keyword left None is that model's default."""
    @property
    def mesh(self) -> Mesh: ...
    @property
    def tool(self) -> Optional[Tool]: ...
    @tool.setter
    def tool(self, tool: Optional[Tool]) -> None: ...
    def set_tool_pose(self, position: ArrayLike, orientation: Optional[ArrayLike] = None) -> None:
        """Target pose for the next tick: tip position (m), unit quaternion (w, x, y, z) or None."""
    @property
    def tool_pose(self) -> Tuple[Vec3, Quat]: ...
    def step(self, ticks: int = 1) -> None:
        """Advance `ticks` ticks; releases the GIL, answers Ctrl-C between chunks of ticks."""
    def cancel(self) -> None:
        """Stop a step running on another thread between two ticks (it raises Cancelled)."""
    @property
    def report(self) -> Report: ...
    @property
    def node_count(self) -> int: ...
    @property
    def spring_count(self) -> int: ...
    @property
    def memory_bytes(self) -> int: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(n, 3) m, read-only live view (StateError while a Runner runs)."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """(n, 3) m/s, read-only live view (StateError while a Runner runs)."""
    @property
    def masses(self) -> npt.NDArray[np.float64]:
        """(n,) kg."""
    @property
    def damping(self) -> npt.NDArray[np.float64]:
        """(n,) c_i of eq 2."""
    @property
    def spring_alive(self) -> npt.NDArray[np.uint8]:
        """(s,) 0 for a cut spring, read-only live view (StateError while a Runner runs)."""
    def set_state(self, positions: Optional[ArrayLike] = None, velocities: Optional[ArrayLike] = None) -> None:
        """Overwrite positions and/or velocities ((node_count, 3) array-likes of finite reals)."""
    def save(self, path: PathLike) -> None:
        """Write a checkpoint (HDF5): the whole mutable state (Unsupported without 'io')."""
    def load(self, path: PathLike) -> None:
        """Restore a checkpoint into this world (same mesh, parameters and tool as the saved one)."""
    @property
    def model(self) -> Model: ...
    @property
    def time_step(self) -> float: ...
    @property
    def integrator(self) -> Integrator: ...
    def stable_time_step(self) -> float:
        """Largest stable tau (s) for the integrator and current springs (inf if unconditionally stable)."""
    def prefetch(self, max_seconds: float = ...) -> None:
        """Read the memory the next tick uses into the caches (at most max_seconds > 0), changing nothing."""
    def fragment_count(self) -> int:
        """Connected groups of nodes over alive springs."""
    def fragment_sizes(self) -> List[int]:
        """Node counts of the fragments (connected groups of nodes over alive springs), largest first."""
    def tet_stats(self) -> Dict[str, Any]:
        """tet_count, intact_count, inverted_count, intact_volume_ratio (1: the volume is kept)."""
    def surface(self) -> Dict[str, Any]:
        """Copies of the visible surface: vertices, triangles, triangle_flags, triangle_tets, counts."""
    @property
    def substeps(self) -> int: ...
    @property
    def guard(self) -> bool:
        """Whether the tick guard runs (World(guard=...))."""
    @property
    def material(self) -> Material:
        """The (frozen) Material the world was made with; setting it raises FrozenError."""
    @property
    def gravity(self) -> Vec3: ...
    @property
    def ground_height(self) -> float: ...
    @property
    def features(self) -> Feature: ...

class Scene:
    """A parsed JSON scene (tofu_scene.h, docs/scene-format.md).

    run() is tofu_scene_run; make_world() is tofu_scene_create_world and drive() runs
    tofu_scene_run's own loop on that World, returning the per-tick record (what
    libtofu.sweep measures).
    """

    @staticmethod
    def load(path: PathLike, set: Union[None, Mapping[str, Any], Sequence[str]] = None) -> "Scene":
        """Read and check a scene file (ParseError names the key path); set: overrides
        {"key.path": value} or ["key.path=value"], as tofu-run --set."""
    @staticmethod
    def parse(
        json: Union[str, Mapping[str, Any]],
        base_dir: Optional[PathLike] = None,
        set: Union[None, Mapping[str, Any], Sequence[str]] = None,
    ) -> "Scene":
        """A scene from a JSON text or a dict; base_dir resolves a relative object.file."""
    @staticmethod
    def default_json() -> str:
        """The embedded default scene (the paper's cube press)."""
    @property
    def json(self) -> str:
        """The JSON text it was parsed from ('' when loaded from a file)."""
    @property
    def path(self) -> Optional[str]: ...
    @property
    def info(self) -> Dict[str, Any]:
        """tofu_scene_get_info as a dict: name, mesh, world, tool, motion, duration, ticks, outputs."""
    def tool_pose(self, t: float) -> Tuple[Vec3, Quat]:
        """Pose of the scripted motion at simulated time t (StateError without waypoints)."""
    def run(
        self,
        output_directory: Optional[PathLike] = None,
        progress: Optional[Any] = None,
        progress_interval: float = 0.1,
        skip_unsupported_outputs: bool = False,
    ) -> Dict[str, Any]:
        """tofu_scene_run; the summary as a dict. A failing run's TofuError has .summary;
        Ctrl-C stops the run between ticks (KeyboardInterrupt with .summary, cancelled=True)."""
    def make_world(
        self,
        mesh: Optional[Mesh] = None,
        tool_position: Optional[ArrayLike] = None,
        tool_orientation: Optional[ArrayLike] = None,
    ) -> World:
        """tofu_scene_create_world: a World as tofu_scene_run builds it, the tool where the
        run starts it (mesh: share one built from the same object; tool_position and
        tool_orientation: elsewhere, when the motion is not scripted)."""
    def drive(self, world: World, ticks: Optional[int] = None, raise_on_error: bool = True) -> Dict[str, Any]:
        """Step world through the scene's motion by tofu_scene_run's loop (no outputs
        written); per-tick arrays time, tick, tool_position,
        force, force_filtered, contacts, springs_alive, springs_cut, plus ticks, wall_seconds,
        ticks_per_second, status, error. More ticks than their record fits in memory:
        OutOfMemory before any tick. Answers Ctrl-C."""

class DeviceState:
    @property
    def position(self) -> Vec3: ...
    @property
    def orientation(self) -> Quat: ...
    @property
    def velocity(self) -> Vec3: ...
    @property
    def buttons(self) -> int: ...
    @property
    def timestamp(self) -> float: ...

class DeviceInfo:
    @property
    def max_force(self) -> float: ...
    @property
    def workspace_min(self) -> Vec3: ...
    @property
    def workspace_max(self) -> Vec3: ...
    @property
    def nominal_rate(self) -> float: ...

class DeviceStats:
    @property
    def reads(self) -> int: ...
    @property
    def writes(self) -> int: ...
    @property
    def clamped_forces(self) -> int: ...
    @property
    def rate_limited_forces(self) -> int: ...
    @property
    def nonfinite_forces(self) -> int: ...
    @property
    def rejected_poses(self) -> int: ...
    @property
    def device_errors(self) -> int: ...
    @property
    def last_force_sent(self) -> Vec3: ...

class DevicePlugin:
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def abi_version(self) -> int: ...

class Device:
    """A haptic device from a plugin; a context manager that closes it."""

    @staticmethod
    def open(name: str, config: Union[None, str, Mapping[str, Any]] = None) -> "Device":
        """Open plugin `name` (TOFU_PLUGIN_PATH, then the package's plugins) with a dict or JSON config;
        None: for 'simulated' the paper's press (1 mm above the cube to its bottom at 1 mm/s)."""
    @staticmethod
    def list() -> List[DevicePlugin]: ...
    def start(self) -> None: ...
    def stop(self) -> None: ...
    def read_state(self) -> DeviceState: ...
    def write_force(self, force: ArrayLike) -> None: ...
    def set_force_rate_limit(self, max_step: float) -> None: ...
    @property
    def info(self) -> DeviceInfo: ...
    @property
    def stats(self) -> DeviceStats: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def closed(self) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> "Device": ...
    def __exit__(self, *args: Any) -> None: ...

class RunnerStats:
    @property
    def ticks(self) -> int: ...
    @property
    def overruns(self) -> int: ...
    @property
    def missed_periods(self) -> int: ...
    @property
    def device_errors(self) -> int: ...
    @property
    def world_errors(self) -> int: ...
    @property
    def achieved_rate(self) -> float: ...
    @property
    def jitter_p50_us(self) -> float: ...
    @property
    def jitter_p99_us(self) -> float: ...
    @property
    def jitter_max_us(self) -> float: ...
    @property
    def tick_mean_us(self) -> float: ...
    @property
    def tick_max_us(self) -> float: ...
    @property
    def tick_p50_us(self) -> float: ...
    @property
    def tick_p99_us(self) -> float: ...
    @property
    def realtime(self) -> bool: ...
    @property
    def running(self) -> bool: ...

class Snapshot:
    @property
    def tick(self) -> int: ...
    @property
    def runner_tick(self) -> int: ...
    @property
    def tool_position(self) -> Vec3: ...
    @property
    def tool_orientation(self) -> Quat: ...
    @property
    def buttons(self) -> int: ...
    @property
    def force_sent(self) -> Vec3: ...
    @property
    def report(self) -> Report: ...
    @property
    def positions(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def spring_alive(self) -> Optional[npt.NDArray[np.uint8]]: ...
    @property
    def checksum(self) -> int: ...

class Runner:
    """Drives a World and a Device on a real-time servo thread; a context manager that starts/stops it."""

    def __init__(
        self,
        world: World,
        device: Device,
        *,
        period: float = 0.0,
        realtime_priority: int = 80,
        force_scale: float = 1.0,
        start_device: bool = True,
    ) -> None: ...
    def start(self) -> None: ...
    def stop(self) -> None: ...
    def close(self) -> None: ...
    @property
    def running(self) -> bool: ...
    @property
    def world(self) -> World: ...
    @property
    def device(self) -> Device: ...
    @property
    def stats(self) -> RunnerStats: ...
    @property
    def last_error(self) -> str: ...
    def snapshot(self, arrays: bool = True) -> Snapshot: ...
    def __enter__(self) -> "Runner": ...
    def __exit__(self, *args: Any) -> None: ...

class Recording:
    """An HDF5 recording being written; a context manager that closes it (and writes <path>.xmf)."""

    def __init__(
        self,
        path: PathLike,
        world: World,
        *,
        rate: float = 100.0,
        compression: int = 4,
        flush_every: int = 10,
        xdmf: bool = True,
    ) -> None: ...
    def add_frame(self, force: bool = False) -> bool:
        """Append the world's state if the rate asks for a frame (force: always); True if added."""
    def set_text(self, name: str, text: str) -> None:
        """Store a text as /metadata/<name>, once per name."""
    def flush(self) -> None: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def path(self) -> str: ...
    @property
    def world(self) -> World: ...
    @property
    def closed(self) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> "Recording": ...
    def __exit__(self, *args: Any) -> None: ...

class RecordingReader:
    """A recording read back: info, mesh(), frames by index (negative from the end) or by iterating."""

    def __init__(self, path: PathLike) -> None: ...
    @property
    def info(self) -> Dict[str, Any]:
        """node_count, spring_count, tet_count, frame_count, rate, time_step, library_version, format_version,
        frames_in_file."""
    @property
    def frame_count(self) -> int: ...
    @property
    def note(self) -> str:
        """Where and why the frames stop short of those the file declares ('' if they do not)."""
    def mesh(self) -> Dict[str, npt.NDArray[Any]]:
        """rest_positions (n, 3), springs (s, 2), tets (t, 4), surface_flags (n,)."""
    def frame(self, index: int, *, positions: bool = True, spring_alive: bool = True) -> Dict[str, Any]:
        """index, time, tick, positions, spring_alive, tool_position, tool_orientation, force, force_filtered."""
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Dict[str, Any]: ...
    def __iter__(self) -> Iterator[Dict[str, Any]]: ...
    @property
    def path(self) -> str: ...
    @property
    def closed(self) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> "RecordingReader": ...
    def __exit__(self, *args: Any) -> None: ...

class Camera:
    """Where a Renderer looks from: eye and target (m), up, fov_y (degrees)."""

    def __init__(
        self,
        *,
        eye: Optional[Sequence[float]] = None,
        target: Optional[Sequence[float]] = None,
        up: Optional[Sequence[float]] = None,
        fov_y: Optional[float] = None,
    ) -> None: ...
    @property
    def eye(self) -> Vec3: ...
    @property
    def target(self) -> Vec3: ...
    @property
    def up(self) -> Vec3: ...
    @property
    def fov_y(self) -> float: ...
    def as_dict(self) -> Dict[str, Any]: ...

class Renderer:
    """An off-screen renderer (OSMesa), like mujoco.Renderer: render(world) -> (h, w, 3) uint8."""

    def __init__(
        self,
        width: int = 640,
        height: int = 480,
        *,
        camera: Optional[Camera] = None,
        object_color: Optional[Sequence[float]] = None,
        fracture_color: Optional[Sequence[float]] = None,
        tool_color: Optional[Sequence[float]] = None,
        ground_color: Optional[Sequence[float]] = None,
        background: Optional[Sequence[float]] = None,
        draw_tool: bool = True,
        draw_ground: bool = True,
    ) -> None: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def camera(self) -> Camera: ...
    @camera.setter
    def camera(self, camera: Camera) -> None: ...
    def render(self, world: World, tool: Optional[Tool] = ..., *, alpha: bool = False) -> npt.NDArray[np.uint8]:
        """The picture of `world`: (height, width, 3) RGB, or (height, width, 4) RGBA with alpha=True."""
    def write_png(self, path: PathLike) -> None:
        """Write the last picture drawn as a PNG."""
    @property
    def closed(self) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> "Renderer": ...
    def __exit__(self, *args: Any) -> None: ...
