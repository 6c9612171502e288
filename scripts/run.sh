#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job.
# Extra arguments are passed to the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
mkdir -p out
exec ./build/release/src/app/omninav render --world corridor_20m --pose 0,0,90 --out out/corridor_20m.png "$@"
