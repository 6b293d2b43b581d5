"""libtofu: real-time destruction of a soft, brittle object by a rigid stick.

A thin Python face of the libtofu C library (every call goes through its C
ABI; no physics is done here)::

    import libtofu
    mesh = libtofu.Mesh.box(size=(0.03, 0.03, 0.03), spacing=0.0034)
    world = libtofu.World(mesh, model="paper")
    world.tool = libtofu.Tool.round_stick()
    world.set_tool_pose((0.0, 0.031, 0.0))
    world.step(10)
    print(world.report.tool_force_filtered, world.positions.shape)

Arrays (``world.positions``, ``mesh.springs``, ...) are read-only numpy views
on the library's memory. Errors are :class:`TofuError` subclasses carrying
the library's sentence. See docs/python.md.
"""

from ._errors import (
    Cancelled,
    DeviceError,
    FrozenError,
    InternalError,
    InvalidArgument,
    OutOfRange,
    OutOfMemory,
    ParseError,
    PluginError,
    StateError,
    TofuError,
    TofuIOError,
    Unstable,
    Unsupported,
)

# The device plugins shipped in this package (libtofu/tofu/plugins) are found
# by libtofu itself, beside its own libtofu.so: the process's environment is
# left as it is.

from . import _core, _signatures  # noqa: E402

# A call whose arguments match no signature (an unknown keyword, a missing
# argument) raises InvalidArgument with one sentence, not pybind11's list of
# signatures; every argument's type and range are checked by the extension.
_signatures.install(_core)

from ._core import (  # noqa: E402
    VERSION,
    Camera,
    Device,
    DeviceInfo,
    DevicePlugin,
    DeviceState,
    DeviceStats,
    Feature,
    Integrator,
    Material,
    Mesh,
    MeshInfo,
    Model,
    Recording,
    RecordingReader,
    Renderer,
    Report,
    Runner,
    RunnerStats,
    Scene,
    Snapshot,
    Tool,
    ToolShape,
    World,
    __version__,
    has_part,
    status_string,
    version,
    write_png,
)

__all__ = [
    "__version__",
    "VERSION",
    "version",
    "status_string",
    "has_part",
    "write_png",
    "Feature",
    "Integrator",
    "ToolShape",
    "Model",
    "Mesh",
    "MeshInfo",
    "Material",
    "Tool",
    "World",
    "Report",
    "Device",
    "DeviceState",
    "DeviceInfo",
    "DeviceStats",
    "DevicePlugin",
    "Runner",
    "RunnerStats",
    "Scene",
    "Snapshot",
    "Recording",
    "RecordingReader",
    "Renderer",
    "Camera",
    "TofuError",
    "InvalidArgument",
    "OutOfMemory",
    "TofuIOError",
    "ParseError",
    "Unsupported",
    "Unstable",
    "DeviceError",
    "PluginError",
    "StateError",
    "InternalError",
    "Cancelled",
    "FrozenError",
    "OutOfRange",
]


def __getattr__(name):
    # `libtofu.sweep` without importing it first (it needs pandas; import on use).
    if name == "sweep":
        import importlib

        return importlib.import_module(".sweep", __name__)
    raise AttributeError(f"module 'libtofu' has no attribute {name!r}")
