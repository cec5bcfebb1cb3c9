#!/usr/bin/env python3
"""Median latency of the local corrections and global re-plannings of `da-tpp simulate` over seeds.

Usage: scripts/sim-latency.py [--seeds N] [--bin PATH] WORLD.toml...

Runs `da-tpp simulate WORLD --seed K --trace T.json` for K = 1..N (default 10) and prints, per world, the
median (and count) of `latency_s` over the `local_correction` and `global_replan` events, the collisions
the traces count, and the median wall time of a whole run. Build the binary first (`cargo build --release`).
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("worlds", nargs="+")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--bin", default="target/release/da-tpp")
    args = ap.parse_args()
    print("| world | local correction: median (events) | global re-planning: median (events) | collisions | whole run (wall) |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for world in args.worlds:
        local, glob, walls, collisions = [], [], [], 0
        for seed in range(1, args.seeds + 1):
            with tempfile.TemporaryDirectory() as tmp:
                trace = Path(tmp) / "trace.json"
                t0 = time.monotonic()
                run = subprocess.run(
                    [args.bin, "simulate", world, "--seed", str(seed), "--trace", str(trace)],
                    capture_output=True,
                    text=True,
                )
                walls.append(time.monotonic() - t0)
                if run.returncode not in (0, 3):
                    print(f"{world} seed {seed}: exit {run.returncode}: {run.stderr.strip()}", file=sys.stderr)
                    return 1
                record = json.loads(trace.read_text())
                collisions += int(record.get("collisions", 0))
                events = record["events"]
                for e in events:
                    if e.get("kind") == "local_correction" and e.get("latency_s") is not None:
                        local.append(e["latency_s"])
                    elif e.get("kind") == "global_replan" and e.get("latency_s") is not None:
                        glob.append(e["latency_s"])

        def cell(xs):
            return f"{statistics.median(xs) * 1e3:,.0f} ms ({len(xs)})" if xs else "- (0)"

        print(f"| `{world}` | {cell(local)} | {cell(glob)} | {collisions} | {statistics.median(walls):.2f} s |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
