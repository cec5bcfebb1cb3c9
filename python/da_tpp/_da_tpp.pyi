"""Type stubs of the native module da_tpp._da_tpp (Rust, PyO3). Use the documented wrappers in da_tpp."""

from typing import Any, Callable, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

POLL_S: float

_Report = Optional[Callable[[int, int, float], Any]]

class NativeWorld:
    @staticmethod
    def load(path: str) -> "NativeWorld": ...
    @staticmethod
    def from_toml(text: str, path: Optional[str] = None) -> "NativeWorld": ...
    def validate(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def bounds(self) -> Tuple[Tuple[float, float], Tuple[float, float]]: ...
    @property
    def robot_radius(self) -> float: ...
    @property
    def landmarks(self) -> List[Tuple[str, Tuple[float, float], List[str]]]: ...
    @property
    def mission(self) -> Tuple[str, Optional[str]]: ...
    @property
    def obstacle_count(self) -> int: ...
    def to_toml(self) -> str: ...
    def clearance(self, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def cost(self, path: npt.NDArray[np.float64]) -> Tuple[bool, Optional[float], float, Optional[float]]: ...

class NativeTrace:
    def to_json(self) -> str: ...
    @property
    def completed(self) -> bool: ...
    def executed_path(self) -> npt.NDArray[np.float64]: ...
    def write_html(self, path: str) -> None: ...
    def write_mcap(self, path: str) -> None: ...
    def write_svg(self, path: str) -> None: ...

def paths(
    world: NativeWorld,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    seed: Optional[int] = None,
    on_progress: _Report = None,
) -> Tuple[str, bool]: ...
def plan(
    world: NativeWorld,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    seed: Optional[int] = None,
    task_planner: str = "native",
    on_progress: _Report = None,
) -> Tuple[str, int, bool]: ...
def task(problem: str, name: str, solver: str = "auto", time: float = 1.0, seed: int = 1) -> Tuple[str, int]: ...
def simulate(
    world: NativeWorld,
    time: Optional[float] = None,
    iterations: Optional[int] = None,
    seed: Optional[int] = None,
    task_planner: str = "native",
    anytime_rate: float = 400.0,
    anytime_period: Optional[float] = None,
    realtime: bool = False,
    record: bool = True,
    on_progress: _Report = None,
) -> Tuple[NativeTrace, bool]: ...
def generate(
    kind: str,
    size: float = 100.0,
    landmarks: int = 8,
    seed: int = 1,
    layout: Optional[str] = None,
    unknown: Optional[float] = None,
    density: Optional[float] = None,
    name: Optional[str] = None,
    movers: int = 0,
    transient: int = 0,
) -> str: ...
def panic_in_worker() -> None: ...
