"""Stiffness prediction and stiffness-targeted design.

``predict(spec)`` gives the axial stiffness (N/m) of a single or double REBO
from a model with a stated validity domain (the paper's fitted law by
default, or a user calibration); ``design(target_N_per_m)`` ranks the single
and concentric-pair springs that reach a target; ``force_stroke(spec)`` gives
the force-stroke curve with its Hookean and solid regions.  ``PhysicsModel``
(``stiffness.physics``, loaded on first use) is the shell model for any geometry
and sheet; pass it as ``model=`` to ``predict``, ``design`` and ``force_stroke``.
"""

from .calibration import fit_calibration, load_calibration
from .combine import parallel, robot_stiffness, series
from .curve import ForceStrokeCurve, force_stroke, stack_height
from .design import Design, DesignLimits, DesignResult, TargetOutOfReach, design, sweep
from .model import PAPER_LAW, Domain, LinearBetaLaw, Prediction, StiffnessModel, predict
from .stress import effective_area, stress_strain


def __getattr__(name: str):
    # the physics model loads only when asked for (it pulls in the shell mesh and the sparse solvers)
    if name == "PhysicsModel":
        from .physics.model import PhysicsModel

        return PhysicsModel
    raise AttributeError(name)


__all__ = [
    "PAPER_LAW", "Design", "DesignLimits", "DesignResult", "Domain", "ForceStrokeCurve", "LinearBetaLaw",
    "Prediction", "StiffnessModel", "TargetOutOfReach", "design", "effective_area", "fit_calibration",
    "force_stroke", "load_calibration", "parallel", "predict", "robot_stiffness", "series", "stack_height",
    "stress_strain", "sweep",
]
