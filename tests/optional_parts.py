"""Tests that need an optional part skip without it, naming the command that installs it,
and fail instead when ``REBO_REQUIRE_ALL=1`` says every part must be there (``.ci/run`` sets it,
so nothing skips in CI)."""

from __future__ import annotations

import importlib
import os
import shutil
from pathlib import Path
from types import ModuleType

import pytest

REQUIRE_ALL = "REBO_REQUIRE_ALL"
ROOT = Path(__file__).resolve().parent.parent
FOLD_JS_MODULES = ROOT / ".ci" / "node" / "node_modules"

# part -> (what it is, the command that installs it)
PARTS = {
    "fe": ("OpenSees (openseespy), the physics model's reference FE engine",
           'pip install ".[fe]" (it links libblas3 and liblapack3: apt-get install -y libblas3 liblapack3)'),
    "cholmod": ("CHOLMOD (cholespy), the physics model's fast solver", 'pip install ".[fast]"'),
    "sweep": ("Dask and pyarrow, which rebo sweep runs on", 'pip install ".[sweep]"'),
    "chromium": ("Debian's chromium, for the browser tests", "apt-get install -y chromium"),
    "inkscape": ("Inkscape, the reference SVG reader", "apt-get install -y inkscape"),
    "fold_js": ("the npm FOLD library, the reference FOLD reader",
                f"npm install --prefix {FOLD_JS_MODULES.parent} fold@0.12.0"),
}


def required() -> bool:
    return os.environ.get(REQUIRE_ALL, "") == "1"


def missing(part: str, why: str = "") -> None:
    """Skip the calling test (or module) for want of ``part``; fail if every part is required."""
    what, command = PARTS[part]
    text = f"{what} is not available{f' ({why})' if why else ''}; install it with: {command}"
    if required():
        pytest.fail(f"{text} [{REQUIRE_ALL}=1 requires every optional part]", pytrace=False)
    pytest.skip(text, allow_module_level=True)


def module(name: str, part: str) -> ModuleType:
    """``import name``, or skip/fail as ``missing`` says."""
    try:
        return importlib.import_module(name)
    except Exception as exc:   # openseespy raises RuntimeError when its BLAS is missing
        missing(part, f"import {name}: {type(exc).__name__}: {exc}")
        raise  # pragma: no cover  (missing() never returns)


def program(name: str, part: str) -> str:
    """The path of a program on PATH, or skip/fail."""
    found = shutil.which(name)
    if found is None:
        missing(part, f"{name} is not on PATH")
    assert found is not None
    return found
