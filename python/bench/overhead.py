"""The overhead of the Python package (not a test: run it by hand on a quiet machine; it prints medians).

1. ``da_tpp.paths`` on a fixture against the command line's wall time, at equal ``--iterations``: the
   process ``da-tpp paths F --json --iterations N`` (start, load, plan, print) against, in this process,
   ``World.load(F)`` then ``da_tpp.paths(world, iterations=N)`` (load, plan, JSON to arrays). Target:
   within 2%.
2. ``world.clearance`` of 10^6 points against a Python loop over shapely (``pip install shapely``) on the
   same world: the exact distance to the union of the obstacles and to the bounds, minus the radius.
   Target: at least 50x faster.
3. Ctrl-C: from SIGINT to ``KeyboardInterrupt`` out of a long ``da_tpp.plan``. Target: within 0.1 s.

    python python/bench/overhead.py [--bin target/release/da-tpp] [--fixture fixtures/cluttered-50.toml]
"""

from __future__ import annotations

import argparse

import os
import signal
import statistics
import subprocess
import threading
import time
from pathlib import Path

import numpy as np

import da_tpp

REPO = Path(__file__).resolve().parents[2]


def paths_overhead(binary: str, fixture: str, iterations: int, runs: int) -> None:
    import resource

    cli, py, cli_cpu, py_cpu = [], [], [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run([binary, "paths", fixture, "--json", "--iterations", str(iterations)], check=True,
                       stdout=subprocess.DEVNULL)
        cli.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cli_cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        c, t = time.process_time(), time.perf_counter()
        da_tpp.paths(da_tpp.World.load(fixture), iterations=iterations)
        py.append(time.perf_counter() - t)
        py_cpu.append(time.process_time() - c)
    print(f"paths {Path(fixture).name} --iterations {iterations}, {runs} runs each (alternating):")
    for what, a, b in (("wall", cli, py), ("CPU", cli_cpu, py_cpu)):
        c, p = statistics.median(a), statistics.median(b)
        print(f"  {what:4s} CLI median {c:.3f} s (min {min(a):.3f}, max {max(a):.3f}); Python median {p:.3f} s "
              f"(min {min(b):.3f}, max {max(b):.3f}); Python / CLI = {p / c:.4f} ({(p / c - 1) * 100:+.2f}%)")
    print("  target: within 2% (wall)")


def world_of_shapes(seed: int, count: int):
    """A 100 x 100 m world of ``count`` random rectangles and circles: its TOML and the shapes."""
    rng = np.random.default_rng(seed)
    rects, circles, lines = [], [], ["[bounds]", "min = [0.0, 0.0]", "max = [100.0, 100.0]", "[robot]",
                                     "radius = 0.5"]
    for k in range(count):
        x, y = (float(v) for v in rng.uniform(10, 90, size=2))
        if k % 2 == 0:
            w, h = (float(v) for v in rng.uniform(1, 6, size=2))
            rects.append((x, y, x + w, y + h))
            lines += ["[[obstacles]]", 'shape = "rect"', f"min = [{x!r}, {y!r}]", f"max = [{x + w!r}, {y + h!r}]"]
        else:
            r = float(rng.uniform(0.5, 3))
            circles.append((x, y, r))
            lines += ["[[obstacles]]", 'shape = "circle"', f"center = [{x!r}, {y!r}]", f"radius = {r!r}"]
    lines += ["[[landmarks]]", 'name = "base"', "at = [2.0, 2.0]", "[mission]", 'start = "base"']
    return "\n".join(lines) + "\n", rects, circles


def clearance_speed(points: int, loop_points: int) -> None:
    import shapely
    from shapely.geometry import LinearRing, Point, box

    text, rects, circles = world_of_shapes(7, 40)
    world = da_tpp.World.from_toml(text)
    rng = np.random.default_rng(3)
    pts = rng.uniform(0, 100, size=(points, 2))
    ours = []
    for _ in range(5):
        t = time.perf_counter()
        got = world.clearance(pts)
        ours.append(time.perf_counter() - t)
    obstacles = shapely.union_all([box(*r) for r in rects] + [Point(x, y).buffer(r, 256) for x, y, r in circles])
    walls = LinearRing([(0, 0), (100, 0), (100, 100), (0, 100)])
    n = min(loop_points, points)
    t = time.perf_counter()
    loop = [min(Point(x, y).distance(obstacles), Point(x, y).distance(walls)) - 0.5 for x, y in pts[:n].tolist()]
    theirs = (time.perf_counter() - t) * points / n
    outside = got[:n] > 0  # shapely's distance is 0 inside an obstacle; compare the free points
    diff = float(np.max(np.abs(got[:n][outside] - np.array(loop)[outside])))
    o = statistics.median(ours)
    print(f"clearance of {points} points, 40 obstacles (5 runs; shapely loop over {n} points"
          f"{'' if n == points else ', scaled'}):")
    print(f"  da_tpp  median {o:.4f} s ({o / points * 1e9:.0f} ns/point, {os.cpu_count()} cores)")
    print(f"  shapely loop  {theirs:.2f} s ({theirs / points * 1e6:.2f} us/point)")
    print(f"  speed-up {theirs / o:.0f}x (target >= 50x); largest difference on free points {diff:.2e} m"
          " (shapely's circles are 1024-gons)")


def ctrl_c_latency(fixture: str, runs: int) -> None:
    world = da_tpp.World.load(fixture)
    latencies = []
    for k in range(runs):
        sent = []

        def interrupt() -> None:
            time.sleep(0.3 + 0.037 * k)
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)

        threading.Thread(target=interrupt).start()
        try:
            da_tpp.plan(world, time=60.0)
        except KeyboardInterrupt:
            latencies.append(time.perf_counter() - sent[0])
    m = statistics.median(latencies)
    print(f"Ctrl-C in plan --time 60 ({runs} runs): median {m * 1000:.1f} ms, max {max(latencies) * 1000:.1f} ms"
          " (target within 100 ms)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=str(REPO / "target" / "release" / "da-tpp"))
    parser.add_argument("--fixture", default=str(REPO / "fixtures" / "cluttered-100.toml"))
    parser.add_argument("--iterations", type=int, default=60000)
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--loop-points", type=int, default=1_000_000,
                        help="points of the shapely loop (fewer: its time is scaled to --points)")
    parser.add_argument("--only", choices=["paths", "clearance", "ctrl-c"], help="run one of the three")
    args = parser.parse_args()
    print(f"load: {os.getloadavg()}")
    if args.only in (None, "paths"):
        paths_overhead(args.bin, args.fixture, args.iterations, args.runs)
    if args.only in (None, "clearance"):
        clearance_speed(args.points, args.loop_points)
    if args.only in (None, "ctrl-c"):
        ctrl_c_latency(args.fixture, 10)
    print(f"load: {os.getloadavg()}")



if __name__ == "__main__":
    main()
