"""step() releases the GIL while it runs and answers Ctrl-C between chunks of ticks
(no assertion on a duration: each test checks what happened, not how fast)."""

import os
import signal
import threading

import pytest

import libtofu


@pytest.fixture(scope="module")
def cube():
    return libtofu.Mesh.box(size=(0.02, 0.02, 0.02), spacing=0.0034)


def step_until(world, event, limit=2000):
    """Step in chunks until `event` is set by another thread (at most `limit` chunks)."""
    for _ in range(limit):
        try:
            world.step(500)
        except libtofu.StateError:  # the other thread got in first: both are refused in turn
            pass
        if event.is_set():
            return


def test_a_python_thread_runs_while_step_does(cube):
    # The other thread can only find the world busy while a step is under way
    # in the main thread: it runs Python code in the middle of a step, which it
    # cannot do if the step held the GIL.
    world = libtofu.World(cube, model="paper")
    seen, done = threading.Event(), threading.Event()
    errors = []

    def watch():
        while not (seen.is_set() or done.is_set()):
            try:
                world.report
            except libtofu.StateError as e:
                errors.append(e)
                seen.set()

    thread = threading.Thread(target=watch)
    thread.start()
    try:
        step_until(world, seen)
    finally:
        done.set()
        thread.join()
    assert seen.is_set(), "no other Python thread ran during a step"
    assert "another thread" in errors[0].message


def test_a_second_thread_cannot_step_the_same_world(cube):
    # Two threads step one world: whichever comes second while the other is in
    # a step is refused, and every tick that was not refused is done once.
    world = libtofu.World(cube, model="paper")
    refused, done = threading.Event(), threading.Event()
    errors, ok = [], {"main": 0, "other": 0}

    def other():
        while not (refused.is_set() or done.is_set()):
            try:
                world.step(1)
                ok["other"] += 1
            except libtofu.StateError as e:
                errors.append(e)
                refused.set()

    thread = threading.Thread(target=other)
    thread.start()
    try:
        for _ in range(2000):
            try:
                world.step(500)
                ok["main"] += 500
            except libtofu.StateError as e:
                errors.append(e)
                refused.set()
            if refused.is_set():
                break
    finally:
        done.set()
        thread.join()
    assert refused.is_set() and all("another thread" in e.message for e in errors)
    assert world.report.tick == ok["main"] + ok["other"]


def test_ctrl_c_interrupts_a_long_step(cube):
    world = libtofu.World(cube, model="paper")
    timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        world.step(10_000_000)
    timer.join()
    assert 0 < world.report.tick < 10_000_000  # stopped in the middle, the ticks done kept
    world.step(1)  # still usable


def test_cancel_from_another_thread_stops_a_long_step(cube):
    # World.cancel() (tofu_world_cancel) stops the step between two ticks,
    # whenever it comes: the ticks done are whole, the same bits as a world
    # stepped that many in one go.
    import numpy as np

    world = libtofu.World(cube, model="paper")
    timer = threading.Timer(0.2, world.cancel)
    timer.start()
    with pytest.raises(libtofu.Cancelled) as info:
        world.step(2**40)
    timer.join()
    done = world.report.tick
    assert done < 2**40
    assert f"cancelled after {done} of {2**40} ticks" in info.value.message
    straight = libtofu.World(cube, model="paper")
    straight.step(done)
    assert np.array_equal(world.positions, straight.positions)
    assert np.array_equal(world.velocities, straight.velocities)
    world.step(1)  # the request was taken: the world steps on
    assert world.report.tick == done + 1


def test_worker_threads_give_the_same_state():
    """World(threads=2) shares the tick with a worker thread: same bits as one."""
    import numpy as np

    big = libtofu.Mesh.box(size=(0.055, 0.055, 0.055), spacing=0.0034)  # > 2 x 16,384 springs
    stick = libtofu.Tool.round_stick()
    states = []
    for threads in (1, 2):
        world = libtofu.World(big, model="paper", threads=threads)
        world.tool = stick
        for t in range(100):
            world.set_tool_pose((0.0, 0.056 - 1e-5 * t, 0.0))
            world.step(1)
        states.append((world.positions.copy(), world.velocities.copy(), world.spring_alive.copy()))
    for a, b in zip(states[0], states[1]):
        assert np.array_equal(a, b)


def test_too_many_worker_threads_are_refused(cube):
    with pytest.raises(libtofu.InvalidArgument, match="threads"):
        libtofu.World(cube, threads=65)
