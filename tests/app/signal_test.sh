#!/usr/bin/env bash
# Ctrl-C and kill during a command's writing: the command dies of the signal, and leaves no
# temporary and no directory it made; an earlier run's files stay as they were.
# Usage: signal_test.sh OMNINAV
set -euo pipefail
omninav=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for i in $(seq 0 199); do echo "0,$(awk -v i="$i" 'BEGIN { print 2 + i * 0.05 }'),90"; done \
  >"$tmp/poses.csv"

# Waits until `dir` holds a temporary (the command is writing), then sends `signal`.
interrupt_while_writing() {
  local dir=$1 signal=$2 pid=$3
  for _ in $(seq 1 600); do
    if compgen -G "$dir/.*.tmp*" >/dev/null; then kill "-$signal" "$pid"; return 0; fi
    sleep 0.05
  done
  echo "FAIL: no temporary appeared in $dir" >&2
  return 1
}

for signal in INT TERM; do
  # A directory the command makes: gone.
  out=$tmp/new_$signal
  "$omninav" render --poses "$tmp/poses.csv" --spp 16 --out "$out" 2>/dev/null &
  pid=$!
  interrupt_while_writing "$out" "$signal" "$pid"
  status=0
  wait "$pid" || status=$?
  expected=$((128 + $(kill -l "$signal")))
  [[ $status -eq $expected ]] || { echo "FAIL: $signal: exit $status, not $expected" >&2; exit 1; }
  [[ ! -e "$out" ]] || { echo "FAIL: $signal left $out: $(ls -a "$out")" >&2; exit 1; }

  # An earlier run's folder: as it was, no temporary.
  out=$tmp/old_$signal
  mkdir -p "$out"
  echo "earlier" >"$out/000000.png"
  "$omninav" render --poses "$tmp/poses.csv" --spp 16 --out "$out" 2>/dev/null &
  pid=$!
  interrupt_while_writing "$out" "$signal" "$pid"
  wait "$pid" || true
  [[ "$(ls -A "$out")" == "000000.png" ]] || { echo "FAIL: $signal: $(ls -A "$out")" >&2; exit 1; }
  [[ "$(cat "$out/000000.png")" == "earlier" ]] || { echo "FAIL: $signal: changed" >&2; exit 1; }
  echo "$signal: no temporary, no new directory, the earlier files as they were"
done
