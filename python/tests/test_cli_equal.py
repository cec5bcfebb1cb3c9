"""The package answers what the command line prints, byte for byte (time fields aside), at equal seed
and --iterations: plan, paths, task, simulate, cost, validate and generate."""

from __future__ import annotations

import json

import numpy as np
import pytest

import da_tpp
from conftest import FIXTURES, run_cli, without_times

CASES = [("warehouse.toml", 3000, 1), ("small-obstacle.toml", 1500, 7), ("office.toml", 2000, 2)]


@pytest.mark.parametrize("name,iterations,seed", CASES)
def test_plan_json_is_the_cli_s(name: str, iterations: int, seed: int) -> None:
    world = da_tpp.World.load(FIXTURES / name)
    plan = da_tpp.plan(world, iterations=iterations, seed=seed, check=False)
    code, out, err = run_cli("plan", str(FIXTURES / name), "--json", "--iterations", str(iterations), "--seed", str(seed))
    assert code == plan.exit_code, err
    assert without_times(plan.to_json()) == without_times(out)
    assert plan.total_cost == pytest.approx(sum(m["cost"] for m in plan.moves), rel=1e-12)
    if plan.moves:
        first = plan.moves[0]["path"]
        assert first.dtype == np.float64 and first.shape[1] == 2
        assert tuple(first[0]) == tuple(dict((lm.name, lm.at) for lm in world.landmarks)[plan.order[0]])


@pytest.mark.parametrize("name,iterations,seed", CASES[:2])
def test_paths_json_is_the_cli_s(name: str, iterations: int, seed: int) -> None:
    world = da_tpp.World.load(FIXTURES / name)
    paths = da_tpp.paths(world, iterations=iterations, seed=seed)
    code, out, err = run_cli("paths", str(FIXTURES / name), "--json", "--iterations", str(iterations), "--seed", str(seed))
    assert code == 0, err
    assert without_times(paths.to_json()) == without_times(out)
    n = len(world.landmarks)
    assert paths.costs.shape == (n, n) and np.array_equal(paths.costs, paths.costs.T, equal_nan=True)
    for pair in json.loads(out)["pairs"]:
        a, b = pair["from"], pair["to"]
        p = paths.path(a, b)
        if pair["path"] is None:
            assert p is None
            continue
        assert np.array_equal(p, np.array(pair["path"]))
        assert np.array_equal(paths.path(b, a), p[::-1])
        assert world.cost(p).cost == pair["cost"]


def test_task_json_is_the_cli_s(tmp_path) -> None:
    rng = np.random.default_rng(5)
    costs = rng.uniform(1.0, 20.0, size=(7, 7))
    np.fill_diagonal(costs, 0.0)
    costs[2, 5] = np.nan
    costs[5, 2] = np.inf
    names = ["base", "a", "b", "c", "d", "e", "f"]
    tasks = {"a": ["pick"], "c": ["drop", "scan"], "f": ["pick"]}
    result = da_tpp.task(costs, names, goal="base", tasks=tasks, seed=3)
    problem = {
        "landmarks": names,
        "costs": [[None if not np.isfinite(c) else float(c) for c in row] for row in costs],
        "start": "base",
        "goal": "base",
        "tasks": tasks,
    }
    f = tmp_path / "problem.json"
    f.write_text(json.dumps(problem))
    code, out, err = run_cli("task", str(f), "--seed", "3")
    assert code == 0, err
    assert without_times(result.to_json()) == without_times(out.rstrip("\n"))
    assert result.order[0] == "base" and result.order[-1] == "base"
    assert set(result.tasks) == {("pick", "a"), ("drop", "c"), ("scan", "c"), ("pick", "f")}


# A 2 m box the map does not show on the straight way out (the crate's doc example): the run detects it,
# corrects locally and re-plans, in a second or two.
BOX = """
[bounds]
min = [0.0, 0.0]
max = [40.0, 12.0]
[[obstacles]]
shape = "rect"
min = [19.0, 5.0]
max = [21.0, 7.0]
known = false
[[landmarks]]
name = "base"
at = [3.0, 6.0]
[[landmarks]]
name = "a"
at = [37.0, 6.0]
tasks = ["inspect"]
[mission]
start = "base"
goal = "base"
"""


def test_simulate_trace_is_the_cli_s(tmp_path) -> None:
    world_file = tmp_path / "box.toml"
    world_file.write_text(BOX)
    trace = da_tpp.simulate(da_tpp.World.load(world_file), iterations=2000, seed=1, anytime_rate=100)
    out_file = tmp_path / "trace.json"
    code, _, err = run_cli("simulate", str(world_file), "--iterations", "2000", "--seed", "1", "--anytime-rate", "100",
                           "--trace", str(out_file))
    assert code == 0 and trace.completed, err
    assert without_times(trace.to_json()) == without_times(out_file.read_text())
    assert trace.collisions == 0 and trace.events_of("local_correction")
    path = trace.executed_path
    assert type(path.base).__name__ == "PySliceContainer"  # the Rust array itself, not a copy
    assert path.shape == (len(trace.to_dict()["executed_path"]), 3)
    assert np.array_equal(path, np.array(trace.to_dict()["executed_path"]))
    assert all({"t", "kind"} <= set(e) for e in trace.events)
    # The views, written by the command line's writers.
    trace.to_html(tmp_path / "run.html")
    trace.to_mcap(tmp_path / "run.mcap")
    assert (tmp_path / "run.html").read_text().count("<output") >= 2
    assert (tmp_path / "run.mcap").read_bytes()[:8] == b"\x89MCAP0\r\n"
    with pytest.raises(da_tpp.BadInput):
        trace.to_html(world_file)  # never over the world file


def test_cost_and_validate_are_the_cli_s(tmp_path) -> None:
    world_file = FIXTURES / "warehouse.toml"
    world = da_tpp.World.load(world_file)
    polylines = [[[5.0, 5.0], [6.0, 9.0], [20.0, 3.0]], [[5.0, 5.0], [1e300, 5.0]], [[5.0, 5.0]]]
    f = tmp_path / "paths.json"
    f.write_text(json.dumps(polylines))
    code, out, err = run_cli("cost", str(world_file), str(f))
    assert code == 0, err
    # The JSON writes an infinite length (a point at 1e300) as null.
    expected = [dict(c, length=float("inf") if c["length"] is None else c["length"]) for c in json.loads(out)]
    assert [world.cost(np.array(p))._asdict() for p in polylines] == expected
    code, out, err = run_cli("validate", str(world_file))
    assert code == 0, err
    assert world.validate() == out.rstrip("\n")


def test_generate_is_the_cli_s() -> None:
    code, out, err = run_cli("generate", "cluttered", "--size", "60", "--landmarks", "6", "--seed", "4", "--movers", "1")
    assert code == 0, err
    assert da_tpp._da_tpp.generate("cluttered", 60.0, 6, 4, None, None, None, None, 1, 0) == out
    world = da_tpp.generate("cluttered", size=60, landmarks=6, seed=4, movers=1)
    assert len(world.landmarks) == 6 and world.bounds == ((0.0, 0.0), (60.0, 60.0))
