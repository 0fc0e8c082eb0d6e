"""Stiffness prediction and stiffness-targeted design.

``predict(spec)`` gives the axial stiffness (N/m) of a single or double REBO
from a model with a stated validity domain (the paper's fitted law by
default, or a user calibration); ``design(target_N_per_m)`` ranks the single
and concentric-pair springs that reach a target; ``force_stroke(spec)`` gives
the force-stroke curve with its Hookean and solid regions.
"""

from .calibration import fit_calibration, load_calibration
from .combine import parallel, robot_stiffness, series
from .curve import ForceStrokeCurve, force_stroke, stack_height
from .design import Design, DesignLimits, DesignResult, TargetOutOfReach, design, sweep
from .model import PAPER_LAW, Domain, LinearBetaLaw, Prediction, StiffnessModel, predict
from .stress import effective_area, stress_strain

__all__ = [
    "PAPER_LAW", "Design", "DesignLimits", "DesignResult", "Domain", "ForceStrokeCurve", "LinearBetaLaw",
    "Prediction", "StiffnessModel", "TargetOutOfReach", "design", "effective_area", "fit_calibration",
    "force_stroke", "load_calibration", "parallel", "predict", "robot_stiffness", "series", "stack_height",
    "stress_strain", "sweep",
]
