#!/usr/bin/env bash
# The campaigns on Snakemake (scripts/campaign, scripts/workflow/), on the built programs and the
# quick campaign's tiny beds (cases/campaigns/quick.toml). One mode per CTest test:
#   quick    the campaign end to end through scripts/reproduce --quick (every analysis kind), then
#            again through scripts/campaign: nothing to redo; a longer --duration redoes only the
#            runs' new segments and what depends on them
#   kill     the campaign killed (SIGKILL, Snakemake and its jobs) in the middle of a run, after
#            a checkpoint, and run again: it goes on from the checkpoint and ends with the frames
#            of an unbroken run, bit for bit
#   cluster  the same jobs through a stand-in sbatch (scripts/campaign --slurm) that runs each
#            submitted job script on this machine and prints a job id: threads, memory and ranks
#            declared, the 2-rank run started with mpirun -np 2
#   bad      bad campaign files: one line each naming the file and the field, exit 2, nothing run
#   failing  a run that fails stops what depends on it, names itself and shows its last lines,
#            and costs no log; the other runs go on
#   ensemble the ensembles' pipeline (cases/campaigns/quick-ensembles.toml): each bed's statistics
#            across realizations against the tables, the claims per realization and ensemble; a
#            finished run's analyses before later runs' segments; the first realization extended
#            past the campaign's duration after every other run, its tables cut at it unchanged;
#            the answer to the paper's question over the realizations; the runs table
#   usage: run_campaigns.sh MODE BIN SOURCE
set -euo pipefail
MODE=$1 BIN=$(cd "$2" && pwd) SRC=$(cd "$3" && pwd)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
campaign() { "$SRC/scripts/campaign" "$@"; }
PY=/usr/bin/python3

# Every dataset under /particles and /observables of two logs the same, bit for bit.
same_frames() {
  "$PY" - "$1" "$2" <<'EOF'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
def walk(f):
    found = []
    for top in ("particles", "observables"):
        f[top].visititems(lambda n, o: found.append(f"{top}/{n}") if isinstance(o, h5py.Dataset) else None)
    return sorted(found)
na, nb = walk(a), walk(b)
if na != nb:
    sys.exit(f"different datasets: {sorted(set(na) ^ set(nb))[:5]}")
for n in na:
    if a[n].shape != b[n].shape or not np.array_equal(a[n][()], b[n][()], equal_nan=True):
        sys.exit(f"{n} differs")
print(f"{len(na)} datasets the same")
EOF
}

case "$MODE" in
quick)
  "$SRC/scripts/reproduce" --quick --bin "$BIN" --threads 1 --jobs 2 --runs "$W/runs" --results "$W/results" \
    > "$W/first.txt" 2>&1 || { tail -n 30 "$W/first.txt"; fail "the first invocation failed"; }
  R="$W/results"
  for bed in mono bi-density bi-size; do
    for f in "$bed-indices.csv" "$bed-indices.png" "$bed-populations.png" "$bed-temperatures.png" "$bed-exposure.csv" \
             "$bed-map.csv" "$bed-radial.csv" "$bed-species-t0.png" "$bed-temperature-t0.3.png" "$bed-info.txt"; do
      [ -s "$R/$f" ] || fail "no $f"
    done
  done
  for f in beds-indices.png claims.md sensitivity.md sensitivity-heat-variants.md bi-size-report/report.html penetration-model.md exposure-tables.md beds-table.md; do
    [ -s "$R/$f" ] || fail "no $f"
  done
  [ "$(grep -c '^[1-6]\. \*\*' "$R/claims.md")" = 6 ] || fail "claims.md does not give six claims"
  # The beds' table: each bed's TSI at 0.3 s is its index table's at the frame nearest 0.3 s.
  for bed in mono bi-density bi-size; do
    want=$(grep -v '^#' "$R/$bed-indices.csv" | awk -F, 'NR > 1 { d = $3 - 0.3; if (d < 0) d = -d; if (best == "" || d < best) { best = d; v = $9 } } END { printf "%.3f", v }')
    sed -n "/^#### $bed\$/,/^#### /p" "$R/beds-table.md" | grep -q "^| 0.3 s | .* | $want K |" \
      || fail "beds-table.md: $bed's TSI at 0.3 s is not its table's $want K: $(cat "$R/beds-table.md")"
  done
  grep -q 'every claim is inconclusive' "$R/claims.md" || fail "a 0.3 s run must leave every claim inconclusive"
  # Issue 46: the position/response split of each bi-bed (every reading's columns), the answer
  # under every normalisation with the split beside it, the claims' robustness.
  head -n 20 "$R/bi-density-position-response.csv" | grep -q '^frame,.*,position_CA-3_PP-3_k,.*@edem' \
    || fail "bi-density-position-response.csv lacks the split or its readings' columns"
  grep -q '^| bi-density | where they sit: position part of' "$R/normalised-answer.md" || fail "normalised-answer.md: no split rows"
  # until_s = 0.25: the tables cut there, the window its last 0.1 s (frames at most 0.25 s).
  grep -q 'the frames of t = 0\.1[0-9]*–0\.2[0-5][0-9]* s' "$R/normalised-answer.md" || fail "normalised-answer.md: not cut at until_s = 0.25: $(head -n 1 "$R/normalised-answer.md")"
  [ "$(grep -c '^| bi-\(density\|size\) | \(TSI\|where\|how\)' "$R/normalised-answer.md")" = 12 ] \
    || fail "normalised-answer.md: not four normalisations and two split rows per bi-bed: $(cat "$R/normalised-answer.md")"
  grep -q '^| 2 | close (nominal 0.15) |' "$R/claims-robustness.md" || fail "claims-robustness.md: no row for claim 2's closeness"
  # The counterfactual: at 0.2 and 0.3 s, each of the four counterfactuals' three measures, and the
  # position and response parts under the own reading and the shuffled one.
  [ "$(grep -v 'where they sit\|how they respond' "$R/counterfactual-effect.md" | grep -c '^| 0\.[23] | .*, \(shuffled\|shuffled-s2\|all-ca\|all-pp\) | [-+][0-9]')" = 24 ] \
    || fail "counterfactual-effect.md: not 2 times x 4 counterfactuals x 3 measures: $(cat "$R/counterfactual-effect.md")"
  [ "$(grep -c '^| 0\.[23] | \(where they sit\|how they respond\): ' "$R/counterfactual-effect.md")" = 8 ] \
    || fail "counterfactual-effect.md: no position and response rows for own and shuffled at each time"
  # The penetration model read each bed's resolved case from its log (the tiny drum: a fill of
  # the paper's 13 %, with the overrides) and set the DEM's rise beside it.
  for bed in mono bi-density bi-size; do
    grep -q "^| $bed | 0.1[23][0-9] | " "$R/penetration-model.md" || fail "penetration-model.md: no row for $bed at the tiny drum's fill: $(cat "$R/penetration-model.md")"
    # And from its log's own bed: the frame table, its summary, the figure, a row of each table.
    for f in "$bed-penetration.csv" "$bed-penetration-summary.csv" "$bed-penetration.png"; do [ -s "$R/$f" ] || fail "no $f"; done
    [ "$(grep -c "^| $bed | [0-9]" "$R/penetration-measured.md")" = 2 ] || fail "penetration-measured.md: no two rows for $bed: $(cat "$R/penetration-measured.md")"
  done
  # Under the heat variants the runs carry (mono and bi-density: the sensitivity set; bi-size none).
  for v in edem liggghts softened baffles-adiabatic rear-heated; do
    for bed in mono bi-density; do
      [ -s "$R/$bed@$v-penetration-summary.csv" ] || fail "no $bed@$v-penetration-summary.csv"
      [ "$(grep -c "^| $bed@$v | [0-9]" "$R/penetration-measured.md")" = 2 ] || fail "penetration-measured.md: no two rows for $bed@$v"
    done
  done
  ! compgen -G "$R/bi-size@*" > /dev/null || fail "bi-size carries no heat variant, yet has a penetration table of one"
  for v in edem liggghts softened baffles-adiabatic rear-heated; do
    [ "$(grep -c "^| $v |" "$R/sensitivity-heat-variants.md")" = 2 ] || fail "sensitivity-heat-variants.md needs a row for $v for each bed"
  done
  grep -q "^| bi-density-baffle1mm |" "$R/sensitivity.md" || fail "sensitivity.md has no row for bi-density-baffle1mm"
  [ "$(grep -c '^| bi-\(density\|size\) | `c' "$R/sensitivity.md")" = 6 ] || fail "sensitivity.md needs three grids for each bi-bed"
  # The heat is passive and at 0.3 s nearly all of it came from the walls, whose conductance the
  # softened-modulus correction scales by c = (E*_sim / E*_real)^(1/3) = 0.113 for CA against steel.
  ratio=$(sed -n 's/^| softened |.*| \([0-9.]*\), [0-9.]* |$/\1/p' "$R/sensitivity-heat-variants.md" | head -n 1)
  awk -v r="$ratio" 'BEGIN { exit !(r > 0.09 && r < 0.14) }' || fail "softened-modulus rise ratio $ratio, expected about 0.113"
  # Five runs of two segments each.
  [ "$(wc -l < "$W/runs/runs.txt")" = 10 ] || fail "runs.txt should list 10 segments: $(cat "$W/runs/runs.txt")"
  grep -q "mono-2ranks.*mpirun -np 2" "$W/runs/runs.txt" || fail "the 2-rank run was not started with mpirun -np 2"
  # --status reads where the runs stand, running nothing.
  campaign quick --bin "$BIN" --runs "$W/runs" --results "$W/results" --status > "$W/status.txt" 2>&1 \
    || { cat "$W/status.txt"; fail "--status failed"; }
  grep -q "5/5 runs done" "$W/status.txt" || fail "--status: $(tail -n 2 "$W/status.txt")"
  [ "$(grep -c 'of 0.3 s, 2/2 segments  (done)' "$W/status.txt")" = 5 ] || fail "--status: $(cat "$W/status.txt")"
  campaign quick --bin "$BIN" --runs "$W/runs" --results "$W/results" > "$W/second.txt" 2>&1 \
    || { tail -n 20 "$W/second.txt"; fail "the second invocation failed"; }
  grep -q "Nothing to be done" "$W/second.txt" || fail "the second invocation redid something: $(grep -c 'rule ' "$W/second.txt") jobs"
  # Longer: each run gets one more segment (resumed, not rerun) and every analysis is redone.
  campaign quick --bin "$BIN" --runs "$W/runs" --results "$W/results" --duration 0.35 --only bi-size \
    > "$W/third.txt" 2>&1 || { tail -n 20 "$W/third.txt"; fail "the longer invocation failed"; }
  [ "$(grep -c " bi-size commit " "$W/runs/runs.txt")" = 3 ] || fail "--duration 0.35 should add one segment of bi-size"
  tail -n 1 "$W/runs/runs.txt" | grep -q -- "--resume bi-size.h5 --duration 0.35" || fail "the new segment did not resume: $(tail -n 1 "$W/runs/runs.txt")"
  grep -q "analysis .* (report)" "$W/third.txt" || fail "the report of bi-size was not redone"
  ! grep -q "analysis .* (claims)" "$W/third.txt" || fail "--only bi-size redid the claims, which need all three beds"
  # Nor any table over several runs: cut to bi-size it would be a part of the table under the
  # whole one's name, which the uncut campaign would take as up to date.
  ! grep -E "analysis .* \((runs-plot|penetration-model|exposure-tables|indices-table|sensitivity-table|heat-variant-table)\)" "$W/third.txt" \
    || fail "--only bi-size remade a table over several runs from bi-size alone"
  for bed in mono bi-density bi-size; do
    grep -q "^#### $bed\$" "$W/results/beds-table.md" || fail "beds-table.md lost the $bed bed's table"
  done
  # Another thread count changes the segments' commands, so Snakemake redoes them with the log
  # already past their ends: nothing runs, and each marker keeps the rate its segment ran at (from
  # runs.txt), which the runs' tables read.
  campaign quick --bin "$BIN" --runs "$W/runs" --results "$W/results" --threads 2 --only mono > "$W/fourth.txt" 2>&1 \
    || { tail -n 20 "$W/fourth.txt"; fail "the invocation with --threads 2 failed"; }
  ! grep -q "campaign: run mono to .*tumble-sim" "$W/fourth.txt" || fail "--threads 2 ran the finished mono run again"
  grep -q "campaign: run mono: simulated" "$W/fourth.txt" || fail "--threads 2 did not redo mono's segments: $(grep 'campaign: run' "$W/fourth.txt")"
  for marker in "$W"/runs/mono.to-*.done; do
    grep -q "particle-steps/s on 1 thread" "$marker" || fail "$(basename "$marker") lost its segment's rate: $(cat "$marker")"
    # ... and the time its segment ended at, not the log's last frame (0.3 s): within a frame
    # interval (0.1 s) of the segment's end.
    "$PY" -c 'import json, sys; m = json.load(open(sys.argv[1])); sys.exit(not m["end_s"] - 0.01 <= m["reached_s"] < m["end_s"] + 0.1)' "$marker" \
      || fail "$(basename "$marker") says its segment reached the log's end: $(cat "$marker")"
  done
  # A campaign killed during an analysis leaves Snakemake's mark of an incomplete output (a record
  # named by the output's path in URL-safe base64); the next invocation does that analysis again
  # rather than refusing (--rerun-incomplete).
  mark="$W/runs/.snakemake/incomplete/$(printf '%s' "$W/results/beds-table.md" | base64 -w0 | tr '+/' '-_')"
  [ -d "$(dirname "$mark")" ] || fail "no Snakemake record folder $(dirname "$mark")"
  : > "$mark"
  campaign quick --bin "$BIN" --runs "$W/runs" --results "$W/results" > "$W/fifth.txt" 2>&1 \
    || { tail -n 20 "$W/fifth.txt"; fail "the campaign refused to go on after an analysis killed half-way"; }
  grep -q "analysis .* (indices-table)" "$W/fifth.txt" || fail "the half-made indices table was not done again: $(grep -c 'analysis' "$W/fifth.txt") analyses"
  echo "quick campaign: all outputs present; a rerun did nothing; a longer one resumed; another thread count kept the segments' rates; a half-made analysis was done again"
  ;;
kill)
  # The unbroken run.
  campaign quick --bin "$BIN" --only bi-size --runs "$W/unbroken" --results "$W/unbroken-results" > "$W/unbroken.txt" 2>&1 \
    || { tail -n 20 "$W/unbroken.txt"; fail "the unbroken campaign failed"; }
  # The same, killed (the whole process group: Snakemake, the job, tumble-sim) once the run has
  # written a checkpoint and before it has finished.
  mkdir -p "$W/killed"
  setsid "$SRC/scripts/campaign" quick --bin "$BIN" --only bi-size --runs "$W/killed" --results "$W/killed-results" \
    > "$W/killed.txt" 2>&1 &
  leader=$!
  for _ in $(seq 1 6000); do
    compgen -G "$W/killed/bi-size.h5.ckpt.*" > /dev/null && break
    kill -0 "$leader" 2>/dev/null || break
    sleep 0.01
  done
  compgen -G "$W/killed/bi-size.h5.ckpt.*" > /dev/null || { tail -n 20 "$W/killed.txt"; fail "no checkpoint before the campaign ended"; }
  kill -KILL -- "-$leader" 2>/dev/null || true
  wait "$leader" 2>/dev/null || true
  [ ! -e "$W/killed/bi-size.to-0.3s.done" ] || fail "the run had finished before the kill: nothing was tested"
  reached=$(cd "$W/killed" && ls bi-size.h5.ckpt.* | tail -n 1)
  campaign quick --bin "$BIN" --only bi-size --runs "$W/killed" --results "$W/killed-results" > "$W/rerun.txt" 2>&1 \
    || { tail -n 20 "$W/rerun.txt"; fail "the rerun failed"; }
  grep -q -- "--resume bi-size.h5" "$W/rerun.txt" || fail "the rerun did not resume from the checkpoint: $(grep 'campaign: run' "$W/rerun.txt")"
  same_frames "$W/unbroken/bi-size.h5" "$W/killed/bi-size.h5" || fail "killed and rerun, the log differs from the unbroken run's"
  cmp -s "$W/unbroken-results/bi-size-indices.csv" "$W/killed-results/bi-size-indices.csv" \
    || fail "killed and rerun, the index table differs from the unbroken run's"
  echo "killed with the newest checkpoint ${reached} and rerun: resumed; the frames and the index table are the unbroken run's"
  ;;
cluster)
  # A stand-in sbatch: records its options, runs the job script in the background as Slurm would on
  # a node, prints a job id (--parsable).
  mkdir -p "$W/path"
  cat > "$W/path/sbatch" <<EOF
#!/usr/bin/env bash
echo "\$*" >> "$W/sbatch-calls.txt"
id=\$(( 1000 + \$(wc -l < "$W/sbatch-calls.txt") ))
nohup bash "\${@: -1}" > "$W/job-\$id.txt" 2>&1 < /dev/null &
echo \$id
EOF
  chmod +x "$W/path/sbatch"
  PATH="$W/path:$PATH" campaign quick --bin "$BIN" --only bi-size,mono-2ranks --runs "$W/runs" --results "$W/results" \
    --slurm -- --latency-wait 10 > "$W/cluster.txt" 2>&1 || { tail -n 30 "$W/cluster.txt"; cat "$W"/job-*.txt | tail -n 30; fail "the campaign through sbatch failed"; }
  [ -s "$W/sbatch-calls.txt" ] || fail "sbatch was never called"
  grep -q "Submitted job .* with external jobid '10" "$W/cluster.txt" || fail "Snakemake did not take sbatch's job ids"
  # Two runs of two segments; bi-size's own analyses, a job each (info, indices over three grids,
  # exposure, field map, images, report, position-response). Not the tables over several runs (the sensitivity table,
  # the penetration model, the exposure and indices tables): cut to bi-size, each would be a part
  # of its table under the whole one's name.
  n=$(wc -l < "$W/sbatch-calls.txt")
  [ "$n" = 13 ] || fail "expected 13 jobs submitted, got $n: $(cat "$W/sbatch-calls.txt")"
  ! grep -E "job-name=tumble-analysis_[0-9]+_(sensitivity_table|penetration_model|exposure_tables|indices_table)" "$W/sbatch-calls.txt" \
    || fail "a table over several runs was submitted from bi-size alone"
  grep -q -- "--job-name=tumble-run_mono_2ranks_0 --ntasks=2 --cpus-per-task=1 --mem=1000M" "$W/sbatch-calls.txt" \
    || fail "the 2-rank run's job did not declare its ranks and memory: $(grep mono_2ranks "$W/sbatch-calls.txt" | head -n 1)"
  grep -q -- "--job-name=tumble-run_bi_size_1 --ntasks=1 --cpus-per-task=1 --mem=500M" "$W/sbatch-calls.txt" \
    || fail "the bi-size run's job did not declare its threads and memory"
  grep -q "mpirun -np 2 .*tumble-sim" "$W/runs/mono-2ranks.out" || fail "the 2-rank run was not started with mpirun -np 2"
  [ -s "$W/results/bi-size-report/report.html" ] || fail "the analyses did not run through sbatch"
  [ -e "$W/runs/bi-size.to-0.3s.done" ] && [ -e "$W/runs/mono-2ranks.to-0.3s.done" ] || fail "a run did not finish"
  echo "cluster: $n jobs through the stand-in sbatch, ranks and memory declared, mpirun -np 2"
  ;;
bad)
  mkdir -p "$W/c"
  base() { sed -n '/^\[campaign\]/,$p' "$SRC/cases/campaigns/quick.toml" | sed '/^#/d'; }
  # NAME|EXPECTED (grep -E)|EDIT (a sed script on the quick campaign, or =TEXT for the whole file)
  rows=(
    "unknown-key|bad-unknown-key.toml: campaign.segmnt_s: unknown key \(did you mean 'segment_s'\?\)|s/^segment_s = /segmnt_s = /"
    "no-case|bad-no-case.toml: runs\[0\].case: no case file cases/nope.toml|0,/^case = \"mono.toml\"/s//case = \"nope.toml\"/"
    "twice|bad-twice.toml: runs: the run name 'mono' is used twice|s/^name = \"bi-size\"/name = \"mono\"/"
    "override|bad-override.toml: runs\[0\].set\[0\]: expected KEY=VALUE|0,/drum.inner_diameter_m=0.1/s//drum.inner_diameter_m/"
    "duration|bad-duration.toml: campaign.duration_s: expected a positive number, got -1|s/^duration_s = 0.3/duration_s = -1/"
    "kind|bad-kind.toml: analyses\[1\].kind: unknown kind 'indice' \(did you mean 'indices'\?\)|0,/^kind = \"indices\"/s//kind = \"indice\"/"
    "run-name|bad-run-name.toml: analyses\[0\].runs: no run 'bi-sise' in the campaign \(did you mean 'bi-size'\?\)|0,/^runs = \[\"mono\", \"bi-density\", \"bi-size\"\]/s//runs = [\"mono\", \"bi-density\", \"bi-sise\"]/"
    "variant|bad-variant.toml: runs: mono: tumble-sim: .*heat.variants\[0\].set: materials.CA.density_kg_m3 is not a heat-only key|0,/^variants_file = .*/s//variants = [\"edem:materials.CA.density_kg_m3=1000\"]/"
    "variants-files|bad-variants-files.toml: runs\[0\].variants_file: no file cases/campaigns/nope.txt \(relative to the repository\)|0,/^variants_file = \(.*\)/s//variants_file = [\1, \"cases\/campaigns\/nope.txt\"]/"
    "combination-checks|bad-combination-checks.toml: analyses\[21\].checks\[0\]: the run 'bi-size' carries no heat variant|\$a[[analyses]]\nkind = \"reading-combinations\"\nrealizations = [{ name = \"a\", mono = \"mono\", bi_density = \"bi-density\", bi_size = \"bi-size\" }]\nchecks = [\"bi-size\"]"
    "penetration-variant|bad-penetration-variant.toml: analyses\[21\].heat_variants: the run 'bi-size' carries no heat variant 'edem'|\$a[[analyses]]\nkind = \"penetration-model\"\nruns = [\"bi-size\"]\nheat_variants = [\"edem\"]"
    "case-value|bad-case-value.toml: runs: mono: .*drum.speed_rpm|0,/populations.CA-3.count=870\"\]/s//populations.CA-3.count=870\", \"drum.speed_rpm=-5\"]/"
    "claims|bad-claims.toml: analyses\[11\].mono: missing \(required\)|/^mono = \"mono\"/d"
    "until|bad-until.toml: analyses\[1\].until_s: 1 s: past every run's end \(the longest, 'mono', has duration_s 0.3 s\)|0,/^plot = true/s//until_s = 1/"
    "readings|bad-readings.toml: analyses\[21\].readings: two or more|\$a[[analyses]]\nkind = \"reading-claims\"\nreadings = [{ name = \"a\", mono = \"mono\", bi_density = \"bi-density\", bi_size = \"bi-size\" }]"
    "toml|bad-toml.toml: not TOML|=[campaign\ndescription = \"x\n"
    "sweep|bad-sweep.toml: sweeps\[0\].name: 'fill\{fill\}' does not contain \{rpm\}|=[campaign]\ndescription = \"s\"\nduration_s = 1\n[[sweeps]]\nname = \"fill{fill}\"\ncase = \"small-drum.toml\"\n[sweeps.axes.fill]\n\"15\" = []\n[sweeps.axes.rpm]\n\"15\" = []\n"
  )
  for row in "${rows[@]}"; do
    IFS='|' read -r name expected edit <<< "$row"
    f="$W/c/bad-$name.toml"
    if [[ "$edit" == =* ]]; then printf "${edit#=}" > "$f"; else base | sed -e "$edit" > "$f"; fi
    if campaign "$f" --bin "$BIN" --runs "$W/runs-$name" --results "$W/results-$name" > "$W/out-$name.txt" 2>&1; then
      fail "$name: the bad campaign was accepted"
    else
      status=$?
    fi
    [ "$status" = 2 ] || fail "$name: exit $status, expected 2: $(cat "$W/out-$name.txt")"
    [ "$(wc -l < "$W/out-$name.txt")" = 1 ] || fail "$name: more than one line: $(cat "$W/out-$name.txt")"
    grep -Eq "$expected" "$W/out-$name.txt" || fail "$name: got '$(cat "$W/out-$name.txt")', expected /$expected/"
    ! compgen -G "$W/runs-$name/*.h5" > /dev/null || fail "$name: something ran"
  done
  if campaign nope --bin "$BIN" > "$W/nope.txt" 2>&1; then fail "campaign nope accepted"; fi
  grep -q "no campaign 'nope'" "$W/nope.txt" || fail "campaign nope: $(cat "$W/nope.txt")"
  if campaign quick --bin "$BIN" --cores 0 > "$W/cores.txt" 2>&1; then fail "--cores 0 accepted"; fi
  grep -q -- "--cores 0: expected a positive whole number" "$W/cores.txt" || fail "--cores 0: $(cat "$W/cores.txt")"
  if "$SRC/scripts/reproduce" --beds mono,nope --bin "$BIN" > "$W/beds.txt" 2>&1; then fail "reproduce --beds nope accepted"; fi
  grep -q "no case cases/nope.toml" "$W/beds.txt" || fail "reproduce --beds nope: $(cat "$W/beds.txt")"
  # A log the campaign did not make is never touched, nor one made with other settings.
  mkdir -p "$W/foreign"
  echo "someone's data" > "$W/foreign/bi-size.h5"
  if campaign quick --bin "$BIN" --only bi-size --runs "$W/foreign" --results "$W/foreign-results" > "$W/foreign.txt" 2>&1; then
    fail "a foreign bi-size.h5 was run over"
  fi
  grep -q "bi-size.h5 exists and this campaign did not make it" "$W/foreign.txt" || fail "foreign log: $(tail -n 5 "$W/foreign.txt")"
  [ "$(cat "$W/foreign/bi-size.h5")" = "someone's data" ] || fail "the foreign log was changed"
  # The paper campaign's grid table lists each bed's grids once (its BED-indices.csv and its
  # grid-cartesian-10mm table are over the same grid).
  "$PY" - "$SRC" <<'EOF4' || fail "the paper campaign's grid table lists a grid twice"
import collections, os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "scripts", "workflow"))
import campaign as cp
c = cp.load(os.path.join(sys.argv[1], "cases", "campaigns", "paper.toml"), sys.argv[1])
grids = [g.rsplit("|", 1)[0] for a in c.analyses if a.kind == "sensitivity-table" for g in a.spec["grids"]]
twice = [g for g, n in collections.Counter(grids).items() if n > 1]
assert grids and not twice, twice
EOF4
  echo "bad campaigns: ${#rows[@]} files, one line each, nothing run; a foreign log untouched; the paper's grids each once"
  ;;
failing)
  # A tumble-sim that passes --check and fails on the run, beside the real analysis programs.
  mkdir -p "$W/failing"
  cat > "$W/failing/tumble-sim" <<EOF
#!/bin/sh
for a in "\$@"; do [ "\$a" = --check ] && exec "$BIN/tumble-sim" "\$@"; done
case "\$*" in *mono.toml*) echo "tumble-sim: deliberately failing" >&2; exit 1 ;; esac
exec "$BIN/tumble-sim" "\$@"
EOF
  chmod +x "$W/failing/tumble-sim"
  ln -s "$BIN/tumble-analyze" "$BIN/tumble-render" "$W/failing/"
  if campaign quick --bin "$W/failing" --only mono,bi-size --cores 2 --runs "$W/runs" --results "$W/results" \
      > "$W/failing.txt" 2>&1; then fail "a failing run did not fail the campaign"; fi
  grep -q "campaign: run mono failed (tumble-sim exit 1)" "$W/failing.txt" || fail "the failed run was not named: $(tail -n 5 "$W/failing.txt")"
  grep -q "deliberately failing" "$W/failing.txt" || fail "the failed run's last lines were not shown"
  [ ! -e "$W/results/mono-indices.csv" ] || fail "an analysis of the failed run ran"
  [ -s "$W/results/bi-size-indices.csv" ] || fail "the other run's analyses did not go on (--keep-going)"
  echo "failing run: named with its last lines, its analyses not run, the others done"
  ;;
ensemble)
  campaign quick-ensembles --bin "$BIN" --cores 2 --runs "$W/runs" --results "$W/results" > "$W/ensemble.txt" 2>&1 \
    || { tail -n 30 "$W/ensemble.txt"; fail "the quick-ensembles campaign failed"; }
  R="$W/results"
  # An analysis goes before the run segments that are ready with it: on 2 cores the first
  # realization's index table is made before the last run (bi-size-r2) starts.
  analysed=$(grep -n "analysis 0 (indices) of mono-r1$" "$W/ensemble.txt" | head -n 1 | cut -d: -f1)
  started=$(grep -n "run bi-size-r2 to " "$W/ensemble.txt" | head -n 1 | cut -d: -f1)
  [ -n "$analysed" ] && [ -n "$started" ] || fail "the campaign's log does not name both jobs"
  [ "$analysed" -lt "$started" ] || fail "mono-r1's index table waited for the last run to start (line $analysed, after $started)"
  # The first realization's extension (0.3 to 0.45 s, past the campaign's duration) goes after
  # every run's 0.3 s, and the tables cut at 0.3 s do not wait for it.
  extended=$(grep -n "run mono-r1 to 0.45 s" "$W/ensemble.txt" | head -n 1 | cut -d: -f1)
  last_main=$(grep -n "run bi-size-r2 to 0.3 s" "$W/ensemble.txt" | head -n 1 | cut -d: -f1)
  [ -n "$extended" ] && [ -n "$last_main" ] || fail "the campaign's log does not name the extension and the last run"
  [ "$last_main" -lt "$extended" ] || fail "mono-r1's extension went before bi-size-r2's 0.3 s (line $extended, before $last_main)"
  [ "$analysed" -lt "$extended" ] || fail "mono-r1's table cut at 0.3 s waited for the extension"
  # The cut table is the whole one's frames to the one nearest 0.3 s, row for row.
  "$PY" - "$R" <<'EOF3' || fail "a table cut at until_s is not the whole table's first frames"
import sys
R = sys.argv[1]
def body(p):
    return [l for l in open(p) if not l.startswith("#")]
for bed in ("mono", "bi-density", "bi-size"):
    cut, whole = body(f"{R}/{bed}-r1-indices.csv"), body(f"{R}/{bed}-r1-indices-long.csv")
    t = lambda row: float(row.split(",")[2])
    assert whole[0] == cut[0] and whole[0].split(",")[2] == "time_s", bed
    assert cut[1:] == whole[1:len(cut)], bed
    assert t(whole[-1]) > 0.4 and abs(t(cut[-1]) - 0.3) < 0.02 and t(whole[len(cut)]) > 0.3 + 0.02, (bed, t(cut[-1]))
print("cut tables are the whole tables' frames to 0.3 s")
EOF3
  for bed in mono bi-density bi-size; do
    for f in "ensemble-$bed.csv" "ensemble-$bed.png" "$bed-r1-indices.csv" "$bed-r2-indices.csv"; do [ -s "$R/$f" ] || fail "no $f"; done
  done
  # The statistics against the realizations' own tables, computed here independently: at every
  # frame, the mean, the sample sd (n - 1 = 1: |a - b| / sqrt 2), min and max of two numbers, for
  # the run's own TSI and a variant's mean temperature.
  "$PY" - "$R" <<'EOF2' || fail "the ensemble statistics differ from the realizations' tables"
import csv, math, sys
R = sys.argv[1]
def rows(p):
    return list(csv.DictReader(l for l in open(p) if not l.startswith("#")))
for bed in ("mono", "bi-density", "bi-size"):
    e, a, b = rows(f"{R}/ensemble-{bed}.csv"), rows(f"{R}/{bed}-r1-indices.csv"), rows(f"{R}/{bed}-r2-indices.csv")
    assert len(e) == min(len(a), len(b)), (bed, len(e))
    for col in ("tsi_k", "t_mean_c@edem", "tsi_k@wall-lambda-bead"):
        for re_, ra, rb in zip(e, a, b):
            x, y = float(ra[col]), float(rb[col])
            for q, want in (("mean", (x + y) / 2), ("sd", abs(x - y) / math.sqrt(2)), ("min", min(x, y)), ("max", max(x, y))):
                got = float(re_[f"{col}_{q}"])
                assert abs(got - want) <= 1e-8 * max(1.0, abs(want)), (bed, col, q, got, want)
print("ensemble statistics match")
EOF2
  C="$R/ensemble-claims.md"
  [ "$(grep -c '^| [1-6]\. ' "$C")" = 6 ] || fail "ensemble-claims.md does not judge six claims for the bed's own reading"
  for reading in "the bed’s own" edem wall-lambda-bead; do
    grep -q "^| $reading | " "$C" || fail "ensemble-claims.md has no row for the reading $reading"
  done
  # At 0.3 s every claim is inconclusive in both realizations, hence on the ensemble (0/0/2).
  [ "$(grep -o 'inconclusive (0/0/2)' "$C" | wc -l)" = 18 ] || fail "expected every reading's six claims inconclusive (0/0/2)"
  C="$R/reading-claims.md"
  [ "$(grep -c '^| [1-6]\. .* | inconclusive | inconclusive |$' "$C")" = 6 ] || fail "reading-claims.md does not judge six claims under both readings"
  grep -q "all cut at t = 0.2 s" "$C" || fail "reading-claims.md is not cut at until_s = 0.2 s"
  # The answer: the three beds over both realizations, each bi-bed against the mono bed.
  C="$R/answer.md"
  grep -q "^\*\*Does mechanical segregation enhance thermal segregation?\*\* On 2 realizations of each bed (r1, r2)" "$C" \
    || fail "answer.md does not open with the question on two realizations: $(head -c 300 "$C")"
  [ "$(grep -c '^| \(mono\|bi-density\|bi-size\) | ' "$C")" = 3 ] || fail "answer.md does not table the three beds"
  [ "$(grep -o "the bi-[a-z]* bed's temperatures spread" "$C" | wc -l)" = 2 ] || fail "answer.md does not set both bi-beds against the mono bed"
  # ... per kelvin of the count mean's rise and of the heat content's (each bed's m c from its first log).
  [ "$(grep -o "per kelvin of heat taken (TSI / ΔT̄_H" "$C" | wc -l)" = 2 ] || fail "answer.md does not compare the bi-beds by heat content"
  # The runs table, to 0.3 s: every run's one segment there, the extension left out.
  [ "$(grep -c '^| [a-z-]*-r[12] | `cases/[a-z-]*.toml` | [12] | .* | 1/1 | 0.[23][0-9]* | ' "$R/runs.md")" = 6 ] \
    || fail "runs.md does not list the six runs with their one segment to 0.3 s: $(cat "$R/runs.md")"
  C="$R/claims-long.md"
  [ "$(grep -c '^| [1-6]\. ' "$C")" = 6 ] || fail "claims-long.md does not judge six claims"
  grep -q "0.45 s\|0.4[0-9] s" "$C" || fail "claims-long.md does not judge the extended runs to 0.45 s: $(head -n 3 "$C")"
  # The combinations: the two singles of two inputs, four with the bed's own; the combination that
  # bi-size-r2 carries set beside its estimate, an error for each thermal column the claims use.
  C="$R/reading-combinations.md"
  grep -q "^4 combinations of 2 single readings of 2 inputs" "$C" || fail "reading-combinations.md does not combine the two readings: $(head -c 300 "$C")"
  [ "$(grep -c '^| [1-6]\. ' "$C")" = 6 ] || fail "reading-combinations.md does not judge six claims"
  grep -q "^| bi-size-r2-indices.csv | edem-bead | edem + wall-lambda-bead | t_mean_c [0-9.]* %, tsi_k [0-9.]* %, " "$C" \
    || fail "reading-combinations.md does not check the estimate against bi-size-r2's edem-bead: $(tail -n 3 "$C")"
  echo "ensembles: statistics match the realizations, the claims judged for three readings, the readings table cut at 0.2 s, the combinations checked"
  ;;
*) fail "unknown mode $MODE" ;;
esac
