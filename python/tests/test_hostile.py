"""The hostile catalogue's bad worlds (crates/tpp-supervisor/tests/hostile.rs) raise da_tpp.BadInput with
the command line's sentence, and never crash the interpreter."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Callable, List, Tuple

import pytest

import da_tpp
from conftest import cli_sentence, run_cli

WORLD = """
[bounds]
min = [0, 0]
max = [20, 20]

[[landmarks]]
name = "base"
at = [2, 2]

[[landmarks]]
name = "shelf"
at = [18, 18]
tasks = ["pick"]

[mission]
start = "base"
"""


def map_yaml(image: str) -> str:
    return f"image: {image}\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"


def map_world(yaml: str) -> str:
    return f'[[occupancy]]\nmap = "{yaml}"\n\n[[landmarks]]\nname = "base"\nat = [0.5, 0.5]\n\n[mission]\nstart = "base"\n'


def checkerboard(n: int, free: int = 0) -> bytes:
    rows = bytearray(f"P5 {n} {n} 255\n".encode())
    for k in range(n * n):
        i, j = k % n, n - 1 - k // n
        rows.append(255 if (i < free and j < free) or (i + j) % 2 == 1 else 0)
    return bytes(rows)


def many_landmarks(n: int) -> str:
    return "".join(f'[[landmarks]]\nname = "l{k}"\nat = [10, 10]\n\n' for k in range(n)) + "[mission]"


def star_polygon_world(n: int) -> str:
    pts = []
    for k in range(n):
        t = k / n * math.tau
        r = 100.0 if k % 2 == 0 else 90.0
        pts.append(f"[{500 + r * math.cos(t):.9f}, {500 + r * math.sin(t):.9f}]")
    return ("[bounds]\nmin = [0, 0]\nmax = [1000, 1000]\n\n[[obstacles]]\nshape = \"polygon\"\npoints = ["
            + ", ".join(pts) + ']\n\n[[landmarks]]\nname = "base"\nat = [5, 5]\n\n[mission]\nstart = "base"\n')


def write(d: Path, name: str, data) -> Path:
    p = d / name
    if isinstance(data, bytes):
        p.write_bytes(data)
    else:
        p.write_text(data)
    return p


def catalogue(d: Path) -> List[Tuple[str, Path, str]]:
    """(case, world file, a phrase its sentence holds) for every bad world of the catalogue."""
    cases = []
    # Class 1: decompression-sized maps.
    n = 3000
    board = bytearray(f"P5 {n} {n} 255\n".encode())
    row_a = bytes(0 if (x % 2 == 0) else 255 for x in range(n))
    row_b = bytes(255 if (x % 2 == 0) else 0 for x in range(n))
    for y in range(n):
        board += row_a if y % 2 == 0 else row_b
    write(d, "board.pgm", bytes(board))
    write(d, "board.yaml", map_yaml("board.pgm"))
    cases.append(("checkerboard", write(d, "board.toml", map_world("board.yaml")), "limit of 1000000 obstacles"))
    write(d, "huge.pgm", b"P5 100000 100000 255\n\0")
    write(d, "huge.yaml", map_yaml("huge.pgm"))
    cases.append(("huge header", write(d, "huge.toml", map_world("huge.yaml")), "limit of 100000000 pixels"))
    # Class 2: only regular files are read.
    cases.append(("/dev/zero world", Path("/dev/zero"), "not a regular file"))
    write(d, "zero.yaml", map_yaml("/dev/zero"))
    cases.append(("/dev/zero image", write(d, "zero.toml", map_world("zero.yaml")), "not a regular file"))
    sub = d / "a-directory"
    sub.mkdir()
    cases.append(("directory", sub, "a directory"))
    fifo = d / "fifo.toml"
    if hasattr(os, "mkfifo"):
        os.mkfifo(fifo)
        cases.append(("fifo", fifo, "a FIFO"))
    # Class 3: nested YAML.
    write(d, "nested.yaml", map_yaml("m.pgm") + "x: " + "[" * 200_000 + "\n")
    cases.append(("nested yaml", write(d, "nested.toml", map_world("nested.yaml")), "nested more than 32 deep"))
    # Class 4: landmarks the robot cannot hold.
    cases.append(("landmark at the wall", write(d, "wall.toml", WORLD.replace("at = [2, 2]", "at = [0.4, 2]")),
                  "landmarks[0]"))
    # Class 5: every limit is named.
    limits = [
        ("tiny resolution", WORLD.replace("[mission]", "[cost]\nresolution = 1e-9\n\n[mission]"), "cost.resolution"),
        ("denormal resolution", WORLD.replace("[mission]", "[cost]\nresolution = 5e-324\n\n[mission]"),
         "cost.resolution"),
        ("sensor rays", WORLD.replace("[mission]", "[robot]\nsensor_rays = 100000000\n\n[mission]"), "100,000"),
        ("10,001 landmarks", WORLD.replace("[mission]", many_landmarks(10_000)), "limit of 10000"),
        ("misspelt key", WORLD.replace("[mission]", "[robot]\nradiu = 0.3\n\n[mission]"), "radiu"),
        ("unknown start", WORLD.replace('start = "base"', 'start = "ba\\u001b]0;x\\u0007se"'), "start"),
    ]
    for k, (case, text, needle) in enumerate(limits):
        cases.append((case, write(d, f"limit-{k}.toml", text), needle))
    return cases


def test_every_bad_world_raises_bad_input_with_the_cli_sentence(tmp_path: Path) -> None:
    for case, world_file, needle in catalogue(tmp_path):
        with pytest.raises(da_tpp.BadInput) as raised:
            da_tpp.World.load(world_file)
        code, _, err = run_cli("validate", str(world_file))
        assert code == 2, case
        assert str(raised.value) == cli_sentence(err), case
        assert needle in str(raised.value), (case, str(raised.value))
        assert raised.value.code == 2 and isinstance(raised.value, ValueError)
        assert "\n" not in str(raised.value) and "\x1b" not in str(raised.value), case


def test_a_world_the_planner_cannot_start_on_raises_bad_input_in_every_command(tmp_path: Path) -> None:
    write(tmp_path, "board.pgm", checkerboard(200))
    write(tmp_path, "board.yaml", map_yaml("board.pgm"))
    text = map_world("board.yaml").replace(
        "[[landmarks]]", "[bounds]\nmin = [0, 0]\nmax = [1000, 1000]\n\n[robot]\nradius = 0.1\n\n[[landmarks]]")
    world_file = write(tmp_path, "board.toml", text.replace("[0.5, 0.5]", "[1.5, 0.5]"))
    world = da_tpp.World.load(world_file)  # free by the exact rules
    code, _, err = run_cli("validate", str(world_file))
    assert code == 2
    calls: List[Callable[[], object]] = [
        world.validate,
        lambda: da_tpp.plan(world, time=0.2),
        lambda: da_tpp.paths(world, time=0.2),
        lambda: da_tpp.simulate(world, time=0.2),
    ]
    for call in calls:
        with pytest.raises(da_tpp.BadInput) as raised:
            call()
        assert str(raised.value) == cli_sentence(err)
        assert "not free for the planner" in str(raised.value)


def test_large_good_inputs_load(tmp_path: Path) -> None:
    world = da_tpp.World.load(write(tmp_path, "star.toml", star_polygon_world(100_000)))
    assert world.obstacle_count == 1
    tasks = ", ".join(f'"t{k}"' for k in range(100_000))
    world = da_tpp.World.from_toml(WORLD.replace('tasks = ["pick"]', f"tasks = [{tasks}]"))
    assert len(world.landmarks[1].tasks) == 100_000


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda w: da_tpp.plan(w, time=0.0), "time"),
        (lambda w: da_tpp.plan(w, time=float("nan")), "time"),
        (lambda w: da_tpp.plan(w, iterations=0), "iterations"),
        (lambda w: da_tpp.plan(w, time=1.0, iterations=10), "cannot be used together"),
        (lambda w: da_tpp.plan(w, seed=-1), "seed"),
        (lambda w: da_tpp.plan(w, task_planner="nope"), "task_planner"),
        (lambda w: da_tpp.simulate(w, iterations=10, anytime_rate=-1), "--anytime-rate"),
        (lambda w: w.clearance([1.0, 2.0, 3.0]), "shape (N, 2)"),
        (lambda w: w.cost([[1.0, float("inf")]]), "finite"),
        (lambda w: da_tpp.task([[0.0, -1.0], [1.0, 0.0]]), "costs[0][1]"),
        (lambda w: da_tpp.task([[0.0, 1.0]]), "square"),
    ],
)
def test_bad_arguments_raise_bad_input(call, needle: str) -> None:
    world = da_tpp.World.from_toml(WORLD)
    with pytest.raises(da_tpp.BadInput) as raised:
        call(world)
    assert needle in str(raised.value)


def test_unreachable_and_unconnected_raise_their_exceptions() -> None:
    walled = WORLD.replace("[mission]", '[[obstacles]]\nshape = "rect"\nmin = [14, 14]\nmax = [20, 15]\n\n'
                           '[[obstacles]]\nshape = "rect"\nmin = [14, 15]\nmax = [15, 20]\n\n[mission]')
    world = da_tpp.World.from_toml(walled)
    with pytest.raises(da_tpp.NoPlan) as raised:
        da_tpp.plan(world, iterations=500)
    assert raised.value.code == 3 and "shelf" in str(raised.value)
    assert raised.value.result.unreachable == ["shelf"] and not raised.value.result.feasible
    assert da_tpp.plan(world, iterations=500, check=False).exit_code == 3
    open_world = da_tpp.World.from_toml(WORLD.replace("max = [20, 20]", "max = [200, 20]").replace("[18, 18]", "[198, 18]"))
    with pytest.raises(da_tpp.Unconnected) as unconnected:
        da_tpp.plan(open_world, iterations=1)
    assert unconnected.value.code == 4 and unconnected.value.result.unconnected == ["shelf"]
    with pytest.raises(da_tpp.NoPlan):
        da_tpp.task([[0.0, np.inf], [np.inf, 0.0]], ["a", "b"], tasks={"b": ["x"]})


def test_a_panic_becomes_an_exception() -> None:
    with pytest.raises(da_tpp.InternalError) as raised:
        da_tpp._da_tpp.panic_in_worker()
    assert "a deliberate panic" in str(raised.value)
    # The interpreter and the package go on.
    assert da_tpp.World.from_toml(WORLD).name == "<string>"


import numpy as np  # noqa: E402  (used by the tests above)
