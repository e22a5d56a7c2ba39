#!/usr/bin/env bash
# Install.Consumer: `cmake --install` of the build into a temporary prefix, then tests/consumer
# configured and built against that prefix only (find_package(fxsmc CONFIG)), and run on the
# paper's FFSMC case; its IAE_e1 must equal what the installed `fxsmc simulate` writes.
# Usage: consumer.sh CMAKE BUILD_DIR SOURCE_DIR CXX_COMPILER BUILD_TYPE; the environment's
# FXSMC_CONSUMER_CXX_FLAGS and FXSMC_CONSUMER_LAUNCHER (may be empty) are passed on.
set -euo pipefail
cmake_bin=$1 build=$2 src=$3 cxx=$4 build_type=$5
cxx_flags=${FXSMC_CONSUMER_CXX_FLAGS:-} launcher=${FXSMC_CONSUMER_LAUNCHER:-}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/fxsmc_consumer_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

"$cmake_bin" --install "$build" --prefix "$prefix" > "$tmp/install.log" ||
  { cat "$tmp/install.log"; exit 1; }
for f in lib/cmake/fxsmc/fxsmcConfig.cmake lib/cmake/fxsmc/fxsmcConfigVersion.cmake \
         include/fxsmc/study/run.hpp bin/fxsmc; do
  [ -e "$prefix/$f" ] || { echo "consumer.sh: $prefix/$f was not installed"; exit 1; }
done

# Only the installed copy may be found: no path into the source or build tree.
"$cmake_bin" -S "$src/tests/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE="$build_type" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} > "$tmp/configure.log" ||
  { cat "$tmp/configure.log"; exit 1; }
grep -q "fxsmc_DIR:PATH=$prefix/" "$tmp/build/CMakeCache.txt" ||
  { echo "consumer.sh: find_package(fxsmc) did not use the installed copy:"; grep fxsmc_DIR "$tmp/build/CMakeCache.txt"; exit 1; }
"$cmake_bin" --build "$tmp/build" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }

cfg=$src/configs/paper/ffsmc.toml
"$prefix/bin/fxsmc" simulate "$cfg" --out "$tmp/run" > /dev/null
expected=$(sed -n 's/^ *"IAE_e1": *\([^,]*\),\?$/\1/p' "$tmp/run/metrics.json" | head -n 1)
[ -n "$expected" ] || { echo "consumer.sh: no IAE_e1 in $tmp/run/metrics.json"; exit 1; }
"$tmp/build/fxsmc_consumer" "$cfg" "$expected"
