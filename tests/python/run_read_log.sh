#!/usr/bin/env bash
# The Python example (docs/examples/read_log.py) on a short real run: its TSI and mean temperature
# of the last frame must match tumble-analyze's CSV to 1e-6 K.  usage: run_read_log.sh BIN PYTHON SOURCE
set -euo pipefail
BIN=$1 PY=$2 SRC=$3
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
"$BIN/tumble-sim" "$SRC/cases/demo.toml" --set populations.CA-3.count=150 --set populations.PP-3.count=150 \
  --duration 0.3 --threads 1 --quiet --out "$W/run.h5"
"$BIN/tumble-analyze" "$W/run.h5" --frames last --min-beads 1 --quiet --csv "$W/run.csv"
"$PY" "$SRC/docs/examples/read_log.py" "$W/run.h5" --check-csv "$W/run.csv"
