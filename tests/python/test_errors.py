"""Every tofu_status error is a TofuError subclass carrying the library's sentence."""

import numpy as np
import pytest

import libtofu


def test_invalid_argument_from_the_library():
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.box(spacing=-1.0)
    e = info.value
    assert "spacing" in e.message and "-1" in e.message
    assert str(e) == e.message
    assert e.status == -1 and e.status_name == "TOFU_E_INVALID_ARGUMENT"
    assert isinstance(e, ValueError) and isinstance(e, libtofu.TofuError)
    assert libtofu.status_string(e.status) == e.status_name


def test_bad_material_names_the_field():
    mesh = libtofu.Mesh.from_springs([[0, 0, 0], [0.01, 0, 0]], [[0, 1]])
    with pytest.raises(libtofu.InvalidArgument, match="spring_k"):
        libtofu.World(mesh, material=libtofu.Material.paper(spring_k=-1.0))
    with pytest.raises(libtofu.InvalidArgument, match="time_step"):
        libtofu.World(mesh, model="paper", time_step=0.0)


def test_missing_file_is_an_io_error(tmp_path):
    missing = tmp_path / "nope.obj"
    with pytest.raises(libtofu.TofuIOError) as info:
        libtofu.Mesh.from_file(missing)
    assert "nope.obj" in info.value.message
    assert isinstance(info.value, OSError)
    assert info.value.status == -3


def test_malformed_file_is_a_parse_error(data_dir):
    with pytest.raises(libtofu.ParseError, match="'one' is not a vertex reference"):
        libtofu.Mesh.from_file(data_dir / "malformed.obj")


def test_bad_tets():
    nodes = [[0, 0, 0], [1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]]
    with pytest.raises(libtofu.InvalidArgument):
        libtofu.Mesh.from_tets(nodes, [[0, 2, 1, 3]])  # inverted: refused, not flipped
    with pytest.raises(libtofu.InvalidArgument):
        libtofu.Mesh.from_tets(nodes, [[0, 1, 2, 9]])  # no node 9
    with pytest.raises(libtofu.InvalidArgument, match="tets must be integers"):
        libtofu.Mesh.from_tets(nodes, [[0.0, 1.5, 2.0, 3.0]])
    with pytest.raises(libtofu.InvalidArgument, match="out of range"):
        libtofu.Mesh.from_tets(nodes, [[0, 1, 2, -3]])
    with pytest.raises(libtofu.InvalidArgument, match=r"nodes must have shape \(n, 3\)"):
        libtofu.Mesh.from_tets(np.zeros((4, 2)), [[0, 1, 2, 3]])


def test_bad_tool_pose():
    world = libtofu.World(libtofu.Mesh.from_springs([[0, 0, 0], [0.01, 0, 0]], [[0, 1]]), model="paper")
    world.tool = libtofu.Tool.round_stick()
    with pytest.raises(libtofu.InvalidArgument):
        world.set_tool_pose((0.0, float("nan"), 0.0))
    with pytest.raises(libtofu.InvalidArgument, match="position must have shape"):
        world.set_tool_pose((0.0, 1.0))
    # A Tool is only data; the library checks it when it is set.
    with pytest.raises(libtofu.InvalidArgument):
        world.tool = libtofu.Tool.cylinder(radius=-1.0, length=0.05)
    assert world.tool.radius == pytest.approx(0.004)  # the failed set changed nothing


def test_plugin_and_parse_errors_of_devices():
    with pytest.raises(libtofu.PluginError, match="no_such_device"):
        libtofu.Device.open("no_such_device")
    with pytest.raises(libtofu.ParseError, match="bogus"):
        libtofu.Device.open("simulated", config={"bogus": 1})
    with pytest.raises(libtofu.ParseError):
        libtofu.Device.open("simulated", config="{not json")


def test_state_error_before_start():
    press = {"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.001, "depth": 0.031}}
    with libtofu.Device.open("simulated", config=press) as dev:
        with pytest.raises(libtofu.StateError):
            dev.read_state()
    assert dev.closed
    with pytest.raises(libtofu.StateError, match="closed"):
        dev.start()


def test_every_status_has_a_class():
    classes = {
        -1: libtofu.InvalidArgument, -2: libtofu.OutOfMemory, -3: libtofu.TofuIOError,
        -4: libtofu.ParseError, -5: libtofu.Unsupported, -6: libtofu.Unstable,
        -7: libtofu.DeviceError, -8: libtofu.PluginError, -9: libtofu.StateError, -10: libtofu.InternalError,
        -11: libtofu.Cancelled,
    }
    from libtofu._errors import _error_class

    assert _error_class(-99) is libtofu.TofuError  # a status this version does not know
    for status, cls in classes.items():
        assert _error_class(status) is cls
        assert cls.status == status
        assert cls.status_name == libtofu.status_string(status)
        assert issubclass(cls, libtofu.TofuError)


# ---------------------------------------------------------------- wrong arguments are InvalidArgument too


@pytest.fixture
def small_world():
    return libtofu.World(libtofu.Mesh.box(size=(0.01, 0.01, 0.01), spacing=0.0034), model="paper")


def assert_sentence(info, *words):
    """One sentence naming the argument: no pybind11 signature dump, no C names."""
    e = info.value
    assert isinstance(e, libtofu.InvalidArgument), type(e)
    for w in words:
        assert w in e.message, (w, e.message)
    for leak in ("incompatible", "Invoked with", "def->", "TOFU_", "libtofu._core", "PYBIND11"):
        assert leak not in e.message, (leak, e.message)


def test_wrong_shapes_and_types_name_the_argument(small_world):
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.box(size=(0.03, 0.03))
    assert_sentence(info, "size must have shape (3,), got (2,)")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World(small_world.mesh, gravity=(0.0, -9.81))
    assert_sentence(info, "gravity must have shape (3,)")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.box(spacing="fine")
    assert_sentence(info, "spacing must be a real number", "'fine' (str)")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.box(relax_iterations=-2)
    assert_sentence(info, "relax_iterations must be an integer in [0, 4294967295], got -2")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.from_tets([[0, 0], [1]], [[0, 1, 2, 3]])
    assert_sentence(info, "nodes must be an array-like of numbers")


def test_step_takes_a_count_of_ticks(small_world):
    for bad, shown in ((-1, "got -1"), (1.5, "1.5 (float)"), ("3", "'3' (str)"), (2**64, "got 18446744073709551616"),
                       (None, "None")):
        with pytest.raises(libtofu.InvalidArgument) as info:
            small_world.step(bad)
        assert_sentence(info, "ticks must be an integer >= 0", shown)
    small_world.step(np.uint8(2))  # any integer type
    assert small_world.report.tick == 2


def test_tool_must_be_a_tool(small_world):
    with pytest.raises(libtofu.InvalidArgument) as info:
        small_world.tool = "round"
    assert_sentence(info, "world.tool must be a Tool", "Tool.round_stick()", "'round' (str)")
    assert small_world.tool is None
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Tool.cylinder(radius=None, length=0.05)
    assert_sentence(info, "radius must be a real number")


def test_enums_by_member_value_or_name(small_world):
    mesh = small_world.mesh
    assert libtofu.World(mesh, model="paper", integrator="xpbd").integrator == libtofu.Integrator.XPBD
    assert libtofu.World(mesh, model="paper", integrator=2).integrator == libtofu.Integrator.IMPLICIT_EULER
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World(mesh, integrator=7)
    assert_sentence(info, "integrator must be an Integrator", "Integrator.EXPONENTIAL", "Integrator.XPBD", "got 7")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World(mesh, features=64)
    assert_sentence(info, "features must be a set of Feature flags")


def test_library_sentences_use_python_names(small_world):
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Mesh.box(min_tet_quality=2.0)
    assert_sentence(info, "min_tet_quality must be in [0, 1)")
    # Symplectic Euler past its stable step: the advice names the Python enum.
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World(small_world.mesh, model="paper", integrator=libtofu.Integrator.SYMPLECTIC_EULER,
                      material=libtofu.Material.paper(spring_k=1e5), time_step=1e-2)
    assert_sentence(info, "Integrator.EXPONENTIAL", "substeps")
    with pytest.raises(libtofu.StateError, match="set world.tool first"):
        small_world.set_tool_pose((0, 0.02, 0))


def test_calls_that_match_no_signature(small_world):
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World(small_world.mesh, spacing=0.003)
    assert_sentence(info, "World() got an unexpected keyword argument 'spacing'", "time_step")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World()
    assert_sentence(info, "World() is missing the argument 'mesh'")
    with pytest.raises(libtofu.InvalidArgument) as info:
        small_world.step(1, 2)
    assert_sentence(info, "World.step() takes 1 positional argument(s) but 2 were given")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Tool.cylinder(0.004)
    assert_sentence(info, "Tool.cylinder() is missing the argument 'length'")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.World("mesh.obj")
    assert_sentence(info, "mesh must be a Mesh", "'mesh.obj' (str)")
    with pytest.raises(libtofu.InvalidArgument) as info:
        libtofu.Device.open(3)
    assert_sentence(info, "name must be a plugin name")
