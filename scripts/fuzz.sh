#!/usr/bin/env bash
# Bounded libFuzzer run of every target in build-fuzz/bin (built by `cmake --build --preset fuzz`).
#   scripts/fuzz.sh [SECONDS]     (default 60, split over the targets)
# The committed seeds (fuzz/corpus/<name>/) are read, never written: new inputs go to
# build-fuzz/corpus/<name>/. A crash leaves build-fuzz/crashes/<name>/crash-*; copy it to
# tests/data/fuzz_regressions/ (it becomes a test) and fix the bug.
set -euo pipefail
cd "$(dirname "$0")/.."
total="${1:-60}"
mapfile -t targets < <(find build-fuzz/bin -maxdepth 1 -type f -name 'fuzz_*' -perm -u+x | sort)
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no targets in build-fuzz/bin (cmake --build --preset fuzz)" >&2; exit 1; }
per=$(( total / ${#targets[@]} ))
[ "$per" -ge 1 ] || per=1
rc=0
for t in "${targets[@]}"; do
  name="$(basename "$t")"; short="${name#fuzz_}"
  work="build-fuzz/corpus/$short"; crashes="build-fuzz/crashes/$short"
  mkdir -p "$work" "$crashes"
  dict=(); [ -f "fuzz/$short.dict" ] && dict=(-dict="fuzz/$short.dict")
  echo "fuzz: $name for $per s"
  if ! "$t" "${dict[@]}" -max_total_time="$per" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "fuzz/corpus/$short" 2>"build-fuzz/$name.log"; then
    tail -40 "build-fuzz/$name.log" >&2
    echo "fuzz: $name FAILED; the input is in $crashes/" >&2
    rc=1
  else
    grep -E "stat::number_of_executed_units|Done" "build-fuzz/$name.log" | tail -2
  fi
done
exit $rc
