#!/usr/bin/env bash
# The installed package from outside the tree: `cmake --install` the build into a temporary
# prefix, build examples/consumer against it with find_package(omninav), and check that its
# unproject agrees with `omninav camera unproject` to 1e-9 and that its process_leg gives the
# motion `omninav process` gives on the same rendered leg.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log"
for f in lib/cmake/omninav/omninavConfig.cmake include/omninav/camera/camera.h bin/omninav \
         share/omninav/worlds/corridor_20m.yaml share/omninav/calib/default.yaml; do
  [[ -e "$prefix/$f" ]] || { echo "FAIL: the install has no $f" >&2; exit 1; }
done
cli=$prefix/bin/omninav

# The installed Python module imports from the prefix alone (Debian's python3, where numpy is).
if [[ -d "$prefix/lib/python3/dist-packages/omninav" ]]; then
  ray=$(cd "$tmp" && PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    'import numpy, omninav; print(omninav.load_calibration("default").camera.unproject(numpy.array([[100.0, 200.0]]))[0, 0])')
  theirs=$("$cli" camera unproject --pixel 100,200 | cut -d' ' -f1)
  awk -v a="$ray" -v b="$theirs" 'BEGIN { d = a - b; if (d < 0) d = -d; if (d > 1e-9) {
    print "FAIL: the installed Python module: " a " vs " b > "/dev/stderr"; exit 1 } }'
  echo "python: the installed module imports and agrees with the CLI"
fi

cmake -S "$src/examples/consumer" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" >"$tmp/configure.log" ||
  { cat "$tmp/configure.log" >&2; exit 1; }
cmake --build "$tmp/build" >"$tmp/build.log" || { cat "$tmp/build.log" >&2; exit 1; }
consumer=$tmp/build/omninav_consumer

# The same rays as the CLI, to 1e-9, for every camera model; invalid where the CLI says invalid.
for calib in default mei_640x480 ocam_1024x768 "$src/calib/mei_1280x960.yaml"; do
  for pixel in "100 200" "320 240" "400.25 300.5" "0 0" "5 470"; do
    set -- $pixel
    ours=$("$consumer" unproject "$calib" "$1" "$2" || true)
    theirs=$("$cli" camera unproject --calib "$calib" --pixel "$1,$2")
    if [[ "$theirs" == invalid || "$ours" == invalid ]]; then
      [[ "$ours" == "$theirs" ]] || { echo "FAIL: $calib ($1,$2): '$ours' vs '$theirs'" >&2; exit 1; }
      continue
    fi
    awk -v a="$ours" -v b="$theirs" -v what="$calib ($1,$2)" 'BEGIN {
      n = split(a, x, " "); m = split(b, y, " ");
      if (n != 3 || m != 3) { print "FAIL: " what ": " a " vs " b > "/dev/stderr"; exit 1 }
      for (i = 1; i <= 3; ++i) { d = x[i] - y[i]; if (d < 0) d = -d;
        if (d > 1e-9) { print "FAIL: " what ": " a " vs " b > "/dev/stderr"; exit 1 } } }'
  done
done
echo "unproject: the consumer agrees with omninav camera unproject"

# One rendered leg (1.25 m down corridor_20m, 8 images) through both.
for i in 0 1 2 3 4 5 6 7; do
  awk -v i="$i" 'BEGIN { printf "0,%.6f,90\n", 1.25 * i / 7 }'
done >"$tmp/poses.csv"
"$cli" render --world corridor_20m --poses "$tmp/poses.csv" --out "$tmp/leg" >/dev/null
"$cli" process --images "$tmp/leg" --distance 1.25 --out "$tmp/process" >/dev/null
"$consumer" process default "$tmp/leg" 1.25 >"$tmp/consumer.txt"
grep -q '^status ok$' "$tmp/consumer.txt" || { cat "$tmp/consumer.txt" >&2; exit 1; }
python3 - "$tmp/consumer.txt" "$tmp/process/motion.json" <<'PY'
import json, sys
lines = dict(l.split(" ", 1) for l in open(sys.argv[1]).read().splitlines())
motion = json.load(open(sys.argv[2]))
ours = [float(v) for v in lines["t"].split()]
theirs = motion["frames"][-1]["t"]
assert motion["status"] == "ok", motion["status"]
diff = max(abs(a - b) for a, b in zip(ours, theirs))
assert diff < 1e-9, f"consumer t {ours} vs omninav process {theirs}"
print(f"process: the consumer's last translation agrees with omninav process ({diff:.1e} m)")
PY
