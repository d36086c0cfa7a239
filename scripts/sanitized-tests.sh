#!/usr/bin/env bash
# The sanitized build and its tests (docs/reliability.md): everything built by clang
# with AddressSanitizer + UndefinedBehaviorSanitizer (and the libFuzzer targets), then the unit
# suites, the command-line tests (the aoas binary under the sanitizers) and the fuzzers, each
# for a fixed time. Any sanitizer report fails its test. The tests that drive other programs
# (the browser, Blender, three.js, Babylon, glslang) run in the main build only.
# Usage: bash scripts/sanitized-tests.sh [build folder, default build-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build-sanitize}"
CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DAOAS_SANITIZE=ON -DAOAS_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
cmake --build "$dir" --target aoas aoas_core_tests aoas_export_tests aoas_editor_tests \
  aoas_fuzz_style aoas_fuzz_editor_files aoas_fuzz_dict aoas_leak_probe
# Two GPU-against-CPU comparisons are left to the main build: they draw every patterned preset
# and random styles on both backends, which takes 4 minutes under the sanitizers; the same
# CPU code runs here in the pattern, cloud-layer and CPU property tests.
ctest --test-dir "$dir" -j2 -L 'unit|cli|fuzz' --output-on-failure \
  -E 'agree on the presets with ambiguity or clouds|accepts is finite and non-negative on the GPU'
