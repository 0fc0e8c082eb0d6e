"""The one table of interface units (every report and manifest quotes from it)."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

UNITS: Mapping[str, str] = MappingProxyType({
    "length": "mm", "area": "mm^2", "volume": "mm^3", "force": "N", "time": "s", "angle": "deg",
    "stiffness": "N/m", "energy": "J", "stress": "kPa", "velocity": "mm/s", "mass": "kg",
    "damping": "N*s/m", "power": "W",
})


def units(*quantities: str) -> dict[str, str]:
    """The units of ``quantities``, in that order (what one report needs of the table)."""
    return {q: UNITS[q] for q in quantities}


MANIFEST_UNITS = units("length", "force", "time", "angle", "stiffness")
STIFFNESS_UNITS = units("stiffness", "length", "force", "energy", "angle", "stress")
JUGGLER_UNITS = units("length", "volume", "time", "angle", "velocity", "mass", "stiffness", "damping", "energy",
                      "power")
