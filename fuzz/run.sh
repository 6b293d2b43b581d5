#!/usr/bin/env bash
# Runs the libFuzzer targets of a fuzz build (make fuzz, make fuzz-long).
#
#   fuzz/run.sh [--parallel N] [--keep-going] [--only t1,t2] BUILD_DIR [libFuzzer flags...]
#
#   make fuzz       -> fuzz/run.sh build-fuzz -runs=2000          (fixed work)
#   make fuzz-long  -> fuzz/run.sh --parallel 2 --keep-going build-fuzz -max_total_time=600
#
# --keep-going runs libFuzzer in fork mode (-fork=1 -ignore_crashes=1
# -ignore_ooms=1 -ignore_timeouts=1): a target goes on after a finding for
# its whole time, and every distinct finding is saved.
#
# Each target <t> reads its seeds (copied into BUILD/fuzz/seeds/<t>/ from
# tests/data, examples/scenes, tests/scene/data, tests/bad_inputs, fuzz/seeds,
# fuzz/regressions/<t> and the files tofu_fuzz_make_seeds writes) and grows its own corpus in
# BUILD/fuzz/corpus/<t>/. A crash, leak, timeout or violated invariant is
# saved as BUILD/fuzz/artifacts/<t>/crash-* (or leak-, timeout-, oom-);
# the log is BUILD/fuzz/logs/<t>.log. One line per target goes to
# BUILD/fuzz/summary.tsv: target, seconds, executions, corpus size, result.
# The exit status is non-zero when any target found something.
set -uo pipefail

parallel=1
only=""
keep_going=0
while [ $# -gt 0 ]; do
  case "$1" in
    --parallel) parallel="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --keep-going) keep_going=1; shift ;;
    *) break ;;
  esac
done
if [ $# -lt 1 ]; then
  echo "usage: $0 [--parallel N] [--only t1,t2] BUILD_DIR [libFuzzer flags...]" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"; shift
flags=("$@")
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="$build/fuzz/bin"
work="$build/fuzz"
mkdir -p "$work/seeds" "$work/corpus" "$work/artifacts" "$work/logs"

targets=(fuzz_obj fuzz_stl fuzz_mesh_from_tets fuzz_scene fuzz_device_config fuzz_checkpoint fuzz_recording)
if [ -n "$only" ]; then IFS=, read -r -a targets <<< "$only"; fi

# ---- seeds
if [ -x "$bin/tofu_fuzz_make_seeds" ] && [ ! -f "$work/seeds/generated/checkpoint/fresh.h5" ]; then
  "$bin/tofu_fuzz_make_seeds" "$work/seeds/generated" > "$work/logs/make_seeds.log" 2>&1 \
    || { echo "tofu_fuzz_make_seeds failed:"; cat "$work/logs/make_seeds.log"; }
fi
# Catalogue rows marked xfail are known findings, reported and waiting for
# a fix: they are not seeds (the run would stop on them at once).
xfail_files=" $(awk -F'\t' '$5 == "xfail" && $2 !~ /^gen:/ {printf "%s ", $2}' "$src/tests/bad_inputs/catalogue.tsv" 2>/dev/null)"
copy_seeds() {  # target, then globs
  local t="$1"; shift
  local dir="$work/seeds/$t"
  rm -rf "$dir"; mkdir -p "$dir"
  local f rel
  for f in "$@"; do
    rel="${f#"$src/tests/bad_inputs/"}"
    case "$xfail_files" in *" $rel "*) continue ;; esac
    [ -f "$f" ] && cp "$f" "$dir/"
  done
}
shopt -s nullglob
bad="$src/tests/bad_inputs"
copy_seeds fuzz_obj "$src"/tests/data/*.obj "$bad"/obj/*
copy_seeds fuzz_stl "$src"/tests/data/*.stl "$bad"/stl/*
copy_seeds fuzz_mesh_from_tets "$work"/seeds/generated/tets/*
copy_seeds fuzz_scene "$src"/examples/scenes/*.json "$src"/tests/scene/data/*.json "$bad"/scene/*
mkdir -p "$work/seeds/generated"
printf '{"mode": "replay", "speed": 2, "interpolation": "smooth", "file": "%s"}' "$src/fuzz/seeds/replay.csv" \
  > "$work/seeds/generated/device_replay.json"
copy_seeds fuzz_device_config "$src"/fuzz/seeds/device_config/* "$bad"/device_config/* \
  "$work/seeds/generated/device_replay.json"
copy_seeds fuzz_checkpoint "$work"/seeds/generated/checkpoint/* "$bad"/checkpoint/*
copy_seeds fuzz_recording "$work"/seeds/generated/recording/* "$bad"/recording/*
# The inputs of past findings (fuzz/regressions/<target>/) are seeds too: libFuzzer
# runs every seed first, as it runs its own inputs, so a finding that comes back
# is caught at once (a crash- or oom- artifact, or the RSS limit).
for t in "${targets[@]}"; do
  for f in "$src"/fuzz/regressions/"$t"/*; do
    [ -f "$f" ] && [ -d "$work/seeds/$t" ] && cp "$f" "$work/seeds/$t/"
  done
done

dict_of() {
  case "$1" in
    fuzz_obj) echo "$src/fuzz/dicts/obj.dict" ;;
    fuzz_stl) echo "$src/fuzz/dicts/stl.dict" ;;
    fuzz_scene) echo "$src/fuzz/dicts/scene.dict" ;;
    fuzz_device_config) echo "$src/fuzz/dicts/device_config.dict" ;;
    fuzz_checkpoint | fuzz_recording) echo "$src/fuzz/dicts/hdf5.dict" ;;
    *) echo "" ;;
  esac
}

run_one() {
  local t="$1"
  local exe="$bin/$t"
  if [ ! -x "$exe" ]; then
    printf '%s\t0\t0\t0\tnot built\n' "$t" > "$work/logs/$t.result"
    return 0
  fi
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  local dict; dict="$(dict_of "$t")"
  local extra=()
  [ -n "$dict" ] && [ -f "$dict" ] && extra+=("-dict=$dict")
  # libhdf5 trusts the sizes in a damaged file and mallocs gigabytes it never
  # touches (see docs/reliability.md): only the resident size is limited.
  case "$t" in fuzz_checkpoint | fuzz_recording) extra+=("-malloc_limit_mb=16384") ;; esac
  [ "$keep_going" = 1 ] && extra+=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  local before; before=$(ls "$work/artifacts/$t" | wc -l)
  local start end rc
  start=$(date +%s)
  # Leaks are checked by make asan; inside libhdf5's free lists they are noise here.
  # The targets' scratch folders go under here (a crashed child cannot
  # remove its own), cleared after the run.
  local tmp="$work/tmp/$t"
  mkdir -p "$tmp"
  TMPDIR="$tmp" \
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
  TOFU_PLUGIN_PATH="$build/plugins" \
    "$exe" -artifact_prefix="$work/artifacts/$t/" -rss_limit_mb=2048 -timeout=25 -max_len=65536 \
      -print_final_stats=1 "${extra[@]}" "${flags[@]}" "$work/corpus/$t" "$work/seeds/$t" \
      > "$work/logs/$t.log" 2>&1
  rc=$?
  end=$(date +%s)
  rm -rf "$tmp"
  local execs corpus result
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/logs/$t.log" | tail -1 | grep -o '[0-9]*$')
  # Fork mode prints "#<total>: cov: ..." lines instead of final stats.
  [ -z "$execs" ] && execs=$(grep -o '^#[0-9]*:' "$work/logs/$t.log" | tail -1 | tr -dc '0-9')
  corpus=$(ls "$work/corpus/$t" | wc -l)
  local found; found=$(( $(ls "$work/artifacts/$t" | wc -l) - before ))
  if [ $rc -eq 0 ] && [ "$found" -le 0 ]; then result=ok; else
    result="FOUND (rc $rc, $found new artifacts): $(ls -t "$work/artifacts/$t" | head -3 | tr '\n' ' ')"
  fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$t" "$((end - start))" "${execs:-?}" "$corpus" "$result" > "$work/logs/$t.result"
  echo "$t: $((end - start)) s, ${execs:-?} executions, corpus $corpus: $result"
}

running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then wait -n; running=$((running - 1)); fi
done
wait

status=0
printf 'target\tseconds\texecutions\tcorpus\tresult\n' > "$work/summary.tsv"
for t in "${targets[@]}"; do
  cat "$work/logs/$t.result" >> "$work/summary.tsv"
  grep -q $'\tFOUND' "$work/logs/$t.result" && status=1
done
echo "summary: $work/summary.tsv"
exit $status
