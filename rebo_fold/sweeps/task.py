"""One design of a study, solved: a pure function of (study, point) that returns one row.

A worker imports the installed rebo_fold and runs exactly what ``rebo stiffness``
runs: the study carries that job (``Study.solve``, ``jobs.stiffness``) and the spec
reader (``Study.read_design``), so a row's K is the command's K and this layer
sits below the jobs.  A design the toolkit refuses is a
row with the refusal's one line; an unexpected failure is a row too, never a crash of
the study.  Every row names its model, calibration and validation status.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import SpecError
from .grid import SHEET_FIELDS

# what each kind of model has been checked against (docs/physics.md, docs/stiffness.md)
VALIDATION = {
    "law": "the paper's fitted line over its seven single-layer specimens (R^2 0.95); outside them an extrapolation",
    "calibration": "a line fitted to the user's own measured points; outside them an extrapolation",
    "physics": "verified against OpenSees within 1 %; not yet validated against the measured springs",
}


@dataclass(frozen=True)
class Study:
    """What every point shares: the base design, the model (with its options), and the job that solves a
    design and the reader that makes one from a spec table (what ``rebo stiffness`` runs and reads)."""

    base: Any                  # ReboSpec or DoubleSpec
    model: Any                 # a StiffnessModel (the paper's law, a user calibration, the physics model)
    solve: Callable[..., Any]  # (design, model=...) -> a JobResult whose report has the prediction and curve
    read_design: Callable[[dict[str, Any]], Any]    # a spec table -> a validated design
    timeout: float | None = None    # seconds one design may take

    @property
    def kind(self) -> str:
        return "physics" if hasattr(self.model, "facts") else "law"

    @property
    def validation(self) -> str:
        """What the study's model has been checked against (every row says it)."""
        from ..stiffness.model import PAPER_LAW

        if self.kind == "law" and self.model != PAPER_LAW:
            return VALIDATION["calibration"]
        if self.kind == "physics":         # and what its K is not yet: the shape caveat of its calibration
            return f"{VALIDATION['physics']}; {self.model.caveat()['text']}"
        return VALIDATION[self.kind]


def check_layer_axis(name: str, double: bool) -> None:
    """An axis of one layer (``outer.FIELD``) needs a double base: refused on a single one."""
    layer, _, field = name.rpartition(".")
    if layer and not double:
        raise SpecError(name, "sets one layer of a double design, but the base is a single layer",
                        f"{field} without {layer}.")


def design_of(study: Study, point: dict[str, Any]) -> Any:
    """The study's base design with the point's spec fields set (validated as a spec file is)."""
    changes = {k: v for k, v in point.items() if k != "sheet" and k not in SHEET_FIELDS}
    data = study.base.to_dict()
    double = "outer" in data
    for name, value in changes.items():
        check_layer_axis(name, double)
        layer, _, field = name.rpartition(".")
        if double:
            for part in ([layer] if layer else ["outer", "inner"]):
                data[part][field] = value
        else:
            data[field] = value
    return study.read_design(data)


def model_of(study: Study, point: dict[str, Any]) -> Any:
    """The study's model, with the point's sheet (a preset name) and sheet constants."""
    fields = {k: point[k] for k in SHEET_FIELDS if k in point}
    if "sheet" not in point and not fields:
        return study.model
    from ..stiffness.physics.sheets.presets import resolve_sheet

    sheet = resolve_sheet(point.get("sheet", study.model.sheet)).replace(**fields)
    return dataclasses.replace(study.model, sheet=sheet)


def key_of(study: Study, point: dict[str, Any]) -> str:
    """A content hash of the design, the model, its calibration and the toolkit version (the store's key)."""
    from ..version import __version__

    try:
        design = design_of(study, point).to_dict()
        model = model_of(study, point).describe()
    except SpecError:                      # an infeasible point: keyed by what was asked
        design, model = {"base": study.base.to_dict(), "point": point}, study.model.describe()
    text = json.dumps({"design": design, "model": model, "version": __version__}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _energy(layers: dict[str, Any]) -> dict[str, float]:
    """Shares of stretching, bending and creases in the strain energy, summed over the layers."""
    totals = {"stretching": 0.0, "bending": 0.0, "creases": 0.0}
    for layer in layers.values():
        for k in totals:
            totals[k] += layer["energy_detail_N_mm"][k]
    whole = sum(totals.values()) or 1.0
    return {f"energy_{k}": v / whole for k, v in totals.items()}


EMPTY = {"stiffness_N_per_m": None, "usable_stroke_mm": None, "first_bifurcation_stroke_mm": None,
         "energy_stretching": None, "energy_bending": None, "energy_creases": None}


def _solve(study: Study, point: dict[str, Any]) -> dict[str, Any]:
    design = design_of(study, point)
    model = model_of(study, point)
    report = study.solve(design, model=model).report
    row = {**EMPTY, "stiffness_N_per_m": float(report["prediction"]["stiffness_N_per_m"]),
           "usable_stroke_mm": float(report["curve"]["usable_stroke_mm"])}
    if "physics" in report:
        row.update(_energy(report["physics"]["layers"]))
        row["first_bifurcation_stroke_mm"] = report["curve"].get("first_bifurcation_stroke_mm")
    return row


def solve_point(study: Study, index: int, point: dict[str, Any]) -> dict[str, Any]:
    """The row of one point: its inputs, K and what the model says beside it, or why there is none."""
    start = time.perf_counter()
    answer: dict[str, Any] = {}

    def work() -> None:
        try:
            answer.update(_solve(study, point), feasible=True, reason=None)
        except SpecError as exc:
            answer.update(EMPTY, feasible=False, reason=" ".join(str(exc).split()))
        except Exception as exc:  # a defect must not end the study: the row says what happened
            answer.update(EMPTY, feasible=False, reason=f"internal error: {type(exc).__name__}: {exc}")

    if study.timeout is None:
        work()
    else:  # the solve cannot be interrupted; past the limit its row says so and the solve is abandoned
        runner = threading.Thread(target=work, daemon=True)
        runner.start()
        runner.join(study.timeout)
        if runner.is_alive():
            answer = {**EMPTY, "feasible": False,
                      "reason": f"timeout: took longer than the per-design limit of {study.timeout:g} s"}
    model = study.model
    describe = model.describe()
    calibration = describe.get("calibration")
    return {"index": index, "key": None, **point, **answer, "model": model.name,   # the caller keys the row
            "calibration": json.dumps(calibration, sort_keys=True) if isinstance(calibration, dict)
            else str(describe.get("source", "")),
            "validation": study.validation, "seconds": time.perf_counter() - start,
            "host": f"{socket.gethostname()}:{os.getpid()}"}
