"""rebo_fold: exact, laser-ready REBO origami springs.

The public API is re-exported lazily so that ``import rebo_fold`` (and the
CLI's ``--help``) stays fast: heavy modules load on first use.  Type checkers
see the real names through the ``TYPE_CHECKING`` imports below.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .version import __version__

if TYPE_CHECKING:  # pragma: no cover
    from . import jobs
    from .api import write_patterns
    from .errors import SpecError
    from .formats import export, render
    from .outputs import JobResult, write_result
    from .pattern.double import DoubleSpec
    from .pattern.layout import CreasePattern, build_pattern
    from .pattern.presets import preset
    from .pattern.rest_state import rest_state
    from .pattern.spec import ReboSpec, ThetaRule

# name -> the module that defines it (loaded on first use)
_EXPORTS = {
    "ReboSpec": "rebo_fold.pattern.spec",
    "ThetaRule": "rebo_fold.pattern.spec",
    "DoubleSpec": "rebo_fold.pattern.double",
    "SpecError": "rebo_fold.errors",
    "build_pattern": "rebo_fold.pattern.layout",
    "CreasePattern": "rebo_fold.pattern.layout",
    "rest_state": "rebo_fold.pattern.rest_state",
    "preset": "rebo_fold.pattern.presets",
    "export": "rebo_fold.formats",
    "render": "rebo_fold.formats",
    "JobResult": "rebo_fold.outputs",
    "write_result": "rebo_fold.outputs",
    "write_patterns": "rebo_fold.api",
}

__all__ = ["CreasePattern", "DoubleSpec", "JobResult", "ReboSpec", "SpecError", "ThetaRule", "__version__",
           "build_pattern", "export", "jobs", "preset", "render", "rest_state", "write_patterns", "write_result"]


def __getattr__(name: str) -> Any:
    if name == "jobs":
        return importlib.import_module("rebo_fold.jobs")
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rebo_fold' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
