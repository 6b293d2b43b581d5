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
        libtofu.World(mesh, material=libtofu.Material(spring_k=-1.0))
    with pytest.raises(libtofu.InvalidArgument, match="time_step"):
        libtofu.World(mesh, time_step=0.0)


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
    world = libtofu.World(libtofu.Mesh.from_springs([[0, 0, 0], [0.01, 0, 0]], [[0, 1]]))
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
        -7: libtofu.DeviceError, -8: libtofu.PluginError, -9: libtofu.StateError,
    }
    for status, cls in classes.items():
        assert cls.status == status
        assert cls.status_name == libtofu.status_string(status)
        assert issubclass(cls, libtofu.TofuError)
