#!/usr/bin/env bash
# The sanitized build's leak check hides Mesa's driver and nothing else: a GPU process with no
# leak of its own exits 0 with no report; the same process leaking one block of its own fails
# with a report that names the function that leaked.
# Usage: leak_probe_test.sh PROBE_BINARY
set -uo pipefail
probe="$1"
out=$("$probe" 2>&1); rc=$?
if [ "$rc" -ne 0 ] || [[ "$out" == *"LeakSanitizer"* ]]; then
  echo "FAIL: a GPU process without a leak of its own failed (rc $rc):"; echo "$out"; exit 1
fi
out=$("$probe" leak 2>&1); rc=$?
if [ "$rc" -eq 0 ] || [[ "$out" != *"Direct leak of 28 byte(s)"* ]] || [[ "$out" != *"leakOnPurpose"* ]]; then
  echo "FAIL: the project's own leak was not reported (rc $rc):"; echo "$out"; exit 1
fi
if [[ "$out" == *"swrast_dri"* ]]; then
  echo "FAIL: Mesa's driver's blocks were reported:"; echo "$out"; exit 1
fi
echo "leak check: Mesa's driver suppressed, the probe's own 28-byte leak reported in leakOnPurpose"
