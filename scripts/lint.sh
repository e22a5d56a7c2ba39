#!/usr/bin/env bash
# Lint step of CI (.ci/run): the layering check of #include lines, the browser page's names check, clang-format (no changes allowed) on every C++ file, then clang-tidy
# (.clang-tidy, clang-tidy 14) on src/ and apps/ using build/compile_commands.json.
#   scripts/lint.sh            both
#   scripts/lint.sh layers     the include-layering check only (scripts/check_layers.py)
#   scripts/lint.sh format     clang-format only
#   scripts/lint.sh tidy       clang-tidy only
# Fix formatting with: clang-format -i $(git ls-files '*.cpp' '*.hpp')
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-all}"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
FORMAT="${CLANG_FORMAT:-clang-format}"
TIDY="${CLANG_TIDY:-clang-tidy}"
BUILD="${BUILD_DIR:-build}"

mapfile -t all_files < <(find include src apps tests bench examples fuzz web/wasm -type f \( -name '*.cpp' -o -name '*.hpp' \) 2>/dev/null | sort)
rc=0
if [ "$what" = all ] || [ "$what" = layers ]; then
  # Arrows run one way: core <- plant/control/observer <- sim <- metrics <- io <- study.
  /usr/bin/python3 scripts/check_layers.py || rc=1
  # No AVX/AVX-512 instruction outside the batch kernels (issue 14; needs a build).
  if [ -x "$BUILD/bin/fxsmc" ]; then
    /usr/bin/python3 scripts/check_isa.py "$BUILD" "$BUILD/bin/fxsmc" || rc=1
    # The browser page types no key, gain name or rule: they come from the schema (issue 18).
    /usr/bin/python3 scripts/check_web_names.py "$BUILD/bin/fxsmc" web || rc=1
  fi
fi
if [ "$what" = all ] || [ "$what" = format ]; then
  echo "lint: clang-format --dry-run -Werror on ${#all_files[@]} files"
  if ! "$FORMAT" --dry-run -Werror "${all_files[@]}"; then
    echo "lint: formatting differs; run: clang-format -i \$(git ls-files '*.cpp' '*.hpp')" >&2
    rc=1
  fi
fi
if [ "$what" = all ] || [ "$what" = tidy ]; then
  if [ ! -f "$BUILD/compile_commands.json" ]; then
    echo "lint: $BUILD/compile_commands.json missing (cmake --preset release first)" >&2
    exit 1
  fi
  # batch_avx2/avx512.cpp are batch_sse2.cpp's kernel (src/study/batch_kernel.hpp) with other
  # -m flags: only system headers differ, and tidy does not check those. src/study/export_abi/
  # is the exported folder's C ABI: it compiles only beside an export's generated config, which
  # tests/test_export.cpp builds with the project's warnings as errors (-Werror) instead.
  mapfile -t tidy_files < <(find src apps -type f -name '*.cpp' ! -name 'batch_avx2.cpp' \
                              ! -name 'batch_avx512.cpp' ! -path 'src/study/export_abi/*' | sort)
  echo "lint: clang-tidy on ${#tidy_files[@]} files ($JOBS in parallel)"
  if ! printf '%s\n' "${tidy_files[@]}" |
      xargs -P "$JOBS" -n 1 "$TIDY" -p "$BUILD" --quiet --extra-arg=-Wno-unknown-warning-option 2>/dev/null; then
    echo "lint: clang-tidy found problems (see above)" >&2
    rc=1
  fi
fi
[ $rc -eq 0 ] && echo "lint: ok"
exit $rc
