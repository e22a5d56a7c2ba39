#!/usr/bin/env bash
# Installs fxsmc's build and run dependencies from Debian packages (run as root).
set -euo pipefail
PKGS=(build-essential cmake make pkg-config
      pybind11-dev python3-dev python3-pytest python3-nbclient python3-nbformat python3-ipykernel
      python3-venv python3-setuptools python3-wheel  # pip install ./python into build/venv (make test)
      libeigen3-dev libfmt-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
      libgtest-dev libgmock-dev googletest libbenchmark-dev
      libmatio-dev libmuparser-dev
      libpagmo-dev  # fxsmc tune: pagmo2 optimisers (docs/tuning.md)
      libdart-dev libdart-utils-urdf-dev libtinyxml2-dev  # plant.model = "urdf": DART dynamics, URDF checks (docs/robots.md)
      liborocos-kdl-dev libkdl-parser-dev  # tests only: KDL checks DART (tests/test_robots.cpp)
      libxsimd-dev libsleef-dev libhwy-dev  # SIMD batches, vector math (bench/bench_vecmath.cpp, docs/vector-math.md)
      qemu-user  # scripts/qemu_check.sh: runs the binaries as CPUs without AVX / AVX-512
      gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm  # fxsmc export on emulated Cortex-M (tests/test_export.cpp, docs/deploy.md)
      python3 python3-numpy python3-scipy python3-matplotlib python3-pil  # pil: fxsmc plot's motion.gif
      clang-format clang-tidy clang libclang-rt-14-dev  # clang + runtime: libFuzzer (make fuzz)
      libopenmpi-dev openmpi-bin)
# `make bench` only (scripts/deps.sh --bench): the Octave peer of bench/peers/. Not needed by
# `make test`.
if [ "${1:-}" = "--bench" ]; then
  PKGS=(octave)
fi
# `make web` (scripts/deps.sh --web): emscripten (em++; node-acorn is its JS optimiser), Chromium
# for the browser tests, Node.js and npm (Debian's, unless a node with npm is already installed);
# then the page's npm packages, exactly as web/package-lock.json pins them.
if [ "${1:-}" = "--web" ]; then
  PKGS=(emscripten node-acorn chromium)
  command -v npm > /dev/null 2>&1 || PKGS+=(nodejs npm)
fi
web_npm() {
  [ "${1:-}" = "--web" ] || return 0
  cd "$(dirname "$0")/../web"
  # npm ci only when the installed tree is not the locked one.
  if ! cmp -s package-lock.json node_modules/.fxsmc-lock 2>/dev/null; then
    echo "deps: npm ci in web/ (web/package-lock.json)"
    npm ci --no-audit --no-fund
    cp package-lock.json node_modules/.fxsmc-lock
  fi
}
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all Debian packages present"
  web_npm "${1:-}"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
web_npm "${1:-}"
