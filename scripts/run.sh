#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job: the
# simulated robot drives the default corridor (corridor_20m) with nothing but images, the
# calibration and odometry, and writes its report (run.json, topview.png, map.ply) to out/run.
# Extra arguments go to `omninav run` (e.g. --seed 3, --world corner).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
bin=./build/release/src/app/omninav
mkdir -p out
"$bin" render --world corridor_20m --pose 0,0,90 --out out/corridor_20m.png
exec "$bin" run --world corridor_20m --out out/run "$@"
