"""World: a world file (docs/CONTRACTS.md section 1) loaded, checked and queried with numpy."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable, List, Mapping, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _da_tpp
from .errors import BadInput

PathLike = Union[str, "os.PathLike[str]"]
Point = Tuple[float, float]


class Landmark(NamedTuple):
    """A landmark of the world: its name, its point and the tasks to perform there."""

    name: str
    at: Point
    tasks: List[str]


class PathCost(NamedTuple):
    """One polyline scored as ``da-tpp cost`` prints it (section 1 of docs/CONTRACTS.md)."""

    #: Every point of every segment is free.
    valid: bool
    #: The section-1 cost; None where it is infinite (a sample not free) or a point leaves the bounds.
    cost: Optional[float]
    #: The polyline's length, metres (inf where the command's JSON prints null: a point at 1e300, say).
    length: float
    #: The smallest exact clearance along the path (negative where it overlaps); None outside the bounds.
    min_clearance: Optional[float]


def as_points(points: npt.ArrayLike, what: str = "points") -> "np.ndarray":
    """``points`` as an (N, 2) float64 array: the array itself (no copy) when it already is one."""
    array = np.asarray(points, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 2:
        raise BadInput(f"{what} must be an array of shape (N, 2), not {array.shape}")
    return array


class World:
    """A world: bounds, robot, obstacles, landmarks and mission, checked by every rule of the world file.

    Make one with :meth:`load`, :meth:`from_toml`, :meth:`from_ros_map` or :func:`da_tpp.generate`.
    A world that breaks a rule raises :class:`da_tpp.BadInput` with the command line's sentence, which
    names the file, the field and its line.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_da_tpp.NativeWorld") -> None:
        self._native = native

    @classmethod
    def load(cls, path: PathLike) -> "World":
        """Loads and checks the world file (TOML) at ``path``, as ``da-tpp validate`` reads it."""
        return cls(_da_tpp.NativeWorld.load(os.fspath(path)))

    @classmethod
    def from_toml(cls, text: str, path: Optional[PathLike] = None) -> "World":
        """Parses and checks world TOML ``text``. ``path``, when given, is the file it stands for: errors
        name it, the default name is its stem, and ``[[occupancy]]`` maps are relative to its folder."""
        return cls(_da_tpp.NativeWorld.from_toml(text, None if path is None else os.fspath(path)))

    @classmethod
    def from_ros_map(
        cls,
        yaml_path: PathLike,
        landmarks: Union[Mapping[str, Sequence[float]], Iterable[Tuple[str, Sequence[float]]]],
        *,
        tasks: Optional[Mapping[str, Sequence[str]]] = None,
        start: Optional[str] = None,
        goal: Optional[str] = None,
        name: Optional[str] = None,
        bounds: Optional[Tuple[Sequence[float], Sequence[float]]] = None,
        robot: Optional[Mapping[str, float]] = None,
        cost: Optional[Mapping[str, float]] = None,
        planner: Optional[Mapping[str, float]] = None,
    ) -> "World":
        """A world on a ROS map_server map (the YAML beside its PGM or PNG image), as Nav2 saves it.

        ``landmarks`` maps names to ``(x, y)`` in map metres (in order); ``tasks`` maps landmark names to
        their task lists; ``start`` defaults to the first landmark, ``goal`` to none (the robot may end
        anywhere). ``bounds`` defaults to the map's extent; ``robot``, ``cost`` and ``planner`` set keys of
        those world-file sections (for example ``robot={"radius": 0.3}``). Unknown cells count as occupied.
        """
        yaml = Path(yaml_path).resolve()
        items = list(landmarks.items() if isinstance(landmarks, Mapping) else landmarks)
        if not items:
            raise BadInput(f"{yaml}: landmarks is empty; a world needs at least one landmark")
        lines = [f"name = {_toml(name if name is not None else yaml.stem)}"]
        if bounds is not None:
            lines += ["[bounds]", f"min = {_toml(list(bounds[0]))}", f"max = {_toml(list(bounds[1]))}"]
        for section, keys in (("robot", robot), ("cost", cost), ("planner", planner)):
            if keys:
                lines.append(f"[{section}]")
                lines += [f"{k} = {_toml(v)}" for k, v in keys.items()]
        lines += ["[[occupancy]]", f"map = {_toml(yaml.name)}"]
        for lname, at in items:
            lines += ["[[landmarks]]", f"name = {_toml(lname)}", f"at = {_toml([float(c) for c in at])}"]
            if tasks and lname in tasks:
                lines.append(f"tasks = {_toml(list(tasks[lname]))}")
        lines += ["[mission]", f"start = {_toml(start if start is not None else items[0][0])}"]
        if goal is not None:
            lines.append(f"goal = {_toml(goal)}")
        if tasks:
            unknown = [t for t in tasks if t not in dict(items)]
            if unknown:
                raise BadInput(f"{yaml}: tasks names {unknown[0]!r}, which is not a landmark")
        return cls.from_toml("\n".join(lines) + "\n", yaml.with_suffix(".toml"))

    def validate(self) -> str:
        """Runs every check ``da-tpp validate`` runs (the planner can root a tree at every landmark) and
        returns its one-line summary; raises :class:`da_tpp.BadInput` otherwise."""
        return self._native.validate()

    @property
    def name(self) -> str:
        """The world's name (the file stem when the file gives none)."""
        return self._native.name

    @property
    def file(self) -> str:
        """The file the world came from (``<string>`` for :meth:`from_toml` without a path)."""
        return os.fspath(self._native.file)

    @property
    def bounds(self) -> Tuple[Point, Point]:
        """``((min_x, min_y), (max_x, max_y))``, metres."""
        return self._native.bounds

    @property
    def robot_radius(self) -> float:
        """The robot disc's radius, metres."""
        return self._native.robot_radius

    @property
    def landmarks(self) -> List[Landmark]:
        """The landmarks in file order."""
        return [Landmark(n, at, tasks) for n, at, tasks in self._native.landmarks]

    @property
    def start(self) -> str:
        """The landmark where the robot starts."""
        return self._native.mission[0]

    @property
    def goal(self) -> Optional[str]:
        """The landmark where the robot must end, or None."""
        return self._native.mission[1]

    @property
    def obstacle_count(self) -> int:
        """Obstacles, known and unknown (occupied map cells merged into rectangles)."""
        return self._native.obstacle_count

    def clearance(self, points: npt.ArrayLike) -> "np.ndarray":
        """Exact clearance ``delta(q)`` of each row of ``points`` (an ``(N, 2)`` array): the distance to the
        nearest known obstacle or wall minus the robot radius (section 1). Returns an ``(N,)`` float64
        array. A C-contiguous float64 array is read in place; the work runs in parallel without the GIL."""
        return self._native.clearance(as_points(points))

    def cost(self, path: npt.ArrayLike) -> PathCost:
        """``da-tpp cost`` of one polyline of robot centres (an ``(N, 2)`` array, N >= 1)."""
        return PathCost(*self._native.cost(as_points(path, "path")))

    def to_toml(self) -> str:
        """The world as world-file TOML."""
        return self._native.to_toml()

    def __repr__(self) -> str:
        return self._native.__repr__()


def generate(
    kind: str,
    *,
    size: float = 100.0,
    landmarks: int = 8,
    seed: int = 1,
    layout: Optional[str] = None,
    unknown: Optional[float] = None,
    density: Optional[float] = None,
    name: Optional[str] = None,
    movers: int = 0,
    transient: int = 0,
) -> World:
    """A random world of the paper's kinds, as ``da-tpp generate`` makes it: ``kind`` is ``"cluttered"``
    or ``"structured"`` (``layout`` ``"rooms"`` or ``"blocks"``), ``size`` x ``size`` metres with
    ``landmarks`` landmarks; ``movers`` people and forklifts on routes and ``transient`` pallets and doors."""
    text = _da_tpp.generate(kind, size, landmarks, seed, layout, unknown, density, name, movers, transient)
    return World.from_toml(text)


def _toml(value: Any) -> str:
    """A TOML value: strings as basic strings (JSON escapes are TOML's), numbers, booleans and lists."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise BadInput(f"{value} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise BadInput(f"cannot write {value!r} into a world file")


__all__: Sequence[str] = ["World", "Landmark", "PathCost", "generate", "as_points"]
