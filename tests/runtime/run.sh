#!/usr/bin/env bash
# The three.js runtime (runtime/three) in a real browser: Debian's chromium, headless with
# software GL (SwiftShader), driven by puppeteer-core, renders each preset through the runtime
# into a float render target and check_runtime.mjs compares it with `aoas sample` of the same
# style and tier. three and puppeteer-core (pinned by tests/runtime/package-lock.json) are
# installed with `npm ci` into a cache folder in the build tree, only when the lockfile changes.
# Skips (exit 77) only when no chromium is installed; fails with a message on anything else.
# Usage: AOAS=<aoas binary> run.sh <source dir> <cache dir>
set -euo pipefail
src="$1"
cache="$2"
shift 2
here="$src/tests/runtime"
: "${AOAS:?set AOAS to the aoas binary}"
source "$src/tests/require_node.sh"
require_node runtime_browser
browser="${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}"
if [ -z "$browser" ]; then
  echo "runtime_browser: SKIP: no chromium installed (Debian: apt-get install chromium; scripts/install-deps.sh installs it)" >&2
  exit 77
fi
stamp="$cache/.installed-package-lock.json"
if ! cmp -s "$here/package-lock.json" "$stamp" || [ ! -f "$cache/node_modules/three/package.json" ] \
   || [ ! -f "$cache/node_modules/puppeteer-core/package.json" ]; then
  mkdir -p "$cache"
  rm -f "$stamp"
  cp "$here/package.json" "$here/package-lock.json" "$cache/"
  if ! PUPPETEER_SKIP_DOWNLOAD=1 npm ci --prefix "$cache" --no-audit --no-fund --loglevel=error >&2; then
    echo "runtime_browser: FAIL: npm ci could not install tests/runtime/package-lock.json into $cache" \
         "(is the npm registry reachable?)" >&2
    exit 1
  fi
  cp "$here/package-lock.json" "$stamp"
fi
# The runtime's generated sources, from this checkout's shaders/ and schema.
node "$src/runtime/three/scripts/build.mjs" "$cache/generated" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
CHROMIUM="$browser" node "$here/check_runtime.mjs" "$src" "$cache" "$work" "$@"
