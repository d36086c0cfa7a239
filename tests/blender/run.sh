#!/usr/bin/env bash
# A real consumer of `aoas export --target blender`: Debian's Blender renders, headless with
# Cycles on the CPU, a tiny view towards the style's sun with our EXR as the World's Environment
# Texture (check_blender.py has the checks). Skipped (exit 77) only where blender is not installed
# (scripts/install-deps.sh installs it).
# Usage: AOAS=<aoas binary> run.sh <source dir>
set -euo pipefail
src="$1"
: "${AOAS:?set AOAS to the aoas binary}"
if ! command -v blender >/dev/null; then
  echo "blender_world: SKIP: blender is not installed (Debian: apt-get install blender)" >&2
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/cases"
status=0
# Blender's own chatter goes to a log, shown only on failure; the checks go to the report.
blender -b --factory-startup --python-exit-code 1 --python "$src/tests/blender/check_blender.py" -- \
  "$AOAS" "$work/cases" "$work/report.txt" >"$work/blender.log" 2>&1 || status=$?
[ -f "$work/report.txt" ] && cat "$work/report.txt"
if [ "$status" -ne 0 ]; then
  if [ ! -s "$work/report.txt" ]; then
    echo "blender_world: FAIL: blender exited $status before any check; its log:" >&2
    tail -40 "$work/blender.log" >&2
  fi
  exit 1
fi
