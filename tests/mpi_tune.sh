#!/usr/bin/env bash
# Usage: mpi_tune.sh FXSMC MPIRUN SPEC — a tune under `mpirun -n 2` and `-n 3` (uneven shares of
# the 8 candidates) must write pareto.csv, history.csv and best/knee.toml byte-identical to one
# process (every rank runs the same optimiser on the gathered evaluations); rank 0 alone reports;
# an output folder that holds a tune is refused once, with exit 2, by all ranks together.
set -euo pipefail
fx=$1; mpirun=$2; spec=$3
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$fx" tune "$spec" --out "$d/one" --threads 1 --no-plot > /dev/null
for n in 2 3; do
  "$mpirun" --allow-run-as-root --oversubscribe -n $n "$fx" tune "$spec" --out "$d/mpi$n" \
    --threads 1 --no-plot > "$d/log" 2>&1 || { cat "$d/log"; exit 1; }
  grep -q "$n ranks x 1 threads" "$d/log" || { echo "not run on $n ranks:"; cat "$d/log"; exit 1; }
  [ "$(grep -c '^tune ' "$d/log")" = 1 ] || { echo "more than one rank reported:"; cat "$d/log"; exit 1; }
  for f in pareto.csv history.csv best/knee.toml; do cmp "$d/one/$f" "$d/mpi$n/$f"; done
  grep -q "\"ranks\": $n" "$d/mpi$n/tune.json" || { echo "tune.json lacks ranks $n"; exit 1; }
  echo "mpirun -n $n: pareto.csv, history.csv, best/knee.toml identical to one process ($(wc -l < "$d/one/history.csv") history lines)"
done
set +e
"$mpirun" --allow-run-as-root --oversubscribe -n 2 "$fx" tune "$spec" --out "$d/mpi2" \
  --threads 1 --no-plot > "$d/log" 2>&1
rc=$?
set -e
[ $rc = 2 ] || { echo "a second tune into a tune's folder: exit $rc, expected 2"; cat "$d/log"; exit 1; }
[ "$(grep -c 'already holds a tune' "$d/log")" = 1 ] || { echo "expected one refusal:"; cat "$d/log"; exit 1; }
echo "mpirun -n 2 into a tune's folder: refused once, exit 2"
