#!/usr/bin/env python3
"""Compares two `omninav eval` output folders stop for stop: the same runs (world, method, seed)
must have the same stops (true and estimated poses, decisions, rules, edge point counts, every
per-stop field but the timings). Used to show that a refactoring changed no behaviour:

    omninav-before eval --worlds W --seeds 1 --method full,seeds --out A
    omninav-after  eval --worlds W --seeds 1 --method full,seeds --out B
    scripts/compare_runs.py A B

Exit status 0 when every run matches, 1 otherwise (the first differences are printed)."""
import json
import math
import sys
from pathlib import Path

TIMING_KEYS = {"timings_ms", "latency_ms", "wall_time_s"}


def differences(a, b, path=""):
    """Yields (path, a, b) for every leaf that differs (numbers within 1e-9 relative)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in TIMING_KEYS:
                continue
            if k not in a or k not in b:
                yield (f"{path}.{k}", a.get(k, "<missing>"), b.get(k, "<missing>"))
            else:
                yield from differences(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield (f"{path}[len]", len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{path}[{i}]")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
            yield (path, a, b)
    elif a != b:
        yield (path, a, b)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: compare_runs.py BEFORE_DIR AFTER_DIR")
    before, after = Path(sys.argv[1]) / "runs", Path(sys.argv[2]) / "runs"
    runs_a = {p.parent.name: p for p in before.glob("*/run.json")}
    runs_b = {p.parent.name: p for p in after.glob("*/run.json")}
    if not runs_a or set(runs_a) != set(runs_b):
        print(f"runs differ: only before {sorted(set(runs_a) - set(runs_b))}, "
              f"only after {sorted(set(runs_b) - set(runs_a))}")
        return 1
    bad = 0
    stops = 0
    for name in sorted(runs_a):
        a = json.loads(runs_a[name].read_text())
        b = json.loads(runs_b[name].read_text())
        stops += len(a["per_stop"])
        # The options echo may name options differently; the behaviour is what is compared.
        a.pop("options", None)
        b.pop("options", None)
        diff = list(differences(a, b))
        if diff:
            bad += 1
            print(f"{name}: {len(diff)} differences, first: {diff[:3]}")
    print(f"{len(runs_a)} runs, {stops} stops: {len(runs_a) - bad} the same, {bad} different")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
