#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds the release preset.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
if [[ ! -f build/release/build.ninja ]]; then
  cmake --preset release >/dev/null
fi
cmake --build --preset release -- -j"$(nproc)"
