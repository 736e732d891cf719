#!/usr/bin/env bash
# scripts/reproduce --quick --sensitivity end to end on the built programs: the three tiny beds, each
# again with the sensitivity set's heat variants, and the baffle variant run, the results (tables, figures, images, claims, sensitivity
# tables) are written, and a second invocation resumes nothing that has reached its time.
#   usage: run_reproduce_quick.sh BIN SOURCE
set -euo pipefail
BIN=$1 SRC=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$SRC/scripts/reproduce" --quick --sensitivity --bin "$BIN" --threads 1 --jobs 2 --runs "$W/runs" --results "$W/results" > "$W/first.txt" 2>&1 \
  || { tail -n 20 "$W/first.txt"; fail "the first invocation failed"; }
R="$W/results"
for bed in mono bi-density bi-size; do
  for f in "$bed-indices.csv" "$bed-indices.png" "$bed-populations.png" "$bed-temperatures.png" "$bed-exposure.csv" \
           "$bed-map.csv" "$bed-radial.csv" "$bed-species-t0.png" "$bed-temperature-t0.png" "$bed-info.txt"; do
    [ -s "$R/$f" ] || fail "no $f"
  done
done
for f in beds-indices.png beds-populations.png beds-temperatures.png claims.md sensitivity.md sensitivity-heat-variants.md; do [ -s "$R/$f" ] || fail "no $f"; done
[ "$(grep -c '^[1-6]\. \*\*' "$R/claims.md")" = 6 ] || fail "claims.md does not give six claims"
grep -q 'every claim is inconclusive' "$R/claims.md" || fail "a 0.3 s run must leave every claim inconclusive"
# Each bed's thermal readings on its one trajectory: a row for every heat variant in each bed's table.
for v in edem liggghts softened baffles-adiabatic rear-heated; do
  [ "$(grep -c "^| $v |" "$R/sensitivity-heat-variants.md")" = 3 ] || fail "sensitivity-heat-variants.md needs a row for $v in each bed's table"
done
grep -q "^| bi-density-baffle1mm |" "$R/sensitivity.md" || fail "sensitivity.md has no row for bi-density-baffle1mm"
[ "$(grep -c '^| bi-\(density\|size\) | `c' "$R/sensitivity.md")" = 6 ] || fail "sensitivity.md needs three grids for each bi-bed"
# The heat is passive (the mechanics do not depend on it) and at 0.3 s nearly all of it came from
# the walls, whose conductance the correction scales by c = (E*_sim / E*_real)^(1/3) = 0.113 for CA
# (G 1 MPa simulated, 0.7 GPa real, nu 0.4) against steel: the mean rise must scale by about c.
ratio=$(sed -n 's/^| softened |.*| \([0-9.]*\), [0-9.]* |$/\1/p' "$R/sensitivity-heat-variants.md" | head -n 1) # the mono bed's table first
awk -v r="$ratio" 'BEGIN { exit !(r > 0.09 && r < 0.14) }' || fail "softened-modulus rise ratio $ratio, expected about 0.113"
[ "$(wc -l < "$W/runs/runs.txt")" = 7 ] || fail "runs.txt should list 7 runs"
"$SRC/scripts/reproduce" --quick --sensitivity --bin "$BIN" --threads 1 --runs "$W/runs" --results "$W/results" > "$W/second.txt" 2>&1 \
  || { tail -n 20 "$W/second.txt"; fail "the second invocation failed"; }
[ "$(grep -c 'has reached t = .* already' "$W/second.txt")" = 7 ] || fail "the second invocation should run nothing"
[ "$(wc -l < "$W/runs/runs.txt")" = 7 ] || fail "the second invocation ran something"
# A run that fails stops the script, also when runs go side by side (--jobs 2): a tumble-sim that
# fails at once, beside the real analysis programs.
mkdir -p "$W/failing"
printf '#!/bin/sh\necho "tumble-sim: deliberately failing" >&2\nexit 1\n' > "$W/failing/tumble-sim"
chmod +x "$W/failing/tumble-sim"
ln -s "$(cd "$BIN" && pwd)/tumble-analyze" "$(cd "$BIN" && pwd)/tumble-render" "$W/failing/"
if "$SRC/scripts/reproduce" --quick --bin "$W/failing" --jobs 2 --runs "$W/runs-failing" --results "$W/results-failing" \
    > "$W/failing.txt" 2>&1; then fail "a failing run did not stop reproduce --jobs 2"; fi
grep -q "mono failed" "$W/failing.txt" || fail "reproduce --jobs 2 did not name the failed run: $(tail -n 3 "$W/failing.txt")"
grep -q "deliberately failing" "$W/failing.txt" || fail "reproduce did not show the failed run's last lines"
[ ! -e "$W/results-failing/claims.md" ] || fail "a failed reproduce wrote results"
# Bad input is one line and exit 2.
if "$SRC/scripts/reproduce" --beds mono,nope --bin "$BIN" > "$W/bad.txt" 2>&1; then fail "--beds nope accepted"; fi
grep -q "no case cases/nope.toml" "$W/bad.txt" || fail "--beds nope: $(cat "$W/bad.txt")"
echo "reproduce --quick --sensitivity: all outputs present; rerun resumed nothing"
