# Shared by the end-to-end test scripts: a scratch folder removed on exit, pass/fail
# counters, and the closing "N passed, N failed" line (the exit status follows it).
set -uo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
