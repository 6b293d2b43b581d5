"""Checkpoints (World.save / load), recordings (Recording, RecordingReader) and the
off-screen renderer (Renderer) from Python; each part raises Unsupported with the
library's sentence when libtofu was built without it."""

import numpy as np
import pytest

import libtofu

IO = libtofu.has_part("io")
RENDER = libtofu.has_part("render")
needs_io = pytest.mark.skipif(not IO, reason="libtofu built without HDF5")
needs_render = pytest.mark.skipif(not RENDER, reason="libtofu built without OSMesa")


@pytest.fixture(scope="module")
def mesh():
    return libtofu.Mesh.box(size=(0.01, 0.01, 0.01), spacing=0.0034)


def pressed_world(mesh, ticks=0):
    world = libtofu.World(mesh, model="paper")
    world.tool = libtofu.Tool.round_stick()
    for k in range(ticks):
        world.set_tool_pose((0.0, 0.0105 - 2e-5 * k, 0.0))
        world.step()
    return world


def press(world, first, ticks):
    for k in range(first, first + ticks):
        world.set_tool_pose((0.0, 0.0105 - 2e-5 * k, 0.0))
        world.step()


def test_has_part_names_the_parts():
    assert all(isinstance(libtofu.has_part(p), bool) for p in ("io", "render", "scene"))
    with pytest.raises(libtofu.InvalidArgument, match="'io'.*'render'"):
        libtofu.has_part("hdf5")


@pytest.mark.skipif(IO, reason="libtofu has HDF5")
def test_without_hdf5_the_io_calls_say_so(mesh, tmp_path):
    world = pressed_world(mesh)
    for call in (lambda: world.save(tmp_path / "c.h5"), lambda: libtofu.Recording(tmp_path / "r.h5", world),
                 lambda: libtofu.RecordingReader(tmp_path / "r.h5")):
        with pytest.raises(libtofu.Unsupported, match="TOFU_WITH_HDF5"):
            call()


@pytest.mark.skipif(RENDER, reason="libtofu has OSMesa")
def test_without_osmesa_the_renderer_says_so():
    with pytest.raises(libtofu.Unsupported, match="TOFU_WITH_OSMESA"):
        libtofu.Renderer(64, 48)


# ------------------------------------------------------------ checkpoints


@needs_io
def test_checkpoint_resumes_bit_for_bit(mesh, tmp_path):
    straight = pressed_world(mesh, 200)
    straight.save(tmp_path / "c.h5")
    press(straight, 200, 150)
    resumed = pressed_world(mesh)  # same mesh, parameters and tool
    resumed.load(tmp_path / "c.h5")
    assert resumed.report.tick == 200
    press(resumed, 200, 150)
    assert resumed.report.tick == straight.report.tick == 350
    assert np.array_equal(resumed.positions, straight.positions)
    assert np.array_equal(resumed.velocities, straight.velocities)
    assert np.array_equal(resumed.spring_alive, straight.spring_alive)
    assert resumed.report.tool_force_filtered == straight.report.tool_force_filtered


@needs_io
def test_checkpoint_errors(mesh, tmp_path):
    world = pressed_world(mesh, 10)
    with pytest.raises(libtofu.TofuIOError, match="nope.h5"):
        world.load(tmp_path / "nope.h5")
    world.save(tmp_path / "c.h5")
    other = libtofu.World(libtofu.Mesh.box(size=(0.02, 0.01, 0.01), spacing=0.0034), model="paper")
    other.tool = libtofu.Tool.round_stick()
    before = other.positions.copy()
    with pytest.raises(libtofu.TofuError):
        other.load(tmp_path / "c.h5")  # another mesh: refused, the world unchanged
    assert np.array_equal(other.positions, before)
    with pytest.raises(libtofu.InvalidArgument, match="path must be a str"):
        world.save(3)


# ------------------------------------------------------------- recordings


@needs_io
def test_recording_written_and_read_back(mesh, tmp_path):
    world = pressed_world(mesh)
    path = tmp_path / "press.h5"
    states = []
    with libtofu.Recording(path, world, rate=0) as rec:  # rate 0: a frame every call
        assert rec.world is world and not rec.closed
        for i in range(4):
            press(world, 25 * i, 25)
            assert rec.add_frame()
            states.append((world.report.tick, world.positions.copy(), world.spring_alive.copy()))
        assert rec.frame_count == 4
        rec.set_text("note", "pressed from Python")
        with pytest.raises(libtofu.StateError):
            rec.set_text("note", "twice")  # once per name
    assert rec.closed and (tmp_path / "press.h5.xmf").exists()
    with pytest.raises(libtofu.StateError, match="closed"):
        rec.add_frame()

    h5py = pytest.importorskip("h5py")  # the [io] extra reads the same file
    with h5py.File(path, "r") as f:
        assert f["metadata/note"][()].decode() == "pressed from Python"
        assert f["frames/positions"].shape[0] == 4
    with libtofu.RecordingReader(path) as reader:
        info = reader.info
        assert len(reader) == info["frame_count"] == 4
        assert info["frames_in_file"] == 4 and reader.note == ""  # an intact file: every frame, no note
        assert (info["node_count"], info["spring_count"]) == (mesh.node_count, mesh.spring_count)
        assert info["time_step"] == world.time_step
        m = reader.mesh()
        assert np.array_equal(m["rest_positions"], mesh.rest_positions)
        assert np.array_equal(m["tets"], mesh.tets) and np.array_equal(m["springs"], mesh.springs)
        for frame, (tick, x, alive) in zip(reader, states):  # iterating gives every frame
            assert frame["tick"] == tick
            assert np.array_equal(frame["positions"], x) and np.array_equal(frame["spring_alive"], alive)
        last = reader[-1]
        assert last["tick"] == 100 and last["time"] == pytest.approx(0.1)
        assert len(last["tool_position"]) == 3 and len(last["force_filtered"]) == 3
        assert reader.frame(0, positions=False)["positions"] is None
        with pytest.raises(libtofu.OutOfRange) as e:
            reader[4]
        assert isinstance(e.value, IndexError) and "4 frames" in e.value.message
        with pytest.raises(libtofu.InvalidArgument, match="index must be an integer in"):
            reader.frame(-5)


@needs_io
def test_recording_rate_and_bad_arguments(mesh, tmp_path):
    world = pressed_world(mesh)
    with libtofu.Recording(tmp_path / "r.h5", world, rate=100.0) as rec:  # a frame per 10 ms at most
        written = []
        for _ in range(30):
            world.step()
            written.append(rec.add_frame())
        assert rec.add_frame(force=True)
    assert written.count(True) in (3, 4) and written[0]
    with pytest.raises(libtofu.InvalidArgument, match="compression must be an integer in \\[0, 9\\]"):
        libtofu.Recording(tmp_path / "x.h5", world, compression=12)
    with pytest.raises(libtofu.InvalidArgument, match="world must be a World"):
        libtofu.Recording(tmp_path / "x.h5", mesh)
    (tmp_path / "text.h5").write_text("not an HDF5 file")
    with pytest.raises(libtofu.TofuError):
        libtofu.RecordingReader(tmp_path / "text.h5")


# --------------------------------------------------------------- renderer


@needs_render
def test_renderer_returns_the_picture_as_an_array(mesh, tmp_path):
    world = pressed_world(mesh, 100)
    with libtofu.Renderer(96, 64) as renderer:
        assert (renderer.width, renderer.height) == (96, 64)
        img = renderer.render(world)
        assert img.shape == (64, 96, 3) and img.dtype == np.uint8 and img.flags.writeable
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 10  # a picture, not a blank
        rgba = renderer.render(world, alpha=True)
        assert rgba.shape == (64, 96, 4) and np.array_equal(rgba[..., :3], img)
        no_tool = renderer.render(world, None)
        assert not np.array_equal(no_tool, img)  # the stick is drawn by default
        renderer.write_png(tmp_path / "a.png")
        assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        default = renderer.camera
        renderer.camera = libtofu.Camera(eye=(0.0, 0.08, 0.0001), target=(0, 0, 0))
        assert renderer.camera.eye == (0.0, 0.08, 0.0001) and renderer.camera.fov_y == default.fov_y
        assert not np.array_equal(renderer.render(world), img)
    assert renderer.closed
    with pytest.raises(libtofu.StateError, match="closed"):
        renderer.render(world)
    libtofu.write_png(tmp_path / "b.png", img)
    assert (tmp_path / "b.png").stat().st_size > 100


@needs_render
def test_renderer_bad_arguments(mesh):
    with pytest.raises(libtofu.InvalidArgument, match="width must be an integer in \\[1, 8192\\]"):
        libtofu.Renderer(0, 10)
    with pytest.raises(libtofu.InvalidArgument, match="object_color must be linear RGB"):
        libtofu.Renderer(8, 8, object_color=(2.0, 0, 0))
    plain = libtofu.World(mesh, model="paper", features=libtofu.Feature.ALL & ~libtofu.Feature.RENDER_GEOMETRY)
    with libtofu.Renderer(8, 8) as renderer:
        with pytest.raises(libtofu.StateError, match="RENDER_GEOMETRY"):
            renderer.render(plain)
        with pytest.raises(libtofu.InvalidArgument, match="tool must be a Tool"):
            renderer.render(plain, "stick")
    with pytest.raises(libtofu.InvalidArgument, match="image must have shape"):
        libtofu.write_png("x.png", np.zeros((4, 4), np.uint8))
