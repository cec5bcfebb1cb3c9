"""A seed sweep over generated worlds: how the plan's cost falls with the planning time (anytime).

For each of a few generated worlds (``da_tpp.generate``, the paper's cluttered and structured kinds), plan
with each wall-clock budget and each seed, and plot the plan's total cost against the budget: the median
over the seeds, and the range, relative to the cheapest plan found for that world. Run it from the
repository's root::

    python python/examples/sweep.py --out python/examples/sweep.svg

matplotlib is optional (``pip install matplotlib``); without it the table is printed and no figure drawn.
"""

from __future__ import annotations

import argparse
import statistics
from typing import Dict, List, Tuple

import da_tpp

WORLDS = [
    ("cluttered", dict(size=60.0, landmarks=8, seed=11)),
    ("cluttered", dict(size=100.0, landmarks=10, seed=12)),
    ("structured", dict(size=60.0, landmarks=8, seed=13)),
]


def sweep(budgets: List[float], seeds: List[int]) -> Dict[str, List[Tuple[float, List[float]]]]:
    """For every world, ``(budget, [total cost per seed])`` rows; infeasible plans are left out."""
    results: Dict[str, List[Tuple[float, List[float]]]] = {}
    for kind, params in WORLDS:
        world = da_tpp.generate(kind, **params)
        rows = []
        for budget in budgets:
            costs = []
            for seed in seeds:
                plan = da_tpp.plan(world, time=budget, seed=seed, check=False)
                if plan.feasible:
                    costs.append(plan.total_cost)
            rows.append((budget, costs))
            shown = f"{statistics.median(costs):10.1f}" if costs else "         -"
            print(f"{world.name:24s} {budget:5.2f} s  median cost {shown}  ({len(costs)}/{len(seeds)} feasible)")
        results[world.name] = rows
    return results


def plot(results: Dict[str, List[Tuple[float, List[float]]]], out: str, seeds: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for name, rows in results.items():
        best = min(c for _, costs in rows for c in costs)
        xs = [b for b, costs in rows if costs]
        med = [statistics.median(costs) / best for _, costs in rows if costs]
        lo = [min(costs) / best for _, costs in rows if costs]
        hi = [max(costs) / best for _, costs in rows if costs]
        (line,) = ax.plot(xs, med, marker="o", label=name)
        ax.fill_between(xs, lo, hi, alpha=0.2, color=line.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("planning time budget (s, wall clock)")
    ax.set_ylabel("plan cost / cheapest found")
    ax.set_title(f"Plan cost against time (median, range over {seeds} seeds)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out)
    print(f"wrote {out}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budgets", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.5, 1.0])
    parser.add_argument("--seeds", type=int, default=5, help="seeds 1..N per world and budget")
    parser.add_argument("--out", default="sweep.svg", help="the figure (SVG or PNG)")
    args = parser.parse_args()
    results = sweep(args.budgets, list(range(1, args.seeds + 1)))
    try:
        plot(results, args.out, args.seeds)
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)")


if __name__ == "__main__":
    main()
