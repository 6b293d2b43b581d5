"""bench/report.py's new sections from made-up runs: the tick against its
floor, the servo loop against the hot loop, and the capacity at one and two
threads, each with its target (never a measured duration)."""

import sys

import pytest

from conftest import REPO

pytest.importorskip("matplotlib")
sys.path.insert(0, str(REPO / "bench"))
import report  # noqa: E402  bench/report.py


def run(cpu_ns, **counters):
    return {"cpu_ns": cpu_ns, "real_ns": cpu_ns, **counters}


BENCH = {
    "press/cube/all": run(36_000.0, springs=8000, **{"ticks/s": 27_777.0, "x floor": 4.5, "floor_us": 8.0}),
    "free/box1M/all": run(9e7, springs=1_000_000, **{"ns/spring": 90.0, "x floor": 1.5, "floor_us": 6e4}),
}
RUNNER = {
    "runner/cube_press/2000/real_time": {"tick_mean_us": 200.0, "hot_tick_mean_us": 100.0, "tick x hot": 2.0},
    "servo/cube_press/2000/real_time": {"tick_mean_us": 120.0, "tick_p99_us": 140.0, "hot_tick_mean_us": 100.0,
                                        "mean x hot": 1.2, "p99 x hot": 1.4},
}


def test_floor_section_lists_each_run_with_its_ratio():
    text = "\n".join(report.floor_section(BENCH.get))
    assert "| `press/cube/all` | 8,000 | 36 us | 8 us | 4.50x |" in text
    assert "| `free/box1M/all` | 1,000,000 | 90 ms | 60 ms | 1.50x |" in text


def test_floor_section_is_empty_without_the_counter():
    assert report.floor_section({"press/cube/all": run(1.0)}.get) == []


def test_servo_section_puts_the_servo_loop_beside_the_hot_loop():
    text = "\n".join(report.servo_section(RUNNER))
    assert "| runner (tofu_runner, device + snapshot) | 200 us |  | 100 us | 2.00x |  |" in text
    assert "| plain servo loop (sleep to 1 ms, pose, step) | 120 us | 140 us | 100 us | 1.20x | 1.40x |" in text


def test_targets_name_the_floor_and_servo_goals():
    text = report.build_report(BENCH, {}, [], None, {}, runner=RUNNER)
    assert "| cube press within 3.00x of its floor | 4.50x (`press/cube/all`) | not met |" in text
    assert "| 1M box within 2.00x of its floor | 1.50x (`free/box1M/all`) | met |" in text
    assert "| servo-loop p99 tick within 1.50x of the hot-loop mean | 1.40x (140 us against 100 us) | met |" in text


def test_capacity_table_gives_one_and_two_threads_and_the_solid_model():
    one = [{"edge": 0.03, "nodes": 1, "springs": 10, "ticks_per_s": 900.0, "ns_per_spring": 1.0},
           {"largest_springs": 0, "largest_ticks_per_s": 0, "boxes_below": 3}]
    two = [{"largest_springs": 500_000, "largest_ticks_per_s": 1100.0, "boxes_below": 3}]
    solid = [{"largest_springs": 8000, "largest_ticks_per_s": 2000.0, "boxes_below": 1}]
    text = report.build_report({}, {}, one, None, {}, two, None, solid)
    assert "| paper model, 1 thread | 0 | 0 | 3 |" in text
    assert "| paper model, 2 threads (wall clock) | 500,000 | 1,100 | 3 |" in text
    assert "| solid model, 1 thread | 8,000 | 2,000 | 1 |" in text


RUNNER_PREFETCH = {
    "runner/cube_press/2000/prefetch:0/iterations:3/real_time": {
        "tick_mean_us": 60.0, "tick_p99_us": 90.0, "hot_tick_mean_us": 40.0, "tick x hot": 1.5, "p99 x hot": 2.25},
    "runner/cube_press/2000/prefetch:1/iterations:3/real_time": {
        "tick_mean_us": 50.0, "tick_p99_us": 70.0, "hot_tick_mean_us": 40.0, "tick x hot": 1.25, "p99 x hot": 1.75},
    "servo/cube_press/2000/prefetch:0/iterations:3/real_time": {
        "tick_mean_us": 60.0, "tick_p99_us": 100.0, "hot_tick_mean_us": 40.0, "mean x hot": 1.5, "p99 x hot": 2.5},
    "servo/cube_press/2000/prefetch:1/iterations:3/real_time": {
        "tick_mean_us": 44.0, "tick_p99_us": 56.0, "hot_tick_mean_us": 40.0, "mean x hot": 1.1, "p99 x hot": 1.4},
    "servo/busy_loop/2000/iterations:3/real_time": {
        "tick_mean_us": 40.0, "tick_p99_us": 48.0, "hot_tick_mean_us": 40.0, "mean x hot": 1.0, "p99 x hot": 1.2},
}


def test_servo_section_gives_each_loop_with_and_without_the_prefetch_and_the_machine():
    text = "\n".join(report.servo_section(RUNNER_PREFETCH))
    assert "| runner (tofu_runner, device + snapshot) | 50.0 us | 70.0 us | 40.0 us | 1.25x | 1.75x |" in text
    assert "| runner without the prefetch | 60.0 us | 90.0 us | 40.0 us | 1.50x | 2.25x |" in text
    assert "| plain servo loop (sleep to 1 ms, pose, step) | 60.0 us | 100 us | 40.0 us | 1.50x | 2.50x |" in text
    assert "| servo loop with tofu_world_prefetch 100 us ahead | 44.0 us | 56.0 us | 40.0 us | 1.10x | 1.40x |" in text
    assert "| the machine: a busy loop of the hot tick's length | 40.0 us | 48.0 us | 40.0 us | 1.00x | 1.20x |" in text


def test_the_servo_target_is_judged_on_the_loop_with_the_prefetch():
    text = report.build_report(BENCH, {}, [], None, {}, runner=RUNNER_PREFETCH)
    assert "| servo-loop p99 tick within 1.50x of the hot-loop mean | 1.40x (56.0 us against 40.0 us) | met |" in text
