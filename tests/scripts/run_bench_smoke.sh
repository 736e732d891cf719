#!/usr/bin/env bash
# scripts/bench cannot rot: every step (sim, log, mpi, analyze, render) in its smoke mode on tiny
# beds, against the built programs; each section must print its numbers.
# Usage: run_bench_smoke.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build="$1" src="$2"
out="$(mktemp)"; trap 'rm -f "$out"' EXIT
TUMBLE_BENCH_SMOKE=1 TUMBLE_BUILD_DIR="$build" "$src/scripts/bench" all >"$out" 2>&1
status=$?
cat "$out"
[ "$status" -eq 0 ] || { echo "FAILED: scripts/bench exited $status"; exit 1; }
need() { # COUNT PATTERN WHAT
  local n; n=$(grep -cE "$2" "$out")
  [ "$n" -ge "$1" ] || { echo "FAILED: $3: $n lines match '$2', expected at least $1"; exit 1; }
}
need 4 '^settled, heat (true|false), [12] thread\(s\): [0-9.e+]+ particle-steps/s' "the settled bed's rates"
need 2 '^flowing, [12] thread\(s\): [0-9.e+]+ particle-steps/s' "the developed flow's rates"
need 2 '^flowing, busy machine, [12] thread\(s\): [0-9.e+]+' "the busy machine's rates"
need 2 '^(quantized|lossless): .*bytes per particle-frame' "the log sizes"
need 2 '^every [12]: [0-9]+ frames in .* particle-frames/s' "the analysis rates"
need 1 's per image in a sequence of 5; .* for one image' "the render times"
need 1 '^big, 1 rank\(s\): peak GB per process starting and running: [0-9.]+; resuming: [0-9.]+; a frame: [0-9.]+ s' "the big bed's memory and frame"
if grep -q 'TUMBLE_HAVE_MPI:INTERNAL=ON' "$build/CMakeCache.txt"; then
  need 3 '^round 1: .*: [0-9.e+]+ particle-steps/s' "the MPI rounds"
  need 1 '^big, 2 rank\(s\): peak GB per process starting and running: [0-9.]+ [0-9.]+; resuming: [0-9.]+ [0-9.]+; a frame: [0-9.]+ s' "the big bed on 2 ranks"
fi
echo "1 passed, 0 failed"
