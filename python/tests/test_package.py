"""The package as installed: typed (py.typed, the native module's stubs), documented, an abi3 module."""

from __future__ import annotations

import inspect
from pathlib import Path

import da_tpp
from da_tpp import _da_tpp


def test_the_package_is_typed_and_abi3() -> None:
    here = Path(da_tpp.__file__).parent
    assert (here / "py.typed").is_file()
    stub = (here / "_da_tpp.pyi").read_text()
    for name in ("NativeWorld", "NativeTrace", "def paths", "def plan", "def task", "def simulate", "def generate"):
        assert name in stub, name
    assert Path(_da_tpp.__file__).name.endswith(".abi3.so"), _da_tpp.__file__


def test_every_public_name_is_documented() -> None:
    for name in da_tpp.__all__:
        item = getattr(da_tpp, name)
        if name == "ProgressCallback":
            continue
        assert inspect.getdoc(item), name
        if inspect.isclass(item):
            for member, value in vars(item).items():
                if not member.startswith("_") and callable(value) or isinstance(value, property):
                    if not member.startswith("_"):
                        assert inspect.getdoc(value), f"{name}.{member}"
