#!/usr/bin/env bash
# A real consumer of our files: three.js's HDRLoader, HDRCubeTextureLoader and EXRLoader (npm
# package "three", pinned in tests/threejs/package.json) parse aoas exports in Node, and
# check_loaders.mjs compares what they return with `aoas sample` along the directions three.js
# samples. three is installed on first use into a cache folder in the build tree (never the
# source tree) from the npm registry. Fails, with a message, when node or npm is missing.
# Usage: AOAS=<aoas binary> run.sh <source dir> <cache dir>
set -euo pipefail
src="$1"
cache="$2"
here="$src/tests/threejs"
: "${AOAS:?set AOAS to the aoas binary}"
source "$src/tests/require_node.sh"
require_node threejs_loaders
wanted=$(node -p 'require(process.argv[1]).dependencies.three' "$here/package.json")
installed=$(node -p 'require(process.argv[1]).version' "$cache/node_modules/three/package.json" 2>/dev/null || true)
if [ "$installed" != "$wanted" ]; then
  mkdir -p "$cache"
  cp "$here/package.json" "$cache/package.json"
  if ! npm install --prefix "$cache" --no-audit --no-fund --loglevel=error >&2; then
    echo "threejs_loaders: FAIL: npm could not install three@$wanted into $cache (is the npm registry reachable?)" >&2
    exit 1
  fi
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
node "$here/check_loaders.mjs" "$src" "$cache" "$work"
