"""The stiffness models the toolkit offers by name: one table that the server (and any front end) lists.

A model is registered by one entry in ``MODELS``: a short key, what it is,
and where its object lives as ``"module:attribute"``.  The module is imported
only when the model is used, so a slow or heavy model (a physics solver)
costs nothing until it is asked for.  User calibrations are not listed: they
are fitted from the user's own points (``calibration.fit_calibration``).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

from ..errors import SpecError


@dataclass(frozen=True)
class ModelEntry:
    key: str            # what a request names, e.g. "paper"
    summary: str        # one line for a menu
    target: str         # "package.module:ATTRIBUTE" holding a StiffnessModel
    live: bool = True   # fast enough (milliseconds) to answer every change a designer makes; a model of
                        # seconds (a physics solve) is computed when asked for


MODELS: tuple[ModelEntry, ...] = (
    ModelEntry("paper", "the paper's fitted linear law in the cone angle (its single-layer specimens)",
               "rebo_fold.stiffness.model:PAPER_LAW"),
    ModelEntry("physics", "the shell model of the folded sheet (any sides, size, layer height, cone angle and "
               "sheet; calibrated crease constants, converged mesh estimate)",
               "rebo_fold.stiffness.physics.model:DEFAULT_MODEL", live=False),
)

DEFAULT_MODEL = "paper"


def model_keys() -> tuple[str, ...]:
    return tuple(m.key for m in MODELS)


def get_model(key: str) -> Any:
    """The StiffnessModel registered as ``key``; SpecError naming the known keys otherwise."""
    for entry in MODELS:
        if entry.key == key:
            module, attribute = entry.target.split(":")
            return getattr(importlib.import_module(module), attribute)
    raise SpecError("model", f"unknown stiffness model {key!r}", "one of " + ", ".join(model_keys()))
