#!/usr/bin/env bash
# One fuzz target's CI run: every regression input it ever crashed on (tests/fuzz/regressions/
# NAME/, kept forever) must now pass, then a time-bounded run from the seeds (a fixed seed:
# the same mutations each time). A new crash fails the test and names the file libFuzzer wrote;
# copy it into the regressions folder with the fix.
# Usage: run_fuzz.sh BINARY NAME SECONDS WORK_DIR [libFuzzer options and seed folders...]
set -euo pipefail
binary="$1" name="$2" seconds="$3" work="$4"
shift 4
here="$(cd "$(dirname "$0")" && pwd)"
regressions=("$here/regressions/$name"/*)
if [ -e "${regressions[0]}" ]; then
  "$binary" "${regressions[@]}" 2>&1 | tail -3
fi
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
"$binary" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$@" 2>"$work/log" || {
  tail -40 "$work/log"
  echo "$name: the fuzzer found a failure: $(ls "$work/artifacts" | head -3) in $work/artifacts (add it to tests/fuzz/regressions/$name/)"
  exit 1
}
grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/log" | tr '\n' ' '
echo "$name: no failure in $seconds s from the seeds ($(ls "$work/corpus" | wc -l) corpus inputs)"
