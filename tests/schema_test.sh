#!/usr/bin/env bash
# Validates the style presets against styles/aoas-style.schema.json with ajv (tests/schema_check.mjs).
# ajv is installed, pinned, into a cache folder outside the source tree on first use, from the
# npm registry. Exits 77 (CTest: skipped) when node or npm is missing.
# Usage: schema_test.sh <source dir> <cache dir>
set -euo pipefail
src="$1"
cache="$2"
ajv_version=8.20.0
for tool in node npm; do
  if ! command -v "$tool" >/dev/null; then
    echo "schema test skipped: $tool is not installed (Debian: apt-get install nodejs npm)" >&2
    exit 77
  fi
done
installed=$(node -p 'require(process.argv[1]).version' "$cache/node_modules/ajv/package.json" 2>/dev/null || true)
if [ "$installed" != "$ajv_version" ]; then
  mkdir -p "$cache"
  npm install --prefix "$cache" --no-audit --no-fund --loglevel=error "ajv@$ajv_version"
fi
exec node "$src/tests/schema_check.mjs" "$src" "$cache"
