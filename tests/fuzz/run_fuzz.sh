#!/usr/bin/env bash
# Runs the log-reader fuzzer (half the time, over fresh seeds, after replaying every kept crashing
# input in tests/fuzz/regressions), the header check's (a sixth) and the case-loader fuzzer (a
# third, seeded with cases/*.toml) for a bounded time. Usage: run_fuzz.sh FUZZ_BUILD_DIR SECONDS
set -euo pipefail
bin="$1"; seconds="$2"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"; trap 'rm -rf "$work" /tmp/tumble-fuzz-*.h5' EXIT
mkdir -p "$work/corpus" "$work/artifacts" "$work/cases"
cp "$here"/../../cases/*.toml "$work/cases/"
# A structure-aware corpus beside the cases: the shapes that once took the parser down (deep
# nesting, long dotted keys, long keys, NULs and control characters in strings and names), so
# the mutations start next to them rather than having to find them in 4 kB of random bytes.
seed() { printf '%s' "$2" > "$work/cases/shape-$1.toml"; }
rep() { local s=""; for ((i = 0; i < $2; i++)); do s+="$1"; done; printf '%s' "$s"; }
seed deep-header "[a$(rep .a 3000)]"$'\n''x = 1'
seed dotted-key "a$(rep .b 40) = 1"
seed nested-arrays "x = $(rep '[' 400)$(rep ']' 400)"
seed nested-inline "x = $(rep '{a = ' 200)1$(rep '}' 200)"
seed array-of-inline "x = [$(rep '{a = [' 100)1$(rep ']}' 100)]"
seed long-key "$(rep k 5000) = 1"
seed quoted-key "\"$(rep q 3000)\" = 1"
seed nul-escape "$(sed 's/name = "CA-3"/name = "CA-\\u0000x"/' "$here/../../cases/demo.toml")"
seed control-name "$(sed 's/name = "CA-3"/name = "CA\\n\\u001b[31m"/' "$here/../../cases/demo.toml")"
seed quote-name "$(sed 's/name = "CA-3"/name = "CA\\"3"/' "$here/../../cases/demo.toml")"
printf '[case]\nname = "a\0b"\n' > "$work/cases/shape-raw-nul.toml"
seed multiline "x = \"\"\"$(rep 'a\"\"' 100)\"\"\""$'\n''y = 2'
"$bin/make_log_seeds" "$work/corpus"
export ASAN_OPTIONS=detect_leaks=0
shopt -s nullglob
regressions=("$here"/regressions/*)
if [ ${#regressions[@]} -gt 0 ]; then
  "$bin/fuzz_log_reader" -runs=1 "${regressions[@]}"
fi
set +e
"$bin/fuzz_log_reader" -max_total_time="$((seconds / 2))" -timeout=20 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/corpus" > "$work/log" 2>&1
status=$?
if [ "$status" -eq 0 ]; then
  echo "== log header check"
  mkdir -p "$work/headers"
  "$bin/fuzz_log_header" -max_total_time="$((seconds / 6))" -timeout=20 -rss_limit_mb=2048 \
    -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/headers" > "$work/log" 2>&1
  status=$?
fi
if [ "$status" -eq 0 ]; then
  echo "== case loader"
  "$bin/fuzz_case_loader" -max_total_time="$((seconds - seconds / 2 - seconds / 6))" -timeout=20 -rss_limit_mb=2048 \
    -max_len=65536 -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/cases" > "$work/log" 2>&1
  status=$?
fi
set -e
tail -n 40 "$work/log"
if [ "$status" -ne 0 ]; then
  echo "fuzzer found a failing input; artifacts:"; ls -l "$work/artifacts"
  mkdir -p "$here/../../build-fuzz-findings" && cp "$work"/artifacts/* "$here/../../build-fuzz-findings/" || true
  exit "$status"
fi
