#!/usr/bin/env bash
# The runtime's style reading against hostile pointers and JSON (check_style_pointers.mjs); Node
# only, no browser. Usage: style_pointers_test.sh <source dir>
set -euo pipefail
src="$1"
source "$src/tests/require_node.sh"
require_node runtime_style_pointers
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runtime_copy "$src" "$work"
node "$src/tests/runtime/check_style_pointers.mjs" "$work" "$src"
