"""The answers: Paths, Plan, TaskResult and Trace, each built on the command line's own JSON text."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, NamedTuple, Optional, Tuple, Union

import numpy as np

from . import _da_tpp

PathLike = Union[str, "os.PathLike[str]"]


class Progress(NamedTuple):
    """What an ``on_progress`` callback is given, every 0.1 s while a planner runs and once at the end."""

    #: Tree-growth iterations so far (the units of ``--iterations``).
    iterations: int
    #: Landmark pairs with a path found so far.
    connected_pairs: int
    #: Landmark pairs in all (L * (L - 1) / 2).
    pairs: int
    #: Wall-clock seconds since the call began.
    elapsed_s: float
    #: The anytime cost: None while the trees grow; in the last report (``done``) the answer's cost
    #: (the plan's ``total_cost``, the run's ``executed_cost``; None for ``paths``).
    cost: Optional[float]
    #: True in the last report, once the answer is ready.
    done: bool


def _path(points: Optional[List[List[float]]]) -> Optional["np.ndarray"]:
    return None if points is None else np.asarray(points, dtype=np.float64).reshape(-1, 2)


class _Answer:
    """An answer on the command's JSON text: its fields are attributes; ``to_json`` gives the text back."""

    _text: str
    _data: Dict[str, Any]

    def _read(self, text: str) -> None:
        self._text = text
        self._data = json.loads(text)

    def __getattr__(self, key: str) -> Any:
        data = self.__dict__.get("_data")
        if data is not None and key in data:
            return data[key]
        raise AttributeError(key)

    def to_json(self) -> str:
        """The JSON text the command prints (or writes), as it printed it."""
        return self._text

    def to_dict(self) -> Dict[str, Any]:
        """The JSON as Python objects (paths as lists)."""
        return json.loads(self._text)


class Paths(_Answer):
    """The path layer's answer (``da-tpp paths --json``, section 6): the best path of every landmark pair.

    ``costs`` and ``lengths`` are ``(L, L)`` float64 arrays in landmark order, symmetric, 0 on the
    diagonal and NaN where no path was found; :meth:`path` gives a pair's polyline as a ``(K, 2)`` array.
    """

    def __init__(self, text: str, landmarks: List[str], stopped: bool = False) -> None:
        self._read(text)
        data = self._data
        #: Landmark names in file order (the rows and columns of ``costs``).
        self.landmarks: List[str] = landmarks
        #: True when ``on_progress`` returned False and the growth was cut short.
        self.stopped = stopped
        index = {n: i for i, n in enumerate(landmarks)}
        n = len(landmarks)
        self.costs = np.full((n, n), np.nan)
        self.lengths = np.full((n, n), np.nan)
        np.fill_diagonal(self.costs, 0.0)
        np.fill_diagonal(self.lengths, 0.0)
        self._paths: Dict[Tuple[int, int], "np.ndarray"] = {}
        for pair in data["pairs"]:
            a, b = index[pair["from"]], index[pair["to"]]
            if pair["path"] is None:
                continue
            self.costs[a, b] = self.costs[b, a] = pair["cost"]
            self.lengths[a, b] = self.lengths[b, a] = pair["length"]
            self._paths[(a, b)] = _path(pair["path"])  # type: ignore[assignment]

    def path(self, a: Union[int, str], b: Union[int, str]) -> Optional["np.ndarray"]:
        """The path from landmark ``a`` to ``b`` (names or indices) as a ``(K, 2)`` array, or None."""
        i, j = (self.landmarks.index(x) if isinstance(x, str) else int(x) for x in (a, b))
        if i == j:
            return None
        found = self._paths.get((min(i, j), max(i, j)))
        if found is None:
            return None
        return found if i < j else found[::-1]

    @property
    def connected(self) -> bool:
        """True when the found pairs join every landmark into one graph."""
        return bool(self._data["connected"])

    @property
    def iterations(self) -> int:
        """Tree-growth iterations run."""
        return int(self._data["iterations"])

    @property
    def vertices(self) -> int:
        """Vertices over all trees."""
        return int(self._data["vertices"])

    @property
    def seed(self) -> int:
        """The seed used."""
        return int(self._data["seed"])

    @property
    def time_to_connected_s(self) -> Optional[float]:
        """Wall-clock seconds from the call to the landmark graph connected (None if never)."""
        return self._data["time_to_connected_s"]

    def __repr__(self) -> str:
        found = len(self._paths)
        return f"Paths(landmarks={len(self.landmarks)}, pairs_found={found}, iterations={self.iterations})"


class Plan(_Answer):
    """The base planner's answer (``da-tpp plan --json``, section 3): the action-motion sequence.

    ``steps`` are the JSON's steps in order (a move's ``path`` as a ``(K, 2)`` array), ``order`` the
    landmarks visited (the start, then where each move ends), ``moves`` and ``actions`` the two kinds of
    step. ``to_json()`` is the command's output byte for byte (at equal seed and ``iterations``, time
    fields aside).
    """

    def __init__(self, text: str, exit_code: int = 0, stopped: bool = False) -> None:
        self._read(text)
        data = self._data
        #: 0 feasible, 3 a landmark proven unreachable, 4 not connected within the budget.
        self.exit_code = exit_code
        #: True when ``on_progress`` returned False and the growth was cut short.
        self.stopped = stopped
        self.steps: List[Dict[str, Any]] = []
        for step in data["steps"]:
            step = dict(step)
            if "path" in step:
                step["path"] = _path(step["path"])
            self.steps.append(step)

    @property
    def moves(self) -> List[Dict[str, Any]]:
        """The move steps: ``from``, ``to``, ``cost``, ``length``, ``path``."""
        return [s for s in self.steps if s["action"] == "move"]

    @property
    def actions(self) -> List[Tuple[str, str]]:
        """The task steps as ``(action, landmark)``, in order."""
        return [(s["action"], s["at"]) for s in self.steps if s["action"] != "move"]

    @property
    def order(self) -> List[str]:
        """The landmarks visited: where the first move starts, then where each move ends."""
        moves = self.moves
        return ([moves[0]["from"]] if moves else []) + [m["to"] for m in moves]

    @property
    def costs(self) -> "np.ndarray":
        """Each move's cost, in order."""
        return np.array([m["cost"] for m in self.moves], dtype=np.float64)

    def __repr__(self) -> str:
        d = self._data
        return f"Plan(world={d['world']!r}, feasible={d['feasible']}, total_cost={d['total_cost']}, steps={len(self.steps)})"


class TaskResult(_Answer):
    """The task layer's answer (``da-tpp task``, section 4): ``order``, ``cost``, ``optimal``, ``solver``,
    ``tasks`` (as ``(action, landmark)``), ``feasible``, ``unreachable``, ``solve_time_s``, ``task_cost``."""

    def __init__(self, text: str, exit_code: int = 0) -> None:
        self._read(text)
        #: 0 feasible, 3 a task landmark (or the goal) unreachable.
        self.exit_code = exit_code

    @property
    def tasks(self) -> List[Tuple[str, str]]:
        """The tasks in the order they are done, as ``(action, landmark)``."""
        return [(t["action"], t["at"]) for t in self._data["tasks"]]

    def __repr__(self) -> str:
        return f"TaskResult(order={self._data['order']}, cost={self._data['cost']}, optimal={self._data['optimal']})"


class Trace(_Answer):
    """A simulated DA-TPP run (``da-tpp simulate --trace``, section 5).

    ``events`` are the trace's events as dicts; ``executed_path`` the driven path as an ``(N, 3)`` array
    of ``[t, x, y]``; the trace's other fields are attributes (``completed``, ``collisions``,
    ``executed_cost``, ``mission_duration``, ...). ``to_html``, ``to_mcap`` and ``to_svg`` write the views
    the command writes with ``--html``, ``--mcap`` and ``--svg``.
    """

    def __init__(self, native: "_da_tpp.NativeTrace", stopped: bool = False) -> None:
        self._native = native
        self._read(native.to_json())
        #: True when ``on_progress`` returned False and the run was cut short (``interrupted``).
        self.stopped = stopped
        self._path: Optional["np.ndarray"] = None

    @property
    def events(self) -> List[Dict[str, Any]]:
        """The events in time order, each a dict with ``t``, ``kind`` and its figures."""
        return self._data["events"]

    @property
    def executed_path(self) -> "np.ndarray":
        """The driven path: ``(N, 3)`` float64, rows ``[t, x, y]``."""
        if self._path is None:
            self._path = self._native.executed_path()
        return self._path

    def events_of(self, kind: str) -> List[Dict[str, Any]]:
        """The events of one ``kind`` (``"local_correction"``, ``"global_replan"``, ...)."""
        return [e for e in self.events if e["kind"] == kind]

    def to_html(self, path: PathLike) -> None:
        """Writes the self-contained HTML replay page (section 7), whole or not at all."""
        self._native.write_html(os.fspath(path))

    def to_mcap(self, path: PathLike) -> None:
        """Writes the run as an MCAP file that Foxglove opens (section 7)."""
        self._native.write_mcap(os.fspath(path))

    def to_svg(self, path: PathLike) -> None:
        """Draws the run over the world into an SVG file."""
        self._native.write_svg(os.fspath(path))

    def __repr__(self) -> str:
        d = self._data
        return (
            f"Trace(world={d['world']!r}, completed={d['completed']}, collisions={d['collisions']}, "
            f"events={len(d['events'])}, mission_duration={d['mission_duration']})"
        )
