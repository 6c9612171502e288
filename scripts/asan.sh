#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (preset asan: -O1, with
# float-cast-overflow, every report fatal). By default the tests labelled `unit_asan` (the modules
# below the pipeline and the fuzz cases: what CI runs); --all builds and runs every unit test
# (labels unit and unit_asan).
set -euo pipefail
cd "$(dirname "$0")/.."
label=unit_asan
[[ "${1:-}" == "--all" ]] && label=unit
./scripts/deps.sh
# ccache keys on paths relative to the checkout: a second clone (CI's) reuses the first's cache.
export CCACHE_BASEDIR="$PWD"
[[ -f build/asan/build.ninja ]] || cmake --preset asan >/dev/null
# Build only what the selected tests run (the <label>_tests target: tests/CMakeLists.txt).
targets=("${label}_tests")
[[ "$label" == unit ]] && targets+=(unit_asan_tests)
cmake --build build/asan --target "${targets[@]}" -- -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
pattern="^unit_asan$"
[[ "$label" == unit ]] && pattern="^unit"
ctest --test-dir build/asan -L "$pattern" --output-on-failure --no-tests=error -j"$(nproc)"
