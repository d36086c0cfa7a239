#!/usr/bin/env bash
# A real consumer of our files: Babylon.js's own code (npm @babylonjs/core, with pngjs to decode
# PNG; exact versions pinned by tests/babylon/package-lock.json) loads aoas --target babylon
# exports in Node on a NullEngine: CubeTexture with the six _px.._nz.png faces and HDRCubeTexture
# with the equirect .hdr. check_babylon.mjs checks which file Babylon puts on which GL cube face
# and that the sun lands on the face and texel the GL cube lookup of the sun's direction (in
# Babylon's axes) reads. The packages are installed with `npm ci` into a cache folder in the
# build tree (never the source tree) from the npm registry, again only when the lockfile changes.
# Fails, with a message, when node or npm is missing.
# Usage: AOAS=<aoas binary> run.sh <source dir> <cache dir>
set -euo pipefail
src="$1"
cache="$2"
here="$src/tests/babylon"
: "${AOAS:?set AOAS to the aoas binary}"
source "$src/tests/require_node.sh"
require_node babylon_loaders
# The lockfile the cache was last installed from; install again when ours differs or the
# install is incomplete.
stamp="$cache/.installed-package-lock.json"
if ! cmp -s "$here/package-lock.json" "$stamp" \
   || [ ! -f "$cache/node_modules/@babylonjs/core/package.json" ] \
   || [ ! -f "$cache/node_modules/pngjs/package.json" ]; then
  mkdir -p "$cache"
  rm -f "$stamp"
  cp "$here/package.json" "$here/package-lock.json" "$cache/"
  if ! npm ci --prefix "$cache" --no-audit --no-fund --loglevel=error >&2; then
    echo "babylon_loaders: FAIL: npm ci could not install tests/babylon/package-lock.json into $cache" \
         "(is the npm registry reachable?)" >&2
    exit 1
  fi
  cp "$here/package-lock.json" "$stamp"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
node "$here/check_babylon.mjs" "$src" "$cache" "$work"
