# Sourced by the tests that run a real JavaScript consumer (threejs/run.sh, babylon/run.sh, the runtime's):
# require_node NAME exits 1 with one clear line when node or npm is missing or Node is older
# than 18.
require_node() {
  local name="$1" tool
  for tool in node npm; do
    if ! command -v "$tool" >/dev/null; then
      echo "$name: FAIL: $tool is not installed; this test needs Node.js 18+ and npm" \
           "(Debian: apt-get install nodejs npm; scripts/install-deps.sh installs them)" >&2
      exit 1
    fi
  done
  if ! node -e 'process.exit(Number(process.versions.node.split(".")[0]) >= 18 ? 0 : 1)'; then
    echo "$name: FAIL: Node.js $(node --version) is too old (18+ needed)" >&2
    exit 1
  fi
}

# runtime_copy SRC DIR: the three.js runtime of the checkout SRC as a page loads it, its sources
# in DIR/src and what its build script generates from shaders/ and the schema in DIR/generated.
runtime_copy() {
  mkdir -p "$2/src"
  cp "$1"/runtime/three/src/*.js "$2/src/"
  node "$1/runtime/three/scripts/build.mjs" "$2/generated" >/dev/null
}
