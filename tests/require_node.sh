# Sourced by the tests that run a real JavaScript consumer (threejs/run.sh, babylon/run.sh):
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
