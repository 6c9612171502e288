#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds the release preset.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
# ccache keys on paths relative to the checkout: a second clone (CI's) reuses the first's cache.
export CCACHE_BASEDIR="$PWD"
if [[ ! -f build/release/build.ninja ]]; then
  cmake --preset release >/dev/null
fi
cmake --build --preset release -- -j"$(nproc)"
