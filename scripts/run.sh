#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job: renders
# what the robot's camera sees in the default corridor, then one forward leg of 10 images over
# 1.25 m, and runs the perception pipeline on it (motion, 3-D edges, planes, heading decision).
# Outputs go to out/. (The closed-loop robot run joins here when `omninav run` exists.)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
bin=./build/release/src/app/omninav
mkdir -p out
"$bin" render --world corridor_20m --pose 0,0,90 --out out/corridor_20m.png
{
  echo "x,y,heading_deg"
  for k in 0 1 2 3 4 5 6 7 8 9; do
    awk -v k="$k" 'BEGIN { printf "%.4f,%.4f,%.3f\n", 0.1, 4 + 1.25 * k / 9, 90 + 0.05 * k }'
  done
} > out/leg_poses.csv
"$bin" render --world corridor_20m --poses out/leg_poses.csv --out out/leg
"$bin" process --images out/leg --distance 1.25 --out out/leg_result "$@"
