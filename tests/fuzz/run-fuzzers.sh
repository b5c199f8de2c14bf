#!/usr/bin/env bash
# Runs the libFuzzer harnesses of the fuzz preset, each for a bounded time, on a copy of its
# seed corpus (the repository is never written). Fails if any harness finds a crash, a
# sanitizer report, a leak, a timeout (one input over 25 s) or an out-of-memory (2 GB).
#
# Usage: tests/fuzz/run-fuzzers.sh [-t SECONDS] [-s SEED] [-j JOBS] [-b BUILD_DIR] [-w WORK_DIR] [HARNESS...]
#   -t  time per harness (default 60; 0: each corpus input once)       -j  harnesses run at once (default 2)
#   -s  libFuzzer's random seed (default: a new one each run; CI fixes it, so that its mutations
#       are the ones a run here went through: a time-bounded run only cuts the same sequence short)
#   -b  build dir of the preset (build/fuzz) -w  keep corpora and crash inputs there (default: a temp dir)
#   HARNESS: experiment, merge, ... (default: every fuzz_* executable in BUILD_DIR/tests/fuzz)
# Each harness prints libFuzzer's final stats; its log is WORK_DIR/<harness>.log, a crashing
# input WORK_DIR/<harness>/crash-* (reproduce: build/fuzz/tests/fuzz/fuzz_<harness> FILE).
set -euo pipefail
src="$(cd "$(dirname "$0")" && pwd)"
seconds=60 seed=0 jobs=2 build="$src/../../build/fuzz" work=""
while getopts "t:s:j:b:w:" opt; do
  case "$opt" in
    t) seconds="$OPTARG" ;; s) seed="$OPTARG" ;; j) jobs="$OPTARG" ;; b) build="$OPTARG" ;; w) work="$OPTARG" ;;
    *) sed -n '2,14p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
bin="$build/tests/fuzz"
if [ $# -gt 0 ]; then harnesses=("$@"); else
  harnesses=()
  for f in "$bin"/fuzz_*; do [ -x "$f" ] && harnesses+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi
[ ${#harnesses[@]} -gt 0 ] || { echo "run-fuzzers: no fuzz_* executables in $bin (cmake --preset fuzz && cmake --build --preset fuzz)" >&2; exit 2; }
if [ -z "$work" ]; then work="$(mktemp -d "${TMPDIR:-/tmp}/ehss-fuzz.XXXXXX")"; fi
mkdir -p "$work"

dictionary() {
  case "$1" in
    experiment|parameters|register_map|merge|setup) echo "$src/json.dict" ;;
    recording_csv) echo "$src/recording.dict" ;;
    modbus_reply) echo "$src/modbus_reply.dict" ;;
  esac
}

run_one() {
  local h="$1" exe="$bin/fuzz_$1" dict
  [ -x "$exe" ] || { echo "run-fuzzers: $exe missing" >&2; return 2; }
  mkdir -p "$work/$h/corpus"
  [ -d "$src/corpus/$h" ] && cp -r "$src/corpus/$h/." "$work/$h/corpus/"
  dict="$(dictionary "$h")"
  # -t 0: regression only, every corpus input once (no mutation: deterministic).
  local limit=(-max_total_time="$seconds")
  [ "$seconds" = 0 ] && limit=(-runs=0)
  local args=("${limit[@]}" -seed="$seed" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=25
              -print_final_stats=1 -artifact_prefix="$work/$h/" -close_fd_mask=1)
  [ -n "$dict" ] && args+=(-dict="$dict")
  local rc=0
  "$exe" "${args[@]}" "$work/$h/corpus" > "$work/$h.log" 2>&1 || rc=$?
  local execs
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$h.log" | tail -1)"
  if [ "$rc" -eq 0 ]; then
    echo "fuzz_$h: ok, ${execs:-?} executions in ${seconds} s, corpus $(ls "$work/$h/corpus" | wc -l) inputs"
  else
    echo "fuzz_$h: FAILED (exit $rc) after ${execs:-?} executions; log $work/$h.log:"
    grep -E "ERROR|SUMMARY|fuzz:|terminate|what\(\)|Test unit written|Base64" "$work/$h.log" | head -20 | sed 's/^/  /'
  fi
  echo "$rc" > "$work/$h.rc"
}

echo "run-fuzzers: ${#harnesses[@]} harnesses, ${seconds} s each, ${jobs} at a time, work dir $work"
for h in "${harnesses[@]}"; do
  rm -f "$work/$h.rc"
  run_one "$h" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
done
wait
failed=0
for h in "${harnesses[@]}"; do
  [ "$(cat "$work/$h.rc" 2>/dev/null || echo 1)" = 0 ] || failed=$((failed + 1))
done
passed=$(( ${#harnesses[@]} - failed ))
echo "fuzz: ${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ]
