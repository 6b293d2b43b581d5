"""The same physics checks as the C tests, at a smaller size, through Python."""

import math

import numpy as np
import pytest

import libtofu
from conftest import bare_world

S = 0.0034
GRAVITY = (0.3, -9.81, 1.7)  # a constant force with a component on every axis


def closed_form(x0, v0, accel, a, t):
    """m dv/dt + c v = m g with a = c/m: exact x(t), v(t)."""
    y = a * t
    phi = -math.expm1(-y) / a if y > 0 else t
    if y < 0.1:  # g(y) = (y - 1 + e^-y) / y^2 by its series
        term = total = 0.5
        for k in range(1, 15):
            term *= -y / (k + 2)
            total += term
        g = total
    else:
        g = (y + math.expm1(-y)) / (y * y)
    return x0 + v0 * phi + accel * t * t * g, v0 * math.exp(-y) + accel * phi


@pytest.mark.parametrize("alpha", [0.0, 30.0])
def test_free_tet_falls_as_the_closed_form(alpha):
    # One tetrahedron, ground off: its springs stay at rest length, so every
    # node feels exactly m g and moves as m dv/dt + c v = m g.
    nodes = [[0, 0, 0], [S, 0, 0], [0, S, 0], [0, 0, S]]
    mesh = libtofu.Mesh.from_tets(nodes, [[0, 1, 2, 3]])
    world = libtofu.World(
        mesh,
        model="paper",
        time_step=1e-3,
        gravity=GRAVITY,
        material=libtofu.Material.paper(damping_alpha=alpha),
        features=libtofu.Feature.ALL & ~libtofu.Feature.GROUND,
    )
    x0 = world.positions.copy()
    v0 = np.tile([0.01, -0.01, -0.01], (4, 1))
    world.set_state(velocities=v0)
    ticks = 50
    world.step(ticks)
    t = ticks * 1e-3
    assert world.report.tick == ticks
    assert world.report.time == pytest.approx(t, rel=1e-12)
    k = world.material.spring_k
    for i in range(4):
        m, c = world.masses[i], world.damping[i]
        assert c == pytest.approx(2 * alpha * math.sqrt(k * m), abs=1e-15)
        for d in range(3):
            x, v = closed_form(x0[i, d], v0[i, d], GRAVITY[d], c / m, t)
            assert abs(world.positions[i, d] - x) <= 1e-12 * abs(x) + 1e-18, (i, d)
            assert abs(world.velocities[i, d] - v) <= 1e-12 * abs(v) + 1e-18, (i, d)


def test_spring_cuts_exactly_when_longer_than_the_limit():
    # Two nodes flying apart at 0.01 m/s each with a spring too weak to
    # matter: length 0.01 + 0.02 t, cut in the first tick that ends > 1.3 l0.
    mesh = libtofu.Mesh.from_springs([[0, 0, 0], [0.01, 0, 0]], [[0, 1]])
    world = bare_world(mesh, spring_k=1e-12, damping_alpha=0.0, stretch_limit=1.3)
    world.set_state(velocities=[[-0.01, 0, 0], [0.01, 0, 0]])
    l0 = mesh.rest_lengths[0]
    assert l0 == pytest.approx(0.01)
    alive = world.spring_alive  # a live view: read it after every tick
    for tick in range(1, 201):
        world.step(1)
        length = np.linalg.norm(world.positions[1] - world.positions[0])
        assert bool(alive[0]) == (length <= 1.3 * l0), (tick, length)
        if tick <= 149:
            assert alive[0] == 1, tick
        if tick >= 152:
            assert alive[0] == 0, tick
        assert world.report.springs_alive == int(alive[0])


def test_short_cube_press_cuts_springs():
    # The paper's cube and round stick, pressed down 15 mm at 10 mm/s.
    mesh = libtofu.Mesh.box(size=(0.03, 0.03, 0.03), spacing=0.0034)
    world = libtofu.World(mesh, model="paper", time_step=1e-3)
    world.tool = libtofu.Tool.round_stick()
    cut = 0
    forces = []
    for tick in range(1, 1501):
        world.set_tool_pose((0.0, 0.031 - 0.01 * 1e-3 * tick, 0.0))
        world.step()
        r = world.report
        cut += r.springs_cut_last_tick
        forces.append(r.tool_force_filtered)
    forces = np.array(forces)
    assert np.all(np.isfinite(forces))
    assert cut > 0
    assert world.report.springs_alive == mesh.spring_count - cut
    assert int(world.spring_alive.sum()) == world.report.springs_alive
    assert forces[-100:, 1].mean() > 0  # pressed down, the stick feels +Y
    assert np.all(np.isfinite(world.positions))


def test_the_guard_is_its_own_setting_not_the_energy_feature():
    # The network at three times its stable tau, kicked: it blows up. With the
    # energy feature off the guard (on by default) still refuses that tick
    # and rolls it back; with guard=False the same run goes through it.
    mesh = libtofu.Mesh.box(size=(0.012, 0.012, 0.012), spacing=0.004)
    quiet = libtofu.Feature.ALL & ~libtofu.Feature.GROUND & ~libtofu.Feature.ENERGY

    def world(**more):
        return libtofu.World(mesh, model="paper", gravity=(0.0, 0.0, 0.0), features=quiet,
                             material=libtofu.Material.paper(damping_alpha=0.05), **more)

    tau = 3 * world().stable_time_step()
    kick = 1e-4 * np.sin(1.7 * np.arange(3 * mesh.node_count)).reshape(-1, 3)
    guarded = world(time_step=tau)
    assert guarded.guard is True
    guarded.set_state(velocities=kick)
    with pytest.raises(libtofu.Unstable, match="energy grew"):
        for _ in range(2000):
            before = guarded.positions.copy()
            guarded.step()
    assert np.array_equal(guarded.positions, before)  # rolled back
    assert guarded.report.kinetic_energy == 0.0  # the report holds no energies
    refused = guarded.report.tick

    unguarded = world(time_step=tau, guard=False)
    assert unguarded.guard is False
    unguarded.set_state(velocities=kick)
    unguarded.step(refused)
    assert np.array_equal(unguarded.positions, guarded.positions)  # the same run up to there
    with np.errstate(all="ignore"):
        unguarded.step(2000 - refused)  # through the refused tick and on, never raising
    assert unguarded.report.tick == 2000


def test_prefetch_changes_nothing_and_refuses_no_time():
    # A servo loop warms the caches before its deadline: the next tick gives the
    # same bits as without it; a time limit that is not positive is refused.
    mesh = libtofu.Mesh.box(size=(0.012, 0.012, 0.012), spacing=0.004)
    plain, warmed = libtofu.World(mesh), libtofu.World(mesh)
    for _ in range(5):
        warmed.prefetch()
        warmed.prefetch(max_seconds=1e-4)
        plain.step()
        warmed.step()
    assert np.array_equal(plain.positions, warmed.positions)
    assert np.array_equal(plain.velocities, warmed.velocities)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(libtofu.InvalidArgument):
            warmed.prefetch(max_seconds=bad)
