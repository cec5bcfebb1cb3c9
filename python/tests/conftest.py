"""Shared fixtures: the repository's fixtures folder and the da-tpp command line to compare against."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path
from typing import List, Tuple

import pytest

REPO = Path(__file__).resolve().parents[2]
FIXTURES = REPO / "fixtures"


def cli_binary() -> Path:
    """The da-tpp binary: $DA_TPP_BIN, else the workspace's release build, else its debug build."""
    env = os.environ.get("DA_TPP_BIN")
    candidates = [Path(env)] if env else [REPO / "target" / "release" / "da-tpp", REPO / "target" / "debug" / "da-tpp"]
    for c in candidates:
        if c.is_file():
            return c
    pytest.skip("no da-tpp binary: build it (cargo build --release -p tpp-supervisor) or set DA_TPP_BIN")
    raise AssertionError  # unreachable


def run_cli(*args: str) -> Tuple[int, str, str]:
    """Runs da-tpp with ``args``: (exit code, stdout, stderr)."""
    out = subprocess.run([str(cli_binary()), *args], capture_output=True, text=True, timeout=300)
    return out.returncode, out.stdout, out.stderr


def cli_sentence(stderr: str) -> str:
    """The one sentence of a da-tpp error on stderr, without its ``da-tpp: `` prefix."""
    lines: List[str] = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("da-tpp: "), stderr
    return lines[0][len("da-tpp: "):]


TIME_FIELDS = ("planning_time_s", "time_to_connected_s", "time_to_all_pairs_s", "solve_time_s", "wall_time_s",
               "latency_s")


def without_times(text: str) -> str:
    """``text`` (JSON) with the values of the fields that measure wall-clock time blanked."""
    for field in TIME_FIELDS:
        text = re.sub(rf'("{field}":\s*)(-?[0-9.eE+-]+|null)', r"\1T", text)
    return text


@pytest.fixture
def fixtures() -> Path:
    return FIXTURES
