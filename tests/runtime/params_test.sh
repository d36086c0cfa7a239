#!/usr/bin/env bash
# The runtime's host packing against `aoas params` on seeded random styles (check_params.mjs);
# Node only, no browser. Usage: AOAS=<aoas binary> params_test.sh <source dir> [count] [seed]
set -euo pipefail
src="$1"
: "${AOAS:?set AOAS to the aoas binary}"
source "$src/tests/require_node.sh"
require_node runtime_params
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runtime_copy "$src" "$work"
node "$src/tests/runtime/check_params.mjs" "$work" "${2:-60}" "${3:-1}"
