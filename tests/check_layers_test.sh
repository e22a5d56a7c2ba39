#!/usr/bin/env bash
# scripts/check_layers.py passes on the tree and fails when a wrong-way include is added (a sim
# header including io/), when a private header of src/ includes a layer above it, and when an
# installed header includes an implementation library (nlohmann), naming the file and the line.
set -euo pipefail
root="$1"
python3 "$root/scripts/check_layers.py" "$root"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$root/include" "$root/src" "$root/CMakeLists.txt" "$tmp/"
sed -i '0,/^#include "fxsmc\/sim\/signals.hpp"/s//#include "fxsmc\/sim\/signals.hpp"\n#include "fxsmc\/io\/config.hpp"/' \
  "$tmp/include/fxsmc/sim/engine.hpp"
if out=$(python3 "$root/scripts/check_layers.py" "$tmp" 2>&1); then
  echo "check_layers accepted a wrong-way include:"; echo "$out"; exit 1
fi
echo "$out"
echo "$out" | grep -q 'include/fxsmc/sim/engine.hpp:[0-9]*: #include "fxsmc/io/config.hpp" (io is above sim'
# A private header of the study layer's sibling below it (src/sim) including study/: caught.
rm -rf "$tmp/include" "$tmp/src"
cp -r "$root/include" "$root/src" "$tmp/"
printf '#pragma once\n#include "fxsmc/study/run.hpp"\n' > "$tmp/src/sim/private_probe.hpp"
if out=$(python3 "$root/scripts/check_layers.py" "$tmp" 2>&1); then
  echo "check_layers accepted a wrong-way include in a private header:"; echo "$out"; exit 1
fi
echo "$out" | grep -q 'src/sim/private_probe.hpp:2: #include "fxsmc/study/run.hpp" (study is above sim'
rm "$tmp/src/sim/private_probe.hpp"
# An installed header including nlohmann (an implementation library): caught.
sed -i '0,/^#include <string>/s//#include <string>\n#include <nlohmann\/json.hpp>/' \
  "$tmp/include/fxsmc/io/output.hpp"
if out=$(python3 "$root/scripts/check_layers.py" "$tmp" 2>&1); then
  echo "check_layers accepted nlohmann in an installed header:"; echo "$out"; exit 1
fi
echo "$out" | grep -q 'include/fxsmc/io/output.hpp:[0-9]*: #include <nlohmann/json.hpp> (an installed header'
echo "check_layers_test: ok"
