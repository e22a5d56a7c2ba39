#!/usr/bin/env bash
# Usage: mpi_sweep.sh FXSMC MPIRUN SPEC — for each engine (scalar, simd): one process on 1 and on
# 2 threads and mpirun -n 2 must write byte-identical results.csv (issue 14: batches are filled
# from each rank's share of the run list, and a lane never depends on its neighbours).
set -euo pipefail
fx=$1; mpirun=$2; spec=$3
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
for engine in scalar simd; do
  "$fx" sweep "$spec" --engine "$engine" --out "$d/one-$engine" --threads 1 > /dev/null
  "$fx" sweep "$spec" --engine "$engine" --out "$d/two-$engine" --threads 2 > /dev/null
  "$mpirun" --allow-run-as-root --oversubscribe -n 2 "$fx" sweep "$spec" --engine "$engine" \
    --out "$d/mpi-$engine" --threads 1 > "$d/log" 2>&1 || { cat "$d/log"; exit 1; }
  grep -q "2 ranks" "$d/log" || { echo "not run on 2 ranks:"; cat "$d/log"; exit 1; }
  cmp "$d/one-$engine/results.csv" "$d/two-$engine/results.csv"
  cmp "$d/one-$engine/results.csv" "$d/mpi-$engine/results.csv"
  echo "engine $engine: 1 thread, 2 threads and mpirun -n 2 wrote identical results.csv ($(wc -l < "$d/one-$engine/results.csv") lines)"
done
