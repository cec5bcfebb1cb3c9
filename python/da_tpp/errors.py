"""The exceptions of da_tpp: the command line's exit codes as Python exceptions.

Each carries the command line's one sentence (``str(e)``) and its exit code (``e.code``):

- :class:`BadInput` (exit 2): a bad world, file, argument or value; also a :class:`ValueError`.
- :class:`NoPlan` (exit 3): no plan exists (a task landmark or the goal proven unreachable), or a
  simulated mission that did not complete; ``e.result`` holds the answer all the same.
- :class:`Unconnected` (exit 4): no plan found within the budget (task landmarks neither reached nor
  proven unreachable); ``e.result`` holds the partial plan.
- :class:`InternalError` (exit 1): a bug in da-tpp (a Rust panic); the interpreter goes on.
"""

from __future__ import annotations

from typing import Any, Optional

__all__ = ["Error", "BadInput", "NoPlan", "Unconnected", "InternalError"]


class Error(Exception):
    """Any failure of da_tpp (the command line's exit 1); the base of the others."""

    code: int = 1

    def __init__(self, message: str, result: Optional[Any] = None) -> None:
        super().__init__(message)
        #: The answer that came with the failure (a Plan, TaskResult or Trace), when there is one.
        self.result = result


class BadInput(Error, ValueError):
    """Bad input: a world, file, argument or value the command line refuses with exit code 2."""

    code = 2


class NoPlan(Error):
    """No plan exists (exit 3): a task landmark or the goal is proven unreachable; or a simulated
    mission that did not complete. ``result`` holds the plan, task answer or trace."""

    code = 3


class Unconnected(Error):
    """No plan found within the budget (exit 4): task landmarks neither reached nor proven
    unreachable. ``result`` holds the partial plan."""

    code = 4


class InternalError(Error):
    """A bug in da-tpp: a panic in the Rust code, caught at the boundary."""

    code = 1
