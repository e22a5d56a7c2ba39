#!/usr/bin/env bash
# Runs fxsmc's binaries under qemu-user as CPUs the build machine is not (issue 14): one x86-64
# without AVX/AVX2/AVX-512 and one with AVX2+FMA but no AVX-512. An instruction the emulated CPU
# lacks kills the program with SIGILL (qemu: "uncaught target signal 4 (Illegal instruction)",
# exit status 132), so a clean run proves that no AVX (resp. AVX-512) code leaks into the paths
# that CPU takes. Debian's qemu-user 7.2: its TCG executes SSE4.2, AVX, AVX2 and FMA but no AVX-512
# (even -cpu Skylake-Server reports no avx512f), so an AVX-512 path can only run on real hardware.
#
#   scripts/qemu_check.sh BUILD_DIR     simulate, sweep and the SIMD agreement test under both CPUs
#   scripts/qemu_check.sh --self-test   proves the check bites: an -mavx2 program dies with SIGILL
#                                       under the no-AVX CPU and runs under the AVX2 one, an
#                                       -mavx512f program dies under the AVX2 CPU (needs $CXX or c++)
#
# Exit status 0 when everything that exists ran cleanly; 1 on SIGILL or any non-zero exit.
# Children a program starts (the CLI that some tests spawn) run natively, not under qemu.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"

NOAVX_CPU="${QEMU_NOAVX_CPU:-Nehalem}"  # SSE2..SSE4.2, POPCNT; no AVX, AVX2, FMA, AVX-512
AVX2_CPU="${QEMU_AVX2_CPU:-Haswell}"    # AVX, AVX2, FMA, BMI2; no AVX-512
QEMU="${QEMU:-qemu-x86_64}"
declare -A CPU_WHAT=(["$NOAVX_CPU"]="no AVX/AVX2/FMA/AVX-512" ["$AVX2_CPU"]="AVX2+FMA, no AVX-512")

usage() {
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}
[ $# -eq 1 ] || usage
command -v "$QEMU" >/dev/null || { echo "qemu_check: error: $QEMU not found (apt-get install qemu-user)" >&2; exit 2; }
models="$("$QEMU" -cpu help || true)"  # it exits 1 after the list
for m in "$NOAVX_CPU" "$AVX2_CPU"; do
  grep -qE "^x86 +$m( |$)" <<<"$models" ||
    { echo "qemu_check: error: $QEMU has no CPU model '$m' ($QEMU -cpu help)" >&2; exit 2; }
done
ulimit -c 0  # qemu would write a core file for every SIGILL

TMP="$(mktemp -d "${TMPDIR:-/tmp}/fxsmc_qemu_check.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
failures=0
n_log=0

# quiet CMD...: CMD's exit status; the shell's own "Illegal instruction" report goes to the
# caller's redirection, not to the terminal.
quiet() { bash -c '"$@"; exit $?' qemu_check "$@"; }

# same_as_native FILE_A FILE_B: one information line (not a failure: without FMA glibc's libm
# takes other code paths, chosen at load time, so the last bits may differ).
same_as_native() {
  [ -f "$2" ] || return 0
  if cmp -s "$1" "$2"; then
    echo "          $(basename "$2") identical to this machine's native run"
  else
    echo "          $(basename "$2") differs from this machine's native run (libm variants without FMA; not a failure)"
  fi
}

# run_on CPU LABEL CMD...: runs CMD under qemu as CPU, prints one line, counts failures.
run_on() {
  local cpu="$1" label="$2"
  shift 2
  n_log=$((n_log + 1))
  local log="$TMP/log.$n_log" rc=0 t0 t1
  t0=$(date +%s.%N)
  quiet "$QEMU" -cpu "$cpu" "$@" >"$log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  local secs
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  if [ "$rc" -eq 0 ]; then
    echo "  ok      [$cpu: ${CPU_WHAT[$cpu]}] $label (${secs} s)"
    return 0
  fi
  failures=$((failures + 1))
  if [ "$rc" -eq 132 ] || grep -q "uncaught target signal 4" "$log"; then
    echo "  SIGILL  [$cpu: ${CPU_WHAT[$cpu]}] $label: an instruction this CPU lacks (exit $rc)"
  else
    echo "  FAILED  [$cpu: ${CPU_WHAT[$cpu]}] $label: exit status $rc"
  fi
  grep -v "TCG doesn't support requested feature" "$log" | tail -n 20 | sed 's/^/          | /'
  return 0
}

self_test() {
  local cxx="${CXX:-c++}"
  command -v "$cxx" >/dev/null || { echo "qemu_check: error: no C++ compiler ($cxx) for --self-test" >&2; exit 2; }
  cat >"$TMP/probe.cpp" <<'EOF'
#include <immintrin.h>
#include <cstdio>
// One 256-bit integer add (AVX2) or one 512-bit FMA (AVX-512F), on data the compiler cannot fold.
int main(int argc, char**) {
#if defined(__AVX512F__)
  __m512d v = _mm512_set1_pd(static_cast<double>(argc));
  v = _mm512_fmadd_pd(v, v, v);
  std::printf("avx512f ran: %g\n", _mm512_reduce_add_pd(v));
#else
  __m256i v = _mm256_set1_epi64x(argc);
  v = _mm256_add_epi64(v, v);
  std::printf("avx2 ran: %lld\n", static_cast<long long>(_mm256_extract_epi64(v, 0)));
#endif
}
EOF
  "$cxx" -O2 -mavx2 "$TMP/probe.cpp" -o "$TMP/probe_avx2"
  "$cxx" -O2 -mavx512f "$TMP/probe.cpp" -o "$TMP/probe_avx512"
  echo "qemu_check --self-test: $($QEMU --version | head -n 1)"
  local ok=1 rc
  for spec in "$NOAVX_CPU probe_avx2 132" "$AVX2_CPU probe_avx2 0" "$AVX2_CPU probe_avx512 132"; do
    # shellcheck disable=SC2086
    set -- $spec
    rc=0
    quiet "$QEMU" -cpu "$1" "$TMP/$2" >"$TMP/self.log" 2>&1 || rc=$?
    local what="ran cleanly"
    [ "$rc" -eq 132 ] && what="killed by SIGILL (qemu: $(grep -o 'uncaught target signal 4 ([^)]*)' "$TMP/self.log" || true))"
    [ "$rc" -ne 0 ] && [ "$rc" -ne 132 ] && what="exit status $rc"
    if [ "$rc" -eq "$3" ]; then
      echo "  ok      [$1: ${CPU_WHAT[$1]}] -${2#probe_} program: $what, as expected"
    else
      echo "  WRONG   [$1: ${CPU_WHAT[$1]}] -${2#probe_} program: $what (expected exit $3)"
      ok=0
    fi
  done
  if [ "$ok" -eq 1 ]; then
    echo "qemu_check --self-test: passed (the no-AVX CPU catches AVX2 code, the AVX2 CPU catches AVX-512 code)"
    exit 0
  fi
  echo "qemu_check --self-test: FAILED" >&2
  exit 1
}

[ "$1" = "--self-test" ] && self_test
case "$1" in -*) usage ;; esac

BUILD="$1"
CLI="$BUILD/bin/fxsmc"
[ -x "$CLI" ] || { echo "qemu_check: error: $CLI not found (build the fxsmc_cli target first)" >&2; exit 2; }
echo "qemu_check: $($QEMU --version | head -n 1); binaries from $BUILD"
echo "qemu_check: a program that executes an instruction its CPU model lacks dies with SIGILL here"

# 1. One run of the paper case (the scalar engine's run path).
echo "simulate configs/paper/ffsmc.toml:"
"$CLI" simulate configs/paper/ffsmc.toml --out "$TMP/native" --force >/dev/null 2>&1 ||
  echo "  (the native run failed: no comparison with it)"
for cpu in "$NOAVX_CPU" "$AVX2_CPU"; do
  run_on "$cpu" "fxsmc simulate configs/paper/ffsmc.toml" \
    "$CLI" simulate configs/paper/ffsmc.toml --out "$TMP/sim_$cpu" --force
  same_as_native "$TMP/native/timeseries.csv" "$TMP/sim_$cpu/timeseries.csv"
done

# 2. A small sweep (paper_ic.toml with 8 runs) on 2 threads, with the SIMD engine where it exists.
echo "sweep (configs/sweeps/paper_ic.toml reduced to 8 runs):"
spec="$TMP/qemu_small.toml"
sed -e "s|^base = .*|base = \"$ROOT/configs/paper/ffsmc.toml\"|" -e 's|^runs = .*|runs = 8|' \
  configs/sweeps/paper_ic.toml >"$spec"
if ! grep -q '^runs = 8$' "$spec" || ! grep -q "^base = \"$ROOT/" "$spec"; then
  echo "qemu_check: error: configs/sweeps/paper_ic.toml no longer has a 'base = ' and a 'runs = ' line" >&2
  exit 2
fi
sweep_args=()
if "$CLI" sweep --help 2>/dev/null | grep -q -- '--engine'; then
  sweep_args=(--engine simd)
else
  echo "  skipped --engine simd: this fxsmc sweep has no --engine option yet (ran its default engine)"
fi
"$CLI" sweep "$spec" "${sweep_args[@]}" --threads 2 --out "$TMP/sweep_native" --force >/dev/null 2>&1 ||
  echo "  (the native run failed: no comparison with it)"
for cpu in "$NOAVX_CPU" "$AVX2_CPU"; do
  run_on "$cpu" "fxsmc sweep qemu_small.toml${sweep_args[*]:+ ${sweep_args[*]}} --threads 2" \
    "$CLI" sweep "$spec" "${sweep_args[@]}" --threads 2 --out "$TMP/sweep_$cpu" --force
  same_as_native "$TMP/sweep_native/results.csv" "$TMP/sweep_$cpu/results.csv"
done

# 3. The agreement test of the SIMD engine against the scalar one.
echo "test_simd (SimdAgreement):"
test_bin=""
for t in "$BUILD/tests/test_simd" "$BUILD/bin/test_simd"; do
  [ -x "$t" ] && test_bin="$t" && break
done
if [ -z "$test_bin" ]; then
  echo "  skipped: no test_simd in $BUILD/tests or $BUILD/bin (not built, or not written yet)"
else
  # Each CPU runs the levels it has (the widest is its dispatch default): SSE2 and the scalar cap
  # on the no-AVX model, AVX2 on the AVX2 one (the SSE2 level there is what the first run shows).
  # FXSMC_TEST_QUICK=1: every case over a quarter of its t_final (tests/test_simd.cpp; the same
  # code paths, 4x less emulated time; the native release run checks the full length).
  export FXSMC_TEST_QUICK=1
  declare -A FILTER=(["$NOAVX_CPU"]='SimdAgreement.Sse2:SimdAgreement.CapScalar*:SimdAgreement.Avx*'
                     ["$AVX2_CPU"]='SimdAgreement.Avx*')
  for cpu in "$NOAVX_CPU" "$AVX2_CPU"; do
    run_on "$cpu" "${test_bin#"$BUILD"/} --gtest_filter='${FILTER[$cpu]}'" \
      "$test_bin" --gtest_filter="${FILTER[$cpu]}"
  done
fi

if [ "$failures" -ne 0 ]; then
  echo "qemu_check: FAILED ($failures)" >&2
  exit 1
fi
echo "qemu_check: passed"
