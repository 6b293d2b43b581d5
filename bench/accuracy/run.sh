#!/usr/bin/env bash
# Error against run time of the four integrators (docs/accuracy.md): runs
# tofu_accuracy (the cube press and the stiff block's free vibration, every
# integrator over tau and substeps, against converged references), then
# plot.py: the CSV (kept as bench/accuracy/accuracy.csv),
# docs/figures/accuracy_{press,vibration}.svg, and the
# generated part of docs/accuracy.md (orders, references, the 1 ms
# recommendation). Builds nothing: give it a build dir where tofu_accuracy
# is built (cmake --build BUILD --target tofu_accuracy).
#
#   bench/accuracy/run.sh [BUILD]            full run (~10 minutes on 2 shared cores), updates the docs
#   bench/accuracy/run.sh [BUILD] --quick    coarser sweeps, cheaper references; output only
#                                            in BUILD/accuracy-results, the docs are left alone
#
# BUILD defaults to $BUILD or build-bench (as bench/run_all.sh). TOFU_BENCH_REV
# names the libtofu measured (default: git HEAD, marked when libtofu/ has
# uncommitted changes).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
quick=0
args=()
for a in "$@"; do
  case "$a" in --quick) quick=1 ;; *) args+=("$a") ;; esac
done
BUILD=${args[0]:-${BUILD:-$root/build-bench}}
case "$BUILD" in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
exe=$BUILD/bench/accuracy/tofu_accuracy
if [ ! -x "$exe" ]; then
  echo "run.sh: $exe not found: cmake --build $BUILD --target tofu_accuracy" >&2
  exit 1
fi

out=$BUILD/accuracy-results
mkdir -p "$out"
if [ -n "${TOFU_BENCH_REV:-}" ]; then
  git_rev=$TOFU_BENCH_REV
else
  git_rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
  if [ -n "$(git -C "$root" status --porcelain -- libtofu 2>/dev/null)" ]; then git_rev="$git_rev + uncommitted changes in libtofu/"; fi
fi
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
load=$(cut -d' ' -f1-3 /proc/loadavg)
date=$(date -u '+%Y-%m-%d %H:%M UTC')

flags=()
[ $quick = 1 ] && flags=(--quick)
start=$(date +%s)
"$exe" "${flags[@]}" >"$out/accuracy.csv"
elapsed=$(( $(date +%s) - start ))

python3 - "$out/meta.json" <<PY
import json, sys
json.dump({"date": "$date", "cpu": "$cpu", "cores": "$(nproc)", "git": "$git_rev", "load": "$load",
           "command": "bench/accuracy/run.sh BUILD" + (" --quick" if $quick else ""),
           "elapsed": "took $((elapsed / 60)) min $((elapsed % 60)) s of wall time"}, open(sys.argv[1], "w"))
PY

# The figures need matplotlib (python3-matplotlib; PYTHON=... to choose).
py=${PYTHON:-python3}
"$py" -c "import matplotlib" 2>/dev/null || py=/usr/bin/python3
plot=("$py" "$root/bench/accuracy/plot.py" --csv "$out/accuracy.csv" --meta "$out/meta.json")
if [ $quick = 1 ]; then
  "${plot[@]}" --svg-dir "$out"
  echo "run.sh: quick run: $out/accuracy.csv and $out/accuracy_*.svg (docs untouched)" >&2
else
  mkdir -p "$root/docs/figures"
  cp "$out/accuracy.csv" "$root/bench/accuracy/accuracy.csv"
  "${plot[@]}" --svg-dir "$root/docs/figures" --doc "$root/docs/accuracy.md"
fi
