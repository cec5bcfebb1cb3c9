"""Planning beside Python: the GIL is released, threads give the seeded answers, Ctrl-C raises
KeyboardInterrupt, on_progress sees the growth and can stop it. (Timings are measured in
bench/overhead.py; these tests only allow generous bounds.)"""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import da_tpp
from conftest import FIXTURES

LONG = 60.0  # a budget no test waits for


def world(name: str = "warehouse.toml") -> da_tpp.World:
    return da_tpp.World.load(FIXTURES / name)


def test_two_threads_plan_what_one_after_the_other_plans() -> None:
    w = world()
    alone = [da_tpp.plan(w, iterations=2500, seed=s).to_json() for s in (1, 2)]
    got = {}

    def run(seed: int) -> None:
        got[seed] = da_tpp.plan(w, iterations=2500, seed=seed).to_json()

    threads = [threading.Thread(target=run, args=(s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    from conftest import without_times

    assert [without_times(got[s]) for s in (1, 2)] == [without_times(a) for a in alone]


def test_the_gil_is_released_while_planning() -> None:
    w = world()
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    began = time.monotonic()
    da_tpp.paths(w, time=1.0)
    took = time.monotonic() - began
    done.set()
    counter.join()
    # With the GIL held for the whole second the counter would not tick at all.
    assert took >= 0.5 and ticks >= 50, (took, ticks)


def test_ctrl_c_raises_keyboard_interrupt_long_before_the_budget() -> None:
    w = world()
    sent = []

    def interrupt() -> None:
        time.sleep(0.5)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    with pytest.raises(KeyboardInterrupt):
        da_tpp.plan(w, time=LONG)
    latency = time.monotonic() - sent[0]
    assert latency < 5.0, latency
    # The planner thread was stopped: a new plan runs at full speed, and the same seed gives the same plan.
    a = da_tpp.plan(w, iterations=1500, seed=3).to_json()
    b = da_tpp.plan(w, iterations=1500, seed=3).to_json()
    from conftest import without_times

    assert without_times(a) == without_times(b)


def test_on_progress_sees_the_growth_and_false_stops_it() -> None:
    w = world()
    seen = []

    def progress(p: da_tpp.Progress):
        seen.append(p)
        return False if p.elapsed_s > 0.3 else None

    began = time.monotonic()
    plan = da_tpp.plan(w, time=LONG, on_progress=progress, check=False)
    assert time.monotonic() - began < 20.0
    assert plan.stopped and plan.feasible
    growing = [p for p in seen if not p.done]
    assert growing and all(p.cost is None for p in growing)
    assert [p.iterations for p in growing] == sorted(p.iterations for p in growing)
    assert seen[-1].done and seen[-1].cost == plan.total_cost
    assert seen[-1].pairs == len(w.landmarks) * (len(w.landmarks) - 1) // 2
    assert 0 < seen[-1].connected_pairs == growing[-1].connected_pairs <= seen[-1].pairs


def test_on_progress_may_raise_keyboard_interrupt() -> None:
    w = world()

    def progress(p: da_tpp.Progress) -> None:
        if p.iterations > 0:
            raise KeyboardInterrupt

    began = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        da_tpp.paths(w, time=LONG, on_progress=progress)
    assert time.monotonic() - began < 10.0


def test_an_exception_in_on_progress_propagates() -> None:
    class Mine(Exception):
        pass

    def progress(p: da_tpp.Progress) -> None:
        raise Mine("from the callback")

    with pytest.raises(Mine):
        da_tpp.plan(world(), time=LONG, on_progress=progress)


def test_a_stopped_simulation_is_an_interrupted_trace(tmp_path) -> None:
    w = world("small-obstacle.toml")
    trace = da_tpp.simulate(w, time=LONG, on_progress=lambda p: False if p.elapsed_s > 0.2 else None)
    assert trace.stopped and trace.interrupted is True and not trace.completed
    out = tmp_path / "run.html"
    trace.to_html(out)
    assert out.read_text().startswith("<!DOCTYPE html>") or "<html" in out.read_text()[:200]
