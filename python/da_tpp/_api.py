"""paths, plan, task and simulate: the command line's planners as functions."""

from __future__ import annotations

import json
import math
import time as clock
from typing import Any, Callable, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _da_tpp
from ._results import Paths, Plan, Progress, TaskResult, Trace
from ._world import World
from .errors import BadInput, NoPlan, Unconnected

#: An ``on_progress`` callback: given a :class:`Progress`; returning ``False`` stops the growth (the call
#: then answers with what was grown), raising (``KeyboardInterrupt`` included) stops the call and re-raises.
ProgressCallback = Callable[[Progress], Optional[bool]]


class _Reporter:
    """Turns the native module's ``(iterations, connected_pairs, elapsed_s)`` reports into :class:`Progress`
    for the user's callback, and sends the last report once the answer is ready."""

    def __init__(self, on_progress: Optional[ProgressCallback], world: World) -> None:
        n = len(world.landmarks)
        self.on_progress = on_progress
        self.pairs = n * (n - 1) // 2
        self.connected = 0
        self.began = clock.monotonic()

    def native(self) -> Optional[Callable[[int, int, float], Any]]:
        if self.on_progress is None:
            return None
        callback = self.on_progress

        def report(iterations: int, connected: int, elapsed_s: float) -> Any:
            self.connected = connected
            return callback(Progress(iterations, connected, self.pairs, elapsed_s, None, False))

        return report

    def last(self, iterations: int, cost: Optional[float]) -> None:
        if self.on_progress is not None:
            elapsed = clock.monotonic() - self.began
            self.on_progress(Progress(iterations, self.connected, self.pairs, elapsed, cost, True))


def paths(
    world: World,
    *,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    seed: Optional[int] = None,
    on_progress: Optional[ProgressCallback] = None,
) -> Paths:
    """The path layer alone (``da-tpp paths --json``): the multi-tree T-RRT* between every landmark pair.

    ``time`` is a wall-clock deadline in seconds (default 1); ``iterations`` instead grows exactly that many
    iterations and is reproducible byte for byte; never both. ``seed`` defaults to the world's
    ``planner.seed``. The GIL is released while the trees grow; Ctrl-C raises ``KeyboardInterrupt``.
    """
    reporter = _Reporter(on_progress, world)
    text, stopped = _da_tpp.paths(world._native, time, iterations, seed, reporter.native())
    out = Paths(text, [lm.name for lm in world.landmarks], stopped)
    reporter.connected = int(np.count_nonzero(~np.isnan(out.costs[np.triu_indices(len(out.landmarks), 1)])))
    reporter.last(out.iterations, None)
    return out


def plan(
    world: World,
    *,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    seed: Optional[int] = None,
    task_planner: str = "native",
    on_progress: Optional[ProgressCallback] = None,
    check: bool = True,
) -> Plan:
    """The base planner (``da-tpp plan --json``): every landmark-pair path, then the task plan.

    Budget and seed as in :func:`paths`; ``task_planner`` is ``native``, ``lpg``, ``enhsp`` or
    ``metric-ff``. With ``check`` (the default) a plan that is not feasible raises :class:`NoPlan` (a
    landmark proven unreachable, exit 3) or :class:`Unconnected` (not connected within the budget, exit 4),
    the plan in ``e.result``; without it the plan is returned either way (see ``Plan.feasible``).
    """
    reporter = _Reporter(on_progress, world)
    text, code, stopped = _da_tpp.plan(world._native, time, iterations, seed, task_planner, reporter.native())
    out = Plan(text, code, stopped)
    reporter.last(out.iterations, out.total_cost)
    if check and code == 3:
        raise NoPlan(f"no plan exists: unreachable: {', '.join(out.unreachable)}", out)
    if check and code == 4:
        raise Unconnected(f"no plan found within the budget: not connected: {', '.join(out.unconnected)}", out)
    return out


def task(
    costs: npt.ArrayLike,
    landmarks: Optional[Sequence[str]] = None,
    *,
    start: Optional[str] = None,
    goal: Optional[str] = None,
    tasks: Optional[Mapping[str, Sequence[Union[str, Mapping[str, Any]]]]] = None,
    solver: str = "auto",
    time: float = 1.0,
    seed: int = 1,
    check: bool = True,
) -> TaskResult:
    """The task layer alone (``da-tpp task``) on a cost matrix.

    ``costs[i][j]`` is the cost of moving from landmark ``i`` to ``j`` (an ``(L, L)`` array; NaN or +inf
    where there is no direct move, the JSON's ``null``). ``landmarks`` names them (default ``"0"``,
    ``"1"``, ...), ``start`` defaults to the first, ``goal`` to none; ``tasks`` maps landmark names to task
    names. ``solver`` is ``auto``, ``exact``, ``heuristic``, ``lpg``, ``enhsp`` or ``metric-ff``; ``time`` a
    deadline in seconds. With ``check``, an unreachable task landmark raises :class:`NoPlan`.
    """
    matrix = np.asarray(costs, dtype=np.float64)
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise BadInput(f"costs must be a square (L, L) array, not {matrix.shape}")
    names: List[str] = [str(i) for i in range(matrix.shape[0])] if landmarks is None else list(landmarks)
    rows = [[None if (math.isnan(c) or c == math.inf) else float(c) for c in row] for row in matrix.tolist()]
    problem = {"landmarks": names, "costs": rows, "start": start if start is not None else (names[0] if names else "")}
    if goal is not None:
        problem["goal"] = goal
    if tasks:
        problem["tasks"] = {k: list(v) for k, v in tasks.items()}
    text, code = _da_tpp.task(json.dumps(problem), "costs", solver, time, seed)
    out = TaskResult(text, code)
    if check and code == 3:
        raise NoPlan(f"no plan exists: unreachable: {', '.join(out.unreachable)}", out)
    return out


def simulate(
    world: World,
    *,
    seed: Optional[int] = None,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    task_planner: str = "native",
    anytime_rate: float = 400,
    anytime_period: Optional[float] = None,
    realtime: bool = False,
    record: bool = True,
    on_progress: Optional[ProgressCallback] = None,
    check: bool = False,
) -> Trace:
    """The full DA-TPP in simulation (``da-tpp simulate``): plan, drive, sense, correct and re-plan.

    ``iterations`` makes the run reproducible byte for byte (time fields aside), ``time`` budgets the
    initial plan in wall-clock seconds (default 1); ``anytime_rate`` is ``--anytime-rate``. ``record``
    keeps what :meth:`Trace.to_html` and :meth:`Trace.to_mcap` need. ``on_progress`` returning False ends
    the run early (the trace says ``interrupted``). With ``check``, a run that did not complete raises
    :class:`NoPlan` (the command's exit 3), the trace in ``e.result``.
    """
    reporter = _Reporter(on_progress, world)
    native, stopped = _da_tpp.simulate(
        world._native, time, iterations, seed, task_planner, float(anytime_rate), anytime_period, realtime, record,
        reporter.native(),
    )
    out = Trace(native, stopped)
    reporter.last(out.iterations, out.executed_cost)
    if check and not out.completed and not stopped:
        raise NoPlan(f"the mission did not complete: {out.end_reason}", out)
    return out
