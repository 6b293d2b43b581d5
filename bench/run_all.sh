#!/usr/bin/env bash
# Runs every benchmark and prints the whole table: libtofu against
# the plain reference loop, against Bullet and against the paper's 350 Hz,
# each tick against its floor (floor_kernel.h), ns/spring across mesh sizes,
# the largest box at 1 kHz at one and two threads (paper model) and at one
# thread (solid model), memory, the real-time runner's rate and jitter and the
# servo loop's tick against the hot loop's (bench_runner.cpp). Then writes
# docs/figures/ns_per_spring.svg and the generated part of docs/performance.md.
#
#   bench/run_all.sh            full run (a few minutes), updates the docs
#   bench/run_all.sh --quick    no 1M box, one repetition, short sweep; the
#                               docs are left alone (output in $BUILD/bench-results)
#
# Environment: BUILD (build dir, default build-bench; configured Release
# without tests/examples if it does not exist yet), JOBS (build jobs, 1),
# TOFU_BENCH_REV (names the libtofu measured; default: git HEAD, marked when
# libtofu/ has uncommitted changes).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$root/build-bench}
case "$BUILD" in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
JOBS=${JOBS:-1}
quick=0
[ "${1:-}" = "--quick" ] && quick=1

mkdir -p "$BUILD"
log=$BUILD/bench-build.log
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DTOFU_BUILD_TESTS=OFF -DTOFU_BUILD_EXAMPLES=OFF >"$log" 2>&1 \
    || { tail -30 "$log" >&2; echo "run_all: configure failed ($log)" >&2; exit 1; }
fi
cmake --build "$BUILD" -j"$JOBS" --target tofu_bench tofu_bench_capacity tofu_peak_memory >"$log" 2>&1 \
  || { grep -E "error|Error" "$log" | head -30 >&2; echo "run_all: build failed ($log)" >&2; exit 1; }

out=$BUILD/bench-results
mkdir -p "$out"
if [ -n "${TOFU_BENCH_REV:-}" ]; then
  git_rev=$TOFU_BENCH_REV
else
  git_rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
  if [ -n "$(git -C "$root" status --porcelain -- libtofu 2>/dev/null)" ]; then git_rev="$git_rev + uncommitted changes in libtofu/"; fi
fi
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
# The machine named as the goals are quoted: model number, hypervisor, widest vector unit.
cpu_model=$(lscpu 2>/dev/null | sed -n 's/^Model:[[:space:]]*//p' | head -1)
hypervisor=$(lscpu 2>/dev/null | sed -n 's/^Hypervisor vendor:[[:space:]]*//p' | head -1)
vector=$(grep -qw avx512f /proc/cpuinfo && echo AVX-512 || { grep -qw avx2 /proc/cpuinfo && echo AVX2 || echo SSE2; })
python3 - "$out/meta.json" <<PY
import json, sys
json.dump({"date": "$(date -u '+%Y-%m-%d %H:%M UTC')", "cpu": "$cpu", "cores": "$(nproc)",
           "cpu_model": "$cpu_model", "hypervisor": "$hypervisor", "vector": "$vector",
           "git": "$git_rev", "load": "$(cut -d' ' -f1-3 /proc/loadavg)",
           "command": "bench/run_all.sh"}, open(sys.argv[1], "w"))
PY

if [ $quick = 1 ]; then
  bench_args=(--benchmark_filter=-box1M)
  cap_args=(--max 0.1)
else
  # Repetitions in random order: drift in the machine's load (it is shared)
  # then spreads over every run instead of favouring some.
  bench_args=(--benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
              --benchmark_report_aggregates_only=true)
  cap_args=()
fi
echo "== tofu_bench (Google Benchmark) ==" >&2
"$BUILD/bench/tofu_bench" "${bench_args[@]}" --benchmark_out="$out/bench.json" --benchmark_out_format=json \
  >"$out/bench.txt"
head -5 "$out/bench.txt" >&2
echo "== tofu_bench_capacity (largest box at 1 kHz) ==" >&2
"$BUILD/bench/tofu_bench_capacity" "${cap_args[@]}" | tee "$out/capacity.jsonl" >&2
echo "== tofu_bench_capacity --threads 2 ==" >&2
"$BUILD/bench/tofu_bench_capacity" "${cap_args[@]}" --threads 2 | tee "$out/capacity2.jsonl" >&2
echo "== tofu_bench_capacity --model solid ==" >&2
"$BUILD/bench/tofu_bench_capacity" "${cap_args[@]}" --model solid | tee "$out/capacity_solid.jsonl" >&2
echo "== tofu_peak_memory (1M-spring box) ==" >&2
if [ $quick = 1 ]; then "$BUILD/bench/tofu_peak_memory" 0.072; else "$BUILD/bench/tofu_peak_memory"; fi \
  | tee "$out/peak_memory.json" >&2
# The runner's timing needs the simulated plugin (nlohmann-json): skipped without it.
if cmake --build "$BUILD" -j"$JOBS" --target tofu_bench_runner >>"$log" 2>&1; then
  echo "== tofu_bench_runner (the servo thread: rate, jitter, overruns; servo-loop tick against the hot loop) ==" >&2
  "$BUILD/bench/tofu_bench_runner" --benchmark_out="$out/runner.json" \
    --benchmark_out_format=json | tee "$out/runner.txt" >&2
  runner_args=(--runner "$out/runner.json")
else
  echo "== tofu_bench_runner skipped: not built (the simulated plugin needs nlohmann-json) ==" >&2
  runner_args=()
fi
echo >&2

# The figures need matplotlib (python3-matplotlib; PYTHON=... to choose).
py=${PYTHON:-python3}
"$py" -c "import matplotlib" 2>/dev/null || py=/usr/bin/python3
report=("$py" "$root/bench/report.py" --bench "$out/bench.json" --capacity "$out/capacity.jsonl"
        --capacity2 "$out/capacity2.jsonl" --capacity-solid "$out/capacity_solid.jsonl"
        --memory "$out/peak_memory.json" --meta "$out/meta.json" "${runner_args[@]}")
if [ $quick = 1 ]; then
  "${report[@]}" --svg "$out/ns_per_spring.svg"
else
  mkdir -p "$root/docs/figures"
  "${report[@]}" --svg "$root/docs/figures/ns_per_spring.svg" --doc "$root/docs/performance.md"
fi
