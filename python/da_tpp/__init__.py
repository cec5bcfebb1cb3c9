"""da_tpp: dynamic, anytime task and path planning for mobile robots (DA-TPP, Wong et al.), from Python.

The command line's faces as functions, with numpy where there are arrays::

    import numpy as np
    import da_tpp

    world = da_tpp.World.load("fixtures/warehouse.toml")
    world.clearance(np.array([[5.0, 5.0], [40.0, 40.0]]))   # exact clearance, one per row
    plan = da_tpp.plan(world, iterations=5000, seed=1)       # == `da-tpp plan --json --iterations 5000`
    plan.total_cost, plan.order, plan.moves[0]["path"]       # paths as (K, 2) float64 arrays
    trace = da_tpp.simulate(world, iterations=5000)
    trace.to_html("run.html")

Planning releases the GIL and runs on a thread of its own: other Python threads run beside it, Ctrl-C
raises ``KeyboardInterrupt`` within a few hundredths of a second, and an ``on_progress`` callback sees
the growth (returning False stops it). Errors are :mod:`da_tpp.errors` exceptions with the command
line's one sentence: :class:`BadInput` (exit 2), :class:`NoPlan` (exit 3), :class:`Unconnected` (exit 4).
"""

from ._api import ProgressCallback, paths, plan, simulate, task
from ._results import Paths, Plan, Progress, TaskResult, Trace
from ._world import Landmark, PathCost, World, generate
from .errors import BadInput, Error, InternalError, NoPlan, Unconnected

__version__ = "0.1.0"

__all__ = [
    "World",
    "Landmark",
    "PathCost",
    "generate",
    "paths",
    "plan",
    "task",
    "simulate",
    "Paths",
    "Plan",
    "TaskResult",
    "Trace",
    "Progress",
    "ProgressCallback",
    "Error",
    "BadInput",
    "NoPlan",
    "Unconnected",
    "InternalError",
]
