#!/usr/bin/env python3
"""The performance table of docs/performance.md from the three bench programs' output
(the figure through bench/plotting.py: matplotlib).

    report.py --bench bench.json --capacity capacity.jsonl --memory peak_memory.json
              [--meta meta.json] [--svg docs/figures/ns_per_spring.svg]
              [--doc docs/performance.md]

Prints the whole table (markdown) on stdout; with --svg draws ns per spring
against mesh size; with --doc replaces the part of the document between
<!-- BEGIN GENERATED --> and <!-- END GENERATED --> with the same table.
bench/run_all.sh runs the programs and then this.
"""
import argparse
import json
import math
import re
import sys

import plotting
from doc_section import replace_generated

PAPER_HZ = 350.0
MESHES = ["cube", "box10k", "box100k", "box1M"]
TARGETS = {
    "press_ticks_per_s": 100_000.0,
    "vs_reference": 3.0,
    "vs_bullet": 10.0,
    "flatness": 1.5,
    "capacity_springs": 500_000,
    "floor_box1M": 2.0,
    "floor_cube": 3.0,
    "servo_p99_x_hot": 1.5,
}
# The tick runs reported against their floor (bench/floor_kernel.h), in this order.
FLOOR_RUNS = [
    "press/cube/all", "press/cube/haptic", "press/cube/none", "press/cube/all/substeps:10",
    "press/cube/solid/all", "press/cube/solid/haptic",
] + [f"free/{m}/{f}" for m in MESHES for f in ("all", "none", "cutting")] + [
    "free/box100k/none/threads:2/real_time", "free/box1M/none/threads:2/real_time",
] + [f"reference/{m}" for m in MESHES]


# ----------------------------------------------------------------- input


def load_bench(path):
    """name -> {cpu_ns, real_ns, counters...}: the median when repeated, else the run."""
    with open(path) as f:
        data = json.load(f)
    unit = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    runs, medians = {}, {}
    for b in data.get("benchmarks", []):
        name = re.sub(r"/(min_time|repeats|iterations):[^/]+", "", b.get("run_name", b["name"]))
        if b.get("error_occurred"):
            continue
        row = dict(b)
        row["cpu_ns"] = b["cpu_time"] * unit[b.get("time_unit", "ns")]
        row["real_ns"] = b["real_time"] * unit[b.get("time_unit", "ns")]
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = row
        else:
            runs.setdefault(name, row)
    runs.update(medians)
    return runs, data.get("context", {})


def load_jsonl(path):
    rows = []
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line.startswith("{"):
                    rows.append(json.loads(line))
    except OSError:
        pass
    return rows


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


# ----------------------------------------------------------------- format


def fmt_int(n):
    return f"{int(round(n)):,}"


def fmt_num(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if mag >= digits:
        return fmt_int(x)
    return f"{x:.{max(0, digits - 1 - mag)}f}"


def fmt_time(ns):
    if ns is None:
        return "n/a"
    if ns >= 1e6:
        return f"{ns / 1e6:.3g} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.3g} us"
    return f"{ns:.3g} ns"


def fmt_ratio(x):
    return "n/a" if x is None else f"{x:.2f}x"


table = plotting.markdown_table


# ----------------------------------------------------------------- report


def run_order(name):
    """The order tofu_bench registers its runs in (the JSON may be interleaved)."""
    parts = name.split("/")
    kinds = ["press", "free", "reference", "bullet"]
    kind = kinds.index(parts[0]) if parts[0] in kinds else len(kinds)
    mesh = MESHES.index(parts[1]) if len(parts) > 1 and parts[1] in MESHES else len(MESHES)
    feats = ["all", "none", "cutting", "haptic"]
    feat = feats.index(parts[2]) if len(parts) > 2 and parts[2] in feats else len(feats)
    return (kind != 0, mesh, kind, feat, name)


def floor_section(get):
    """The tick against its floor: markdown lines, [] when no run has the counter."""
    rows = []
    for name in FLOOR_RUNS:
        b = get(name)
        if b and "x floor" in b:
            t = b["real_ns"] if name.endswith("/real_time") else b["cpu_ns"]
            rows.append([f"`{name}`", fmt_int(b.get("springs", 0)), fmt_time(t),
                         fmt_time(b["floor_us"] * 1e3), fmt_ratio(b["x floor"])])
    if not rows:
        return []
    return [
        "### The tick against its floor (same process, same mesh)",
        "",
        table(["run", "springs", "time per tick", "floor per tick", "x floor"], rows),
        "",
        "Floor: `bench/floor_kernel.cpp`, the least memory traffic of a substep as a plain streaming kernel "
        "over arrays of the mesh's sizes (the paper model: each spring's two end positions read through its "
        "indices; the solid model, `press/cube/solid/*`: each tet's four corners), then each node's position "
        "and velocity read and written once; times the tick's substeps. Measured right after each run, by the "
        "same clock (wall clock for the two-thread runs, the floor itself on one thread).",
        "",
    ]


def machine_name(m, context):
    """'2 vCPU KVM guest, Intel(R) Xeon(R) Processor model 167, AVX-512' from run_all.sh's meta."""
    cores = m.get("cores", context.get("num_cpus", "?"))
    where = f"{cores} vCPU {m['hypervisor']} guest" if m.get("hypervisor") else f"{cores} cores"
    cpu = m.get("cpu", "?") + (f" model {m['cpu_model']}" if m.get("cpu_model") else "")
    return ", ".join([where, cpu] + ([m["vector"]] if m.get("vector") else []))


def first_run(runs, prefix):
    """The first run whose name starts with prefix (names carry their arguments), or None."""
    for name in sorted(runs or {}):
        if name.startswith(prefix):
            return runs[name]
    return None


def run_with(runs, prefix, tag, untagged=False):
    """The first run whose name starts with prefix and holds tag (as "prefetch:1"); with
    untagged, else one whose name has no "prefetch:" at all (a bench from before it); or None."""
    for name in sorted(runs or {}):
        if name.startswith(prefix) and tag in name:
            return runs[name]
    if untagged:
        for name in sorted(runs or {}):
            if name.startswith(prefix) and "prefetch:" not in name:
                return runs[name]
    return None


def servo_run(runner):
    """The servo loop the goal is judged on: with the prefetch where the bench has it."""
    return run_with(runner, "servo/cube_press", "prefetch:1", untagged=True)


def servo_section(runner):
    """The servo loop's tick against the hot loop's (bench_runner.cpp): markdown lines."""
    rows = []
    for tag, what in (("prefetch:1", "runner (tofu_runner, device + snapshot)"),
                      ("prefetch:0", "runner without the prefetch")):
        r = run_with(runner, "runner/cube_press", tag, untagged=tag == "prefetch:1")
        if r and "hot_tick_mean_us" in r:
            rows.append([what, f"{fmt_num(r['tick_mean_us'])} us",
                         f"{fmt_num(r['tick_p99_us'])} us" if "tick_p99_us" in r else "",
                         f"{fmt_num(r['hot_tick_mean_us'])} us", fmt_ratio(r["tick x hot"]),
                         fmt_ratio(r["p99 x hot"]) if "p99 x hot" in r else ""])
    for prefix, tag, what in (("servo/cube_press", "prefetch:0", "plain servo loop (sleep to 1 ms, pose, step)"),
                              ("servo/cube_press", "prefetch:1", "servo loop with tofu_world_prefetch 100 us ahead"),
                              ("servo/busy_loop", "", "the machine: a busy loop of the hot tick's length")):
        s = run_with(runner, prefix, tag, untagged=tag == "prefetch:0")
        if s and "hot_tick_mean_us" in s:
            rows.append([what, f"{fmt_num(s['tick_mean_us'])} us",
                         f"{fmt_num(s['tick_p99_us'])} us", f"{fmt_num(s['hot_tick_mean_us'])} us",
                         fmt_ratio(s["mean x hot"]), fmt_ratio(s["p99 x hot"])])
    if not rows:
        return []
    return [
        "### Latency in the servo loop (cube press, 1 ms period)",
        "",
        table(["loop", "mean tick", "p99 tick", "hot-loop mean", "mean x hot", "p99 x hot"], rows),
        "",
        "Hot loop: the same world ticked back to back right after (caches warm). The servo loop sleeps "
        "between ticks, so each tick starts with cold caches on a core that may have been idle; the "
        "prefetch reads the world back into them before the deadline. The busy loop is the same sleep "
        "and a tick's length of arithmetic: the tail the machine makes by itself. The servo loops run "
        "under SCHED_FIFO where permitted, as the runner does.",
        "",
    ]


def build_report(bench, context, capacity, memory, meta, capacity2=(), runner=None, capacity_solid=()):
    def get(name):
        return bench.get(name)

    def cpu(name):
        b = get(name)
        return b["cpu_ns"] if b else None

    def ratio(slow, fast):
        s, f = cpu(slow), cpu(fast)
        return s / f if s and f else None

    lines = []
    m = meta or {}
    lines.append(
        f"Measured {m.get('date', context.get('date', '?'))} on {machine_name(m, context)}, libtofu at `{m.get('git', '?')}`, "
        f"load average {m.get('load', '?')} at the start (the machine was shared). Times are CPU "
        f"time of the benchmark thread (one core); the ratios compare runs of the same process "
        f"on the same mesh, their repetitions interleaved, which is what to trust when the machine is busy."
    )
    if m.get("command"):
        lines.append(f"Regenerate with `{m['command']}`.")
    lines.append("")

    # --- ratios first
    lines.append("### Ratios (same process, same mesh)")
    lines.append("")
    rows = []
    for mesh in MESHES:
        ref = ratio(f"reference/{mesh}", f"free/{mesh}/cutting")
        bul = ratio(f"bullet/{mesh}", f"free/{mesh}/none")
        springs = get(f"free/{mesh}/none") or get(f"free/{mesh}/cutting")
        if not springs:
            continue
        tb = (1 / bul) if bul else None
        rows.append(
            [
                mesh,
                fmt_int(springs["springs"]),
                fmt_ratio(ref),
                fmt_ratio(bul),
                fmt_num(tb) if tb else "n/a (no Bullet)",
            ]
        )
    lines.append(
        table(
            ["mesh", "springs", "reference loop / libtofu", "Bullet / libtofu", "libtofu / Bullet (time per step)"],
            rows,
        )
    )
    lines.append("")
    lines.append(
        "Reference loop: the plain loop of `bench/reference_loop.cpp` against libtofu with the same "
        "work (`free/<mesh>/cutting`: gravity and cutting, no ground, no tool; the two agree to 1e-9 m "
        "after 100 ticks, checked at start-up). Bullet: `btSoftBody` with one position iteration and "
        "no collisions against libtofu with every feature off (`free/<mesh>/none`: gravity only)."
    )
    lines.append("")
    lines.extend(floor_section(get))
    press = get("press/cube/all")
    rows = []
    for name in ["press/cube/all", "press/cube/haptic", "press/cube/none", "press/cube/all/substeps:10"]:
        b = get(name)
        if b:
            rows.append([name, fmt_int(b["ticks/s"]), fmt_ratio(b["ticks/s"] / PAPER_HZ)])
    lines.append(table(["cube press", "ticks/s", "x the paper's 350 Hz"], rows))
    lines.append("")

    # --- cost per spring across sizes
    lines.append("### ns per spring per substep across mesh sizes (10k to 1M springs)")
    lines.append("")
    rows = []
    boxes = ["box10k", "box100k", "box1M"]
    for label, pattern in [
        ("libtofu, all features", "free/{}/all"),
        ("libtofu, no features", "free/{}/none"),
        ("libtofu, cutting only", "free/{}/cutting"),
        ("reference loop", "reference/{}"),
        ("Bullet", "bullet/{}"),
    ]:
        vals = [get(pattern.format(m)) for m in boxes]
        if not any(vals):
            continue
        nums = [v["ns/spring"] for v in vals if v]
        rows.append([label] + [fmt_num(v["ns/spring"]) if v else "n/a" for v in vals] + [fmt_ratio(max(nums) / min(nums))])
    lines.append(table(["", "10k", "100k", "1M", "max/min"], rows))
    lines.append("")

    # --- targets
    lines.append("### The performance targets")
    lines.append("")
    trows = []
    if press:
        v = press["ticks/s"]
        trows.append(
            [
                "cube press, one core: >= 100,000 ticks/s",
                f"{fmt_int(v)} ticks/s ({fmt_time(press['cpu_ns'])} per tick, {fmt_ratio(v / PAPER_HZ)} the paper)",
                "met" if v >= TARGETS["press_ticks_per_s"] else "not met",
            ]
        )
    refs = [ratio(f"reference/{m}", f"free/{m}/cutting") for m in MESHES]
    buls = [ratio(f"bullet/{m}", f"free/{m}/none") for m in MESHES]
    refs_ok = [r for r in refs if r]
    buls_ok = [r for r in buls if r]
    if refs_ok:
        trows.append(
            [
                ">= 3x faster per step than the reference loop",
                f"{fmt_ratio(min(refs_ok))} to {fmt_ratio(max(refs_ok))} (cube {fmt_ratio(refs[0])})",
                "met" if min(refs_ok) >= TARGETS["vs_reference"] else ("met on some meshes" if max(refs_ok) >= TARGETS["vs_reference"] else "not met"),
            ]
        )
    trows.append(
        [
            ">= 10x faster per step than Bullet",
            f"{fmt_ratio(min(buls_ok))} to {fmt_ratio(max(buls_ok))} (cube {fmt_ratio(buls[0])})" if buls_ok else "Bullet not built",
            ("met" if min(buls_ok) >= TARGETS["vs_bullet"] else ("met on some meshes" if max(buls_ok) >= TARGETS["vs_bullet"] else "not met")) if buls_ok else "not measured",
        ]
    )
    flat = {}
    for feat in ["all", "none"]:
        vals = [get(f"free/{m}/{feat}") for m in ["box10k", "box100k", "box1M"]]
        vals = [v["ns/spring"] for v in vals if v]
        if len(vals) == 3:
            flat[feat] = (max(vals) / min(vals), vals)
    if not flat:
        trows.append([f"ns/spring within {fmt_ratio(TARGETS['flatness'])} from 10k to 1M springs", "the three boxes were not all run", "not measured"])
    else:
        worst = max(r for r, _ in flat.values())
        trows.append(
            [
                f"ns/spring within {fmt_ratio(TARGETS['flatness'])} from 10k to 1M springs",
                "; ".join(
                    f"{feat}: {' / '.join(fmt_num(v) for v in vals)} ns, max/min {fmt_ratio(r)}"
                    for feat, (r, vals) in flat.items()
                ),
                "met" if worst <= TARGETS["flatness"] else "not met",
            ]
        )
    cap = [r for r in capacity if "largest_springs" in r]
    sweep_rows = [r for r in capacity if "ticks_per_s" in r]
    if cap:
        c = cap[-1]
        beyond = "" if c.get("fell_below") else " (the sweep ended before falling below 1 kHz)"
        if c["largest_springs"]:
            got = f"{fmt_int(c['largest_springs'])} springs ({fmt_int(c['largest_ticks_per_s'])} ticks/s){beyond}"
        else:
            s0 = sweep_rows[0] if sweep_rows else None
            got = "none: the smallest box tried" + (
                f" ({fmt_int(s0['springs'])} springs) ran at {fmt_int(s0['ticks_per_s'])} ticks/s" if s0 else "")
        best = c["largest_springs"]
        cap2 = [r for r in capacity2 if "largest_springs" in r]
        if cap2:
            got = f"1 thread: {got}; 2 threads: {fmt_int(cap2[-1]['largest_springs'])} springs (wall clock)"
            best = max(best, cap2[-1]["largest_springs"])
        trows.append(
            [
                ">= 500k-spring box at 1 kHz on two threads, one substep, haptic features, stick pressing",
                got,
                "met" if best >= TARGETS["capacity_springs"] else "not met",
            ]
        )
    for name, key, label in (("free/box1M/all", "floor_box1M", "1M box"), ("press/cube/all", "floor_cube", "cube press")):
        b = get(name)
        if b and "x floor" in b:
            trows.append([f"{label} within {fmt_ratio(TARGETS[key])} of its floor", f"{fmt_ratio(b['x floor'])} (`{name}`)",
                          "met" if b["x floor"] <= TARGETS[key] else "not met"])
    servo = servo_run(runner)
    if servo and "p99 x hot" in servo:
        trows.append([f"servo-loop p99 tick within {fmt_ratio(TARGETS['servo_p99_x_hot'])} of the hot-loop mean",
                      f"{fmt_ratio(servo['p99 x hot'])} ({fmt_num(servo['tick_p99_us'])} us against {fmt_num(servo['hot_tick_mean_us'])} us)",
                      "met" if servo["p99 x hot"] <= TARGETS["servo_p99_x_hot"] else "not met"])
    lines.append(table(["target", "measured", ""], trows))
    lines.append("")
    lines.append(
        f"The targets are the ones this page tracks; measured on {machine_name(m, context)}, shared with other engineers' builds "
        f"and tests (load average {m.get('load', '?')} at the start), so a 1 kHz deadline met on one run may be "
        "missed on the next: the ratios, taken in one process one run after the other, are what carries over."
    )
    lines.append("")

    # --- all runs
    lines.append("### Every run")
    lines.append("")
    rows = []
    for name, b in sorted(bench.items(), key=lambda kv: run_order(kv[0])):
        rows.append(
            [
                f"`{name}`",
                fmt_int(b.get("springs", 0)),
                fmt_time(b["cpu_ns"]),
                fmt_time(b["real_ns"]),
                fmt_num(b.get("ticks/s")),
                fmt_num(b.get("ns/spring")),
                fmt_int(b["world_bytes"]) if "world_bytes" in b else "",
            ]
        )
    lines.append(
        table(["run", "springs", "CPU per tick", "wall per tick", "ticks/s", "ns/spring/substep", "world bytes"], rows)
    )
    lines.append("")
    lines.append(
        "`press/cube/<f>`: the paper's cube (3 cm, 3.4 mm spacing) pressed by the round stick, 3 to 5 mm deep "
        "and back at 1 mm/s. `free/<mesh>/<f>`: no tool; with `all` the block stands on the ground, otherwise "
        "it falls freely. Features: `all` = every TOFU_FEATURE_*, `none` = 0, `cutting` = TOFU_FEATURE_CUTTING, "
        "`haptic` = cutting + friction + ground. Boxes are cubes at the paper's spacing and density."
    )
    lines.append("")

    # --- two threads
    rows = []
    for mesh in ["box100k", "box1M"]:
        one, two = get(f"free/{mesh}/none"), get(f"free/{mesh}/none/threads:2/real_time")
        if one and two:
            rows.append([mesh, fmt_int(one.get("springs", 0)), fmt_time(one["real_ns"]), fmt_time(two["real_ns"]),
                         fmt_ratio(one["real_ns"] / two["real_ns"])])
    if rows:
        lines.append("### Two threads (tofu_world_def.threads = 2, wall clock, features off)")
        lines.append("")
        lines.append(table(["mesh", "springs", "1 thread", "2 threads", "speed-up"], rows))
        lines.append("")
        spin1, spin2 = get("machine/spin/real_time/threads:1"), get("machine/spin/real_time/threads:2")
        machine = ""
        if spin1 and spin2:
            # Google Benchmark divides the wall time by the iterations of all threads.
            machine = (f" The machine itself: a plain arithmetic loop run on two threads at once gets through "
                       f"{fmt_ratio(spin1['real_ns'] / spin2['real_ns'])} the work of one thread in the same wall "
                       f"time (`machine/spin`; 2x on two free cores): that bounds what a second thread can give here.")
        lines.append("Wall-clock times: on a machine whose two cores are shared with other jobs they are only "
                     "indicative. The results are the same, bit for bit, for any thread count." + machine)
        lines.append("")

    # --- capacity sweep
    lines.extend(servo_section(runner or {}))
    cap_rows = []
    for label, runs in (("paper model, 1 thread", capacity), ("paper model, 2 threads (wall clock)", capacity2),
                        ("solid model, 1 thread", capacity_solid)):
        last = [r for r in runs if "largest_springs" in r]
        if last:
            c = last[-1]
            cap_rows.append([label, fmt_int(c["largest_springs"]), fmt_int(c["largest_ticks_per_s"]),
                             str(c.get("boxes_below", ""))])
    if cap_rows:
        lines.append("### Capacity at 1 kHz (largest box that held; the sweep goes on two boxes past its first miss)")
        lines.append("")
        lines.append(table(["model, threads", "largest box (springs)", "its ticks/s", "boxes below 1 kHz"], cap_rows))
        lines.append("")
    for title, runs in (("", capacity), (", two threads (wall clock)", capacity2), (", solid model", capacity_solid)):
        sweep = [r for r in runs if "ticks_per_s" in r]
        if not sweep:
            continue
        lines.append(f"### Largest box at 1 kHz (one substep, haptic features, stick pressing{title})")
        lines.append("")
        rows = [
            [
                f"{r['edge'] * 100:.1f} cm",
                fmt_int(r["nodes"]),
                fmt_int(r["springs"]),
                fmt_int(r["ticks_per_s"]),
                fmt_int(r["wall_ticks_per_s"]) if "wall_ticks_per_s" in r else "",
                fmt_num(r["ns_per_spring"]),
                "yes" if r["ticks_per_s"] >= 1000 else "no",
            ]
            for r in sweep
        ]
        lines.append(table(["box edge", "nodes", "springs", "ticks/s (CPU)", "ticks/s (wall)", "ns/spring", ">= 1 kHz"], rows))
        lines.append("")

    # --- memory
    lines.append("### Memory")
    lines.append("")
    rows = []
    for mesh in MESHES:
        for feat in ["all", "none"]:
            b = get(f"free/{mesh}/{feat}")
            if b and "world_bytes" in b:
                rows.append(
                    [
                        f"{mesh}, {feat}",
                        fmt_int(b["world_bytes"]),
                        fmt_num(b["world_bytes"] / b["springs"]),
                        fmt_num(b["world_bytes"] / b["nodes"]),
                    ]
                )
    lines.append(table(["world", "bytes", "bytes per spring", "bytes per node"], rows))
    lines.append("")
    lines.append(
        "World bytes are `tofu_world_memory_bytes` (the world's heap, not its mesh), divided by the spring "
        "count and, separately, by the node count (both are the whole world over one count, not a split)."
    )
    lines.append("")
    if memory:
        mb = 1024.0
        mp = memory["mesh_public_bytes"]
        lines.append(
            table(
                [f"box of {fmt_int(memory['springs'])} springs (tofu_peak_memory)", "value"],
                [
                    ["nodes / springs / tets", f"{fmt_int(memory['nodes'])} / {fmt_int(memory['springs'])} / {fmt_int(memory['tets'])}"],
                    ["mesh, public arrays (counts x array sizes)", f"{mp / 1e6:.1f} MB ({fmt_num(mp / memory['springs'])} B/spring)"],
                    ["world (tofu_world_memory_bytes, all features)", f"{memory['world_bytes'] / 1e6:.1f} MB ({fmt_num(memory['world_bytes'] / memory['springs'])} B/spring, {fmt_num(memory['world_bytes'] / memory['nodes'])} B/node)"],
                    ["resident growth from tofu_world_create + 100 ticks", f"{(memory['rss_after_100_ticks_kb'] - memory['rss_after_mesh_kb']) / mb:.0f} MiB (the world reserves room it may never touch, e.g. a contact slot per node)"],
                    ["resident after mesh build / world / 100 ticks", f"{memory['rss_after_mesh_kb'] / mb:.0f} / {memory['rss_after_world_kb'] / mb:.0f} / {memory['rss_after_100_ticks_kb'] / mb:.0f} MiB"],
                    ["peak during the mesh build (ru_maxrss)", f"{memory['peak_after_mesh_kb'] / mb:.0f} MiB"],
                    ["peak of the whole run (ru_maxrss)", f"{memory['ru_maxrss_kb'] / mb:.0f} MiB"],
                ],
            )
        )
        lines.append("")
    return "\n".join(lines)


# ----------------------------------------------------------------- plot


def plot_ns_per_spring(bench, capacity, path):
    """ns per spring against springs, log-log, one line per series."""
    series = []

    def add(label, color, names, style=plotting.SOLID):
        pts = [(bench[n]["springs"], bench[n]["ns/spring"]) for n in names if n in bench]
        if pts:
            series.append((label, color, style, sorted(pts)))

    add("libtofu, all features (free block)", "#1f77b4", [f"free/{m}/all" for m in MESHES])
    add("libtofu, no features (free fall)", "#2ca02c", [f"free/{m}/none" for m in MESHES])
    add("libtofu, cutting only (= reference work)", "#17becf", [f"free/{m}/cutting" for m in MESHES])
    sweep = [(r["springs"], r["ns_per_spring"]) for r in capacity if "ticks_per_s" in r]
    if sweep:
        series.append(("libtofu, haptic press (capacity sweep)", "#9467bd", plotting.DOTTED, sorted(sweep)))
    add("plain reference loop", "#ff7f0e", [f"reference/{m}" for m in MESHES], plotting.DASHED)
    add("Bullet btSoftBody", "#d62728", [f"bullet/{m}" for m in MESHES], plotting.DASHED)
    if not series:
        return
    fig, (ax,) = plotting.figure(780, 470, "libtofu: cost per spring per substep against mesh size")
    plotting.loglog_panel(ax, "", series, "springs (log scale)", "ns per spring per substep (log scale)")
    plotting.save(fig, path)


# ----------------------------------------------------------------- main


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--capacity", default="")
    ap.add_argument("--capacity2", default="", help="the capacity sweep at --threads 2")
    ap.add_argument("--capacity-solid", default="", help="the capacity sweep at --model solid")
    ap.add_argument("--runner", default="", help="tofu_bench_runner's JSON (servo-loop latency)")
    ap.add_argument("--memory", default="")
    ap.add_argument("--meta", default="")
    ap.add_argument("--svg", default="")
    ap.add_argument("--doc", default="")
    a = ap.parse_args()
    bench, context = load_bench(a.bench)
    capacity = load_jsonl(a.capacity) if a.capacity else []
    memory = load_json(a.memory) if a.memory else {}
    meta = load_json(a.meta) if a.meta else {}
    capacity2 = load_jsonl(a.capacity2) if a.capacity2 else []
    capacity_solid = load_jsonl(a.capacity_solid) if a.capacity_solid else []
    runner = load_bench(a.runner)[0] if a.runner else None
    text = build_report(bench, context, capacity, memory, meta, capacity2, runner, capacity_solid)
    print(text)
    if a.svg:
        plot_ns_per_spring(bench, capacity, a.svg)
    if a.doc:
        replace_generated(a.doc, text)


if __name__ == "__main__":
    main()
