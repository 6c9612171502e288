#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs the whole test suite on
# the release build, then the unit_asan tests (and the fuzz cases) under AddressSanitizer and
# UndefinedBehaviorSanitizer (scripts/asan.sh). Arguments go to the release ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
ctest --preset release "$@"
./scripts/asan.sh
