"""rebo_fold: exact, laser-ready REBO origami springs.

The public API is re-exported lazily so that ``import rebo_fold`` (and the
CLI's ``--help``) stays fast: heavy modules load on first use.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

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
    "write_patterns": "rebo_fold.formats.bundle",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'rebo_fold' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
