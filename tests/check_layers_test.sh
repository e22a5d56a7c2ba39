#!/usr/bin/env bash
# scripts/check_layers.py passes on the tree and fails when a wrong-way include is added (a sim
# header including io/), naming the file and the line.
set -euo pipefail
root="$1"
python3 "$root/scripts/check_layers.py" "$root"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$root/include" "$root/src" "$tmp/"
sed -i '0,/^#include "fxsmc\/sim\/signals.hpp"/s//#include "fxsmc\/sim\/signals.hpp"\n#include "fxsmc\/io\/config.hpp"/' \
  "$tmp/include/fxsmc/sim/engine.hpp"
if out=$(python3 "$root/scripts/check_layers.py" "$tmp" 2>&1); then
  echo "check_layers accepted a wrong-way include:"; echo "$out"; exit 1
fi
echo "$out"
echo "$out" | grep -q 'include/fxsmc/sim/engine.hpp:[0-9]*: #include "fxsmc/io/config.hpp" (io is above sim'
echo "check_layers_test: ok"
