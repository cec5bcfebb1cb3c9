"""numpy in and out: shapes, dtypes, no copies where the layout allows, and the values of section 1."""

from __future__ import annotations

import math

import numpy as np
import pytest

import da_tpp
from conftest import FIXTURES
from da_tpp._world import as_points

BOX = """
[bounds]
min = [0, 0]
max = [100, 50]

[robot]
radius = 0.5

[[obstacles]]
shape = "circle"
center = [50, 25]
radius = 5

[[landmarks]]
name = "base"
at = [10, 25]

[[landmarks]]
name = "far"
at = [90, 25]
tasks = ["look"]

[mission]
start = "base"
goal = "base"
"""


def test_clearance_is_exact_and_reads_arrays_in_place() -> None:
    world = da_tpp.World.from_toml(BOX)
    pts = np.array([[10.0, 25.0], [50.0, 35.0], [50.0, 25.0], [2.0, 40.0]])
    assert as_points(pts) is pts  # a C-contiguous float64 array is passed on as it is
    got = world.clearance(pts)
    assert got.dtype == np.float64 and got.shape == (4,)
    assert got[0] == pytest.approx(10.0 - 0.5)  # the left wall
    assert got[1] == pytest.approx(5.0 - 0.5)  # the circle, 10 m from its centre
    assert got[2] < 0  # inside the circle
    assert got[3] == pytest.approx(2.0 - 0.5)
    # A strided view (every other row, a column slice of a wider array) gives the same values.
    wide = np.zeros((8, 3))
    wide[::2, :2] = pts
    view = wide[::2, :2]
    assert not view.flags.c_contiguous
    assert np.array_equal(world.clearance(view), got)
    # Lists and integer arrays are converted.
    assert np.array_equal(world.clearance([[10, 25]]), got[:1])
    # The answer is the Rust vector it was computed in, handed to numpy without a copy: the array does not
    # own its data, a container of the vector does.
    assert not got.flags.owndata and type(got.base).__name__ == "PySliceContainer"
    assert not np.shares_memory(got, pts) and got.flags.writeable


def test_clearance_of_many_points_agrees_with_cost_samples() -> None:
    world = da_tpp.World.from_toml(BOX)
    rng = np.random.default_rng(1)
    pts = rng.uniform([0, 0], [100, 50], size=(100_000, 2))
    c = world.clearance(pts)
    centre = np.hypot(pts[:, 0] - 50, pts[:, 1] - 25) - 5
    walls = np.minimum.reduce([pts[:, 0], 100 - pts[:, 0], pts[:, 1], 50 - pts[:, 1]])
    outside = centre > 0  # inside an obstacle the exact rule measures depth its own way
    assert outside.sum() > 90_000
    assert np.allclose(c[outside], np.minimum(centre, walls)[outside] - 0.5, atol=1e-9)
    assert np.all(c[~outside] < 0)


def test_cost_follows_section_1() -> None:
    world = da_tpp.World.from_toml(BOX)
    straight = world.cost(np.array([[10.0, 10.0], [20.0, 10.0]]))
    assert straight.valid and straight.length == pytest.approx(10.0)
    # Equal clearance along a segment parallel to the bottom wall: c = 1 / 9.5^2 at every sample.
    assert straight.cost == pytest.approx(10.0 * (1.0 / 9.5**2 + 1.0))
    through = world.cost([[40.0, 25.0], [60.0, 25.0]])
    assert not through.valid and through.cost is None and through.min_clearance < 0
    outside = world.cost([[10.0, 10.0], [1e300, 10.0]])
    assert outside == da_tpp.PathCost(False, None, outside.length, None)


def test_paths_and_plan_are_arrays() -> None:
    world = da_tpp.World.load(FIXTURES / "warehouse.toml")
    paths = da_tpp.paths(world, iterations=2000, seed=1)
    n = len(world.landmarks)
    assert paths.costs.shape == (n, n) and paths.costs.dtype == np.float64
    assert np.all(np.diag(paths.costs) == 0)
    names = [lm.name for lm in world.landmarks]
    for i in range(n):
        for j in range(n):
            p = paths.path(i, j)
            if p is None:
                assert i == j or math.isnan(paths.costs[i, j])
                continue
            assert p.shape[1] == 2
            assert tuple(p[0]) == world.landmarks[i].at and tuple(p[-1]) == world.landmarks[j].at
            assert paths.path(names[i], names[j]) is not None
    plan = da_tpp.plan(world, iterations=2000, seed=1)
    assert plan.costs.shape == (len(plan.moves),)
    assert plan.order[0] == world.start


def test_from_ros_map_builds_a_world_on_the_map() -> None:
    world = da_tpp.World.from_ros_map(
        FIXTURES / "maps" / "office.yaml",
        {"base": (2.5, 7.25), "printer": (10.0, 12.0)},
        tasks={"printer": ["print"]},
        goal="base",
        robot={"radius": 0.35},
    )
    assert world.bounds == ((0.0, 0.0), (20.0, 15.0))
    assert world.start == "base" and world.goal == "base" and world.name == "office"
    assert world.obstacle_count > 10
    world.validate()
    plan = da_tpp.plan(world, iterations=2000)
    assert plan.feasible and ("print", "printer") in plan.actions
    with pytest.raises(da_tpp.BadInput):
        da_tpp.World.from_ros_map(FIXTURES / "maps" / "office.yaml", {"wall": (0.0, 0.0)})
