#!/usr/bin/env bash
# Usage: mpi_sweep.sh FXSMC MPIRUN SPEC — one process vs mpirun -n 2: results.csv must be identical.
set -euo pipefail
fx=$1; mpirun=$2; spec=$3
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$fx" sweep "$spec" --out "$d/one" --threads 1 > /dev/null
"$mpirun" --allow-run-as-root --oversubscribe -n 2 "$fx" sweep "$spec" --out "$d/mpi" --threads 1 > "$d/log" 2>&1 \
  || { cat "$d/log"; exit 1; }
grep -q "2 ranks" "$d/log" || { echo "not run on 2 ranks:"; cat "$d/log"; exit 1; }
cmp "$d/one/results.csv" "$d/mpi/results.csv"
echo "mpirun -n 2: results.csv identical to the single-process one ($(wc -l < "$d/one/results.csv") lines)"
